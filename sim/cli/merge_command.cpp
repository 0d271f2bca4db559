#include "merge_command.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "sweep_command.hpp"
#include "trajsim/campaign/parallel_sweep.hpp"

namespace trajsim::cli {
namespace {

struct MergeCliOptions {
  std::vector<std::string> shards;
  std::string out;
};

int run_merge_command(const MergeCliOptions& o) {
  const std::atomic<bool>* cancel = cancel_on_signals();
  auto r = sim::merge_sweeps(o.shards, o.out, cancel);
  if (!r) {
    return fail_or_interrupted("merge", r.error(), cancel,
                               "the runs linked so far are whole; the table was not written (merge again)");
  }
  std::printf("merged %zu shard directories: %zu runs, %zu failed; wrote %s/sweep.{csv,json,md}\n", o.shards.size(),
              r->runs, r->failed, o.out.c_str());
  return r->failed == 0 ? 0 : 1;
}

}  // namespace

std::function<int()> add_merge_command(CLI::App& app) {
  auto o = std::make_shared<MergeCliOptions>();
  CLI::App* cmd = app.add_subcommand("merge", "Join the output directories of a sweep's shards into one table");
  cmd->footer(
      "Checks that the directories hold shards of one sweep (plan.json) and that every run is complete\n"
      "in exactly one of them, links (or copies) the runs into DIR/runs/ and writes DIR/sweep.{csv,json,md},\n"
      "byte for byte the table of the unsharded sweep. A run is taken only when its run.h5 is the one\n"
      "its summary.json records and it was made from this plan; DIR must be new or hold this sweep.\n"
      "Exit status: 0 every run ok, 1 a run failed, 2 bad input (a run missing, incomplete or in two\n"
      "shards, shards of different sweeps), 130 interrupted (SIGINT/SIGTERM).");
  cmd->add_option("shards", o->shards, "shard output directories")->required();
  cmd->add_option("--out", o->out, "output directory")->required();
  return [o] { return run_merge_command(*o); };
}

}  // namespace trajsim::cli
