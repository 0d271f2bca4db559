#include "tune_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "cli_util.hpp"
#include "render_flags.hpp"
#include "sweep_command.hpp"
#include "trajsim/campaign/tune.hpp"

namespace trajsim::cli {
namespace {

namespace fs = std::filesystem;

struct TuneCliOptions {
  std::string scenario, out, amax = "0.25:2", jmax = "0.25:4", robust;
  std::vector<std::string> profiles;
  int jobs = 0;
  bool keep_runs = false;
  RenderFlags render;  // --render, --frames, --size, --fps, --quiet
};

int run_tune_command(const TuneCliOptions& o) {
  auto s = sim::load_scenario(o.scenario);
  if (!s) return fail("tune", s.error());
  const bool rendering = o.render.render || o.render.frames;
  auto render = render_options(o.render, *s);
  if (!render) return fail("tune", render.error());
  sim::TuneOptions to;
  auto a = sim::parse_tune_range(o.amax, "--amax-scale");
  if (!a) return fail("tune", a.error());
  to.amax = *a;
  auto j = sim::parse_tune_range(o.jmax, "--jmax-scale");
  if (!j) return fail("tune", j.error());
  to.jmax = *j;
  if (!o.robust.empty()) {
    auto r = sim::parse_tune_robust(o.robust);
    if (!r) return fail("tune", r.error());
    to.robust = *r;
  }
  to.profiles = o.profiles;
  to.keep_runs = o.keep_runs;
  to.out_dir = o.out.empty() ? (fs::path("output") / (s->name + "_tune")).string() : o.out;
  to.jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  to.cancel = cancel_on_signals();
  serve_large_blocks_from_the_heap();
  const bool tty = !o.render.quiet && isatty(fileno(stderr));
  if (tty) {
    to.progress = [](int round, const sim::SweepProgress& p, std::size_t before) {
      sweep_progress_line(p, "round " + std::to_string(round) + " (" + std::to_string(before) + " runs before) ");
    };
  } else if (!o.render.quiet) {
    // not a terminal (a log, a batch job): one line per round, when it is done
    to.progress = [](int round, const sim::SweepProgress& p, std::size_t before) {
      if (p.done != p.pending) return;
      std::fprintf(stderr, "trajsim tune: round %d: %zu runs in %.1f s (%zu before)\n", round, p.done, p.elapsed_s,
                   before);
    };
  }
  auto r = sim::run_tune(*s, to);
  if (!r) return fail("tune", r.error());
  if (r->interrupted) {
    std::fprintf(stderr, "trajsim tune: interrupted after %d rounds (%zu runs); no tables written\n", r->rounds,
                 r->runs);
    return kExitInterrupted;
  }
  const sim::TunePoint& w = r->history[r->overall];
  std::printf("tune %s: %zu points, %zu runs, %d rounds, %.1f s\n", r->scenario.c_str(), r->history.size(), r->runs,
              r->rounds, r->wall_s);
  std::printf("best: %s k_a %.4f", w.profile.c_str(), w.amax_scale);
  if (sim::tune_uses_jerk(w.profile)) std::printf(" k_j %.4f", w.jmax_scale);
  if (w.cycle_time) {
    std::printf(": move %.4f s + settling %.4f s = cycle %.4f s\n", w.move_time, *w.settling_time, *w.cycle_time);
  } else {
    std::printf(": %s\n", w.feasible ? "no candidate settled within the hold window" : "no feasible point");
  }
  std::printf("wrote %s/{tune.md,tune.json,history.csv,pareto.csv,best.yaml,comparison.{json,csv,md}}\n",
              to.out_dir.c_str());
  const int status = w.cycle_time ? 0 : 1;
  if (!rendering) return status;
  // the pictures of the comparison's runs (as given, each candidate's best): their run.h5 are kept
  auto pictures = sim::render_comparison(*s, r->comparison, to.out_dir, *render);
  if (!pictures) {
    std::fprintf(stderr, "trajsim tune: rendering failed: %s\n", pictures.error().message.c_str());
    return 1;
  }
  std::printf("wrote %s\n", pictures->report.c_str());
  return status;
}

}  // namespace

std::function<int()> add_tune_command(CLI::App& app) {
  auto o = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand("tune", "Find the profile, limits and shaper of least cycle time, in physics");
  std::ostringstream profiles;
  for (const auto& p : sim::default_tune_profiles()) profiles << (profiles.tellp() ? "," : "") << p;
  // built with += (GCC 12 warns falsely on "literal" + std::string temporaries)
  std::string footer =
      "Searches point-to-point profiles for the least cycle time: move time + settling time within the\n"
      "scenario's band, with no actuator at its effort limit. Each candidate's free factors scale the\n"
      "scenario's limits: amax by k_a (every family), jmax by k_j (the S-curve); vmax stays. Shapers are\n"
      "designed once, on the dominant closed-loop mode of the scenario as given (DIR/probe/), and kept\n"
      "for every run. The search: a grid per candidate (7 points in k_a; 5 x 5 for the S-curve), then\n"
      "compass searches from its two best local minima, the step halving down to 0.1 %; each round runs\n"
      "in parallel, and the result does not depend on --jobs. An unsettled point ranks by its residual\n"
      "(settling.peak_deviation, the largest distance from the target in the hold window, / band),\n"
      "so the search finds the zeros of an undamped plant too.\n"
      "--robust KEY=LO:HI[:N] judges each point on its worst case over N values of KEY (default 3).\n"
      "Writes DIR/history.csv (every point), DIR/pareto.csv (move vs settling time), DIR/tune.{md,json}\n"
      "(each candidate's best, the best against the best unshaped), DIR/best.yaml (the scenario with the\n"
      "best profile: `trajsim run DIR/best.yaml`), and each round's sweep in DIR/rounds/NN/ (every run's\n"
      "summary.json; run.h5 only for each candidate's best point unless --keep-runs). DIR/comparison.{json,\n"
      "csv,md}: the scenario as given and each candidate's best (its worst case), side by side; --render\n"
      "adds their videos, side_by_side.mp4 and report.html, as `compare --render` does.\n"
      "Default candidates: ";
  footer += profiles.str();
  footer +=
      " (shaped ones only on a compliant robot).\n"
      "Exit status: 0 a point settled, 1 none did or rendering failed (the tables are complete), 2 bad\n"
      "input, 130 interrupted (SIGINT/SIGTERM).";
  cmd->footer(footer);
  cmd->add_option("scenario", o->scenario, "point-to-point scenario YAML file")->required();
  cmd->add_option("--profiles,--profile", o->profiles, "candidates, e.g. scurve,trapezoidal+zv (default: above)")
      ->delimiter(',');
  cmd->add_option("--amax-scale", o->amax, "LO:HI of k_a, or one value to fix it (default 0.25:2)");
  cmd->add_option("--jmax-scale", o->jmax, "LO:HI of k_j, or one value to fix it (default 0.25:4)");
  cmd->add_option("--robust", o->robust, "KEY=LO:HI[:N]: minimize the worst case over N values of KEY");
  cmd->add_option("--jobs,-j", o->jobs, "worker threads (default: the number of CPUs)")->check(CLI::Range(1, 4096));
  cmd->add_option("--out", o->out, "output directory (default output/<scenario>_tune)");
  cmd->add_flag("--keep-runs", o->keep_runs, "keep every run's run.h5 (default: each candidate's best only)");
  add_render_flags(*cmd, o->render);
  return [o] { return run_tune_command(*o); };
}

}  // namespace trajsim::cli
