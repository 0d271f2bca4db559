// Parallel and sharded sweeps: the runs of a SweepPlan on worker threads, their
// table, and the merge of shard outputs (`trajsim sweep`, `trajsim merge`); the one sweep
// engine, also under `trajsim compare --sweep` (compare_sweep).
//
// Output directory of a sweep (or of one shard of it):
//   plan.json             what was swept: the sweep's name, the base scenario (name and
//                         text), the grid, the run count, and the shard this directory holds
//   runs/<id>/            run.h5 and summary.json of each run (run_scenario)
//   sweep.{csv,json,md}   the table: one row per run of the shard, by run index; written
//                         last, only when every run of the shard is complete
// Nothing in the table depends on timing, the worker count or the shard split, so the
// same sweep gives the same bytes however it ran; merge writes the same three files from
// the shards' runs and links (or copies) the runs into its own runs/.
//
// Each worker owns the mjData of its run (run_scenario); the robot's mjModel is loaded
// once per robot file and shared, read-only. A run whose summary.json is on disk is
// complete: run.h5 and summary.json are each written under a temporary name and renamed,
// summary.json last.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "trajsim/records/comparison.hpp"
#include "trajsim/records/summary.hpp"
#include "trajsim/scenario/sweep_plan.hpp"

namespace trajsim::sim {

/// Where a sweep stands, for a progress line (no timings ever reach the table).
struct SweepProgress {
  std::size_t done = 0;     //!< runs finished by this invocation
  std::size_t pending = 0;  //!< runs this invocation executes (done included)
  std::size_t skipped = 0;  //!< runs already complete (--resume)
  std::size_t failed = 0;   //!< finished runs with ok = false
  double elapsed_s = 0;     //!< wall time since the first run started [s]
  std::string last;         //!< the run that just finished: "r0007 scurve profile.jmax=50"
};

/// How a sweep runs.
struct SweepOptions {
  std::string out_dir;  //!< the output directory (see above)
  int jobs = 1;         //!< worker threads, >= 1
  Shard shard;          //!< the slice of the runs this invocation runs
  bool resume = false;  //!< skip runs that are complete in out_dir (the plan must match)
  /// Set (by a signal handler) to stop: no new run starts, runs in flight stop at their
  /// next control update and write nothing, and no table is written.
  const std::atomic<bool>* cancel = nullptr;
  /// Called after each run, from a worker, one call at a time.
  std::function<void(const SweepProgress&)> progress;
};

/// One row of a sweep's table: a complete run, read back from its directory.
struct SweepRow {
  SweepRun run;
  nlohmann::ordered_json summary;  //!< runs/<id>/summary.json as written
  Summary parsed;                  //!< the same, parsed
};

/// What a sweep did.
struct SweepOutcome {
  std::size_t selected = 0;    //!< runs in the shard
  std::size_t executed = 0;    //!< runs simulated by this invocation
  std::size_t skipped = 0;     //!< runs already complete
  std::size_t failed = 0;      //!< runs of the shard with ok = false (executed or skipped)
  bool interrupted = false;    //!< options.cancel stopped it (then no table)
  std::vector<SweepRow> rows;  //!< the table's rows, by run index (none when interrupted)
};

/// A sweep's plan.json read back (what `--resume` and `merge` compare and expand).
struct StoredPlan {
  nlohmann::ordered_json json;  //!< the file as parsed
  std::string name, scenario;   //!< the sweep's and the base scenario's names
  std::vector<SweepAxis> axes;  //!< the grid
  std::vector<SweepRun> runs;   //!< the grid expanded (at most kMaxSweepRuns: counted first)
  Shard shard;                  //!< the shard the directory holds
};

/// Parses plan.json text; `source` names it in errors ("DIR/plan.json: ..."). A damaged or
/// forged file is an error, never a crash or a grid too large to expand (fuzz/fuzz_stored_plan).
Result<StoredPlan> parse_stored_plan(const std::string& text, const std::string& source);

/// Runs the shard's runs of the plan. Every run is checked first (scenario against its
/// robot, the plan of its move), so bad input fails before anything is simulated; the
/// error names the sweep file, the run and its values. I/O errors stop the sweep (runs in
/// flight finish) and are returned too.
Result<SweepOutcome> run_sweep(const SweepPlan& plan, const SweepOptions& options);

/// Joins the outputs of shards of one sweep into out_dir: checks that they come from the
/// same sweep (plan.json) and that every run is complete in exactly one of them, links
/// (or copies) each run into out_dir/runs/, and writes the table and plan.json as the
/// unsharded sweep would. Errors name the shard directory and the run.
struct MergeOutcome {
  std::size_t runs = 0;    //!< runs in the merged table
  std::size_t failed = 0;  //!< of which ok = false
};
/// `cancel` (may be null) stops it between runs with the error kInterrupted: the runs linked
/// so far are whole, and the table is not (re)written.
Result<MergeOutcome> merge_sweeps(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                                  const std::atomic<bool>* cancel = nullptr);

/// `trajsim compare --sweep KEY=V1,V2,...`: the plan of sweep_plan_of (the key's values by
/// the profiles), run by run_sweep into options.out_dir (every run; options.shard and
/// options.resume are not used), then, from the same runs, one comparison per value in
/// out_dir/KEY=V/: comparison.{json,csv,md} and <profile>/ holding that run's files (linked,
/// copied across file systems), what `compare --out out_dir/KEY=V` writes for the value.
struct CompareSweepOutcome {
  SweepPlan plan;                       //!< the plan that ran
  SweepOutcome sweep;                   //!< its runs and table rows
  std::vector<Comparison> comparisons;  //!< one per value, in order (none when interrupted)
};
Result<CompareSweepOutcome> compare_sweep(const Scenario& s, const SweepSpec& spec,
                                          const std::vector<std::string>& profiles, const SweepOptions& options);

/// The table files of a sweep, from the runs' summaries (SweepRow, above).
std::string sweep_csv(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows);
std::string sweep_json(const std::string& name, const std::string& scenario, const std::vector<SweepAxis>& axes,
                       const std::vector<SweepRow>& rows);
std::string sweep_table_markdown(const std::string& name, const std::string& scenario,
                                 const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows);

}  // namespace trajsim::sim
