// Via-point trajectories: cubic spline against an independent dense solve, LSPB against its closed form,
// the S-curve through via states against the trajectory the states came from.
#include "trajsim/planners/via_points.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>

#include "support/profile_checks.hpp"
#include "trajsim/planners/bspline5.hpp"
#include "support/test_env.hpp"

namespace trajsim::planners {
namespace {

constexpr double kSolveTol = 1e-9;  // two different linear solves of the same spline

// the clamped cubic spline by brute force: all 4(n-1) coefficients of the n-1 cubics
// a_k + b_k tau + c_k tau^2 + d_k tau^3 from one dense system (interpolation at both ends of
// every interval, C1 and C2 at interior knots, clamped end velocities). A different
// formulation from the planner's tridiagonal knot-velocity system.
std::vector<Eigen::Vector4d> dense_spline(const std::vector<double>& t, const std::vector<double>& q, double v0,
                                          double vf) {
  const int m = static_cast<int>(t.size()) - 1, N = 4 * m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(N);
  int row = 0;
  for (int k = 0; k < m; ++k) {
    const double h = t[k + 1] - t[k];
    A(row, 4 * k) = 1;
    b(row++) = q[k];
    A.block(row, 4 * k, 1, 4) << 1, h, h * h, h * h * h;
    b(row++) = q[k + 1];
    if (k + 1 < m) {
      A.block(row, 4 * k, 1, 4) << 0, 1, 2 * h, 3 * h * h;  // velocity continuity
      A(row++, 4 * (k + 1) + 1) = -1;
      A.block(row, 4 * k, 1, 4) << 0, 0, 2, 6 * h;  // acceleration continuity
      A(row++, 4 * (k + 1) + 2) = -2;
    }
  }
  A(row, 1) = 1;
  b(row++) = v0;
  const double h = t[m] - t[m - 1];
  A.block(row, 4 * (m - 1), 1, 4) << 0, 1, 2 * h, 3 * h * h;
  b(row++) = vf;
  const Eigen::VectorXd x = A.fullPivLu().solve(b);
  std::vector<Eigen::Vector4d> out;
  for (int k = 0; k < m; ++k) out.push_back(x.segment<4>(4 * k));
  return out;
}

TEST(ViaPointsProperty, CubicSplineEqualsTheDenseSolveOnRandomPaths) {
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> u(0, 1);
  const int cases = std::max(1, testing::test_cases() / 10);
  for (int n = 0; n < cases; ++n) {
    const int points = 2 + static_cast<int>(u(rng) * 10), joints = 1 + n % 3;
    ViaPoints via;
    double now = 0;
    for (int k = 0; k < points; ++k) {
      via.times.push_back(now);
      now += 0.1 + 2 * u(rng);  // unequal spacing
      std::vector<double> row;
      for (int i = 0; i < joints; ++i) row.push_back(4 * u(rng) - 2);
      via.points.push_back(row);
    }
    std::vector<double> v0(joints), vf(joints);
    for (int i = 0; i < joints; ++i) {
      v0[i] = u(rng) - 0.5;
      vf[i] = u(rng) - 0.5;
    }
    auto traj = plan_cubic_spline(via, v0, vf);
    ASSERT_TRUE(traj) << traj.error().message;
    SCOPED_TRACE("case " + std::to_string(n));
    for (int i = 0; i < joints; ++i) {
      std::vector<double> q;
      for (int k = 0; k < points; ++k) q.push_back(via.points[k][i]);
      const auto expected = dense_spline(via.times, q, v0[i], vf[i]);
      const auto& segs = traj->axis(i).segments();
      ASSERT_EQ(segs.size(), expected.size());
      for (size_t k = 0; k < segs.size(); ++k) {
        for (int c = 0; c < 4; ++c)
          ASSERT_NEAR(segs[k].c[c], expected[k](c), kSolveTol * (1 + std::abs(expected[k](c))));
      }
      // and it passes every via point at its time
      for (int k = 0; k < points; ++k) ASSERT_NEAR(traj->axis(i).at(via.times[k]).q, q[k], kSolveTol);
      ASSERT_EQ(testing::continuity_violation(traj->axis(i), kSolveTol, 10, 100, 1000), "");
    }
  }
}

TEST(ViaPointsTest, LspbWorkedCase) {
  // points 0, 1, 3 at t = 0, 2, 4 with blends of 0.4 s everywhere:
  //   first line: through (2, 1) after the rest blend on [0, 0.4]: v01 = (1 - 0)/(2 - 0.2) = 1/1.8
  //   last line: v12 = (3 - 1)/(2 - 0.2) = 2/1.8; interior blend accel (v12 - v01)/0.4
  //   at t = 2 the path is below q = 1 by (v12 - v01) * 0.4 / 8 (parabola sagitta)
  ViaPoints via{{0, 2, 4}, {{0}, {1}, {3}}};
  auto traj = plan_lspb(via, {0.4});
  ASSERT_TRUE(traj) << traj.error().message;
  const Profile& p = traj->axis(0);
  EXPECT_NEAR(p.duration(), 4, 1e-12);
  EXPECT_NEAR(p.at(1.0).v, 1 / 1.8, 1e-12);
  EXPECT_NEAR(p.at(3.0).v, 2 / 1.8, 1e-12);
  EXPECT_NEAR(p.at(2.0).a, (2 / 1.8 - 1 / 1.8) / 0.4, 1e-12);
  EXPECT_NEAR(p.at(2.0).q, 1 + (2 / 1.8 - 1 / 1.8) * 0.4 / 8, 1e-12);
  EXPECT_NEAR(p.end_state().q, 3, 1e-12);
  EXPECT_NEAR(p.end_state().v, 0, 1e-12);
  EXPECT_EQ(testing::continuity_violation(p, 1e-12, 3, 2, INFINITY), "");
}

TEST(ViaPointsProperty, LspbOnRandomPathsEndsAtRestOnTarget) {
  std::mt19937_64 rng(testing::test_seed() + 5);
  std::uniform_real_distribution<double> u(0, 1);
  const int cases = std::max(1, testing::test_cases() / 10);
  for (int n = 0; n < cases; ++n) {
    const int points = 2 + static_cast<int>(u(rng) * 8);
    ViaPoints via;
    double now = 0;
    for (int k = 0; k < points; ++k) {
      via.times.push_back(now);
      now += 0.5 + u(rng);
      via.points.push_back({4 * u(rng) - 2, 4 * u(rng) - 2});
    }
    auto traj = plan_lspb(via, {0.2});  // 0.2 + 0.2 < 0.5: never overlapping
    ASSERT_TRUE(traj) << traj.error().message;
    for (size_t i = 0; i < 2; ++i) {
      const Profile& p = traj->axis(i);
      ASSERT_NEAR(p.duration(), via.times.back(), 1e-12 * now);
      ASSERT_NEAR(p.end_state().q, via.points.back()[i], 1e-9);
      ASSERT_NEAR(p.end_state().v, 0, 1e-9);
      ASSERT_EQ(testing::continuity_violation(p, 1e-9, 2, 10, INFINITY), "");
      // interior via points are missed by exactly the parabola's sagitta (v_out - v_in) b / 8
      for (int k = 1; k + 1 < points; ++k) {
        const double b = 0.2;
        const double v_in = p.at(via.times[k] - b / 2 - 1e-9).v, v_out = p.at(via.times[k] + b / 2 + 1e-9).v;
        ASSERT_NEAR(p.at(via.times[k]).q, via.points[k][i] + (v_out - v_in) * b / 8, 1e-7);
      }
    }
  }
}

TEST(ViaPointsProperty, ScurveThroughViaStatesIsNeverSlowerThanTheirSource) {
  // random via points at random times; a quintic B-spline through them (C4, its exact peaks
  // are its limits, raised by 1e-6 so that no via state sits on a limit); the S-curve through
  // its via states must pass each with that state, within the same limits, and take at most
  // the spline's interval per segment: the spline's piece is one motion between those states
  // within those limits, and the synchronized S-curve is the earliest one every joint allows
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> u(0, 1);
  const int cases = std::max(1, testing::test_cases() / 20);
  double shortest_ratio = 1;
  for (int n = 0; n < cases; ++n) {
    const int points = 2 + static_cast<int>(u(rng) * 7), joints = 1 + n % 4;
    ViaPoints via;
    double now = 0;
    for (int k = 0; k < points; ++k) {
      via.times.push_back(now);
      now += 0.2 + 1.5 * u(rng);
      std::vector<double> q;
      for (int i = 0; i < joints; ++i) q.push_back(4 * u(rng) - 2);
      via.points.push_back(q);
    }
    auto source = plan_bspline5(via);
    ASSERT_TRUE(source) << source.error().message;
    std::vector<Limits> limits(joints);
    for (int i = 0; i < joints; ++i) {
      const Peaks pk = source->axis(i).peaks();
      limits[i] = Limits{pk.velocity * (1 + 1e-6), pk.acceleration * (1 + 1e-6), pk.jerk * (1 + 1e-6)};
    }
    const ViaStates states = via_states(*source, via.times);
    std::vector<double> times;
    auto traj = plan_scurve_via(states, limits, &times);
    ASSERT_TRUE(traj) << "case " << n << ": " << traj.error().message;
    ASSERT_EQ(times.size(), static_cast<size_t>(points));
    shortest_ratio = std::min(shortest_ratio, traj->duration() / source->duration());
    for (int k = 0; k + 1 < points; ++k) {
      ASSERT_LE(times[k + 1] - times[k], (via.times[k + 1] - via.times[k]) * (1 + 1e-9)) << "case " << n;
    }
    for (int i = 0; i < joints; ++i) {
      const Profile& p = traj->axis(i);
      const Limits& l = limits[i];
      const double vs = *l.vmax, as = *l.amax;
      for (int k = 0; k < points; ++k) {
        const State at = p.at(times[k]);
        ASSERT_NEAR(at.q, states.q[k][i], 1e-9 * (1 + std::abs(states.q[k][i]))) << "case " << n << " point " << k;
        ASSERT_NEAR(at.v, states.v[k][i], 1e-9 * vs) << "case " << n << " point " << k;
        ASSERT_NEAR(at.a, states.a[k][i], 1e-9 * as) << "case " << n << " point " << k;
      }
      const Peaks pk = p.peaks();
      ASSERT_LE(pk.velocity, vs * (1 + 1e-9));
      ASSERT_LE(pk.acceleration, as * (1 + 1e-9));
      ASSERT_LE(pk.jerk, *l.jmax * (1 + 1e-9));
      ASSERT_EQ(testing::continuity_violation(p, 1e-9, 4, vs, as), "") << "case " << n;
    }
  }
  // the S-curve is shorter, not merely no longer (measured: down to ~0.5 of the spline)
  EXPECT_LT(shortest_ratio, 0.9);
}

TEST(ViaPointsTest, ScurveThroughTwoStatesIsTheSynchronizedPlan) {
  // two via points: exactly plan_synchronized between them
  ViaStates via{{{0, 1}, {1, -0.5}}, {{0.2, 0}, {0.5, 0}}, {{0, 0}, {0, 0}}};
  const std::vector<Limits> l(2, Limits{1.0, 2.0, 10.0});
  auto t = plan_scurve_via(via, l);
  ASSERT_TRUE(t) << t.error().message;
  std::vector<AxisRequest> r(2);
  for (int i = 0; i < 2; ++i) {
    r[i].q0 = via.q[0][i];
    r[i].qf = via.q[1][i];
    r[i].v0 = via.v[0][i];
    r[i].vf = via.v[1][i];
    r[i].limits = l[i];
  }
  auto direct = plan_synchronized(Family::scurve, r);
  ASSERT_TRUE(direct);
  EXPECT_EQ(t->duration(), direct->duration());
  // a velocity of 1e-10 of vmax is a joint at rest, rounded: taken as 0
  via.v[1][1] = 1e-10;
  auto quiet = plan_scurve_via(via, l);
  ASSERT_TRUE(quiet);
  EXPECT_EQ(quiet->axis(1).end_state().v, 0);
  // errors
  EXPECT_EQ(plan_scurve_via(ViaStates{{{0}}, {{0}}, {{0}}}, std::vector<Limits>(1, l[0])).error().message,
            "via points: 1 given, at least 2 needed");
  EXPECT_EQ(plan_scurve_via(via, std::vector<Limits>(3, l[0])).error().message,
            "via point 0: 2 joints, the limits have 3");
  via.v[1][0] = 1.5;  // beyond vmax
  auto beyond = plan_scurve_via(via, l);
  ASSERT_FALSE(beyond);
  EXPECT_EQ(beyond.error().message.rfind("segment 0 (via point 0 to 1): axis 0: ", 0), 0u) << beyond.error().message;
}

TEST(ViaPointsTest, ErrorsNameTheViaPoint) {
  ViaPoints via{{0, 1, 1}, {{0}, {1}, {2}}};
  EXPECT_EQ(plan_cubic_spline(via).error().message, "times[2] = 1: times must increase strictly");
  via = {{0, 1, 2}, {{0}, {1, 2}, {2}}};
  EXPECT_EQ(plan_cubic_spline(via).error().message, "via point 1: 2 joints, expected 1");
  via = {{0, 1, 2}, {{0}, {1}, {2}}};
  auto overlap = plan_lspb(via, {0.8});
  ASSERT_FALSE(overlap);
  EXPECT_NE(overlap.error().message.find("overlap"), std::string::npos) << overlap.error().message;
  EXPECT_EQ(plan_lspb(via, {0.1, -1, 0.1}).error().message, "blends[1] = -1: must be a positive finite number");
}

}  // namespace
}  // namespace trajsim::planners

namespace trajsim::planners {
namespace {

// a polynomial of degree <= 5 and its derivatives at t
State poly_at(const std::array<double, 6>& c, double t) {
  State s;
  for (int k = 5; k >= 0; --k) s.q = s.q * t + c[k];
  for (int k = 5; k >= 1; --k) s.v = s.v * t + k * c[k];
  for (int k = 5; k >= 2; --k) s.a = s.a * t + k * (k - 1) * c[k];
  return s;
}

// Samples of a polynomial of the interpolant's degree are reproduced exactly (the Hermite
// interpolant of degree 2m - 1 on m conditions per end is unique): a quintic from q, v, a; a
// cubic from q, v. Random polynomials, sample times and evaluation times; 1e-9 of the scale
// (rounding of the closed-form coefficients over intervals of 0.05 to 1 s).
TEST(SamplesProperty, AQuinticFromPositionsVelocitiesAndAccelerationsIsReproduced) {
  std::mt19937_64 rng(testing::test_seed() + 3);
  std::uniform_real_distribution<double> u(0, 1);
  const int cases = std::max(1, testing::test_cases() / 10);
  for (int n = 0; n < cases; ++n) {
    const bool quintic = n % 2 == 0;
    const int joints = 1 + n % 3, points = 2 + n % 6;
    std::vector<std::array<double, 6>> c(joints);
    for (auto& p : c)
      for (int k = 0; k < 6; ++k) p[k] = (quintic || k < 4) ? 2 * u(rng) - 1 : 0.0;
    Samples s;
    double t = 0;
    for (int k = 0; k < points; ++k) {
      s.times.push_back(t);
      std::vector<double> q, v, a;
      for (const auto& p : c) {
        const State st = poly_at(p, t);
        q.push_back(st.q);
        v.push_back(st.v);
        a.push_back(st.a);
      }
      s.states.q.push_back(q);
      s.states.v.push_back(v);
      if (quintic) s.states.a.push_back(a);
      t += 0.05 + u(rng);
    }
    auto traj = plan_samples(s);
    ASSERT_TRUE(traj) << traj.error().message;
    for (int m = 0; m < 20; ++m) {
      const double at = s.times.back() * u(rng);
      const auto got = traj->at(at);
      for (int j = 0; j < joints; ++j) {
        const State want = poly_at(c[j], at);
        EXPECT_NEAR(got[j].q, want.q, 1e-9 * (1 + std::abs(want.q))) << "case " << n << " t " << at;
        EXPECT_NEAR(got[j].v, want.v, 1e-9 * (1 + std::abs(want.v))) << "case " << n << " t " << at;
        EXPECT_NEAR(got[j].a, want.a, 1e-8 * (1 + std::abs(want.a))) << "case " << n << " t " << at;
      }
    }
    if (HasFailure()) return;
  }
}

// Between samples that no polynomial joins: the quintic interpolant is C2 (acceleration
// continuous at every sample, equal to the given one), the cubic C1 (velocity continuous and
// given; acceleration steps), positions only the clamped cubic spline itself.
TEST(SamplesTest, ContinuityIsWhatTheDataGive) {
  Samples s;
  s.times = {0, 0.4, 1.0, 1.3};
  s.states.q = {{0.0}, {0.3}, {0.2}, {0.9}};
  s.states.v = {{0.0}, {1.0}, {-0.5}, {0.0}};
  s.states.a = {{0.0}, {2.0}, {1.0}, {0.0}};
  const auto quintic = plan_samples(s).value();
  const auto& segs = quintic.axis(0).segments();
  ASSERT_EQ(segs.size(), 3u);
  for (std::size_t k = 0; k + 1 < segs.size(); ++k) {
    const State left = segs[k].eval(segs[k].duration), right = segs[k + 1].eval(0);
    EXPECT_NEAR(left.q, s.states.q[k + 1][0], 1e-12);
    EXPECT_NEAR(left.v, s.states.v[k + 1][0], 1e-12);
    EXPECT_NEAR(left.a, s.states.a[k + 1][0], 1e-11);
    EXPECT_NEAR(right.a, s.states.a[k + 1][0], 1e-12);
    EXPECT_EQ(segs[k].name, std::string("samples"));
  }
  s.states.a.clear();
  const auto cubic = plan_samples(s).value();
  const auto& c = cubic.axis(0).segments();
  EXPECT_NEAR(c[0].eval(c[0].duration).v, 1.0, 1e-12);
  EXPECT_NEAR(c[1].eval(0).v, 1.0, 1e-12);
  EXPECT_GT(std::abs(c[0].eval(c[0].duration).a - c[1].eval(0).a), 0.1);  // a C1 join
  s.states.v.clear();
  const auto spline = plan_samples(s).value();
  const auto ref = plan_cubic_spline({s.times, s.states.q}).value();
  for (double t : {0.1, 0.5, 1.2}) EXPECT_EQ(spline.at(t)[0].q, ref.at(t)[0].q);
}

TEST(SamplesTest, ErrorsNameTheSampleAndTheJoint) {
  Samples s;
  s.times = {0, 1};
  s.states.q = {{0.0, 0.0}, {1.0, 1.0}};
  s.states.a = {{0.0, 0.0}, {0.0, 0.0}};
  EXPECT_EQ(plan_samples(s).error().message,
            "accelerations: given without velocities (give both, or velocities alone)");
  s.states.a.clear();
  s.states.v = {{0.0, 0.0}};
  EXPECT_EQ(plan_samples(s).error().message, "velocities: 1 samples for 2 positions");
  s.states.v = {{0.0, 0.0}, {0.0}};
  EXPECT_EQ(plan_samples(s).error().message, "velocities: sample 1: 1 joints, expected 2");
  s.states.v = {{0.0, 0.0}, {0.0, NAN}};
  EXPECT_EQ(plan_samples(s).error().message, "velocities: sample 1 joint 1 = nan: must be finite");
  s.times = {0, 0};
  EXPECT_EQ(plan_samples(s).error().message, "times[1] = 0: times must increase strictly");
}

}  // namespace
}  // namespace trajsim::planners
