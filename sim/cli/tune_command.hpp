// `trajsim tune SCENARIO`: the profile family, limits and input shaper of least cycle time,
// found in physics (campaign/tune.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace trajsim::cli {

/// Adds the `tune` subcommand; returns the function that runs it.
std::function<int()> add_tune_command(CLI::App& app);

}  // namespace trajsim::cli
