// `trajsim inspect ROBOT`: what a URDF or MJCF model offers trajsim (joints, actuators, sites,
// limits, masses, the springs' modes) and every property that keeps trajsim from driving it,
// each named with its fix (model/model_inspection.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace trajsim::cli {

/// Adds the `inspect` subcommand; returns the function that runs it.
std::function<int()> add_inspect_command(CLI::App& app);

}  // namespace trajsim::cli
