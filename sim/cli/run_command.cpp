#include "run_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli_util.hpp"
#include "sweep_command.hpp"
#include "render_flags.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/render/render_run.hpp"
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/records/results_table.hpp"

namespace trajsim::cli {
namespace {

struct RunOptions {
  std::string scenario;
  std::string profile;
  std::string out;
  RenderFlags render;
  bool strict = false;
};

// the verdict line: "ok (no flag)" or each raised flag with its figures
std::string verdict_text(const sim::Verdict& v, const sim::Summary& s) {
  if (v.flags.empty()) return "no flag";
  std::string t;
  auto add = [&](const std::string& x) { t += (t.empty() ? "" : ", ") + x; };
  if (v.torque_saturated) {
    add(sim::format_value("torque_saturated (%.4g s, ", v.saturated_time) +
        sim::format_value("%.3g%% of the run)", 100 * v.saturated_fraction));
  }
  if (v.not_settled) add("not_settled");
  if (v.tracking_error) {
    add(sim::format_value("tracking_error (tool max %.4g mm", s.tracking.tool_max * 1e3) +
        sim::format_value(" > %.4g mm)", v.tool_error_bound * 1e3));
  }
  if (v.model_mismatch) add("model_mismatch (" + v.mismatch + ")");
  if (v.reference_over_limits) add("reference_over_limits (" + v.over_limits + ")");
  return t;
}

// one row per joint, named, each value in its joint's unit: tracking max error, peak torque / limit
std::string joint_table(const sim::Summary& s) {
  const std::size_t n = s.tracking.joint_max.size();
  auto name = [&](std::size_t i) {
    return s.joints && i < s.joints->names.size() ? s.joints->names[i] : "joint " + std::to_string(i);
  };
  int width = 5;
  for (std::size_t i = 0; i < n; ++i) width = std::max(width, static_cast<int>(name(i).size()));
  char line[256];
  std::snprintf(line, sizeof line, "  %-*s  tracking max err  peak torque / limit\n", width, "joint");
  std::string t = line;
  for (std::size_t i = 0; i < n; ++i) {
    const bool prismatic = s.joints && i < s.joints->units.size() && s.joints->units[i] == "m";
    const double fraction = i < s.torque.peak_fraction.size() ? s.torque.peak_fraction[i] : 0.0;
    std::snprintf(line, sizeof line, "  %-*s  %11.4g %-4s  %.2f\n", width, name(i).c_str(),
                  s.tracking.joint_max[i] * 1e3, prismatic ? "mm" : "mrad", fraction);
    t += line;
  }
  return t;
}

int run_run(const RunOptions& o) {
  serve_large_blocks_from_the_heap();  // the bspline5 optimizer's MUMPS workspace
  auto scenario = sim::load_scenario(o.scenario);
  if (!scenario) return fail("run", scenario.error());
  // bad render flags are bad input: found before anything runs
  auto render = render_options(o.render, *scenario);
  if (!render) return fail("run", render.error());
  const std::string profile = o.profile.empty() ? scenario->profile.type : o.profile;
  const std::string out = o.out.empty() ? (std::filesystem::path("output") / scenario->name / profile).string() : o.out;
  const std::atomic<bool>* cancel = cancel_on_signals();
  sim::RunOptions ro;
  ro.cancel = cancel;
  auto report = sim::run_scenario(*scenario, profile, out, ro);
  if (!report) return fail("run", report.error());
  if (report->cancelled) return fail_or_interrupted("run", Error{""}, cancel, "nothing was written");

  const auto& s = report->summary;
  std::printf("%s / %s / %s on %s: %s\n", s.scenario.c_str(), s.profile.c_str(), s.controller.c_str(), s.robot.c_str(),
              s.ok ? "ok" : ("FAILED: " + *s.error).c_str());
  if (report->simulated_s >= s.duration) {
    std::printf("  move %.4f s, hold %.3f s, simulated at %.1f x real time\n", s.duration,
                report->simulated_s - s.duration, report->simulated_s / std::max(report->wall_s, 1e-9));
  } else {  // the run ended early (unstable): say where, not a negative hold
    std::printf("  move %.4f s, ended at %.4f s (during the move), simulated at %.1f x real time\n", s.duration,
                report->simulated_s, report->simulated_s / std::max(report->wall_s, 1e-9));
  }
  std::printf("  tool max error %.4g mm over the move   saturated %.3g s   energy %.4g J\n", s.tracking.tool_max * 1e3,
              s.torque.saturated_time, s.torque.energy);
  std::printf("%s", joint_table(s).c_str());
  if (s.settling.settled) {
    std::printf("  settled within %.3g mm after %.4g s", s.settling.band * 1e3, *s.settling.time);
  } else {
    std::printf("  NOT settled within %.3g mm in the hold window", s.settling.band * 1e3);
  }
  // the hold window's figures (trajsim metrics defines each)
  if (s.settling.arrival) {
    std::printf("\n  hold window: arrival after %.4g s, then overshoot %.4g mm, residual p-p %.4g mm",
                *s.settling.arrival, s.settling.overshoot * 1e3, s.settling.residual_pp * 1e3);
  } else {
    std::printf("\n  hold window: no arrival");
  }
  if (s.settling.frequency) std::printf(" at %.3g Hz", *s.settling.frequency);
  std::printf("\n               peak dev. %.4g mm (the lag at T included), offset %.4g mm",
              s.settling.peak_deviation * 1e3, s.settling.offset * 1e3);
  if (s.path) {
    std::printf("\n  path: %d via points, deviation from the curve max %.4g mm, RMS %.4g mm (reference max %.4g mm)",
                s.path->via_points, s.path->max_deviation * 1e3, s.path->rms_deviation * 1e3,
                s.path->reference_max_deviation * 1e3);
  }
  if (s.planner) {
    const auto& op = s.planner->optimizer;
    std::printf("\n  bspline5 optimizer (W_T %g, W_J %g): execution %.4f s, %d iterations, solved in %.3f s (%s)",
                op.weight_time, op.weight_jerk, s.planner->times.back(), op.iterations, op.solve_time,
                op.status.c_str());
  }
  if (s.reference && !s.reference->samples_file.empty()) {
    std::printf("\n  reference: %d samples of %s, %s between; peak |qd| %s  |qdd| %s", s.reference->samples,
                s.reference->samples_file.c_str(), s.reference->interpolation.c_str(),
                sim::format_list(s.reference->peak_velocity, "%.3g", " ").c_str(),
                sim::format_list(s.reference->peak_acceleration, "%.3g", " ").c_str());
  }
  if (s.verdict) std::printf("\n  verdict: %s", verdict_text(*s.verdict, s).c_str());
  std::printf("\n  wall time %.3f s of simulation", report->wall_s);
  std::printf("\n  wrote %s/run.h5 and %s/summary.json\n", report->out_dir.c_str(), report->out_dir.c_str());
  // --strict: a flagged run fails the command (after its files are written, and its pictures)
  const int status = o.strict && s.verdict && !s.verdict->flags.empty() ? 1 : 0;
  if (!o.render.render && !o.render.frames) return status;

  // the pictures, from the recording just written
  render->cancel = cancel;
  auto pictures = sim::render_run(*scenario, report->out_dir, *render);
  if (!pictures && sim::interrupted(cancel)) {
    return fail_or_interrupted("run", pictures.error(), cancel,
                               "run.h5 and summary.json are complete; no picture was left half-made");
  }
  if (!pictures) {
    std::fprintf(stderr, "trajsim run: rendering failed: %s\n", pictures.error().message.c_str());
    return 1;
  }
  if (pictures->frames > 0) {
    std::printf("  rendered %ld frames at %dx%d in %.1f s (%.1f frames/s, encoding included; %s)\n", pictures->frames,
                render->width, render->height, pictures->frames_s,
                pictures->frames / std::max(pictures->frames_s, 1e-9), workers_phrase(pictures->workers).c_str());
  }
  if (!pictures->video.empty()) std::printf("  wrote %s\n", pictures->video.c_str());
  if (!pictures->frames_dir.empty()) std::printf("  wrote %s/\n", pictures->frames_dir.c_str());
  if (!pictures->plots.empty()) {
    std::printf("  wrote %zu plots in %s/plots/\n", pictures->plots.size(), report->out_dir.c_str());
  }
  return status;
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Simulate one scenario with one profile; write run.h5 and summary.json");
  run->footer(
      "Outputs go to DIR (default output/<scenario>/<profile>/), each written under a temporary\n"
      "name and renamed when complete. A run that goes unstable still writes both files, with\n"
      "\"ok\": false and the time and reason. --render then writes video.mp4 and plots/ from\n"
      "run.h5 (nothing is simulated again); the camera comes from the scenario's render: block.\n"
      "SIGINT/SIGTERM stops the simulation or the rendering and removes what was begun (a second\n"
      "signal kills at once). The directory is locked while it is written: a second trajsim\n"
      "writing it is refused.\n"
      "summary.json's verdict (and the verdict line) flags a run that completed but did not do what\n"
      "was asked: torque_saturated, not_settled, tracking_error (tool max error over the move above\n"
      "the scenario's tool_error_bound, default 10 mm), model_mismatch (the controller's payload is\n"
      "not the plant's), reference_over_limits (the reference passes vmax, amax or jmax by more than\n"
      "0.1 %: a samples trajectory, LSPB at the bspline5 times; jmax not for trapezoidal, lspb, topp);\n"
      "--strict exits 1 on any flag.\n"
      "Exit status: 0 ran (see ok and the verdict), 1 rendering failed (the run's files are\n"
      "complete) or --strict and a flag, 2 bad input, 130 interrupted."
      "\n\nThe hold window's figures (every column: trajsim metrics):\n" +
      sim::definitions_text(sim::result_tables::hold_window));
  run->add_option("scenario", o->scenario, "scenario YAML file")->required();
  run->add_option("--profile,--profiles", o->profile,
                  "profile to run instead of the scenario's (cubic quintic septic trapezoidal scurve; "
                  "path scenarios: cubic_spline lspb bspline5 scurve topp); one (several: trajsim compare)");
  run->add_option("--out", o->out, "output directory");
  run->add_flag("--strict", o->strict, "exit 1 when the verdict raises a flag (the files are still written)");
  add_render_flags(*run, o->render);
  return [o] { return run_run(*o); };
}

}  // namespace trajsim::cli
