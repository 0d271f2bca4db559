// The bspline5 time/jerk problem in lifted form, for a sparse interior-point solver (not
// installed; used by bspline5_optimizer.cpp, tested by tests/planners/bspline5_lifted_test.cpp).
//
// The reduced problem has one variable per interval, but every control point depends on every
// interval through the spline's interpolation solve: its Jacobian and Hessian are dense, and a
// dense SQP costs O(n^3) per iteration. Lifted, the control points become variables too:
//
//   x = (h_0..h_{n-1}; per joint: P_0..P_{m-1}, V_0..V_{m-2}, A_0..A_{m-3}, J_0..J_{m-4}),
//   m = n + 7 control points (the knots of bspline5_knots: clamped, one per interior via point,
//   and one in the middle of each end interval),
//
//   minimize   W_T sum_i h_i + W_J sum_joints sum_spans J_sᵀ G_s(h) J_s     (the jerk integral:
//              G_s the Gram matrix of the quadratic basis on span s, exact)
//   subject to q(t_k) = sum_r N_r(t_k; h) P_r = Q_k             (interior via points)
//              V_i = 5 (P_{i+1} - P_i) / (u_{i+6} - u_{i+1})    (and A from V with 4, J from A
//                                                                with 3: the derivative splines'
//                                                                control points)
//              |V_i|, |A_i|, |J_i| <= limit (interior ones), h_i >= lower_i: simple bounds
//              P_0, V_0, A_0, J_0 and the last ones fixed: the end conditions (clamped knots).
//
// Every constraint is local: a knot difference involves a few neighbouring h, a via point's
// basis values the nine around it. So the constraint Jacobian and the Lagrangian's Hessian are
// banded, and an interior-point solver with a sparse factorization (IPOPT + MUMPS) spends O(n)
// per iteration. Each constraint is sum_r c_r(h) y_r - rhs with y the lifted variables and the
// coefficients c_r smooth functions of the local h; those are computed with their exact first
// and second derivatives in h by forward-mode second-order dual numbers (Hyper below), and the
// rest of the derivatives follow from the linearity in y.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "trajsim/planners/bspline5_optimizer.hpp"

namespace trajsim::planners::detail {

/// The data of one problem: via points (n + 1) x joints; end derivatives 3 x joints (rows v, a,
/// j); per kind (v, a, j) and joint the limit imposed (infinity: none); the lower bound of every
/// interval.
struct LiftedProblem {
  Eigen::MatrixXd points, start, end;
  std::array<std::vector<double>, 3> limit;
  TimeJerkWeights weights;
  std::vector<double> lower;
};

/// A sparse matrix as (row, column, value) triplets; the Hessian's lower triangle only.
struct Triplets {
  std::vector<int> row, col;
  std::vector<double> value;
};

/// The lifted NLP's functions and exact derivatives.
class LiftedNlp {
 public:
  explicit LiftedNlp(LiftedProblem p);

  int variables() const { return n_ + joints_ * block_; }
  int constraints() const { return joints_ * rows_per_joint_; }
  int intervals() const { return n_; }

  /// The lifted point of intervals h: h, and the spline's control points of every order.
  std::vector<double> lift(const std::vector<double>& h) const;
  /// The same from the spline already solved at h (solve_bspline5 of times_of(h)).
  std::vector<double> lift(const std::vector<double>& h, const BSpline5& spline) const;
  /// Variable bounds (the end conditions fixed; infinity where unbounded).
  void bounds(std::vector<double>& lower, std::vector<double>& upper) const;

  /// Scaling factors for a solver: the intervals by x's, the control points of order r and the
  /// constraints defining them by 1 / their limit.
  void scaling(const double* x, double* x_scaling, double* g_scaling) const;

  double objective(const double* x) const;
  void objective_gradient(const double* x, double* grad) const;
  /// The constraint values, all of them equalities = 0.
  void constraint_values(const double* x, double* g) const;
  /// The constraint Jacobian; its pattern (row, col) is the same for every x.
  Triplets jacobian(const double* x) const;
  /// sigma * Hess f + sum_c lambda_c Hess g_c, lower triangle; its pattern is the same for every x.
  Triplets hessian(const double* x, double sigma, const double* lambda) const;
  /// The Hessian's pattern (row, col of each triplet) and, for each term for_each_hessian_term
  /// emits, the triplet it adds to.
  struct HessianPattern {
    std::vector<int> row, col, slot;
  };
  HessianPattern hessian_pattern() const;
  /// The Hessian's values in the pattern's order.
  void hessian_values(const double* x, double sigma, const double* lambda, const HessianPattern& pattern,
                      double* values) const;
  /// Every Hessian contribution as emit(row, col, value), row >= col, in an order that does not
  /// depend on x (repeated (row, col) pairs add up); hessian() sums them.
  template <class Fn>
  void for_each_hessian_term(const double* x, double sigma, const double* lambda, Fn&& emit) const;

 private:
  // One constraint's structure, shared by the joints: kind 0 is the interpolation at interior
  // via point `index`, kind r = 1..3 the definition of the order-r control point `index` from
  // order r - 1; y its terms as (order, control index); h its local intervals (the Hyper's
  // variables, in order).
  struct Row {
    int kind = 0;
    int index = 0;
    std::vector<std::pair<int, int>> y;
    std::vector<int> h;
  };
  // the coefficients and Gram matrices at the last x asked about (a solver asks for f, its
  // gradient, g, the Jacobian and the Hessian at one x)
  struct Cache;
  mutable std::shared_ptr<Cache> cache_;
  const Cache& at(const double* x) const;

  LiftedProblem p_;
  int n_ = 0, m_ = 0, joints_ = 0, block_ = 0, rows_per_joint_ = 0;
  std::vector<Row> rows_;
  std::vector<int> spans_;  // the knot spans of the jerk integral

  int y_index(int joint, int order, int i) const;
};

/// The outcome of an interior-point solve (IPOPT's here, or the reduced one's).
struct LiftedSolution {
  std::vector<double> h;  //!< the intervals found
  int iterations = 0;     //!< the solver's iterations
  std::string status;     //!< how it stopped
  bool solved = false;    //!< it reports an optimum (to its tolerance)
};

/// IPOPT (MUMPS, exact Hessian) on the lifted problem from intervals h_start.
LiftedSolution solve_lifted(const LiftedProblem& p, const std::vector<double>& h_start, double tolerance,
                            int max_iterations);

}  // namespace trajsim::planners::detail
