// The bspline5 time/jerk problem on the intervals alone, with exact derivatives taken from the
// lifted problem (not installed; used by bspline5_optimizer.cpp, tested by
// tests/planners/bspline5_reduced_test.cpp).
//
// The lifted problem (bspline5_lifted.hpp) is min F(h, y) subject to c(h, y) = 0 and bounds on
// some y. Its equalities define y(h) uniquely (they are the spline's interpolation solve), so
// the same problem in h alone is
//
//   minimize f(h) = F(h, y(h))   subject to   lower_k <= y_k(h) <= upper_k,   h >= lower,
//
// n variables and one two-sided constraint per limited control point, with a dense Jacobian and
// Hessian. Both are exact, from the lifted problem's sparse ones by the implicit function
// theorem: with c_y the Jacobian in the free y (square: the spline solve's, lifted) and c_h
// the one in h,
//
//   Y = dy/dh = -c_y^{-1} c_h                    (one sparse LU, n right-hand sides)
//   grad f = F_h + Yᵀ F_y,   grad y_k = row k of Y
//   Hess (σ f + Σ μ_k y_k) = Zᵀ Hess_x(σ F + λᵀ c) Z,   Z = [I; Y],
//   c_yᵀ λ = -(σ F_y + μ)                        (the adjoint: one transposed solve)
//
// (the second-order adjoint: the Lagrangian's curvature along the constraint manifold; every
// joint's block of c_y is the same matrix, so one LU serves all). An iteration costs O(n^2) for
// Y and Zᵀ W Z and O(n^3) for the dense Newton system, against O(n) for IPOPT on the lifted
// problem, but its constant is far smaller: at the Omega's 33 points the whole solve is 3x
// faster than IPOPT's (bench/README.md), so optimize_bspline5 uses it below kReducedIntervals.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "bspline5_lifted.hpp"

namespace trajsim::planners::detail {

/// The reduced problem's functions and exact derivatives; the constraints are the lifted
/// problem's bounded control points, in the order of the lifted variables.
class ReducedNlp {
 public:
  explicit ReducedNlp(const LiftedProblem& p);
  ~ReducedNlp();
  ReducedNlp(const ReducedNlp&) = delete;
  ReducedNlp& operator=(const ReducedNlp&) = delete;

  int variables() const { return n_; }
  int constraints() const { return static_cast<int>(bounded_.size()); }
  /// The constraints' bounds (the limits, tightened as in the problem given).
  void constraint_bounds(std::vector<double>& lower, std::vector<double>& upper) const;
  /// Scaling factors: the intervals by 1 / h, each constraint by 1 / its limit.
  void scaling(const double* h, double* h_scaling, double* g_scaling) const;

  /// f(h) and the constrained control points y_k(h): one spline solve.
  double objective(const double* h) const;
  void constraint_values(const double* h, double* g) const;
  /// grad f (n).
  void objective_gradient(const double* h, double* grad) const;
  /// The constraints' Jacobian, row-major (constraints x n, dense).
  void jacobian(const double* h, double* values) const;
  /// sigma Hess f + sum_k mu_k Hess y_k: its lower triangle, row by row (n (n + 1) / 2 values).
  void hessian(const double* h, double sigma, const double* mu, double* lower_triangle) const;

  const LiftedNlp& lifted() const { return lifted_; }

 private:
  struct State;
  State& values_at(const double* h) const;
  State& derivatives_at(const double* h) const;

  LiftedProblem p_;
  LiftedNlp lifted_;
  int n_ = 0;
  int joints_ = 1, block_ = 0;  // the joints; free y (and lifted constraints) per joint
  std::vector<int> free_;       // lifted index of each free y, in order
  std::vector<int> free_of_;    // per lifted variable: its place among free_, or -1 (h or fixed)
  std::vector<int> bounded_;    // lifted index of each constrained y
  std::vector<double> lower_, upper_;
  LiftedNlp::HessianPattern hessian_pattern_;
  std::unique_ptr<State> state_;
};

/// A primal-dual interior point (written here: dense, exact Hessian) on the reduced problem
/// from intervals h_start; stops when its scaled KKT error is <= tolerance.
LiftedSolution solve_reduced(const LiftedProblem& p, const std::vector<double>& h_start, double tolerance,
                             int max_iterations);

}  // namespace trajsim::planners::detail
