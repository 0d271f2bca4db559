#include "compare_command.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "cli_util.hpp"
#include "trajsim/io/directory_lock.hpp"
#include "sweep_command.hpp"
#include "render_flags.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/campaign/compare.hpp"
#include "trajsim/campaign/parallel_sweep.hpp"
#include "trajsim/campaign/pareto.hpp"
#include "trajsim/records/results_table.hpp"
#include "trajsim/render/render_run.hpp"

namespace trajsim::cli {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct CompareOptions {
  std::string scenario, profiles, out, sweep, pareto;
  bool pareto_runs = false;
  bool self_contained = false;  // --self-contained: report.html carries its media
  int jobs = 0;                 // 0: the number of CPUs
  RenderFlags render;
};

// --pareto's jerk weights (default_pareto_weights when none are given), checked before anything runs
Result<std::vector<double>> pareto_weights(const std::string& text) {
  if (text.empty()) return sim::default_pareto_weights();
  auto w = parse_list("--pareto", text);
  if (!w) return w.error();
  for (double x : *w) {
    if (!(std::isfinite(x) && x >= 0)) {
      return invalid("--pareto", x, "a jerk weight W_J must be a finite number >= 0");
    }
  }
  return w;
}

// the first value given twice in `values`, if any
std::optional<std::string> duplicate(const std::vector<std::string>& values) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::find(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values[k]) !=
        values.begin() + static_cast<std::ptrdiff_t>(k)) {
      return values[k];
    }
  }
  return std::nullopt;
}

// a path scenario's time/jerk trade-off into DIR/pareto.{csv,md}
int write_pareto(const sim::Scenario& s, const std::vector<double>& weights, bool runs, bool quiet,
                 const std::string& out, const std::atomic<bool>* cancel) {
  auto rows = sim::pareto_scenario(s, weights);
  if (!rows) return fail("compare", rows.error());
  if (runs) {
    RunProgress overall(rows->size(), quiet);
    const auto progress = [&](std::size_t i, std::size_t) {
      overall.update(i, "pareto W_J=" + sim::format_value("%g", (*rows)[i].weight_jerk));
    };
    if (auto e = sim::pareto_physics(s, *rows, (fs::path(out) / "pareto").string(), progress, cancel))
      return fail_or_interrupted("compare", *e, cancel, "the comparison is complete; no Pareto table was written");
    // (progress comes before each run: the last one's end clears the line)
    overall.update(rows->size(), "pareto done");
  }
  const std::string md = sim::pareto_markdown(s.name, *rows);
  for (const auto& [name, text] : {std::pair{"pareto.csv", sim::pareto_csv(*rows)}, {"pareto.md", md}}) {
    if (auto e = sim::write_file_atomic((fs::path(out) / name).string(), text)) return fail("compare", *e);
  }
  std::printf("\n%s", md.c_str());
  std::printf("\nwrote %s/pareto.{csv,md}%s\n", out.c_str(),
              runs ? (" and one run per weight in " + out + "/pareto/W_J=<w>/").c_str() : "");
  return 0;
}

int run_compare(const CompareOptions& o) {
  auto s = sim::load_scenario(o.scenario);
  if (!s) return fail("compare", s.error());
  if (!o.pareto.empty() && !s->cartesian) {
    return fail("compare", Error{"--pareto: " + o.scenario + " is not a path scenario (no `path:` block)"});
  }
  if (o.pareto_runs && !s->cartesian) {
    return fail("compare", Error{"--pareto-runs: " + o.scenario + " is not a path scenario (no `path:` block)"});
  }
  const auto profiles = o.profiles.empty() ? sim::default_profiles(*s) : split(o.profiles);
  if (profiles.empty()) return fail("compare", Error{"--profiles: no profile named"});
  // one run per profile and directory: a profile named twice would write one directory twice
  if (auto d = duplicate(profiles)) return fail("compare", Error{"--profiles: '" + *d + "' is given twice"});
  const auto weights = pareto_weights(o.pareto);
  if (!weights) return fail("compare", weights.error());
  const std::string out = o.out.empty() ? (fs::path("output") / s->name).string() : o.out;
  const std::atomic<bool>* cancel = cancel_on_signals();
  // the profiles' runs on this many threads (the tables are the same whatever it is)
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (jobs > 1) serve_large_blocks_from_the_heap();
  RunProgress overall(profiles.size(), o.render.quiet);
  const auto progress = [&overall](size_t done, size_t, const std::string& what) { overall.update(done, what); };
  const bool rendering = o.render.render || o.render.frames;
  auto render = render_options(o.render, *s);
  if (!render) return fail("compare", render.error());
  if (o.self_contained && !rendering) {
    return fail("compare", Error{"--self-contained: only with --render (it is how report.html carries its media)"});
  }
  if (rendering && !o.sweep.empty()) {
    return fail("compare", Error{"--render with --sweep: render one comparison at a time (its DIR/KEY=V/)"});
  }
  if (!o.sweep.empty()) {
    auto spec = sim::parse_sweep(o.sweep);
    if (!spec) return fail("compare", spec.error());
    if (auto d = duplicate(spec->values)) {
      return fail("compare", Error{"--sweep " + spec->key + ": the value " + *d + " is given twice"});
    }
    // the sweep engine of `trajsim sweep`, one run at a time as compare runs them
    sim::SweepOptions so;
    so.out_dir = out;
    so.jobs = jobs;
    so.cancel = cancel;
    if (!o.render.quiet) {
      so.progress = [](const sim::SweepProgress& p) { sweep_progress_line(p, ""); };
    }
    auto r = sim::compare_sweep(*s, *spec, profiles, so);
    if (!r) return fail_or_interrupted("compare", r.error(), cancel, "finished runs stay; no table was written");
    if (r->sweep.interrupted) {
      return fail_or_interrupted("compare", Error{""}, cancel, "finished runs stay; no table was written");
    }
    std::printf("%s", sim::sweep_table_markdown(r->plan.name, r->plan.base.name, r->plan.axes, r->sweep.rows).c_str());
    std::printf("\nwrote %s/sweep.{csv,json,md}, plan.json, runs/ and one comparison per value in %s/%s=V/\n",
                out.c_str(), out.c_str(), spec->key.c_str());
    return 0;
  }
  auto c = sim::compare_scenario(*s, profiles, out, progress, cancel, static_cast<unsigned>(jobs));
  if (!c) return fail_or_interrupted("compare", c.error(), cancel, "finished runs stay; no table was written");
  std::printf("%s", sim::comparison_markdown(*c).c_str());
  std::printf("\nwrote %s/comparison.{json,csv,md} and one directory per profile\n", out.c_str());
  if (s->cartesian) {
    if (const int status = write_pareto(*s, *weights, o.pareto_runs, o.render.quiet, out, cancel); status != 0)
      return status;
  }
  if (!rendering) return 0;

  // the pictures, the directory held for them
  auto lock = sim::DirectoryLock::acquire(out);
  if (!lock) return fail("compare", lock.error());
  render->cancel = cancel;
  render->self_contained_report = o.self_contained;
  auto pictures = sim::render_comparison(*s, *c, out, *render, sim::evaluate_checks(*s, *c));
  if (!pictures && sim::interrupted(cancel)) {
    return fail_or_interrupted("compare", pictures.error(), cancel,
                               "the comparison is complete; no picture was left half-made");
  }
  if (!pictures) {
    std::fprintf(stderr, "trajsim compare: rendering failed: %s\n", pictures.error().message.c_str());
    return 1;
  }
  long frames = 0;
  double seconds = 0;
  for (const auto& r : pictures->runs) {
    frames += r.frames;
    seconds += r.frames_s;
  }
  if (frames > 0) {
    std::printf("rendered %ld frames of %zu runs at %dx%d in %.1f s (%.1f frames/s, encoding included)\n", frames,
                pictures->runs.size(), render->width, render->height, seconds, frames / std::max(seconds, 1e-9));
  }
  if (!pictures->side_by_side.empty()) std::printf("wrote %s\n", pictures->side_by_side.c_str());
  std::printf("wrote %s\n", pictures->report.c_str());
  return 0;
}

}  // namespace

std::function<int()> add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand("compare", "Run one scenario with several profiles and tabulate them");
  cmd->footer(
      "Each profile runs at its own minimum time under the scenario's limits, or all at the\n"
      "scenario's profile.duration when it sets one. Writes DIR/comparison.{json,csv,md} and\n"
      "DIR/<profile>/{run.h5,summary.json} (DIR default output/<scenario>).\n"
      "A path scenario (with `path:`) compares cubic_spline,lspb,bspline5 at equal execution time (the\n"
      "bspline5 optimum's via times) and also writes DIR/pareto.{csv,md}: the bspline5 optimum for each\n"
      "jerk weight W_J of --pareto (default 0,1e-5,1e-4,1e-3,1e-2,0.1) at the scenario's W_T;\n"
      "--pareto-runs also runs each optimum on the robot (DIR/pareto/W_J=<w>/{run.h5,summary.json})\n"
      "and adds what it measured to pareto.{csv,md}: path deviation, tool error, ringing at T, settling.\n"
      "--render then writes each run's video.mp4 and plots/, DIR/side_by_side.mp4 (every profile\n"
      "on one clock) and DIR/report.html, all from the recorded runs: the inputs, the model's modes,\n"
      "the scenario's checks with pass/FAIL, the tables, the plots (a path scenario's tool path and\n"
      "Pareto front among them); --self-contained carries the plots and videos inside the page.\n"
      "--sweep KEY=V1,V2,... runs every value with every profile on the engine of `trajsim sweep`\n"
      "(run r0000 the first value and profile, the profile changing fastest): DIR/plan.json,\n"
      "DIR/runs/<run>/{run.h5,summary.json}, DIR/sweep.{csv,json,md}, and per value the comparison\n"
      "DIR/KEY=V/ (comparison.{json,csv,md}, <profile>/ linked to its run). Not with --render.\n"
      "SIGINT/SIGTERM stops the run in flight or the rendering and removes what was begun.\n"
      "Exit status: 0 ran, 1 rendering failed (the tables are complete), 2 bad input, 130 interrupted."
      "\n\nThe hold window's figures (every column: trajsim metrics):\n" +
      sim::definitions_text(sim::result_tables::hold_window));
  cmd->add_option("scenario", o->scenario, "scenario YAML file")->required();
  cmd->add_option("--profiles,--profile", o->profiles,
                  "comma list (default: cubic,quintic,septic,trapezoidal,scurve; path scenarios: "
                  "cubic_spline,lspb,bspline5); --profile is the same");
  cmd->add_option("--pareto", o->pareto, "W_J1,W_J2,...: jerk weights of the Pareto table (path scenarios)");
  cmd->add_flag("--pareto-runs", o->pareto_runs,
                "also simulate each Pareto optimum and add the measured path deviation and ringing (path scenarios)");
  cmd->add_option("--out", o->out, "output directory");
  cmd->add_option("--jobs,-j", o->jobs, "profiles run at once (default: the number of CPUs; the tables are the same)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--sweep", o->sweep,
                  "KEY=V1,V2,...: one comparison per value of a scenario key, e.g. profile.jmax=20,40,80");
  add_render_flags(*cmd, o->render);
  cmd->add_flag("--self-contained", o->self_contained,
                "with --render: report.html carries its plots and videos inside (data: URIs), one file to send");
  return [o] { return run_compare(*o); };
}

}  // namespace trajsim::cli
