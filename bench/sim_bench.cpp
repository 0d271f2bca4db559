// Simulation timings: the runner's physics steps per second against bare mj_step on
// the same model in the same process (the limit). Both use RK4 at 1 ms, as runs do.
//
// The bare loop replays the very run the runner makes: the same start state and, at
// each step, the torque the runner applied (recorded once, outside the timing), so both
// integrate the same trajectory through the same contacts and limits (none here) and
// the difference is what the runner adds: the reference, the controller, the tool
// positions, the samples and, in runner_recorded, the metrics and run.h5. Overhead =
// runner time per step / bare time per step - 1. Every benchmark iteration is one whole
// run (1 s move, no hold: 1000 steps), setup included.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "trajsim/records/h5_recorder.hpp"
#include "trajsim/metrics/metrics.hpp"
#include "trajsim/physics/path_dynamics.hpp"
#include "trajsim/physics/runner.hpp"
#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/planners/topp.hpp"
#include "trajsim/planners/via_points.hpp"
#include "trajsim/scenario/scenario.hpp"

namespace {

using namespace trajsim;

std::string model_path(const char* rel) {
  const char* root = std::getenv("TRAJSIM_SOURCE_DIR");
  return std::string(root ? root : TRAJSIM_DEFAULT_SOURCE_DIR) + "/" + rel;
}

struct NullSink : sim::SampleSink {
  void add(const sim::Sample&) override {}
};

// keeps the applied torques, one row per sample
struct TorqueSink : sim::SampleSink {
  std::vector<std::vector<double>> torque;
  void add(const sim::Sample& s) override { torque.emplace_back(s.torque.begin(), s.torque.end()); }
};

const sim::Robot& robot(int which) {
  static const sim::Robot ur5 = sim::Robot::load(model_path("models/ur5/ur5.urdf")).value();
  static const sim::Robot scara = sim::Robot::load(model_path("models/scara/scara.xml")).value();
  return which == 0 ? ur5 : scara;
}

// the benchmark move: 0.1 rad (or m) on every joint in 1 s, quintic
planners::JointTrajectory move(const sim::Robot& r) {
  const int n = r.dof();
  std::vector<planners::AxisRequest> axes(n);
  for (int i = 0; i < n; ++i) {
    axes[i].q0 = 0.5 * (r.joints()[i].lower > -1 ? r.joints()[i].lower : -1) * 0.2;
    axes[i].qf = axes[i].q0 + 0.1;
  }
  return planners::plan_synchronized(planners::Family::quintic, axes, 1.0).value();
}

sim::RunConfig config() {
  sim::RunConfig cfg;
  cfg.hold = 0.0;
  return cfg;
}

// bare mj_step: the physics alone, replaying the runner's start state and torques
void bare_mj_step(benchmark::State& state) {
  const sim::Robot& r = robot(static_cast<int>(state.range(0)));
  const auto traj = move(r);
  sim::ComputedTorqueController ct(r, std::vector<double>(r.dof(), 400), std::vector<double>(r.dof(), 40));
  TorqueSink rec;
  sim::SampleSink* sinks[] = {&rec};
  (void)sim::run_trajectory(r, traj, ct, config(), sinks);
  // the start state: the trajectory's start at rest (a rigid robot: nothing to solve)
  std::vector<planners::State> start;
  traj.at(0, start);

  mjModel* m = mj_copyModel(nullptr, r.model());
  m->opt.integrator = mjINT_RK4;
  m->opt.timestep = 0.001;
  mjData* d = mj_makeData(m);
  const auto& joints = r.joints();
  long steps = 0;
  for (auto _ : state) {
    mj_resetData(m, d);
    for (size_t i = 0; i < joints.size(); ++i) d->qpos[joints[i].qpos_adr] = start[i].q;
    for (size_t k = 0; k + 1 < rec.torque.size(); ++k) {
      for (size_t i = 0; i < joints.size(); ++i) d->ctrl[joints[i].actuator_id] = rec.torque[k][i];
      mj_step(m, d);
      ++steps;
    }
  }
  state.SetItemsProcessed(steps);
  mj_deleteData(d);
  mj_deleteModel(m);
}
BENCHMARK(bare_mj_step)->Arg(0)->Arg(1)->ArgName("robot")->Unit(benchmark::kMillisecond);

// the runner: physics + controller + reference + tool positions, into a sink that drops samples
void runner_steps(benchmark::State& state) {
  const sim::Robot& r = robot(static_cast<int>(state.range(0)));
  const auto traj = move(r);
  sim::ComputedTorqueController ct(r, std::vector<double>(r.dof(), 400), std::vector<double>(r.dof(), 40));
  NullSink sink;
  sim::SampleSink* sinks[] = {&sink};
  long steps = 0;
  for (auto _ : state) steps += sim::run_trajectory(r, traj, ct, config(), sinks).steps;
  state.SetItemsProcessed(steps);
}
BENCHMARK(runner_steps)->Arg(0)->Arg(1)->ArgName("robot")->Unit(benchmark::kMillisecond);

// the runner as run_scenario drives it: samples into the metrics and into run.h5 (one file per run)
void runner_recorded(benchmark::State& state) {
  const sim::Robot& r = robot(static_cast<int>(state.range(0)));
  const auto traj = move(r);
  sim::ComputedTorqueController ct(r, std::vector<double>(r.dof(), 400), std::vector<double>(r.dof(), 40));
  const std::string path =
      (std::filesystem::temp_directory_path() / ("trajsim_bench_" + std::to_string(::getpid()) + ".h5")).string();
  sim::MetricsConfig mc;
  mc.joints = r.dof();
  mc.effort_limits.assign(r.dof(), 1e9);
  mc.duration = traj.duration();
  mc.hold = 0.0;
  long steps = 0;
  for (auto _ : state) {
    auto metrics = sim::MetricsAccumulator::create(mc).value();
    auto recorder = sim::H5Recorder::create(path, sim::RunAttributes{}, r.dof(), r.dof()).value();
    sim::SampleSink* sinks[] = {&metrics, recorder.get()};
    steps += sim::run_trajectory(r, traj, ct, config(), sinks).steps;
    benchmark::DoNotOptimize(metrics.finish());
    if (auto e = recorder->finish()) state.SkipWithError(e->message.c_str());
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(steps);
}
BENCHMARK(runner_recorded)->Arg(0)->Arg(1)->ArgName("robot")->Unit(benchmark::kMillisecond);

}  // namespace

// topp on the Omega path of scenarios/omega_ur5.yaml (its topp profile: the cubic spline
// through the via points at the bspline5 optimum's times, the UR5 with the 0.5 kg payload,
// vmax 1, amax 4 and the effort limits), Arg = grid intervals. One iteration = one plan_topp:
// the path and the torque coefficients at every grid point (three mj_inverse each), both
// passes and the composed trajectory. torque:0 leaves the torque limits out (no dynamics): the
// difference is the inverse dynamics' share.
void topp_omega(benchmark::State& state) {
  const auto s = sim::load_scenario(model_path("scenarios/omega_ur5.yaml")).value();
  const auto robot = sim::Robot::load(s.robot).value();
  const auto loaded = robot.with_payload(s.payload.mass).value();
  std::vector<planners::Limits> limits(6, planners::Limits{1.0, 4.0, 30.0});
  const auto opt = planners::optimize_bspline5(s.cartesian->joints, limits, {1.0, 1e-3}).value();
  const auto path = planners::plan_cubic_spline({opt.times, s.cartesian->joints}).value();
  sim::RobotPathDynamics dyn(loaded);
  const auto e = loaded.effort_limits();
  planners::ToppLimits lim{std::vector<double>(6, 1.0), std::vector<double>(6, 4.0), {}};
  if (state.range(1)) lim.torque.assign(e.begin(), e.end());
  const planners::ToppOptions options{static_cast<std::size_t>(state.range(0)),
                                      planners::ToppDiscretization::interpolation, &dyn};
  for (auto _ : state) {
    auto plan = planners::plan_topp(path, lim, options);
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(topp_omega)
    ->ArgsProduct({{250, 500, 1000, 2000, 4000}, {0, 1}})
    ->ArgNames({"grid", "torque"})
    ->Unit(benchmark::kMillisecond);

// The bspline5 optimizer's growth with the via-point count (#18 item 4): the Omega of
// scenarios/omega_ur5.yaml resampled (its arc and line spacing divided by one factor, the
// glyph and the IK unchanged) to at least Arg 0 via points, its limits (vmax 1, amax 4, jmax
// 30) and weights (1, 1e-3); Arg 1: 0 the default method (the interior point from 24 intervals),
// 1 SLSQP, 2 the interior point. Counters: the via points, the solver's iterations (IPOPT's, or SLSQP's objective
// evaluations) and the optimum's objective.
void bspline5_scaling(benchmark::State& state) {
  const auto shipped = sim::load_scenario(model_path("scenarios/omega_ur5.yaml")).value().path_spec;
  const auto target = static_cast<std::size_t>(state.range(0));
  // 33 points at the shipped spacing; the count grows about linearly with 1 / spacing
  double factor = (static_cast<double>(target) - 1) / 32;
  sim::CartesianPath path;
  for (;; factor *= 1.005) {
    auto spec = shipped;
    spec.omega->arc_spacing /= factor;
    spec.omega->line_spacing /= factor;
    path = sim::resolve_path(spec, "omega").value();
    if (path.joints.size() >= target) break;
  }
  std::vector<planners::Limits> limits(6, planners::Limits{1.0, 4.0, 30.0});
  planners::BSpline5OptimizerOptions options;
  if (state.range(1) == 1) options.method = planners::BSpline5Method::slsqp;
  if (state.range(1) == 2) options.method = planners::BSpline5Method::interior_point;
  if (state.range(1) == 3) options.method = planners::BSpline5Method::reduced_interior_point;
  int iterations = 0;
  double objective = 0;
  for (auto _ : state) {
    const auto opt = planners::optimize_bspline5(path.joints, limits, {1.0, 1e-3}, options).value();
    iterations = opt.iterations;
    objective = opt.objective;
    benchmark::DoNotOptimize(objective);
  }
  state.counters["points"] = static_cast<double>(path.joints.size());
  state.counters["iterations"] = iterations;
  state.counters["objective"] = objective;
}
// SLSQP only to 100 points: it took 153 s at 300, and refuses 200 intervals or more
BENCHMARK(bspline5_scaling)
    ->Args({10, 0})
    ->Args({33, 0})
    ->Args({100, 0})
    ->Args({300, 0})
    ->Args({900, 0})
    ->Args({10, 1})
    ->Args({33, 1})
    ->Args({100, 1})
    ->Args({10, 2})
    ->Args({20, 2})
    ->Args({33, 2})
    ->Args({50, 2})
    ->Args({70, 2})
    ->Args({100, 2})
    ->Args({300, 2})
    ->Args({10, 3})
    ->Args({20, 3})
    ->Args({33, 3})
    ->Args({50, 3})
    ->Args({70, 3})
    ->Args({100, 3})
    ->ArgNames({"points", "method"})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
