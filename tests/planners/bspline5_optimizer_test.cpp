// The time/jerk optimizer of quintic B-splines through via points: its scaling law, bounds
// never violated, optimality against brute force, the Pareto trade-off and the Omega-sized
// problem's solve time (moved from bspline5_test.cpp).
#include "trajsim/planners/bspline5_optimizer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <ctime>
#include <numbers>
#include <random>

#include "support/profile_checks.hpp"
#include "support/test_env.hpp"
#include "trajsim/planners/bspline5.hpp"
#include "trajsim/planners/ur5_ik.hpp"

namespace trajsim::planners {
namespace {

constexpr double pi = std::numbers::pi;
// one (n + 7)^2 LU solve and basis evaluations: rounding, relative to the quantity's scale
constexpr double kSplineTol = 1e-9;
// limits after optimization: exact peaks (Profile::peaks) may touch a limit to rounding
constexpr double kLimitTol = 1e-12;
// SLSQP with finite-difference gradients stops at xtol_rel 1e-7: optima agree to ~1e-6
constexpr double kOptimumTol = 1e-5;

// ------------------------------------------------------------------ helpers

// random via points: times with unequal gaps in [0.2, 2] s, positions in [-2, 2]
// (the same as bspline5_test.cpp's)
ViaPoints random_via(std::mt19937_64& rng, int points, int joints) {
  std::uniform_real_distribution<double> gap(0.2, 2.0), pos(-2, 2);
  ViaPoints via;
  double t = 0;
  for (int k = 0; k < points; ++k) {
    via.times.push_back(t);
    t += gap(rng);
    std::vector<double> row;
    for (int j = 0; j < joints; ++j) row.push_back(pos(rng));
    via.points.push_back(row);
  }
  return via;
}

// ------------------------------------------------------------------ optimizer

std::vector<Limits> same_limits(size_t joints, double v, double a, double j) {
  return std::vector<Limits>(joints, Limits{v, a, j});
}

// violations of the limits by the optimum: control points, exact peaks and dense samples
int count_violations(const BSpline5Optimum& r, const std::vector<Limits>& limits) {
  int bad = 0;
  for (size_t j = 0; j < limits.size(); ++j) {
    const Peaks sampled = testing::sampled_peaks(r.trajectory.axis(j), 4000);
    for (const Peaks& pk :
         {r.peaks[j], sampled, Peaks{r.bounds[j].velocity, r.bounds[j].acceleration, r.bounds[j].jerk}}) {
      bad += pk.velocity > *limits[j].vmax * (1 + kLimitTol);
      bad += pk.acceleration > *limits[j].amax * (1 + kLimitTol);
      bad += pk.jerk > *limits[j].jmax * (1 + kLimitTol);
    }
  }
  return bad;
}

TEST(BSpline5OptimizerTest, SingleIntervalFollowsTheScalingLaw) {
  // one interval, at rest at both ends: the spline over h is the unit spline in t / h, so
  // j ~ h^-3 and int j^2 = K h^-5 with K the unit spline's integral. With the limits out of
  // reach, f(h) = W_T h + W_J K h^-5 is least at f' = 0: h* = (5 W_J K / W_T)^(1/6).
  const std::vector<std::vector<double>> points = {{0.0}, {1.0}};
  auto unit = interpolate_bspline5({{0, 1}, points});
  ASSERT_TRUE(unit);
  const double K = unit->jerk_squared_integral()[0];
  const TimeJerkWeights w{1.0, 0.01};
  auto r = optimize_bspline5(points, same_limits(1, 1e3, 1e4, 1e5), w);
  ASSERT_TRUE(r) << r.error().message;
  const double h_star = std::pow(5 * w.jerk * K / w.time, 1.0 / 6);
  EXPECT_NEAR(r->execution_time, h_star, kOptimumTol * h_star) << r->status;
  // with a binding limit and no jerk weight: the shortest h meeting all three bounds,
  // from the unit spline's control bounds (V ~ 1/h, A ~ 1/h^2, J ~ 1/h^3)
  const auto b = unit->control_bounds()[0];
  const double vmax = 2, amax = 5, jmax = 40;
  const double h_min = std::max({b.velocity / vmax, std::sqrt(b.acceleration / amax), std::cbrt(b.jerk / jmax)});
  auto fast = optimize_bspline5(points, same_limits(1, vmax, amax, jmax), {1.0, 0.0});
  ASSERT_TRUE(fast) << fast.error().message;
  EXPECT_NEAR(fast->execution_time, h_min, kOptimumTol * h_min);
  EXPECT_GE(fast->execution_time, h_min * (1 - 1e-12));  // never faster than the limits allow
  EXPECT_EQ(count_violations(*fast, same_limits(1, vmax, amax, jmax)), 0);
}

TEST(BSpline5OptimizerProperty, NeverViolatesTheBounds) {
  std::mt19937_64 rng(testing::test_seed() + 5);
  std::uniform_real_distribution<double> unit(0, 1);
  const int cases = std::max(10, testing::test_cases() / 500);
  int violations = 0;
  for (int c = 0; c < cases; ++c) {
    SCOPED_TRACE("case " + std::to_string(c));
    const int points = 2 + c % 12, joints = 1 + c % 6;
    const ViaPoints via = random_via(rng, points, joints);
    std::vector<Limits> limits;
    for (int j = 0; j < joints; ++j) limits.push_back({0.5 + 2 * unit(rng), 1 + 10 * unit(rng), 5 + 50 * unit(rng)});
    const TimeJerkWeights w{1.0, std::pow(10.0, -6 + 5 * unit(rng))};
    auto r = optimize_bspline5(via.points, limits, w);
    ASSERT_TRUE(r) << r.error().message;
    violations += count_violations(*r, limits);
    // the result is the spline through the points at the reported times
    for (int k = 0; k < points; ++k) {
      for (int j = 0; j < joints; ++j)
        ASSERT_NEAR(r->trajectory.axis(j).at(r->times[k]).q, via.points[k][j], kSplineTol * 2);
    }
  }
  EXPECT_EQ(violations, 0);
}

// smooth via points, as a robot's path samples them: per joint a random sum of three sines
// (amplitudes up to 1.5 rad, up to two periods over the path) at `points` equal steps of the
// path parameter
std::vector<std::vector<double>> smooth_path(std::mt19937_64& rng, int points, int joints) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<std::vector<double>> out(static_cast<size_t>(points), std::vector<double>(static_cast<size_t>(joints)));
  for (int j = 0; j < joints; ++j) {
    double amp[3], freq[3], phase[3];
    for (int k = 0; k < 3; ++k) {
      amp[k] = 1.5 * unit(rng) / (k + 1);
      freq[k] = 2 * pi * 2 * unit(rng);
      phase[k] = 2 * pi * unit(rng);
    }
    for (int i = 0; i < points; ++i) {
      const double s = static_cast<double>(i) / (points - 1);
      double q = 0;
      for (int k = 0; k < 3; ++k) q += amp[k] * std::sin(freq[k] * s + phase[k]);
      out[static_cast<size_t>(i)][static_cast<size_t>(j)] = q;
    }
  }
  return out;
}

// Both interior points (IPOPT on the lifted problem; the reduced one written here), exact
// derivatives, against SLSQP (reduced, finite differences), from the same start on the same
// problem, over random limits and weights: all keep every limit, and on smooth paths (24 to 80
// via points, 1 to 6 joints; the reduced method below 61, where it is the default) an interior
// point's objective is never worse than SLSQP's by more than 1e-6 relative (the issue's "same
// optimum"). Measured over 400 cases (IPOPT): the same in 382, better in 18 (by up to 97 %:
// SLSQP stalled), worse in none; over 100 (the reduced method, 24 to 80 points): the same in 97,
// better in 3, worse in none (2.4e-8 above SLSQP at most). On random zigzags the problem has
// several local optima and any method may end in a worse one: printed, not asserted (400 cases,
// IPOPT: the same in 370, better in 28, worse in 2, by 0.16 % at most; 100 cases, the reduced
// method: the same in 93, better in 7, worse in none).
TEST(BSpline5OptimizerProperty, InteriorPointReachesSlsqpsOptimum) {
  std::mt19937_64 rng(testing::test_seed() + 17);
  std::uniform_real_distribution<double> unit(0, 1);
  // SLSQP takes ~0.5 s on an 80-point problem: 1 case in 2000 (5 per kind by default, 50 in CI)
  const int cases = std::max(5, testing::test_cases() / 2000);
  for (int zigzag = 0; zigzag < 2; ++zigzag) {
    // per interior point (IPOPT, reduced): the worst and best relative difference from SLSQP
    double worst[2] = {-1, -1}, best[2] = {1, 1};
    int violations = 0, better[2] = {0, 0}, same[2] = {0, 0}, worse[2] = {0, 0}, compared[2] = {0, 0};
    for (int c = 0; c < cases; ++c) {
      SCOPED_TRACE("case " + std::to_string(c));
      const int points = 24 + static_cast<int>(57 * unit(rng)), joints = 1 + c % 6;
      const auto via = zigzag ? random_via(rng, points, joints).points : smooth_path(rng, points, joints);
      std::vector<Limits> limits;
      for (int j = 0; j < joints; ++j) limits.push_back({0.5 + 2 * unit(rng), 1 + 10 * unit(rng), 5 + 50 * unit(rng)});
      const TimeJerkWeights w{1.0, std::pow(10.0, -6 + 5 * unit(rng))};
      BSpline5OptimizerOptions ip, rd, sq;
      ip.method = BSpline5Method::interior_point;
      rd.method = BSpline5Method::reduced_interior_point;
      sq.method = BSpline5Method::slsqp;
      auto b = optimize_bspline5(via, limits, w, sq);
      ASSERT_TRUE(b) << b.error().message;
      violations += count_violations(*b, limits);
      for (int k = 0; k < 2; ++k) {
        // the reduced method where automatic uses it (its dense algebra grows as n^3 beyond)
        if (k == 1 && static_cast<std::size_t>(points - 1) >= kReducedIntervals) continue;
        ++compared[k];
        auto a = optimize_bspline5(via, limits, w, k == 0 ? ip : rd);
        ASSERT_TRUE(a) << a.error().message;
        violations += count_violations(*a, limits);
        const double rel = (a->objective - b->objective) / b->objective;
        worst[k] = std::max(worst[k], rel);
        best[k] = std::min(best[k], rel);
        (rel < -1e-6 ? better[k] : rel > 1e-6 ? worse[k] : same[k]) += 1;
        if (!zigzag) {
          EXPECT_LE(rel, 1e-6) << points << " points, " << joints << " joints: " << a->status << " " << a->objective
                               << " against " << b->objective;
        }
      }
    }
    for (int k = 0; k < 2; ++k) {
      std::printf(
          "%s paths, %s against SLSQP over %d cases: %d better, %d the same (1e-6), %d worse; relative "
          "difference from %.2e to %.2e\n",
          zigzag ? "zigzag" : "smooth", k == 0 ? "IPOPT" : "the reduced interior point", compared[k], better[k],
          same[k], worse[k], best[k], worst[k]);
    }
    EXPECT_EQ(violations, 0);
  }
}

// the shortest uniform scaling s of h meeting every control-point bound, by bisection
// on feasibility (independent of the optimizer's closed-form start)
double uniform_scaling_time(const ViaPoints& shape, const std::vector<Limits>& limits) {
  auto feasible = [&](double s) {
    ViaPoints v = shape;
    for (double& t : v.times) t *= s;
    const auto b = interpolate_bspline5(v)->control_bounds();
    for (size_t j = 0; j < limits.size(); ++j) {
      if (b[j].velocity > *limits[j].vmax || b[j].acceleration > *limits[j].amax || b[j].jerk > *limits[j].jmax) {
        return false;
      }
    }
    return true;
  };
  double lo = 1e-6, hi = 1;
  while (!feasible(hi)) hi *= 2;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? hi : lo) = mid;
  }
  return hi * shape.times.back();
}

TEST(BSpline5OptimizerTest, WithoutJerkWeightTheTimeBeatsEveryScaling) {
  // W_J = 0: the execution time is the bound-limited minimum. Uniformly scaling the
  // velocity-bound intervals w_i, and uniformly scaling random interval shapes, are both
  // feasible candidates: the optimum is no longer than any of them, and no shorter than sum w_i
  std::mt19937_64 rng(testing::test_seed() + 6);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int c = 0; c < 4; ++c) {
    const int points = 4 + 2 * c, joints = 3;
    const ViaPoints via = random_via(rng, points, joints);
    const auto limits = same_limits(joints, 1.5, 6, 30);
    auto r = optimize_bspline5(via.points, limits, {1.0, 0.0});
    ASSERT_TRUE(r) << r.error().message;
    ViaPoints shape = via;
    double sum_w = 0;
    for (int k = 0; k + 1 < points; ++k) {
      double w = 0;
      for (int j = 0; j < joints; ++j) w = std::max(w, std::abs(via.points[k + 1][j] - via.points[k][j]) / 1.5);
      sum_w += w;
      shape.times[k + 1] = shape.times[k] + std::max(w, 1e-3);
    }
    const double t_uniform = uniform_scaling_time(shape, limits);
    double t_random = INFINITY;
    for (int trial = 0; trial < 200; ++trial) {
      ViaPoints v = shape;
      for (int k = 0; k + 1 < points; ++k) {
        v.times[k + 1] = v.times[k] + (shape.times[k + 1] - shape.times[k]) * (0.5 + 2 * unit(rng));
      }
      t_random = std::min(t_random, uniform_scaling_time(v, limits));
    }
    std::printf(
        "%d points: optimum %.6f s, uniform scaling %.6f s, best of 200 random shapes %.6f s, sum w %.6f s, "
        "%d evaluations\n",
        points, r->execution_time, t_uniform, t_random, sum_w, r->iterations);
    EXPECT_LE(r->execution_time, t_uniform * (1 + 1e-9));
    EXPECT_LE(r->execution_time, t_random * (1 + 1e-6));
    EXPECT_GE(r->execution_time, sum_w);
    EXPECT_EQ(count_violations(*r, limits), 0);
  }
}

// the Omega test of the paper: the tool draws an "Omega" in a horizontal plane, 20 unequally
// spaced points (a 300 degree arc of radius 0.1 m in 17 steps plus a 0.08 m foot at each
// end) around the UR5's pose at q_home, orientation fixed; joints by branch-continuous IK
std::vector<std::vector<double>> omega_joint_path() {
  Vector6d home;
  home << 0.0, -1.9, 1.9, -1.57, -1.57, 0.0;
  const Eigen::Isometry3d h = forward_kinematics(kUr5Dh, home);
  const double rho = 0.1;
  std::vector<Eigen::Vector2d> shape = {{-1.3, -0.866}};
  for (int k = 0; k <= 17; ++k) {
    const double a = (240.0 - 300.0 * k / 17) * pi / 180;
    shape.emplace_back(std::cos(a), std::sin(a));
  }
  shape.emplace_back(1.3, -0.866);
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& s : shape) {
    Eigen::Isometry3d p = h;
    p.translation() += rho * Eigen::Vector3d(s.x(), s.y(), 0);
    poses.push_back(p);
  }
  auto path = ur5_ik_path(poses, home);
  EXPECT_TRUE(path) << path.error().message;
  std::vector<std::vector<double>> out;
  for (const auto& q : *path) out.emplace_back(q.data(), q.data() + 6);
  return out;
}

TEST(BSpline5OptimizerTest, OmegaProblemSolvesWithinTheLimits) {
  const auto points = omega_joint_path();
  ASSERT_EQ(points.size(), 20u);
  // UR5-like limits: pi rad/s; acceleration and jerk chosen so that all three matter
  const auto limits = same_limits(6, pi, 4.0, 20.0);
  const TimeJerkWeights w{1.0, 1e-3};
  // its thread's CPU time is printed (wall time, reported as solve_time, also counts whatever
  // else the machine runs), not asserted: timings belong in benchmarks
  timespec c0{}, c1{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
  auto r = optimize_bspline5(points, limits, w);
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
  const double cpu = double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(count_violations(*r, limits), 0);
  std::printf(
      "Omega (6 joints, 20 via points): T = %.4f s, objective %.6g, %d evaluations, %d spline solves, "
      "%.1f ms CPU (%.1f ms wall), %s\n",
      r->execution_time, r->objective, r->iterations, r->spline_solves, 1e3 * cpu, 1e3 * r->solve_time,
      r->status.c_str());
  for (size_t j = 0; j < 6; ++j) {
    std::printf("  joint %zu: int j^2 %-10.4g max |v| %-8.4g |a| %-8.4g |j| %-8.4g\n", j + 1, r->jerk_integral[j],
                r->peaks[j].velocity, r->peaks[j].acceleration, r->peaks[j].jerk);
  }
  RecordProperty("omega_solve_time_s", std::to_string(r->solve_time));
  RecordProperty("omega_evaluations", std::to_string(r->iterations));
  // deterministic: the same input gives the same bits
  auto again = optimize_bspline5(points, limits, w);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->intervals, r->intervals);
}

TEST(BSpline5OptimizerTest, ParetoSweepTradesTimeForJerk) {
  // on the Omega path (below): from W_J/W_T = 1e-6 (time rules) to 10 (jerk rules)
  const auto points = omega_joint_path();
  const auto limits = same_limits(6, pi, 4.0, 20.0);
  std::vector<TimeJerkWeights> weights;
  for (int k = -6; k <= 1; ++k) weights.push_back({1.0, std::pow(10.0, k)});
  auto sweep = pareto_sweep(points, limits, weights);
  ASSERT_TRUE(sweep) << sweep.error().message;
  ASSERT_EQ(sweep->size(), weights.size());
  // a heavier jerk weight never buys a shorter move or a larger jerk integral
  for (size_t k = 0; k < sweep->size(); ++k) {
    const auto& a = (*sweep)[k];
    std::printf("W_J/W_T = %-8g T = %-10.6f sum int j^2 = %.6g\n", a.weights.jerk, a.execution_time, a.jerk_integral);
    if (k + 1 == sweep->size()) break;
    const auto& b = (*sweep)[k + 1];
    EXPECT_LE(a.execution_time, b.execution_time * (1 + kOptimumTol));
    EXPECT_GE(a.jerk_integral, b.jerk_integral * (1 - kOptimumTol));
  }
  EXPECT_GT(sweep->back().execution_time, sweep->front().execution_time * 1.2);  // the weights matter
  EXPECT_LT(sweep->back().jerk_integral, sweep->front().jerk_integral / 2);
}

TEST(BSpline5OptimizerTest, GivenEndVelocity) {
  // a move that starts already moving at 0.4 rad/s: the spline starts so, within the limits
  const std::vector<std::vector<double>> points = {{0.0, 0.0}, {0.5, -0.3}, {1.2, 0.2}};
  BSpline5OptimizerOptions o;
  o.ends.start.v = {0.4, 0.0};
  const auto limits = same_limits(2, 1.0, 3.0, 15.0);
  auto r = optimize_bspline5(points, limits, {1.0, 1e-3}, o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_NEAR(r->trajectory.axis(0).segments()[0].eval(0).v, 0.4, kSplineTol);
  EXPECT_EQ(count_violations(*r, limits), 0);
}

TEST(BSpline5OptimizerTest, ErrorsNameTheField) {
  const std::vector<std::vector<double>> points = {{0.0}, {1.0}};
  const auto limits = same_limits(1, 1, 1, 1);
  EXPECT_EQ(optimize_bspline5(points, limits, {0.0, 1.0}).error().message,
            "weights.time = 0: must be positive and finite (without a time weight the jerk term alone stretches the "
            "move forever)");
  EXPECT_EQ(optimize_bspline5(points, limits, {1.0, -1.0}).error().message,
            "weights.jerk = -1: must be non-negative and finite");
  EXPECT_EQ(optimize_bspline5(points, same_limits(2, 1, 1, 1), {}).error().message, "limits: 2 for 1 joints");
  EXPECT_EQ(optimize_bspline5(points, same_limits(1, 1, -2, 1), {}).error().message,
            "amax joint 0 = -2: must be a positive finite number");
  EXPECT_EQ(optimize_bspline5({{0.0}}, limits, {}).error().message,
            "points: at least two via points (start and end) are required");
  BSpline5OptimizerOptions o;
  o.ends.end.v = {2.0};
  EXPECT_EQ(optimize_bspline5(points, limits, {}, o).error().message,
            "ends.end.v joint 0 = 2: exceeds vmax (the end value is a control point of the bound)");
  auto sweep = pareto_sweep(points, limits, {{1.0, 1.0}, {-1.0, 1.0}});
  EXPECT_EQ(sweep.error().message.rfind("weights[1]: weights.time = -1", 0), 0u) << sweep.error().message;
}

}  // namespace
}  // namespace trajsim::planners

// ------------------------------------------------------------------ the max-jerk objective

namespace trajsim::planners {
namespace {

// the largest |jerk control point| over the joints (the bound the max-jerk objective minimizes)
double bound_of(const BSpline5Optimum& r) {
  double m = 0;
  for (const auto& b : r.bounds) m = std::max(m, b.jerk);
  return m;
}

TEST(BSpline5MaxJerkProperty, EachObjectiveWinsItsOwnAtTheSameTime) {
  // At the integral-of-squared-jerk optimum's execution time T, the max-jerk optimum (sum h = T,
  // started from the integral optimum's intervals) must have a jerk bound no larger than the
  // integral optimum's (that one is a feasible point of the max-jerk problem), and the integral optimum a jerk integral no larger than the
  // max-jerk one's (at fixed T it minimizes the integral: its objective is W_T T + W_J int),
  // both to the optimizers' tolerances; sum h = T to rounding, the limits kept.
  std::mt19937_64 rng(testing::test_seed() + 11);
  std::uniform_real_distribution<double> unit(0, 1);
  const int cases = std::max(10, testing::test_cases() / 1000);
  int violations = 0;
  double gain_sum = 0;
  for (int c = 0; c < cases; ++c) {
    SCOPED_TRACE("case " + std::to_string(c));
    const int points = 3 + c % 6, joints = 1 + c % 3;
    const ViaPoints via = random_via(rng, points, joints);
    std::vector<Limits> limits;
    for (int j = 0; j < joints; ++j) limits.push_back({0.5 + 2 * unit(rng), 1 + 10 * unit(rng), 5 + 50 * unit(rng)});
    auto l2 = optimize_bspline5(via.points, limits, TimeJerkWeights{1.0, 1e-3});
    ASSERT_TRUE(l2) << l2.error().message;
    auto mj = optimize_bspline5_max_jerk(via.points, limits, l2->execution_time, {}, l2->intervals);
    ASSERT_TRUE(mj) << mj.error().message;
    EXPECT_NEAR(mj->execution_time, l2->execution_time, 1e-12 * l2->execution_time);
    EXPECT_LE(bound_of(*mj), bound_of(*l2));  // it starts there and takes improvements only
    double i_l2 = 0, i_mj = 0;
    for (double v : l2->jerk_integral) i_l2 += v;
    for (double v : mj->jerk_integral) i_mj += v;
    // the integral optimum stops at ftol_rel 1e-9 of its objective W_T T + W_J int, which leaves
    // int uncertain by 1e-9 objective / W_J (absolute; ~1e-4 relative when the jerk term is a
    // small part of it): ten times that allowed
    EXPECT_LE(i_l2, i_mj + 10 * 1e-9 * l2->objective / 1e-3);
    EXPECT_NEAR(mj->objective, bound_of(*mj), 1e-12 * bound_of(*mj));
    violations += count_violations(*mj, limits);
    gain_sum += 1 - bound_of(*mj) / bound_of(*l2);
  }
  EXPECT_EQ(violations, 0);
  RecordProperty("mean_bound_reduction_percent", std::to_string(100 * gain_sum / cases));
}

TEST(BSpline5MaxJerkTest, OneIntervalHasNothingToChoose) {
  // two via points: h_1 = T, the spline is the rest-to-rest quintic B-spline of duration T
  const std::vector<Limits> limits{Limits{2.0, 10.0, 100.0}};
  auto r = optimize_bspline5_max_jerk({{0.0}, {1.0}}, limits, 3.0);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->intervals.size(), 1u);
  EXPECT_DOUBLE_EQ(r->intervals[0], 3.0);
}

TEST(BSpline5MaxJerkTest, ASymmetricPathGetsSymmetricIntervals) {
  // 0 -> 1 -> 0 -> 1 -> 0 with equal steps: reversing time maps the problem onto itself, so the
  // optimal intervals are a palindrome
  const std::vector<Limits> limits{Limits{5.0, 50.0, 500.0}};
  auto r = optimize_bspline5_max_jerk({{0.0}, {1.0}, {0.0}, {1.0}, {0.0}}, limits, 8.0);  // least time 6.32 s
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->intervals.size(), 4u);
  EXPECT_NEAR(r->intervals[0], r->intervals[3], 1e-6);
  EXPECT_NEAR(r->intervals[1], r->intervals[2], 1e-6);
  // and the bound is lower than the start's equal intervals
  auto eq = interpolate_bspline5(ViaPoints{{0, 2, 4, 6, 8}, {{0.0}, {1.0}, {0.0}, {1.0}, {0.0}}});
  ASSERT_TRUE(eq);
  EXPECT_LT(bound_of(*r), eq->control_bounds()[0].jerk);
}

TEST(BSpline5MaxJerkTest, ErrorsNameTheField) {
  const std::vector<Limits> limits{Limits{1.0, 10.0, 100.0}};
  auto r = optimize_bspline5_max_jerk({{0.0}, {2.0}}, limits, 1.0);  // 2 m at 1 m/s: >= 2 s
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("execution_time = 1: below the least time the limits allow"), std::string::npos)
      << r.error().message;
  auto nan = optimize_bspline5_max_jerk({{0.0}, {2.0}}, limits, std::nan(""));
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.error().message.find("execution_time"), std::string::npos) << nan.error().message;
}

}  // namespace
}  // namespace trajsim::planners
