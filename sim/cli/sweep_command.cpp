#include "sweep_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "cli_util.hpp"
#include "trajsim/campaign/parallel_sweep.hpp"

namespace trajsim::cli {
namespace {

namespace fs = std::filesystem;

// set by SIGINT / SIGTERM; lock-free, so the handler may store to it
std::atomic<bool> g_cancel{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int) { g_cancel.store(true); }

// the first signal asks the sweep to stop cleanly; a second one (the default action,
// restored by SA_RESETHAND) kills the process at once
void install_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string clock_text(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  }
  return buf;
}

}  // namespace

std::string progress_text(const sim::SweepProgress& p, const std::string& prefix) {
  const double rate = p.elapsed_s > 0 ? p.done / p.elapsed_s : 0;
  const double eta = rate > 0 ? (p.pending - p.done) / rate : 0;
  std::string line = prefix + "[" + std::to_string(p.done) + "/" + std::to_string(p.pending) + "] " +
                     std::to_string(p.pending ? 100 * p.done / p.pending : 100) + "% ";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f runs/s ETA %s", rate, clock_text(eta).c_str());
  line += buf;
  if (p.failed) line += " (" + std::to_string(p.failed) + " failed)";
  line += "  " + p.last;
  if (line.size() > 100) line.resize(100);
  return line;
}

void sweep_progress_line(const sim::SweepProgress& p, const std::string& prefix) {
  std::fprintf(stderr, "\r%-100s", progress_text(p, prefix).c_str());
  if (p.done == p.pending) std::fprintf(stderr, "\r%100s\r", "");
  std::fflush(stderr);
}

RunProgress::RunProgress(std::size_t total, bool quiet)
    : enabled_(!quiet && isatty(fileno(stderr))), t0_(std::chrono::steady_clock::now()) {
  p_.pending = total;
}

void RunProgress::update(std::size_t done, const std::string& what) {
  if (!enabled_) return;
  p_.done = done;
  p_.last = what;
  p_.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  sweep_progress_line(p_, "");
}

const std::atomic<bool>* cancel_on_signals() {
  install_handlers();
  return &g_cancel;
}

namespace {

struct SweepCliOptions {
  std::string file, out, shard;
  int jobs = 0;
  bool resume = false, quiet = false;
};

int run_sweep_command(const SweepCliOptions& o) {
  auto plan = sim::load_sweep(o.file);
  if (!plan) return fail("sweep", plan.error());

  // the shard: --shard, else the Slurm array task, else everything
  sim::Shard shard;
  if (!o.shard.empty()) {
    auto s = sim::parse_shard(o.shard);
    if (!s) return fail("sweep", s.error());
    shard = *s;
  } else {
    auto s = sim::shard_from_environment([](const char* name) { return std::getenv(name); });
    if (!s) return fail("sweep", s.error());
    if (*s) shard = **s;
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());

  serve_large_blocks_from_the_heap();

  sim::SweepOptions so;
  so.out_dir = o.out.empty() ? (fs::path("output") / plan->name).string() : o.out;
  so.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(cores);
  so.shard = shard;
  so.resume = o.resume;
  so.cancel = cancel_on_signals();
  if (!o.quiet && isatty(fileno(stderr))) {
    so.progress = [](const sim::SweepProgress& p) { sweep_progress_line(p, ""); };
  }
  auto r = sim::run_sweep(*plan, so);
  if (!r) return fail("sweep", r.error());

  const std::string shard_text = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  if (r->interrupted) {
    if (so.progress) std::fprintf(stderr, "\r%100s\r", "");
    std::fprintf(stderr,
                 "trajsim sweep: interrupted: %zu runs finished now, %zu were complete before; "
                 "no table written (rerun with --resume to finish)\n",
                 r->executed, r->skipped);
    return kExitInterrupted;
  }
  std::printf(
      "sweep %s: %zu of %zu runs (shard %s): %zu ran, %zu skipped (complete), %zu failed; wrote %s/sweep.{csv,json,md}\n",
      plan->name.c_str(), r->selected, plan->runs.size(), shard_text.c_str(), r->executed, r->skipped, r->failed,
      so.out_dir.c_str());
  return r->failed == 0 ? 0 : 1;
}

}  // namespace

std::function<int()> add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepCliOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a grid of scenario variants in parallel (a sweep file)");
  cmd->footer(
      "SWEEP.yaml names a base scenario (relative to the sweep file) and a grid: per dotted scenario\n"
      "key a list [a, b] or a range {from, to, step}; `profile` lists profile families. Runs are the\n"
      "Cartesian product, first key slowest, numbered r0000, r0001, ...\n"
      "Writes DIR/plan.json, DIR/runs/<run>/{run.h5,summary.json} and, when every run is complete,\n"
      "DIR/sweep.{csv,json,md}: one row per run, by run index, the same bytes whatever --jobs or sharding.\n"
      "--shard I/N runs the runs whose index mod N == I (I from 0). Without --shard, a Slurm array task\n"
      "uses I = (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP, N = SLURM_ARRAY_TASK_COUNT.\n"
      "SIGINT/SIGTERM: runs in flight are abandoned (nothing of theirs is left under a final name),\n"
      "finished runs stay complete; --resume then skips them. A second signal kills at once.\n"
      "Exit status: 0 every run ok, 1 a run failed (ok: false), 2 bad input, 130 interrupted.");
  cmd->add_option("sweep", o->file, "sweep YAML file")->required();
  cmd->add_option("--jobs,-j", o->jobs, "worker threads (default: the number of CPUs)")->check(CLI::Range(1, 4096));
  cmd->add_option("--shard", o->shard, "I/N: run the I-th of N slices (run index mod N == I)");
  cmd->add_option("--out", o->out, "output directory (default output/<sweep name>)");
  cmd->add_flag("--resume", o->resume, "skip runs whose outputs are complete in the output directory");
  cmd->add_flag("--quiet,-q", o->quiet, "no progress line (it is shown only when stderr is a terminal)");
  return [o] { return run_sweep_command(*o); };
}

}  // namespace trajsim::cli
