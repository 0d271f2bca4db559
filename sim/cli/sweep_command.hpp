// `trajsim sweep`: a grid of runs on worker threads, sharded for a job array (the join of
// the shards' outputs is `trajsim merge`, merge_command.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

#include "cli_util.hpp"
#include "trajsim/campaign/parallel_sweep.hpp"

namespace trajsim::cli {

/// Installs the handlers of SIGINT and SIGTERM (the first asks for a clean stop, a second
/// kills at once) and returns the flag the first one sets. A command that installs them
/// passes the flag to all of its long work (run, compare, merge, sweep, tune, check).
const std::atomic<bool>* cancel_on_signals();

/// The progress line of a sweep on stderr, rewritten in place; cleared when the last run is
/// done. `prefix` goes in front ("round 3 ").
void sweep_progress_line(const sim::SweepProgress& p, const std::string& prefix);

/// That line's text: "[done/pending] pct% rate runs/s ETA m:ss (n failed)  last", cut at
/// 100 characters.
std::string progress_text(const sim::SweepProgress& p, const std::string& prefix);

/// Overall progress of a command's runs (compare, check): the sweep's line over `total`
/// runs, with the rate and ETA since it was made; nothing when `quiet` or when stderr is not
/// a terminal. update() from one thread at a time (compare_scenario calls its progress
/// under a lock).
class RunProgress {
 public:
  RunProgress(std::size_t total, bool quiet);
  /// `done` of the total runs are finished, the last one `what`.
  void update(std::size_t done, const std::string& what);

 private:
  sim::SweepProgress p_;
  bool enabled_;
  std::chrono::steady_clock::time_point t0_;
};

/// Adds the `sweep` subcommand; returns the function that runs it.
std::function<int()> add_sweep_command(CLI::App& app);

}  // namespace trajsim::cli
