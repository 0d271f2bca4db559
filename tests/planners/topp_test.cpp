// TOPP-RA: against the closed-form bang-bang motion of a straight path with constant inertia,
// against the trapezoid planner on one-joint paths, and by its exact symmetries (the path's
// parameter rescaled, the path reversed) on random multi-joint paths.
#include "trajsim/planners/topp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/test_env.hpp"
#include "trajsim/planners/trapezoidal.hpp"
#include "trajsim/planners/via_points.hpp"

namespace trajsim::planners {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// tau = M q_dd + C(q, q_d) q_d + g with a constant diagonal inertia M, a Coriolis-like term
// k_j (q_d_j)^2 (quadratic in the velocity, as the real one) and a gravity-like g_j + w_j q_j
// (position dependent): a = M q', b = M q'' + k q'^2, c = g + w q
struct SyntheticDynamics final : PathDynamics {
  std::vector<double> M, k, g, w;
  std::size_t size() const override { return M.size(); }
  void coefficients(const double* q, const double* dq, const double* ddq, double* a, double* b, double* c) override {
    for (std::size_t j = 0; j < M.size(); ++j) {
      a[j] = M[j] * dq[j];
      b[j] = M[j] * ddq[j] + (k.empty() ? 0.0 : k[j] * dq[j] * dq[j]);
      c[j] = g[j] + (w.empty() ? 0.0 : w[j] * q[j]);
    }
  }
};

// the straight joint path q(s) = q0 + s d, s in [0, L] (a clamped cubic spline with end
// velocities d over [0, L]: its cubic and quadratic terms are zero)
JointTrajectory straight(const std::vector<double>& q0, const std::vector<double>& d, double L) {
  ViaPoints via{{0.0, L}, {q0, q0}};
  for (std::size_t j = 0; j < d.size(); ++j) via.points[1][j] = q0[j] + L * d[j];
  return plan_cubic_spline(via, d, d).value();
}

// The closed form (derived here): on a straight path with constant a, c (b = 0) the limits
// give constant bounds u in [-D, A] and sd <= V, and the time-optimal motion in s is the
// trapezoid: accelerate at A, cruise at V, decelerate at D. Over a length L it is
//   L >= V^2 / (2A) + V^2 / (2D):  T = L / V + V / (2A) + V / (2D)
//   else (triangle):               peak sd_p = sqrt(2 L A D / (A + D)), T = sd_p / A + sd_p / D.
double bang_bang_duration(double L, double A, double D, double V) {
  if (L >= V * V / (2 * A) + V * V / (2 * D)) return L / V + V / (2 * A) + V / (2 * D);
  const double peak = std::sqrt(2 * L * A * D / (A + D));
  return peak / A + peak / D;
}

// One joint, M = 2, g = 1, |tau| <= 5: A = (5 - 1) / 2 = 2, D = (5 + 1) / 2 = 3; vmax 1 on
// a path of unit slope: V = 1. The end of the acceleration (s = V^2 / 2A = 1/4) and the start
// of the braking (s = 1 - V^2 / 2D = 5/6) lie on the grid when N is a multiple of 12, and then
// the grid's motion is the closed form itself (constant u on every interval is exact): T = 1 +
// 1/4 + 1/6 to rounding, in both discretizations.
TEST(ToppClosedForm, TrapezoidOnTheGridIsExact) {
  SyntheticDynamics dyn;
  dyn.M = {2};
  dyn.g = {1};
  const auto path = straight({0.3}, {1.0}, 1.0);
  for (auto scheme : {ToppDiscretization::collocation, ToppDiscretization::interpolation}) {
    auto plan = plan_topp(path, {{1.0}, {kInf}, {5.0}}, {1200, scheme, &dyn});
    ASSERT_TRUE(plan) << plan.error().message;
    EXPECT_NEAR(plan->trajectory.duration(), 1.0 + 0.25 + 1.0 / 6, 1e-12);
    EXPECT_NEAR(plan->trajectory.duration(), bang_bang_duration(1, 2, 3, 1), 1e-12);
    // the motion: q(t) at the end of the acceleration (t = V / A = 0.5) is q0 + 1/4
    const auto mid = plan->trajectory.at(0.5);
    EXPECT_NEAR(mid[0].q, 0.3 + 0.25, 1e-12);
    EXPECT_NEAR(mid[0].v, 1.0, 1e-12);
    const auto end = plan->trajectory.axis(0).end_state();
    EXPECT_NEAR(end.q, 1.3, 1e-12);
  }
  // triangle: vmax 10 never reached; the switch s* = L D / (A + D) = 0.6 is on a grid of 5k
  auto tri = plan_topp(path, {{10.0}, {kInf}, {5.0}}, {1000, ToppDiscretization::interpolation, &dyn});
  ASSERT_TRUE(tri) << tri.error().message;
  EXPECT_NEAR(tri->trajectory.duration(), std::sqrt(12.0 / 5) * (1.0 / 2 + 1.0 / 3), 1e-12);
}

// Off the grid the switch falls inside an interval, whose motion is the chord under the exact
// x = sd^2 (a tent with slopes 2A and -2D, or a ramp into the cruise). Derived bound: the gap
// under the kink is at most (A + D) Delta / 2 (a tent of width Delta), its integral
// (A + D) Delta^2 / 4, and 1/sqrt(x) grows at most x_min^(-3/2) / 2 below the exact x, so
//   0 <= T_grid - T <= (A + D) Delta^2 / (8 (x_top - 2 max(A, D) Delta)^(3/2))
// with x_top the exact peak sd^2. The grid's motion is feasible for the exact constraints (they
// are constant), so it is never faster than the optimum. Over random limits, lengths and
// grids, in several joints (the tightest joint sets each bound) — what the grid does with the
// kink is exactly what the bound describes, to rounding (1e-12).
TEST(ToppClosedFormProperty, OffTheGridTheErrorIsWithinTheSecondOrderBound) {
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> U(0, 1);
  const int cases = std::max(1, testing::test_cases() / 10);
  double worst_ratio = 0;
  for (int n = 0; n < cases; ++n) {
    const std::size_t joints = 1 + n % 3;
    SyntheticDynamics dyn;
    std::vector<double> q0(joints), d(joints), vmax(joints), amax(joints), torque(joints);
    const double L = 0.2 + 2 * U(rng);
    double A = kInf, D = kInf, V = kInf;
    for (std::size_t j = 0; j < joints; ++j) {
      q0[j] = U(rng) - 0.5;
      d[j] = (U(rng) < 0.5 ? -1 : 1) * (0.2 + U(rng));
      dyn.M.push_back(0.5 + 2 * U(rng));
      dyn.g.push_back(U(rng) - 0.5);
      vmax[j] = 0.3 + 2 * U(rng);
      amax[j] = U(rng) < 0.3 ? kInf : 1 + 5 * U(rng);
      torque[j] = std::abs(dyn.g[j]) + 0.5 + 5 * U(rng);
      // bounds of u from joint j: torque a u + g in [-tau, tau] with a = M d; acceleration d u
      const double a = dyn.M[j] * d[j];
      const double up = (a > 0 ? torque[j] - dyn.g[j] : -torque[j] - dyn.g[j]) / a;
      const double dn = (a > 0 ? torque[j] + dyn.g[j] : torque[j] - dyn.g[j]) / std::abs(a);
      A = std::min({A, up, amax[j] / std::abs(d[j])});
      D = std::min({D, dn, amax[j] / std::abs(d[j])});
      V = std::min(V, vmax[j] / std::abs(d[j]));
    }
    const auto path = straight(q0, d, L);
    const std::size_t N = 200 + static_cast<std::size_t>(U(rng) * 1800);
    const auto scheme = n % 2 ? ToppDiscretization::collocation : ToppDiscretization::interpolation;
    auto plan = plan_topp(path, {vmax, amax, torque}, {N, scheme, &dyn});
    ASSERT_TRUE(plan) << plan.error().message;
    const double T = bang_bang_duration(L, A, D, V);
    const double delta = L / static_cast<double>(N);
    const double x_top = std::min(V * V, 2 * L * A * D / (A + D));
    ASSERT_GT(x_top, 2 * std::max(A, D) * delta) << "case " << n << ": grid too coarse for the bound";
    const double bound = (A + D) * delta * delta / (8 * std::pow(x_top - 2 * std::max(A, D) * delta, 1.5));
    const double err = plan->trajectory.duration() - T;
    EXPECT_GE(err, -1e-12 * T) << "case " << n;
    EXPECT_LE(err, bound + 1e-12 * T) << "case " << n << ": N " << N << " L " << L << " A " << A << " D " << D;
    worst_ratio = std::max(worst_ratio, err / bound);
  }
  // the bound is tight: measured, the worst of the default seed's 1000 cases reaches 0.999 of it
  EXPECT_GT(worst_ratio, 0.5);
  RecordProperty("worst_error_over_bound", std::to_string(worst_ratio));
}

// One joint on a monotone cubic path: every motion of that joint from q0 to q1 is a timing of
// the path, so the time-optimal one within vmax and amax is the trapezoid of the joint (the
// trapezoid planner: an independent closed form in q, not in s). The path's curvature moves the
// constraints within each interval, where TOPP-RA's path acceleration is constant: the error is
// of first order in the grid step. Measured (default seed: 37 of the 100 paths have a slope
// within 0.3x..1x of its largest): relative error 3.2e-5..1.4e-3 at N = 2000, and 7.3..8.9
// times less than at N = 250 (8x is first order). Asserted: below 3e-3 at N = 2000, a ratio
// 5..12, and at least 20 such paths. (A
// path on which the joint nearly stops has an error 10-50x larger: to cross the slow part
// quickly x = sd^2 must be large where the constraints change fastest.)
TEST(ToppOneJointProperty, EqualsTheTrapezoidOfTheJointOnMonotonePaths) {
  std::mt19937_64 rng(testing::test_seed() + 1);
  std::uniform_real_distribution<double> U(0, 1);
  const int cases = std::max(1, testing::test_cases() / 100);
  double worst = 0;
  int checked = 0;
  for (int n = 0; n < cases; ++n) {
    // a spline through increasing points at increasing times, velocities > 0 at the knots
    ViaPoints via;
    const int points = 2 + n % 5;
    double q = U(rng), t = 0;
    for (int k = 0; k < points; ++k) {
      via.times.push_back(t);
      via.points.push_back({q});
      t += 0.5 + U(rng);
      q += 0.5 + U(rng);
    }
    auto path = plan_cubic_spline(via, {0.5}, {0.5});
    ASSERT_TRUE(path);
    double lo = 1e300, hi = 0;
    for (double s = 0; s <= path->duration(); s += path->duration() / 1000) {
      lo = std::min(lo, path->at(s)[0].v);
      hi = std::max(hi, path->at(s)[0].v);
    }
    if (!(lo > 0.3 * hi)) continue;  // no joint nearly at rest on the path (see below)
    const double vmax = 0.5 + U(rng), amax = 0.5 + 3 * U(rng);
    AxisRequest r;
    r.q0 = via.points.front()[0];
    r.qf = via.points.back()[0];
    r.limits = {vmax, amax, 1.0};  // jmax is checked, not used by the trapezoid
    const double T = min_duration(Family::trapezoidal, r).value();
    double err[2];
    int m = 0;
    for (std::size_t N : {250, 2000}) {
      auto plan = plan_topp(*path, {{vmax}, {amax}, {}}, {N});
      ASSERT_TRUE(plan) << plan.error().message;
      err[m++] = std::abs(plan->trajectory.duration() - T) / T;
    }
    EXPECT_LT(err[1], 3e-3) << "case " << n << ": slope " << lo << " to " << hi;
    EXPECT_GT(err[0] / err[1], 5) << "case " << n;
    EXPECT_LT(err[0] / err[1], 12) << "case " << n;
    worst = std::max(worst, err[1]);
    ++checked;
  }
  EXPECT_GE(checked, cases / 5);
  RecordProperty("worst_relative_error_N2000", std::to_string(worst));
}

// a random spline through `points` via points in `joints` joints
JointTrajectory random_path(std::mt19937_64& rng, std::size_t joints, int points, double time_scale) {
  std::uniform_real_distribution<double> U(0, 1);
  ViaPoints via;
  double t = 0;
  for (int k = 0; k < points; ++k) {
    via.times.push_back(t * time_scale);
    std::vector<double> p(joints);
    for (auto& v : p) v = 2 * U(rng) - 1;
    via.points.push_back(p);
    t += 0.3 + U(rng);
  }
  return plan_cubic_spline(via).value();
}

// Symmetries, on random multi-joint paths with synthetic dynamics (Coriolis-like and
// position-dependent terms):
//  - the path parameter rescaled (the same via points at k times the times: s' = k s): the grid
//    maps onto itself and x' = x / k^2, so the duration is the same to rounding (1e-9);
//  - the path reversed (interpolation: an interval's constraints hold at both of its ends, so
//    the discretized problem is its own mirror; a = M q' changes sign with q', b and c do not).
//    The greedy forward pass is optimal only as the grid is refined (Pham & Pham 2018), so the
//    two directions agree to a difference that shrinks fast with N: measured at N = 2000 over
//    the default seed's 100 paths, at most 1.2e-6 relative in 99 and 4.0e-5 in one (3 joints;
//    at N = 100 up to 6e-4). Asserted: 1e-4.
// And the plan itself: at every grid point the state of the result is the path's point, and
// its velocity and acceleration satisfy the limits there (to 1e-9 relative).
TEST(ToppProperty, RescaledAndReversedPathsTakeTheSameTime) {
  std::mt19937_64 rng(testing::test_seed() + 2);
  std::uniform_real_distribution<double> U(0, 1);
  const int cases = std::max(1, testing::test_cases() / 100);
  for (int n = 0; n < cases; ++n) {
    const std::size_t joints = 1 + n % 6;
    const int points = 2 + n % 7;
    const double k = 0.2 + 3 * U(rng);
    std::mt19937_64 r1 = rng, r2 = rng;
    const auto path = random_path(r1, joints, points, 1.0), scaled = random_path(r2, joints, points, k);
    rng = r1;
    SyntheticDynamics dyn;
    ToppLimits lim;
    for (std::size_t j = 0; j < joints; ++j) {
      dyn.M.push_back(0.5 + U(rng));
      dyn.k.push_back(U(rng) - 0.5);
      dyn.g.push_back(0.5 * (U(rng) - 0.5));
      dyn.w.push_back(0.2 * (U(rng) - 0.5));
      lim.vmax.push_back(0.5 + U(rng));
      lim.amax.push_back(1 + 3 * U(rng));
      lim.torque.push_back(1 + 2 * U(rng));
    }
    const std::size_t N = 100 + static_cast<std::size_t>(U(rng) * 400);
    const ToppOptions opt{N, ToppDiscretization::interpolation, &dyn};
    auto a = plan_topp(path, lim, opt), b = plan_topp(scaled, lim, opt);
    ASSERT_TRUE(a) << a.error().message;
    ASSERT_TRUE(b) << b.error().message;
    const double T = a->trajectory.duration();
    EXPECT_NEAR(b->trajectory.duration(), T, 1e-9 * T) << "case " << n << " (scaled by " << k << ")";

    // reversed: q_r(s) = q(L - s), as a spline through the via points in reverse order
    ViaPoints rev;
    const double L = path.duration();
    std::vector<double> knots;
    for (const auto& seg : path.axis(0).segments()) knots.push_back(seg.start);
    knots.push_back(L);
    for (std::size_t m = knots.size(); m-- > 0;) {
      rev.times.push_back(L - knots[m]);
      std::vector<double> p(joints);
      const auto st = path.at(knots[m]);
      for (std::size_t j = 0; j < joints; ++j) p[j] = st[j].q;
      rev.points.push_back(p);
    }
    auto rpath = plan_cubic_spline(rev);
    ASSERT_TRUE(rpath);
    const ToppOptions fine{2000, ToppDiscretization::interpolation, &dyn};
    auto c = plan_topp(path, lim, fine), d = plan_topp(*rpath, lim, fine);
    ASSERT_TRUE(c) << c.error().message;
    ASSERT_TRUE(d) << d.error().message;
    EXPECT_NEAR(d->trajectory.duration(), c->trajectory.duration(), 1e-4 * T) << "case " << n << " (reversed)";

    // the segments: finite and contiguous from 0 to the duration
    const auto& p = *a;
    for (const Profile& axis : p.trajectory.axes()) {
      double end = 0;
      for (const Segment& seg : axis.segments()) {
        ASSERT_TRUE(std::isfinite(seg.start) && std::isfinite(seg.duration)) << "case " << n;
        ASSERT_NEAR(seg.start, end, 1e-12 * T) << "case " << n;
        ASSERT_GT(seg.duration, 0) << "case " << n;
        end = seg.start + seg.duration;
      }
      ASSERT_NEAR(end, T, 1e-12 * T) << "case " << n;
    }
    // at the grid points: on the path, within the limits
    for (std::size_t i = 0; i < N; ++i) {
      const auto ref = path.at(p.s[i]);
      const auto st = p.trajectory.at(p.t[i]);
      for (std::size_t j = 0; j < joints; ++j) {
        EXPECT_NEAR(st[j].q, ref[j].q, 1e-9) << "case " << n << " point " << i;
        EXPECT_LE(std::abs(st[j].v), lim.vmax[j] * (1 + 1e-9)) << "case " << n << " point " << i;
        EXPECT_LE(std::abs(st[j].a), lim.amax[j] * (1 + 1e-9)) << "case " << n << " point " << i;
      }
      if (HasFailure()) return;
    }
  }
}

// The rescaling symmetry at an extreme scale (a case the fuzzer found): a two-point spline
// over 3.9e107 s, so q' ~ 2e-109 and q'' ~ 4e-215, whose product in the elimination of u is a
// denormal. Its twin is the same polynomial in s / L over [0, 1] (coefficients c_k L^k, the
// product taken factor by factor: L^3 overflows) and must take the same time (sd scales by L,
// the time not at all). (A spline through the same points over 1 s is not the twin: the
// stretched spline's cubic coefficient, -3.5e-323, is a denormal with a few bits.) On the grid
// the joint keeps amax, to 1e-6 relative as the fuzzer asserts. With the elimination's
// products in double (before project_on_x took them in long double) the controllable set's
// bound at one grid point came out 0.94 % too high: 32.81 against the limit 32.50 there, and
// the plan took 0.37643 s against the twin's 0.37536.
TEST(ToppProperty, APathStretchedTo1e107KeepsItsLimitsAndItsTime) {
  const double L = 3.9025312388118435e+107, limit = 32.501960784313724;
  const ToppLimits lim{{limit}, {limit}, {}};
  const auto path = plan_cubic_spline(ViaPoints{{0.0, L}, {{32.501961350440979}, {33.466804534313724}}}).value();
  ASSERT_EQ(path.axis(0).segments().size(), 1u);
  Segment unit = path.axis(0).segments()[0];
  unit.duration = 1;
  for (std::size_t k = 0; k < unit.c.size(); ++k)
    for (std::size_t m = 0; m < k; ++m) unit.c[k] *= L;
  const JointTrajectory twin({Profile({unit})});
  const ToppOptions opt{66, ToppDiscretization::interpolation, nullptr};
  const auto stretched = plan_topp(path, lim, opt), unscaled = plan_topp(twin, lim, opt);
  ASSERT_TRUE(stretched) << stretched.error().message;
  ASSERT_TRUE(unscaled) << unscaled.error().message;
  const double T = unscaled->trajectory.duration();
  EXPECT_NEAR(stretched->trajectory.duration(), T, 1e-9 * T);
  const ToppPlan& p = *stretched;
  for (std::size_t i = 0; i + 1 < p.x.size(); ++i) {
    for (std::size_t side = 0; side < 2; ++side) {
      const State st = path.at(p.s[i + side])[0];
      const double a = std::abs(st.v * p.u[i] + st.a * p.x[i + side]);
      EXPECT_LE(a, limit * (1 + 1e-6)) << "grid point " << i + side;
    }
  }
}

// The case the fuzzer found next, against a first fix that scaled every row to
// max(|alpha|, |gamma|) = 1 and kept double: a spline over 2.2e-106 s between 3.6e-11 and a
// denormal, so q' ~ -1.6e94, q'' ~ 4.4e201, against amax 4.6e-13 (collocation, 63 intervals).
// Scaled, an acceleration row's beta is 1e-214 and a stage row's alpha 7e-108: their product,
// 7e-322, is a denormal of two digits; the bound came out 0.02 % too high and the plan exceeded
// amax at 21 grid points (measured with that fix; the unscaled double products pass this case).
// At each grid point the acceleration must stay within amax to 1e-6 relative (the fuzzer's
// tolerance).
TEST(ToppProperty, RowsOfVeryDifferentScalesKeepTheLimits) {
  const double amax = 4.6154627022017485e-13;
  const ToppLimits lim{{0.078125}, {amax}, {}};
  const auto path = plan_cubic_spline(ViaPoints{{0.0, 2.1800754349910563e-106},
                                                {{3.6379788070594923e-11}, {3.2379086165851934e-319}}})
                        .value();
  const auto plan = plan_topp(path, lim, {63, ToppDiscretization::collocation, nullptr});
  ASSERT_TRUE(plan) << plan.error().message;
  const ToppPlan& p = *plan;
  for (std::size_t i = 0; i + 1 < p.x.size(); ++i) {
    const State st = path.at(p.s[i])[0];
    EXPECT_LE(std::abs(st.v * p.u[i] + st.a * p.x[i]), amax * (1 + 1e-6)) << "grid point " << i;
  }
}

// A stop at a grid point: on this path (one of 3,000 random ones, generated here) the greedy
// forward pass comes to rest at the last grid point but one, to a residue of 1e-19, and the last
// interval cannot move on at constant u. Before the stop was detected the plan took 4.2e8 s (the
// residue's 2 Delta / sqrt(x)); now it is an error that asks for a finer grid, and the finer grid
// gives a plan: 77.8 s on 200 intervals, 73.9 s on 1000 (the time falls as the grid's
// stops at grid points become the continuous motion's slowing down; asserted: 60-100 s).
TEST(ToppErrors, AStopAtAGridPointAsksForAFinerGrid) {
  const ViaPoints via{{0, 0.11691878476701435, 2.1521318678379027, 2.3058198056973938, 2.4268298353490363},
                      {{0.0056328166213313654, -0.017165765151468955},
                       {4.970238839660567, -0.0069248341108753804},
                       {0.0042408023714448177, -0.0064396766967469059},
                       {-0.002702327120539986, 12.162584107189254},
                       {2.1029219367556498, -0.68291383427922636}}};
  const ToppLimits lim{{2.0016400401830903, 3.8401249330492715}, {0.10165778410554353, 71.702097783715104}, {}};
  const auto path = plan_cubic_spline(via).value();
  const auto coarse = plan_topp(path, lim, {35, ToppDiscretization::collocation, nullptr});
  ASSERT_FALSE(coarse) << "took " << coarse->trajectory.duration() << " s";
  EXPECT_NE(coarse.error().message.find("the path speed is zero from s = 2.357"), std::string::npos)
      << coarse.error().message;
  EXPECT_NE(coarse.error().message.find("give more grid intervals; 35 now"), std::string::npos)
      << coarse.error().message;
  const auto fine = plan_topp(path, lim, {200, ToppDiscretization::collocation, nullptr});
  ASSERT_TRUE(fine) << fine.error().message;
  EXPECT_GT(fine->trajectory.duration(), 60);
  EXPECT_LT(fine->trajectory.duration(), 100);
}

TEST(ToppErrors, NameTheFieldAndTheValue) {
  const auto path = straight({0.0, 0.0}, {1.0, 1.0}, 1.0);
  auto e = [&](const ToppLimits& l, ToppOptions o = {}) {
    auto r = plan_topp(path, l, o);
    return r ? std::string("ok") : r.error().message;
  };
  EXPECT_EQ(e({{1.0}, {1.0, 1.0}, {}}), "vmax: 1 entries for 2 joints");
  EXPECT_EQ(e({{1.0, -2.0}, {1.0, 1.0}, {}}), "vmax[1] = -2: must be between 1e-15 and 1e15, or inf (no limit)");
  EXPECT_EQ(e({{1.0, 1.0}, {1.0, NAN}, {}}), "amax[1] = nan: must be between 1e-15 and 1e15, or inf (no limit)");
  EXPECT_EQ(e({{1.0, 1.0}, {1.0, 8e-320}, {}}),
            "amax[1] = 7.99991093746146e-320: must be between 1e-15 and 1e15, or inf (no limit)");
  EXPECT_EQ(
      e({{1e-15, 1.0}, {1e-15, 1.0}, {}}),
      "the motion would take 1001999999999999.1 s: beyond what a plan may take (1e-15 to 1e15 s; limits and path too far "
      "apart in scale)");
  EXPECT_EQ(e({{1.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}}), "torque: torque limits need the robot's dynamics (none given)");
  EXPECT_EQ(e({{1.0, 1.0}, {1.0, 1.0}, {}}, {1}), "grid = 1: the grid takes 2 to 1000000 intervals");
  EXPECT_EQ(e({{kInf, kInf}, {kInf, kInf}, {}}),
            "no limit bounds the path speed at s = 0.999 (give finite vmax, amax or torque limits for the joints "
            "that move)");
  // via points 1e-154 s apart (found by fuzz/fuzz_topp.cpp: coefficients of 1e305)
  ViaPoints close{{0.0, 1e-154, 0.5}, {{0.0}, {1e-154}, {1.0}}};
  auto tiny = plan_topp(plan_cubic_spline(close).value(), {{1.0}, {1.0}, {}});
  ASSERT_FALSE(tiny);
  EXPECT_EQ(tiny.error().message,
            "path: joint 0: a segment of 1e-154 at s = 0 on a path of 0.5 (shorter than 1e-12 of it: via points too "
            "close in time)");
  // positions beyond what every planner takes (found by fuzz/fuzz_topp.cpp: 1e308 overflows)
  ViaPoints far{{0.0, 1.0}, {{0.0}, {-4.5e307}}};
  auto huge = plan_topp(plan_cubic_spline(far).value(), {{1.0}, {1.0}, {}});
  ASSERT_FALSE(huge);
  EXPECT_NE(huge.error().message.find("beyond +-1e15 (the range every planner takes)"), std::string::npos)
      << huge.error().message;
  SyntheticDynamics dyn;
  dyn.M = {1, 1};
  dyn.g = {0.5, 3.0};
  EXPECT_EQ(e({{1.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}}, {1000, ToppDiscretization::interpolation, &dyn}),
            "start: joint 1 needs |tau| = 3 to hold still, above its limit 2");
}

}  // namespace
}  // namespace trajsim::planners
