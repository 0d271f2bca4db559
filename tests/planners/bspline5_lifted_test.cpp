// The lifted bspline5 problem (planners/src/bspline5_lifted.hpp) against independent methods:
// its constraints vanish at the spline that solve_bspline5 builds (a different algorithm: one
// banded LU solve of the interpolation conditions), its objective equals W_T T + W_J times
// BSpline5::jerk_squared_integral, and its exact Jacobian, gradient and Hessian (second-order
// dual numbers) agree with central differences of its own values at random points.
#include "bspline5_lifted.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "bspline5_internal.hpp"
#include "support/bspline5_problems.hpp"

namespace trajsim::planners::detail {
namespace {

using testing::kSizes;
using testing::random_intervals;
using testing::random_problem;

TEST(BSpline5LiftedTest, LiftedSplineSatisfiesEveryConstraintAndGivesItsObjective) {
  std::mt19937_64 rng(11);
  double worst_g = 0, worst_f = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = kSizes[trial % 6], joints = 1 + trial % 3;
    const LiftedProblem p = random_problem(rng, n, joints, trial % 2 == 0, trial % 4 < 2 ? 1e-3 : 0.0);
    const LiftedNlp nlp(p);
    const auto h = random_intervals(rng, n);
    const auto x = nlp.lift(h);
    std::vector<double> g(static_cast<size_t>(nlp.constraints()));
    nlp.constraint_values(x.data(), g.data());
    for (double v : g) worst_g = std::max(worst_g, std::abs(v));
    // the objective by the spline's own Gauss quadrature
    const BSpline5 s = solve_bspline5(times_of(h), p.points, p.start, p.end);
    double expected = 0;
    for (double v : h) expected += p.weights.time * v;
    for (double v : s.jerk_squared_integral()) expected += p.weights.jerk * v;
    worst_f = std::max(worst_f, std::abs(nlp.objective(x.data()) - expected) / expected);
  }
  std::printf("lifted spline: worst constraint residual %.2e, objective relative difference %.2e\n", worst_g, worst_f);
  // measured: 3.9e-13 and 3.1e-15 (the residuals are rounding of the banded LU's solution,
  // in units of rad, rad/s, rad/s^2, rad/s^3 with jerks of up to ~1e2)
  EXPECT_LT(worst_g, 1e-10);
  EXPECT_LT(worst_f, 1e-13);
}

TEST(BSpline5LiftedTest, FixedEndsAndBoundsAreTheProblems) {
  std::mt19937_64 rng(5);
  const LiftedProblem p = random_problem(rng, 5, 2, false, 1e-3);
  const LiftedNlp nlp(p);
  std::vector<double> lo, hi;
  nlp.bounds(lo, hi);
  const auto x = nlp.lift(random_intervals(rng, 5));
  // every variable fixed by the bounds has the lifted spline's value: the end conditions
  int fixed = 0;
  for (size_t i = 0; i < lo.size(); ++i) {
    if (lo[i] == hi[i]) {
      ++fixed;
      EXPECT_NEAR(x[i], lo[i], 1e-9) << "variable " << i;
    }
  }
  EXPECT_EQ(fixed, 2 * 4 * 2);  // q, v, a, j at both ends, two joints
  for (int i = 0; i < 5; ++i) EXPECT_EQ(lo[static_cast<size_t>(i)], 1e-3);
}

// central differences of f, g and the Lagrangian's gradient: step 1e-6 (f, g) and 1e-5 (the
// Hessian from exact gradients) relative, truncation ~1e-10 to 1e-9 relative on these scales
TEST(BSpline5LiftedTest, ExactDerivativesAgreeWithCentralDifferences) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_jac = 0, worst_grad = 0, worst_hess = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = kSizes[trial % 6], joints = 1 + trial % 2;
    const LiftedProblem p = random_problem(rng, n, joints, trial % 3 == 0, 1e-2);
    const LiftedNlp nlp(p);
    // a point off the constraint manifold, where every term of the derivatives shows
    auto x = nlp.lift(random_intervals(rng, n));
    for (size_t i = static_cast<size_t>(n); i < x.size(); ++i) x[i] += 1e-2 * u(rng);
    const int nv = nlp.variables(), nc = nlp.constraints();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nc, nv);
    const Triplets jac = nlp.jacobian(x.data());
    for (size_t i = 0; i < jac.row.size(); ++i) J(jac.row[i], jac.col[i]) += jac.value[i];
    std::vector<double> lambda(static_cast<size_t>(nc));
    for (double& l : lambda) l = u(rng);
    const double sigma = 0.7;
    const auto lagrangian_gradient = [&](const std::vector<double>& at) {
      Eigen::VectorXd gr(nv);
      nlp.objective_gradient(at.data(), gr.data());
      gr *= sigma;
      const Triplets jj = nlp.jacobian(at.data());
      for (size_t i = 0; i < jj.row.size(); ++i) gr[jj.col[i]] += lambda[static_cast<size_t>(jj.row[i])] * jj.value[i];
      return gr;
    };
    Eigen::VectorXd grad(nv);
    nlp.objective_gradient(x.data(), grad.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nv, nv);
    const Triplets hs = nlp.hessian(x.data(), sigma, lambda.data());
    for (size_t i = 0; i < hs.row.size(); ++i) {
      ASSERT_GE(hs.row[i], hs.col[i]) << "lower triangle only";
      H(hs.row[i], hs.col[i]) += hs.value[i];
      if (hs.row[i] != hs.col[i]) H(hs.col[i], hs.row[i]) += hs.value[i];
    }
    std::vector<double> g1(static_cast<size_t>(nc)), g2(static_cast<size_t>(nc));
    for (int c = 0; c < nv; ++c) {
      auto xp = x, xm = x;
      const double e = 1e-6 * std::max(1.0, std::abs(x[static_cast<size_t>(c)]));
      xp[static_cast<size_t>(c)] += e;
      xm[static_cast<size_t>(c)] -= e;
      nlp.constraint_values(xp.data(), g1.data());
      nlp.constraint_values(xm.data(), g2.data());
      for (int r = 0; r < nc; ++r) {
        const double fd = (g1[static_cast<size_t>(r)] - g2[static_cast<size_t>(r)]) / (2 * e);
        worst_jac = std::max(worst_jac, std::abs(fd - J(r, c)) / std::max(1.0, std::abs(J(r, c))));
      }
      const double fd = (nlp.objective(xp.data()) - nlp.objective(xm.data())) / (2 * e);
      worst_grad = std::max(worst_grad, std::abs(fd - grad[c]) / std::max(1.0, std::abs(grad[c])));
      auto hp = x, hm = x;
      const double eh = 1e-5 * std::max(1.0, std::abs(x[static_cast<size_t>(c)]));
      hp[static_cast<size_t>(c)] += eh;
      hm[static_cast<size_t>(c)] -= eh;
      const Eigen::VectorXd col = (lagrangian_gradient(hp) - lagrangian_gradient(hm)) / (2 * eh);
      for (int r = 0; r < nv; ++r) {
        worst_hess = std::max(worst_hess, std::abs(col[r] - H(r, c)) / std::max(1.0, std::abs(H(r, c))));
      }
    }
  }
  std::printf("exact against central differences: Jacobian %.2e, gradient %.2e, Hessian %.2e (relative)\n", worst_jac,
              worst_grad, worst_hess);
  // measured: 5.8e-9, 8.4e-8, 1.1e-8 (a wrong term would show at O(1))
  EXPECT_LT(worst_jac, 1e-6);
  EXPECT_LT(worst_grad, 1e-6);
  EXPECT_LT(worst_hess, 1e-6);
}

// the pattern is fixed: a second point gives the same (row, col) lists
TEST(BSpline5LiftedTest, SparsityPatternDoesNotDependOnThePoint) {
  std::mt19937_64 rng(9);
  const int n = 30;
  const LiftedProblem p = random_problem(rng, n, 2, true, 1e-3);
  const LiftedNlp nlp(p);
  const auto a = nlp.lift(random_intervals(rng, n)), b = nlp.lift(random_intervals(rng, n));
  const std::vector<double> lambda(static_cast<size_t>(nlp.constraints()), 0.5);
  const Triplets ja = nlp.jacobian(a.data()), jb = nlp.jacobian(b.data());
  EXPECT_EQ(ja.row, jb.row);
  EXPECT_EQ(ja.col, jb.col);
  const Triplets ha = nlp.hessian(a.data(), 1, lambda.data()), hb = nlp.hessian(b.data(), 1, lambda.data());
  EXPECT_EQ(ha.row, hb.row);
  EXPECT_EQ(ha.col, hb.col);
  // banded: no entry couples intervals more than eight apart (a via point's basis values span
  // h_{k-4} .. h_{k+4}), and no constraint reaches more than that
  int widest = 0;
  for (size_t i = 0; i < ha.row.size(); ++i) {
    if (ha.row[i] < n && ha.col[i] < n) widest = std::max(widest, ha.row[i] - ha.col[i]);
  }
  EXPECT_EQ(widest, 8);
  std::vector<int> lo(static_cast<size_t>(nlp.constraints()), n), hi(static_cast<size_t>(nlp.constraints()), -1);
  for (size_t i = 0; i < ja.row.size(); ++i) {
    if (ja.col[i] >= n) continue;
    const auto r = static_cast<size_t>(ja.row[i]);
    lo[r] = std::min(lo[r], ja.col[i]);
    hi[r] = std::max(hi[r], ja.col[i]);
  }
  for (size_t r = 0; r < lo.size(); ++r) {
    if (hi[r] >= 0) {
      EXPECT_LE(hi[r] - lo[r], 8) << "constraint " << r;
    }
  }
}

}  // namespace
}  // namespace trajsim::planners::detail
