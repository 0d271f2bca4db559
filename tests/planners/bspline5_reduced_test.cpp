// The reduced bspline5 problem and its interior point (planners/src/bspline5_reduced.hpp)
// against independent methods: its exact gradient, constraint Jacobian and Hessian (from the
// lifted problem's dual numbers, the implicit function theorem and the second-order adjoint)
// agree with central differences of its values, which come from solve_bspline5 (a different
// algorithm: one banded LU solve of the interpolation conditions); and the interior point
// written here reaches the optimum IPOPT finds on the lifted problem, from the same start,
// with every limit kept.
#include "bspline5_reduced.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "support/bspline5_problems.hpp"

namespace trajsim::planners::detail {
namespace {

using testing::kSizes;
using testing::random_intervals;
using testing::random_problem;

// central differences, step 1e-5 relative to h for f and g and 3e-5 for the Hessian (from exact
// gradients): near the error's minimum (rounding of objectives up to ~1e3 above, truncation
// below; at 1e-6 the worst gradient was 2.0e-6 off, at 1e-5 2.0e-7)
TEST(BSpline5ReducedTest, ExactDerivativesAgreeWithCentralDifferences) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_jac = 0, worst_grad = 0, worst_hess = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = kSizes[trial % 6], joints = 1 + trial % 3;
    const LiftedProblem p = random_problem(rng, n, joints, trial % 3 == 0, trial % 4 == 3 ? 0.0 : 1e-2);
    const ReducedNlp nlp(p);
    const int m = nlp.constraints();
    const auto h = random_intervals(rng, n);
    std::vector<double> mu(static_cast<size_t>(m));
    for (double& v : mu) v = u(rng);
    const double sigma = 0.7;
    // the Lagrangian's exact gradient sigma grad f + Jᵀ mu, at any h
    const auto lagrangian_gradient = [&](std::vector<double> at) {
      Eigen::VectorXd gr(n);
      nlp.objective_gradient(at.data(), gr.data());
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jj(m, n);
      if (m > 0) nlp.jacobian(at.data(), jj.data());
      return Eigen::VectorXd(sigma * gr + jj.transpose() * Eigen::Map<const Eigen::VectorXd>(mu.data(), m));
    };
    Eigen::VectorXd grad(n);
    nlp.objective_gradient(h.data(), grad.data());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(m, n);
    if (m > 0) nlp.jacobian(h.data(), J.data());
    std::vector<double> lower(static_cast<size_t>(n * (n + 1) / 2));
    nlp.hessian(h.data(), sigma, mu.data(), lower.data());
    std::vector<double> g1(static_cast<size_t>(m)), g2(static_cast<size_t>(m));
    for (int c = 0; c < n; ++c) {
      auto hp = h, hm = h;
      const double e = 1e-5 * h[static_cast<size_t>(c)];
      hp[static_cast<size_t>(c)] += e;
      hm[static_cast<size_t>(c)] -= e;
      nlp.constraint_values(hp.data(), g1.data());
      nlp.constraint_values(hm.data(), g2.data());
      for (int r = 0; r < m; ++r) {
        const double fd = (g1[static_cast<size_t>(r)] - g2[static_cast<size_t>(r)]) / (2 * e);
        worst_jac = std::max(worst_jac, std::abs(fd - J(r, c)) / std::max(1.0, std::abs(J(r, c))));
      }
      const double fd = (nlp.objective(hp.data()) - nlp.objective(hm.data())) / (2 * e);
      worst_grad = std::max(worst_grad, std::abs(fd - grad[c]) / std::max(1.0, std::abs(grad[c])));
      auto lp = h, lm = h;
      const double eh = 3e-5 * h[static_cast<size_t>(c)];
      lp[static_cast<size_t>(c)] += eh;
      lm[static_cast<size_t>(c)] -= eh;
      const Eigen::VectorXd col = (lagrangian_gradient(lp) - lagrangian_gradient(lm)) / (2 * eh);
      for (int r = 0; r < n; ++r) {
        const double exact = lower[static_cast<size_t>(r >= c ? r * (r + 1) / 2 + c : c * (c + 1) / 2 + r)];
        worst_hess = std::max(worst_hess, std::abs(col[r] - exact) / std::max(1.0, std::abs(exact)));
      }
    }
  }
  std::printf("reduced, exact against central differences: Jacobian %.2e, gradient %.2e, Hessian %.2e (relative)\n",
              worst_jac, worst_grad, worst_hess);
  // measured: 2.4e-7, 2.1e-7, 2.4e-7 (a wrong term would show at O(1))
  EXPECT_LT(worst_jac, 1e-6);
  EXPECT_LT(worst_grad, 1e-6);
  EXPECT_LT(worst_hess, 1e-6);
}

// the constraints are the limited control points themselves, in the lifted order, with the
// problem's limits as bounds
TEST(BSpline5ReducedTest, ConstraintsAreTheLimitedControlPoints) {
  std::mt19937_64 rng(4);
  const LiftedProblem p = random_problem(rng, 9, 3, false, 1e-3);
  const ReducedNlp nlp(p);
  std::vector<double> lo, hi;
  nlp.constraint_bounds(lo, hi);
  // interior control points of V, A, J: m - 3, m - 4, m - 5 of them (m = n + 7) per limit set
  int expected = 0;
  for (int kind = 0; kind < 3; ++kind) {
    for (double lim : p.limit[static_cast<size_t>(kind)]) expected += std::isfinite(lim) ? 16 - 3 - kind : 0;
  }
  EXPECT_EQ(nlp.constraints(), expected);
  const auto h = random_intervals(rng, 9);
  std::vector<double> g(static_cast<size_t>(nlp.constraints()));
  nlp.constraint_values(h.data(), g.data());
  const auto x = nlp.lifted().lift(h);
  std::vector<double> all_lo, all_hi;
  nlp.lifted().bounds(all_lo, all_hi);
  // each value is one lifted variable with the same bounds
  size_t k = 0;
  for (size_t i = 9; i < x.size() && k < g.size(); ++i) {
    if (all_lo[i] == all_hi[i] || all_lo[i] < -1e19) continue;
    EXPECT_EQ(g[k], x[i]);
    EXPECT_EQ(lo[k], all_lo[i]);
    EXPECT_EQ(hi[k], all_hi[i]);
    ++k;
  }
  EXPECT_EQ(k, g.size());
}

// the uniform scaling of h (1.05 a step) that meets every limit, as the optimizer's start
bool feasible_start(const ReducedNlp& nlp, std::vector<double>& h) {
  std::vector<double> lo, hi, g(static_cast<size_t>(nlp.constraints()));
  nlp.constraint_bounds(lo, hi);
  for (int k = 0; k < 200; ++k) {
    nlp.constraint_values(h.data(), g.data());
    bool ok = true;
    for (size_t i = 0; i < g.size(); ++i) ok = ok && g[i] <= hi[i] && g[i] >= lo[i];
    if (ok) return true;
    for (double& x : h) x *= 1.05;
  }
  return false;
}

// 30 random problems (29 of them feasible by a uniform scaling), 3 to 45 intervals and 1 to 6
// joints, from and to rest or not, with and without the jerk term: the interior point solves
// every one, keeps every limit, and its objective is IPOPT's to 1e-6 relative (measured: at most
// 1.8e-8 above it; 727 iterations in all, IPOPT's 1,236)
TEST(BSpline5ReducedTest, InteriorPointReachesIpoptsOptimum) {
  std::mt19937_64 rng(1);
  int solved = 0, tried = 0, iterations = 0, ipopt_iterations = 0;
  double worst = -1;
  const double scale[3] = {0.1, 0.3, 2};  // limits about the Omega's 1, 4, 30 (rad/s, /s^2, /s^3)
  for (int t = 0; t < 30; ++t) {
    const int n = 3 + (t * 7) % 43, joints = 1 + t % 6;
    const LiftedProblem p = random_problem(rng, n, joints, t % 3 != 0, t % 4 == 0 ? 0.0 : 1e-3, 0.3, scale);
    const ReducedNlp nlp(p);
    std::vector<double> h(static_cast<size_t>(n), 0.3);
    if (!feasible_start(nlp, h)) continue;  // end derivatives no scaling can meet
    ++tried;
    const LiftedSolution r = solve_reduced(p, h, 1e-9, 300);
    const LiftedSolution l = solve_lifted(p, h, 1e-9, 300);
    EXPECT_TRUE(r.solved) << "problem " << t << ": " << r.status;
    solved += r.solved;
    iterations += r.iterations;
    ipopt_iterations += l.iterations;
    std::vector<double> lo, hi, g(static_cast<size_t>(nlp.constraints()));
    nlp.constraint_bounds(lo, hi);
    nlp.constraint_values(r.h.data(), g.data());
    for (size_t k = 0; k < g.size(); ++k) {
      EXPECT_LE(g[k], hi[k]) << "problem " << t << ", constraint " << k;
      EXPECT_GE(g[k], lo[k]) << "problem " << t << ", constraint " << k;
    }
    for (int i = 0; i < n; ++i) EXPECT_GT(r.h[static_cast<size_t>(i)], p.lower[static_cast<size_t>(i)]);
    const double fr = nlp.objective(r.h.data()), fl = nlp.objective(l.h.data());
    const double rel = (fr - fl) / fl;
    worst = std::max(worst, rel);
    EXPECT_LE(rel, 1e-6) << "problem " << t << ": " << fr << " against IPOPT's " << fl << " (" << l.status << ")";
  }
  std::printf(
      "reduced interior point: %d of %d problems solved, %d iterations (IPOPT on the lifted: %d); objective "
      "at most %.2e relative above IPOPT's\n",
      solved, tried, iterations, ipopt_iterations, worst);
  EXPECT_GE(tried, 25);
}

// stopped early, the interior point says so and returns its last iterate, which is strictly
// inside every limit (the optimizer then hands the problem to IPOPT)
TEST(BSpline5ReducedTest, StoppedEarlyItReturnsAnInteriorPoint) {
  std::mt19937_64 rng(3);
  const double scale[3] = {0.1, 0.3, 2};
  const LiftedProblem p = random_problem(rng, 20, 3, true, 1e-3, 0.3, scale);
  const ReducedNlp nlp(p);
  std::vector<double> h(20, 0.3);
  ASSERT_TRUE(feasible_start(nlp, h));
  const LiftedSolution r = solve_reduced(p, h, 1e-9, 3);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.status, "max_iterations reached");
  EXPECT_EQ(r.iterations, 3);
  std::vector<double> lo, hi, g(static_cast<size_t>(nlp.constraints()));
  nlp.constraint_bounds(lo, hi);
  nlp.constraint_values(r.h.data(), g.data());
  for (size_t k = 0; k < g.size(); ++k) {
    EXPECT_LT(g[k], hi[k]);
    EXPECT_GT(g[k], lo[k]);
  }
}

// without limits only the intervals' lower bounds remain: the optimum is where the time term and
// the jerk integral balance, a zero of the exact gradient and a minimum along random directions
// (IPOPT on the lifted problem, unscaled without limits, does not converge here)
TEST(BSpline5ReducedTest, WithoutLimitsTheGradientVanishes) {
  std::mt19937_64 rng(8);
  LiftedProblem p = random_problem(rng, 8, 2, true, 1e-2);
  for (auto& kind : p.limit) std::fill(kind.begin(), kind.end(), std::numeric_limits<double>::infinity());
  const ReducedNlp nlp(p);
  ASSERT_EQ(nlp.constraints(), 0);
  const LiftedSolution r = solve_reduced(p, std::vector<double>(8, 1.0), 1e-9, 300);
  ASSERT_TRUE(r.solved) << r.status;
  std::vector<double> grad(8);
  nlp.objective_gradient(r.h.data(), grad.data());
  for (double v : grad) EXPECT_LT(std::abs(v), 1e-8);
  const double f = nlp.objective(r.h.data());
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 100; ++k) {
    auto h = r.h;
    for (double& x : h) x *= 1 + 1e-3 * u(rng);
    EXPECT_GE(nlp.objective(h.data()), f);
  }
}

}  // namespace
}  // namespace trajsim::planners::detail
