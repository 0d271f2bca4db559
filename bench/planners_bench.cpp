// Planner timings: plan and sample time for every family, and the 6-axis
// time-synchronized S-curve on random rest-to-rest problems (dq in [-3, 3],
// vmax in [0.5, 3], amax in [1, 20], jmax in [5, 200]; Ruckig's reference median
// on such problems is about 2 us per 6-axis plan), and between arbitrary states
// (plan_general/*, sample_general_*; side by side with Ruckig: bench/README.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/via_points.hpp"

namespace {

using namespace trajsim::planners;

// a fixed pool of random problems, the same for every run
std::vector<std::vector<AxisRequest>> problems(size_t count, int axes) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> dq(-3, 3), v(0.5, 3), a(1, 20), j(5, 200);
  std::vector<std::vector<AxisRequest>> out(count);
  for (auto& p : out) {
    for (int i = 0; i < axes; ++i) {
      AxisRequest r;
      r.qf = dq(rng);
      r.limits = {v(rng), a(rng), j(rng)};
      p.push_back(r);
    }
  }
  return out;
}

void plan_family(benchmark::State& state, Family f, int axes) {
  const auto pool = problems(1024, axes);
  size_t k = 0;
  for (auto _ : state) {
    auto traj = plan_synchronized(f, pool[k++ % pool.size()]);
    benchmark::DoNotOptimize(traj);
  }
  state.SetItemsProcessed(state.iterations());
}

// five repetitions: Google Benchmark reports their mean, median and spread
BENCHMARK_CAPTURE(plan_family, scurve_6axis, Family::scurve, 6)->Repetitions(5);
BENCHMARK_CAPTURE(plan_family, scurve_1axis, Family::scurve, 1);
BENCHMARK_CAPTURE(plan_family, trapezoidal_6axis, Family::trapezoidal, 6);
BENCHMARK_CAPTURE(plan_family, quintic_6axis_min_duration, Family::quintic, 6);

void plan_fixed_quintic(benchmark::State& state) {
  AxisRequest r;
  r.qf = 1;
  r.v0 = 0.2;
  r.a0 = -1;
  r.duration = 1.5;
  for (auto _ : state) benchmark::DoNotOptimize(plan(Family::quintic, r));
}
BENCHMARK(plan_fixed_quintic);

void cubic_spline_20_points(benchmark::State& state) {
  ViaPoints via;
  for (int k = 0; k < 20; ++k) {
    via.times.push_back(0.3 * k + 0.01 * k * k);
    via.points.push_back({std::sin(0.4 * k), std::cos(0.3 * k), 0.1 * k, 0, 0, 0});
  }
  for (auto _ : state) benchmark::DoNotOptimize(plan_cubic_spline(via));
}
BENCHMARK(cubic_spline_20_points);

// general states: random problems like tests/data/ruckig/ (positions in [-2, 2], start
// velocity and acceleration within the limits, 15% of the axes beyond one of them by up to
// 1.5x, a target velocity and acceleration within the limits that can be reached;
// vmax in [0.5, 3], amax in [1, 20], jmax in [5, 200])
std::vector<std::vector<AxisRequest>> general_problems(size_t count, int axes, bool second_order) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1), v(0.5, 3), a(1, 20), j(5, 200);
  auto sym = [&](double x) { return (2 * u(rng) - 1) * x; };
  std::vector<std::vector<AxisRequest>> out(count);
  for (auto& p : out) {
    for (int i = 0; i < axes; ++i) {
      AxisRequest r;
      r.limits = {v(rng), a(rng), j(rng)};
      if (second_order) r.limits.jmax.reset();
      const double vmax = *r.limits.vmax, amax = *r.limits.amax, jmax = r.limits.jmax.value_or(INFINITY);
      r.q0 = sym(2);
      r.qf = sym(2);
      r.v0 = sym(vmax);
      r.a0 = second_order ? 0 : sym(amax);
      const double outside = u(rng);
      if (outside < 0.075) r.v0 = std::copysign(vmax * (1 + 0.5 * u(rng)), sym(1));
      if (!second_order && outside >= 0.075 && outside < 0.15) r.a0 = std::copysign(amax * (1 + 0.5 * u(rng)), sym(1));
      do {
        r.vf = sym(vmax);
        r.af = second_order ? 0 : sym(amax);
      } while (std::abs(r.vf - r.af * std::abs(r.af) / (2 * jmax)) > vmax);
      p.push_back(r);
    }
  }
  return out;
}

void plan_general(benchmark::State& state, Family f, int axes) {
  const auto pool = general_problems(1024, axes, f == Family::trapezoidal);
  size_t k = 0;
  for (auto _ : state) {
    auto traj = plan_synchronized(f, pool[k++ % pool.size()]);
    benchmark::DoNotOptimize(traj);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(plan_general, scurve_6axis, Family::scurve, 6)->Repetitions(5);
BENCHMARK_CAPTURE(plan_general, scurve_1axis, Family::scurve, 1);
BENCHMARK_CAPTURE(plan_general, trapezoidal_6axis, Family::trapezoidal, 6);

// the same into one trajectory kept across iterations (plan_synchronized_into: its storage
// reused, as Ruckig's calculate(input, trajectory) reuses its Trajectory)
void plan_general_into(benchmark::State& state, Family f, int axes) {
  const auto pool = general_problems(1024, axes, f == Family::trapezoidal);
  size_t k = 0;
  JointTrajectory traj;
  for (auto _ : state) {
    auto e = plan_synchronized_into(f, pool[k++ % pool.size()], traj);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(traj);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(plan_general_into, scurve_6axis, Family::scurve, 6)->Repetitions(5);
BENCHMARK_CAPTURE(plan_general_into, scurve_1axis, Family::scurve, 1);
BENCHMARK_CAPTURE(plan_general_into, trapezoidal_6axis, Family::trapezoidal, 6);

// sampling q, v, a, j of a general-state 6-axis S-curve, one at(t) per 1 ms
void sample_general_scurve_6axis(benchmark::State& state) {
  const auto traj = plan_synchronized(Family::scurve, general_problems(1, 6, false)[0]).value();
  std::vector<State> out;
  double t = 0;
  for (auto _ : state) {
    traj.at(t, out);
    benchmark::DoNotOptimize(out.data());
    t += 1e-3;
    if (t > traj.duration()) t = 0;
  }
}
BENCHMARK(sample_general_scurve_6axis);

// sampling: one at(t) of a 6-axis S-curve at 1 kHz over the whole move
void sample_scurve_6axis(benchmark::State& state) {
  const auto traj = plan_synchronized(Family::scurve, problems(1, 6)[0]).value();
  std::vector<State> out;
  double t = 0;
  for (auto _ : state) {
    traj.at(t, out);
    benchmark::DoNotOptimize(out.data());
    t += 1e-3;
    if (t > traj.duration()) t = 0;
  }
}
BENCHMARK(sample_scurve_6axis);

}  // namespace

BENCHMARK_MAIN();
