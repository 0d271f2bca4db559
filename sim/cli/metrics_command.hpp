// `trajsim metrics`: what every column of the result tables means, in the words of the one
// registry (records/results_table.hpp) that docs/ARCHITECTURE.md, --help and report.html quote.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace trajsim::cli {

/// Adds the `metrics` subcommand; returns the function that runs it.
std::function<int()> add_metrics_command(CLI::App& app);

}  // namespace trajsim::cli
