// Time-synchronized multi-axis planning: the slowest axis sets the duration, the others refit.
#include "trajsim/planners/joint_trajectory.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "support/test_env.hpp"
#include "trajsim/planners/scurve.hpp"
#include "trajsim/planners/trapezoidal.hpp"

namespace trajsim::planners {
namespace {

constexpr double kClosedFormTol = 1e-12;
constexpr double kPropertyTol = 1e-9;

AxisRequest axis(double dq, double vmax, double amax, double jmax = NAN) {
  AxisRequest r;
  r.qf = dq;
  r.limits.vmax = vmax;
  r.limits.amax = amax;
  if (!std::isnan(jmax)) r.limits.jmax = jmax;
  return r;
}

TEST(JointTrajectoryTest, ThreeAxisCartesianMoveFromTheSeedArticle) {
  // dX, dY, dZ = 250, 230, -50 mm at vmax 500, 400, 600 mm/s and (our choice) amax 2000 mm/s^2:
  //   Tx = 250/500 + 500/2000 = 0.75 s; Ty = 230/400 + 400/2000 = 0.775 s;
  //   Tz: 600^2/2000 = 180 > 50 mm, triangular, 2 sqrt(50/2000) = 0.3162 s  =>  T = 0.775 s (Y).
  // X refitted to 0.775 s: vc = (aT - sqrt(a^2 T^2 - 4 a h)) / 2 = (1550 - sqrt(402500)) / 2.
  auto traj = plan_synchronized(Family::trapezoidal,
                                {axis(250, 500, 2000), axis(230, 400, 2000), axis(-50, 600, 2000)});
  ASSERT_TRUE(traj) << traj.error().message;
  EXPECT_NEAR(traj->duration(), 0.775, kClosedFormTol);
  EXPECT_NEAR(traj->axis(0).peaks().velocity, (1550 - std::sqrt(402500.0)) / 2, 1e-9);
  EXPECT_NEAR(traj->axis(1).peaks().velocity, 400, 1e-9);
  const auto end = traj->at(traj->duration());
  EXPECT_NEAR(end[0].q, 250, 1e-9);
  EXPECT_NEAR(end[1].q, 230, 1e-9);
  EXPECT_NEAR(end[2].q, -50, 1e-9);
}

TEST(JointTrajectoryTest, ErrorsNameTheAxis) {
  auto traj = plan_synchronized(Family::trapezoidal, {axis(1, 1, 1), axis(1, -2, 1)});
  ASSERT_FALSE(traj);
  EXPECT_EQ(traj.error().message, "axis 1: vmax = -2: must be a positive finite number");
  auto short_t = plan_synchronized(Family::trapezoidal, {axis(1, 1, 1)}, 0.5);
  ASSERT_FALSE(short_t);
  EXPECT_EQ(short_t.error().message.rfind("axis 0: duration = 0.5: shorter than the minimum 2 s", 0), 0u)
      << short_t.error().message;
}

TEST(JointTrajectoryProperty, RandomSixAxisMovesForEveryFamily) {
  // property: the duration is the largest single-axis minimum, every axis ends on target
  // and keeps its own limits
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> dq(-3, 3), v(0.5, 3), a(1, 20), j(5, 200);
  for (Family f : {Family::cubic, Family::quintic, Family::septic, Family::trapezoidal, Family::scurve}) {
    // polynomial minima are searches: fewer cases for them
    const bool search = f == Family::cubic || f == Family::quintic || f == Family::septic;
    const int cases = std::max(1, testing::test_cases() / (search ? 100 : 10));
    for (int n = 0; n < cases; ++n) {
      std::vector<AxisRequest> axes;
      for (int i = 0; i < 6; ++i) axes.push_back(axis(dq(rng), v(rng), a(rng), j(rng)));
      SCOPED_TRACE(std::string(name(f)) + " case " + std::to_string(n));
      double slowest = 0;
      for (const auto& r : axes) {
        auto t = min_duration(f, r);
        ASSERT_TRUE(t) << t.error().message;
        slowest = std::max(slowest, *t);
      }
      auto traj = plan_synchronized(f, axes);
      ASSERT_TRUE(traj) << traj.error().message;
      ASSERT_NEAR(traj->duration(), slowest, kPropertyTol * slowest);
      for (size_t i = 0; i < axes.size(); ++i) {
        const Profile& p = traj->axis(i);
        ASSERT_NEAR(p.duration(), slowest, kPropertyTol * slowest);
        ASSERT_NEAR(p.end_state().q, axes[i].qf, kPropertyTol * std::max(1.0, std::abs(axes[i].qf)));
        const Peaks pk = p.peaks();
        ASSERT_LE(pk.velocity, *axes[i].limits.vmax * (1 + kPropertyTol));
        ASSERT_LE(pk.acceleration, *axes[i].limits.amax * (1 + kPropertyTol));
        if (f != Family::trapezoidal) {
          ASSERT_LE(pk.jerk, *axes[i].limits.jmax * (1 + kPropertyTol));
        }
      }
    }
  }
}

// plan_synchronized's general path written out (every axis' allowed durations, the earliest
// common one from the slowest axis' minimum on, then every axis planned to it), against which
// the one-pass paths of the S-curve and the trapezoid are checked
Result<std::vector<Profile>> general_path(Family f, const std::vector<AxisRequest>& axes,
                                          std::optional<double> duration) {
  double T = duration.value_or(0);
  if (!duration) {
    std::vector<DurationSet> sets;
    for (size_t i = 0; i < axes.size(); ++i) {
      AxisRequest r = axes[i];
      r.duration.reset();
      auto d = f == Family::scurve ? scurve_durations(r) : trapezoidal_durations(r);
      if (!d) return in_context("axis " + std::to_string(i), d.error());
      sets.push_back(*d);
      T = std::max(T, d->t_min);
    }
    T = earliest_common_duration(sets, T);
  }
  std::vector<Profile> out;
  for (size_t i = 0; i < axes.size(); ++i) {
    AxisRequest r = axes[i];
    r.duration = T > 0 ? std::optional<double>(T) : std::nullopt;
    auto p = plan(f, r);
    if (!p) return in_context("axis " + std::to_string(i), p.error());
    out.push_back(std::move(p).value());
  }
  return out;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// the same segments to the bit
void expect_same_bits(const std::vector<Profile>& a, const std::vector<Profile>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const auto& x = a[i].segments();
    const auto& y = b[i].segments();
    ASSERT_EQ(x.size(), y.size());
    ASSERT_EQ(bits(a[i].duration()), bits(b[i].duration())) << "axis " << i;
    for (size_t k = 0; k < x.size(); ++k) {
      ASSERT_STREQ(x[k].name, y[k].name);
      ASSERT_EQ(bits(x[k].start), bits(y[k].start)) << "axis " << i << " phase " << k;
      ASSERT_EQ(bits(x[k].duration), bits(y[k].duration)) << "axis " << i << " phase " << k;
      for (size_t c = 0; c < x[k].c.size(); ++c) {
        ASSERT_EQ(bits(x[k].c[c]), bits(y[k].c[c])) << "axis " << i << " phase " << k << " c" << c;
      }
    }
  }
}

// random 6-axis problems, some with a common duration (some of those too short), some axes
// standing still, some requests invalid (negative vmax, an end velocity beyond vmax, an
// ignored per-axis duration that is itself invalid), some axes starting in motion: the same
// profiles to the bit from the one-pass path as from the general one, or the same error text;
// and the same again from plan_synchronized_into one trajectory kept over all cases (its
// storage reused: 7 to 9 phases an S-curve axis, 3 or 4 a trapezoid's), emptied on an error
void one_pass_equals_general_path(Family f) {
  JointTrajectory kept;
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> dq(-3, 3), v(0.5, 3), a(1, 20), j(5, 200), u(0, 1);
  int planned = 0, refused = 0;
  for (int n = 0; n < testing::test_cases(); ++n) {
    std::vector<AxisRequest> axes;
    for (int i = 0; i < 6; ++i) {
      AxisRequest r = axis(u(rng) < 0.1 ? 0.0 : dq(rng), v(rng), a(rng), j(rng));
      const double fault = u(rng);
      if (fault < 0.01) r.limits.vmax = -1;
      if (fault > 0.99) r.vf = 2 * *r.limits.vmax;
      if (fault > 0.5 && fault < 0.52) r.duration = -3;  // ignored by plan_synchronized
      if (fault > 0.8 && fault < 0.9) {
        // in motion (beyond vmax now and then)
        r.v0 = (2 * u(rng) - 1) * 1.2 * *r.limits.vmax;
        r.vf = (2 * u(rng) - 1) * *r.limits.vmax;
        if (f == Family::scurve) r.a0 = (2 * u(rng) - 1) * *r.limits.amax;
      }
      axes.push_back(r);
    }
    std::optional<double> duration;
    if (u(rng) < 0.3) duration = 0.2 + 4 * u(rng);
    SCOPED_TRACE("case " + std::to_string(n));
    auto fast = plan_synchronized(f, axes, duration);
    auto general = general_path(f, axes, duration);
    const auto into_error = plan_synchronized_into(f, axes, kept, duration);
    ASSERT_EQ(fast.ok(), general.ok()) << (fast ? general.error().message : fast.error().message);
    ASSERT_EQ(fast.ok(), !into_error);
    if (!fast) {
      ASSERT_EQ(fast.error().message, general.error().message);
      ASSERT_EQ(into_error->message, general.error().message);
      ASSERT_EQ(kept.size(), 0u);
      ASSERT_EQ(kept.duration(), 0.0);
      ++refused;
      continue;
    }
    ++planned;
    ASSERT_NO_FATAL_FAILURE(expect_same_bits(fast->axes(), *general));
    ASSERT_NO_FATAL_FAILURE(expect_same_bits(kept.axes(), *general));
    ASSERT_EQ(bits(kept.duration()), bits(fast->duration()));
  }
  std::printf("%s: %d planned, %d refused\n", name(f), planned, refused);
  // both outcomes were exercised (seed 20261212, 10^4 cases: S-curve 7135 planned, 2865
  // refused; trapezoid 7248 planned, 2752 refused)
  EXPECT_GT(planned, testing::test_cases() / 5);
  EXPECT_GT(refused, testing::test_cases() / 5);
}

TEST(JointTrajectoryProperty, SCurveOnePassEqualsTheGeneralPathBitForBit) {
  one_pass_equals_general_path(Family::scurve);
}

TEST(JointTrajectoryProperty, TrapezoidOnePassEqualsTheGeneralPathBitForBit) {
  one_pass_equals_general_path(Family::trapezoidal);
}

TEST(JointTrajectoryTest, PlanningIntoAKeptTrajectoryTakesAnyAxisCountAndFamily) {
  // 6 axes, then 2 (the S-curve), then 3 of another family (built anew), then 6 again:
  // each the same as plan_synchronized's to the bit; an error empties it
  JointTrajectory kept;
  EXPECT_EQ(kept.size(), 0u);
  EXPECT_EQ(kept.duration(), 0.0);
  const std::vector<AxisRequest> six = {axis(1, 2, 3, 40), axis(-2, 2, 3, 40), axis(0.5, 1, 5, 60),
                                        axis(3, 2, 4, 50), axis(0, 1, 1, 10),  axis(-0.1, 3, 9, 90)};
  const std::vector<AxisRequest> two = {axis(0.3, 1, 2, 30), axis(-0.7, 2, 2, 20)};
  const std::vector<AxisRequest> three = {axis(1, 10, 10), axis(-2, 10, 10), axis(0.2, 10, 10)};
  for (const auto& [f, axes] : {std::pair{Family::scurve, six}, std::pair{Family::scurve, two},
                                std::pair{Family::quintic, three}, std::pair{Family::trapezoidal, six}}) {
    ASSERT_FALSE(plan_synchronized_into(f, axes, kept));
    auto fresh = plan_synchronized(f, axes);
    ASSERT_TRUE(fresh);
    ASSERT_NO_FATAL_FAILURE(expect_same_bits(kept.axes(), fresh->axes()));
    EXPECT_EQ(kept.duration(), fresh->duration());
  }
  auto bad = six;
  bad[4].limits.amax = -1;
  const auto e = plan_synchronized_into(Family::scurve, bad, kept);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message, plan_synchronized(Family::scurve, bad).error().message);
  EXPECT_EQ(kept.size(), 0u);
  EXPECT_EQ(kept.duration(), 0.0);
  EXPECT_TRUE(plan_synchronized_into(Family::scurve, {}, kept));
}

TEST(JointTrajectoryTest, CommonDurationFitsEveryAxis) {
  auto traj = plan_synchronized(Family::quintic, {axis(1, 10, 10), axis(-2, 10, 10)}, 3.0);
  ASSERT_TRUE(traj);
  EXPECT_NEAR(traj->duration(), 3.0, kClosedFormTol);
  // quintic rest to rest: peak v = 1.875 h / T
  EXPECT_NEAR(traj->axis(1).peaks().velocity, 1.875 * 2 / 3, kClosedFormTol);
}

}  // namespace
}  // namespace trajsim::planners
