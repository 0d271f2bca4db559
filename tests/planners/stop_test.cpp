// Stops: the brake to rest in closed form (worked by hand below), against an independent
// method over random states (the time-optimal move to the brake's own rest position, planned
// by scurve_general's quartics or the trapezoid, must take exactly as long: the brake is a
// move to rest there, and no move to rest anywhere is faster), and stop_at on planned
// trajectories (the original until the stop, continuity, every axis at rest at the end).
#include "trajsim/planners/stop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "support/test_env.hpp"
#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/scurve_general.hpp"
#include "trajsim/planners/trapezoidal.hpp"

namespace trajsim::planners {
namespace {

// closed form against closed form: rounding of a few operations
constexpr double kClosedFormTol = 1e-12;
// against the independent planner, boundary states, limits: relative to each quantity's scale
constexpr double kTol = 1e-9;
constexpr double kEps = std::numeric_limits<double>::epsilon();

Limits limits(double amax, double jmax) { return Limits{std::nullopt, amax, jmax}; }

AxisBrake brake_ok(State s, Limits l, Brake b) {
  auto r = brake_to_rest(s, l, b);
  if (!r) ADD_FAILURE() << r.error().message;
  return r ? *r : AxisBrake{};
}

State end_state(const AxisBrake& b, const State& from) {
  return b.phases.empty() ? from : b.phases.back().eval(b.phases.back().duration);
}

TEST(Stop, JerkLimitedBrakeWithAPlateau) {
  // v0 = 1, a0 = 0, amax = 2, jmax = 10. Without a plateau the peak would be sqrt(jmax v0) =
  // 3.16 > amax, so: 0.2 s of jerk down to -2 (dv = -0.2), a plateau of t2 with dv = -2 t2,
  // 0.2 s back to 0 (dv = -0.2): t2 = 0.6 / 2 = 0.3, T = 0.7 s. The profile is symmetric in
  // time about its middle, so the distance is v0 T / 2 = 0.35.
  const auto b = brake_ok({0.5, 1, 0, 0}, limits(2, 10), Brake::jerk_limited);
  ASSERT_EQ(b.phases.size(), 3u);
  EXPECT_NEAR(b.phases[0].duration, 0.2, kClosedFormTol);
  EXPECT_NEAR(b.phases[1].duration, 0.3, kClosedFormTol);
  EXPECT_NEAR(b.phases[2].duration, 0.2, kClosedFormTol);
  EXPECT_NEAR(b.duration, 0.7, kClosedFormTol);
  EXPECT_NEAR(b.distance, 0.35, kClosedFormTol);
  const State e = end_state(b, {0.5, 1, 0, 0});
  EXPECT_NEAR(e.q, 0.85, kClosedFormTol);
  EXPECT_NEAR(e.v, 0, kClosedFormTol);
  EXPECT_NEAR(e.a, 0, kClosedFormTol);
}

TEST(Stop, JerkLimitedBrakeWithoutAPlateau) {
  // v0 = -1, amax = 10, jmax = 10: the peak sqrt(jmax |v0|) = 3.16 stays below amax; two
  // jerk phases of sqrt(|v0| / jmax) = 0.3162 s, T = 2 sqrt(0.1) = 0.63246 s; symmetric, so
  // the distance is v0 T / 2.
  const auto b = brake_ok({0, -1, 0, 0}, limits(10, 10), Brake::jerk_limited);
  ASSERT_EQ(b.phases.size(), 2u);
  EXPECT_NEAR(b.duration, 2 * std::sqrt(0.1), kClosedFormTol);
  EXPECT_NEAR(b.distance, -std::sqrt(0.1), kClosedFormTol);
  EXPECT_GT(b.phases[0].eval(0).j, 0);  // pushing a negative velocity up
}

TEST(Stop, StartDeceleratingBeyondTheLimit) {
  // v0 = 2, a0 = -5 (beyond amax = 2), jmax = 10: ramped to zero at once the velocity left is
  // 2 - 25/20 = 0.75 > 0, so the brake goes on: 0.3 s of jerk +10 up to -2 (dv = (4 - 25)/20
  // = -1.05, v = 0.95), a plateau of 0.75 / 2 = 0.375 s (v = 0.2), 0.2 s up to 0 (dv = -0.2).
  const auto b = brake_ok({0, 2, -5, 0}, limits(2, 10), Brake::jerk_limited);
  ASSERT_EQ(b.phases.size(), 3u);
  EXPECT_NEAR(b.phases[0].duration, 0.3, kClosedFormTol);
  EXPECT_NEAR(b.phases[1].duration, 0.375, kClosedFormTol);
  EXPECT_NEAR(b.phases[2].duration, 0.2, kClosedFormTol);
  const State e = end_state(b, {0, 2, -5, 0});
  EXPECT_NEAR(e.v, 0, kClosedFormTol);
  EXPECT_NEAR(e.a, 0, kClosedFormTol);
}

TEST(Stop, OnlyTheAccelerationToRemove) {
  // v0 = -0.05, a0 = 1, jmax = 10: ramping a to zero takes 0.1 s and removes exactly
  // a0^2 / (2 jmax) = 0.05: one phase
  const auto b = brake_ok({0, -0.05, 1, 0}, limits(5, 10), Brake::jerk_limited);
  ASSERT_EQ(b.phases.size(), 1u);
  EXPECT_NEAR(b.duration, 0.1, kClosedFormTol);
  // at rest already: nothing to do
  EXPECT_TRUE(brake_ok({3, 0, 0, 0}, limits(5, 10), Brake::jerk_limited).phases.empty());
  EXPECT_TRUE(brake_ok({3, 0, 0, 0}, limits(5, 10), Brake::acceleration_limited).phases.empty());
}

TEST(Stop, AccelerationLimitedBrake) {
  // v0 = -1.5, amax = 3: a = +3 for 0.5 s, distance v0 T / 2 = -0.375, whatever a0 was
  const auto b = brake_ok({1, -1.5, -2, 0}, limits(3, 10), Brake::acceleration_limited);
  ASSERT_EQ(b.phases.size(), 1u);
  EXPECT_NEAR(b.duration, 0.5, kClosedFormTol);
  EXPECT_NEAR(b.distance, -0.375, kClosedFormTol);
  EXPECT_EQ(b.phases[0].eval(0).a, 3);
}

TEST(Stop, ErrorsNameWhatIsMissing) {
  auto r = brake_to_rest({0, 1, 0, 0}, Limits{1.0, std::nullopt, 5.0}, Brake::jerk_limited);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "a stop needs the acceleration limit amax");
  r = brake_to_rest({0, 1, 0, 0}, Limits{1.0, 2.0, std::nullopt}, Brake::jerk_limited);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "a jerk-limited stop needs the jerk limit jmax");
  EXPECT_TRUE(brake_to_rest({0, 1, 0, 0}, Limits{1.0, 2.0, std::nullopt}, Brake::acceleration_limited));
  r = brake_to_rest({0, NAN, 0, 0}, limits(1, 1), Brake::jerk_limited);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not finite"), std::string::npos);
  EXPECT_EQ(brake_from_name("jerk_limited"), Brake::jerk_limited);
  EXPECT_EQ(brake_from_name("acceleration_limited"), Brake::acceleration_limited);
  EXPECT_FALSE(brake_from_name("hard"));
}

// Measured at 10^6 cases (TRAJSIM_TEST_CASES=1000000): the jerk-limited brake and scurve_general
// differ by at most 1.3e-8 s (the target's rounding through the cube root below), the
// acceleration-limited brake and the trapezoid by 0.
TEST(StopProperty, BrakesAgreeWithTheTimeOptimalMoveToTheirRestPosition) {
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> u(0, 1);
  const int n = testing::test_cases();
  int plateaus = 0;
  for (int i = 0; i < n; ++i) {
    const double amax = 1 + 19 * u(rng), jmax = 5 + 195 * u(rng);
    const double v0 = 6 * u(rng) - 3, a0 = (2 * u(rng) - 1) * amax, q0 = 4 * u(rng) - 2;
    const State s{q0, v0, a0, 0};
    const Limits l = limits(amax, jmax);
    // (1) jerk-limited: at rest at the end, within the limits, continuous
    const auto b = brake_ok(s, l, Brake::jerk_limited);
    plateaus += b.phases.size() == 3;
    const State e = end_state(b, s);
    const double vscale = std::abs(v0) + a0 * a0 / jmax + 1e-3;
    ASSERT_NEAR(e.v, 0, kTol * vscale) << "case " << i;
    ASSERT_NEAR(e.a, 0, kTol * amax) << "case " << i;
    ASSERT_NEAR(e.q, q0 + b.distance, kTol * (std::abs(q0) + std::abs(b.distance)));
    State prev = s;
    for (const Segment& seg : b.phases) {
      const State at0 = seg.eval(0);
      ASSERT_NEAR(at0.v, prev.v, kTol * vscale);
      ASSERT_NEAR(at0.a, prev.a, kTol * amax);
      ASSERT_LE(std::abs(at0.j), jmax * (1 + kTol));
      ASSERT_LE(std::max(std::abs(at0.a), std::abs(seg.eval(seg.duration).a)), amax * (1 + kTol));
      prev = seg.eval(seg.duration);
    }
    // the independent method: scurve_general's time-optimal move to (q0 + distance, 0, 0), with
    // a velocity limit the brake never reaches (the ramp-out velocity bounds it)
    const KinematicLimits kl{2 * vscale, amax, jmax};
    // (positions are shift-invariant: from 0, the target is the brake's distance, rounded once)
    auto plan = plan_jerk_limited({0, v0, a0, b.distance, 0, 0}, kl);
    ASSERT_TRUE(plan) << plan.error().message;
    // no move to rest is faster than the brake
    ASSERT_GE(plan->durations.t_min, b.duration - kTol * std::max(1.0, b.duration)) << "case " << i;
    // and the brake is one: a target off the brake's end by delta needs a correction that grows
    // as delta^(1/3) at third order (a jerk pulse of length ~ (delta / jmax)^(1/3)); delta is
    // the rounding of positions on the planner's own scale, vmax^2 / amax
    const double delta = 4 * kEps * (std::abs(b.distance) + kl.vmax * kl.vmax / amax);
    const double slack = kTol * std::max(1.0, b.duration) + 4 * std::cbrt(delta / jmax);
    ASSERT_LE(plan->durations.t_min, b.duration + slack) << "case " << i;
    // (2) acceleration-limited against the trapezoid from (q0, v0) to its rest position
    const auto c = brake_ok(s, l, Brake::acceleration_limited);
    ASSERT_NEAR(c.duration, std::abs(v0) / amax, kClosedFormTol * std::max(1.0, c.duration));
    ASSERT_NEAR(c.distance, v0 * c.duration / 2, kClosedFormTol * std::max(1.0, std::abs(c.distance)));
    AxisRequest r;
    r.v0 = v0;
    r.qf = c.distance;
    r.limits = Limits{2 * std::abs(v0) + 1e-3, amax, std::nullopt};
    auto t = trapezoidal_min_duration(r);
    ASSERT_TRUE(t) << t.error().message;
    // the target lies exactly at the braking distance, rounded: a target delta beyond it makes
    // the trapezoid accelerate a little first, 2 sqrt(delta / amax) longer (delta as above)
    const double rounded = 4 * kEps * (std::abs(r.qf) + *r.limits.vmax * *r.limits.vmax / amax);
    ASSERT_GE(*t, c.duration - kTol * std::max(1.0, c.duration)) << "case " << i;
    ASSERT_LE(*t, c.duration + kTol * std::max(1.0, c.duration) + 2 * std::sqrt(rounded / amax)) << "case " << i;
  }
  // both shapes were exercised
  EXPECT_GT(plateaus, n / 10);
  EXPECT_LT(plateaus, n - n / 10);
}

JointTrajectory three_axis_move() {
  std::vector<AxisRequest> axes(3);
  const double dq[3] = {1.2, -0.4, 0.0};
  for (int i = 0; i < 3; ++i) {
    axes[i].q0 = 0.1 * i;
    axes[i].qf = axes[i].q0 + dq[i];
    axes[i].limits = Limits{1.5, 4.0, 30.0};
  }
  auto t = plan_synchronized(Family::scurve, axes);
  if (!t) ADD_FAILURE() << t.error().message;
  return *t;
}

TEST(Stop, StopAtKeepsTheOriginalThenBrakesEveryAxis) {
  const JointTrajectory move = three_axis_move();
  const double at = 0.45 * move.duration();
  const std::vector<Limits> l(3, Limits{1.5, 4.0, 30.0});
  auto r = stop_at(move, at, l, Brake::jerk_limited);
  ASSERT_TRUE(r) << r.error().message;
  const JointTrajectory& s = r->trajectory;
  EXPECT_NEAR(s.duration(), at + r->stop_time, 1e-12);
  // the stop time is the slowest axis'; axis 2 does not move and stops at once
  EXPECT_EQ(r->stop_time, *std::max_element(r->axis_time.begin(), r->axis_time.end()));
  EXPECT_EQ(r->axis_time[2], 0);
  for (double t = 0; t < at; t += at / 97) {
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.axis(i).at(t).q, move.axis(i).at(t).q, 1e-12) << "t " << t;
      EXPECT_NEAR(s.axis(i).at(t).v, move.axis(i).at(t).v, 1e-12) << "t " << t;
    }
  }
  for (size_t i = 0; i < 3; ++i) {
    const State before = move.axis(i).at(at), after = s.axis(i).at(at + 1e-12);
    EXPECT_NEAR(after.q, before.q, 1e-9);
    EXPECT_NEAR(after.v, before.v, 1e-9);
    EXPECT_NEAR(after.a, before.a, 1e-9);
    const State end = s.axis(i).end_state();
    EXPECT_EQ(end.v, 0);
    EXPECT_EQ(end.a, 0);
    EXPECT_NEAR(end.q, before.q + r->axis_distance[i], 1e-12);
    // and at rest from its own brake's end on
    const State held = s.axis(i).at(at + r->axis_time[i] + 1e-9);
    EXPECT_NEAR(held.v, 0, 1e-9);
    EXPECT_LE(s.axis(i).peaks().jerk, 30.0 * (1 + kTol));
    EXPECT_LE(s.axis(i).peaks().acceleration, 4.0 * (1 + kTol));
  }
  // the moving axes stop before the target: they were mid-move
  EXPECT_LT(s.axis(0).end_state().q, move.axis(0).end_state().q);
}

TEST(Stop, StopAtRefusesTimesOutsideTheMove) {
  const JointTrajectory move = three_axis_move();
  const std::vector<Limits> l(3, Limits{1.5, 4.0, 30.0});
  for (double t : {0.0, -1.0, move.duration(), move.duration() + 1, double(NAN)}) {
    auto r = stop_at(move, t, l, Brake::jerk_limited);
    ASSERT_FALSE(r) << t;
    EXPECT_NE(r.error().message.find("a stop while it moves"), std::string::npos) << r.error().message;
  }
  auto r = stop_at(move, 0.5, std::vector<Limits>(2, Limits{1.5, 4.0, 30.0}), Brake::jerk_limited);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "2 axes' limits for a 3-axis trajectory");
  r = stop_at(move, 0.5, std::vector<Limits>(3, Limits{1.5, 4.0, std::nullopt}), Brake::jerk_limited);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "axis 0: a jerk-limited stop needs the jerk limit jmax");
}

}  // namespace
}  // namespace trajsim::planners
