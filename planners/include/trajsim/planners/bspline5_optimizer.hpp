// Time/jerk-optimal intervals for the quintic B-spline through via points.
//
// The intervals h_i = t_{i+1} - t_i are chosen to minimise
//   W_T sum_i h_i + W_J sum_j int (q_j''')^2 dt
// subject to |V|, |A|, |J| control points <= the joint's limits (convex hull: the
// trajectory then keeps |v|, |a|, |j| within them everywhere, conservatively) and
// h_i >= max(w_i, min_interval), w_i = max_j |q_{j,i+1} - q_{j,i}| / V_j.
// (The paper this follows weights the time term by the joint count N as well;
// that is W_T here times N.)
//
// Three methods (BSpline5Method), the same problem and the same start, which is the uniform
// time scaling of the lower bounds that just meets the tightest limit (exact for rest-to-rest
// moves: a scaled spline's V, A, J scale by 1/s, 1/s^2, 1/s^3). Limits are tightened by 1e-7
// relative inside all, so that a solver's own tolerance never shows as a violation; the first
// and last control point of each derivative are the end conditions themselves (clamped knots),
// checked once instead.
//
// Reduced interior point (automatic from kInteriorPointIntervals to kReducedIntervals
// intervals; the Omega's 32 among them): a primal-dual interior point written here, on the
// intervals alone (planners/src/bspline5_reduced.hpp). Its gradient, constraint Jacobian and
// Hessian are exact: the lifted problem's sparse derivatives (below) carried to the intervals by
// the implicit function theorem and the second-order adjoint. Each iteration is one dense
// n x n Cholesky; every trial point is a spline solve, so the iterates stay inside the limits.
// 16 iterations on the resampled Omega's 33 points, 29 at 100 (bench/README.md). Should it not
// converge, IPOPT on the lifted problem takes over, then SLSQP.
//
// Interior point (automatic from kReducedIntervals intervals on): IPOPT with MUMPS on the lifted
// problem, where the control points are variables beside the intervals and the spline's
// definition is a set of local equality constraints (planners/src/bspline5_lifted.hpp). Its
// Jacobian and Hessian are exact (second-order dual numbers for the knots' rational functions)
// and banded, so an iteration costs O(n) and the iterations stay about flat (11 at 33 via
// points of the resampled Omega, 13 at 100 and 301; 42 at 901). Its result is re-solved as the spline itself and
// checked like any other point; should IPOPT not converge, SLSQP takes over from the start.
//
// SLSQP (below kInteriorPointIntervals, and as the tests' independent reference): NLopt's
// sequential quadratic programming (LD_SLSQP) on the intervals alone, with central
// finite-difference gradients (one evaluation is one banded LU solve) and constraints
// (x / L)^2 - 1 <= 0, one per control point; variables scaled by the start point and the
// objective by its start value. A dense quasi-Newton method: its iterations grow with n and each
// costs O(n^3), which is why it wins only on small problems. It is restarted from its result
// while that still improves the objective (its quasi-Newton model can stall with
// finite-difference gradients), and the best feasible point visited is returned.
#pragma once

#include <string>
#include <vector>

#include "trajsim/planners/bspline5.hpp"
#include "trajsim/planners/request.hpp"

namespace trajsim::planners {

/// Weights of the objective.
struct TimeJerkWeights {
  double time = 1;     //!< W_T, per second of execution time [1/s]; > 0
  double jerk = 1e-3;  //!< W_J, per unit of sum_j int q_j'''^2 dt [s^5/rad^2]; >= 0
};

/// The most via points the optimizer takes (start and end included): a bound on a plan's time
/// and memory (#16 class 5). The interior point's work grows about linearly to 300 points, then
/// faster: the resampled Omega's 301 points take about 0.7 s, 901 about 11 s (bench/README.md).
inline constexpr std::size_t kMaxOptimizedViaPoints = 1000;

/// How optimize_bspline5 solves its problem.
enum class BSpline5Method {
  /// SLSQP below kInteriorPointIntervals intervals, the reduced interior point below
  /// kReducedIntervals, IPOPT on the lifted problem from there: whichever is fastest at that
  /// size (bench/README.md, "The B-spline optimizer's growth").
  automatic,
  /// IPOPT on the lifted problem (the control points as variables, sparse exact derivatives;
  /// planners/src/bspline5_lifted.hpp): O(n) per iteration, iterations about flat in n.
  interior_point,
  /// The primal-dual interior point written here, on the intervals alone, with the lifted
  /// problem's exact derivatives carried over by the implicit function theorem
  /// (planners/src/bspline5_reduced.hpp): a dense n x n Newton system, O(n^3) per iteration but
  /// the cheapest below about 60 intervals; IPOPT on the lifted problem takes over should it
  /// not converge.
  reduced_interior_point,
  /// NLopt's SLSQP on the intervals alone with finite-difference gradients: O(n^3) per
  /// iteration, kept as the independent reference the tests compare against.
  slsqp,
};

/// From this many intervals on, `automatic` uses the interior point: side by side on the
/// resampled Omega it took 50.0 ms at 23 intervals against SLSQP's 51.0 ms, 43.4 against 29.3
/// at 19, and 71.2 against 104 at 32 (measured before MUMPS's ordering was set to AMD, which
/// brought 32 intervals to 60 ms).
inline constexpr std::size_t kInteriorPointIntervals = 24;

/// Below this many intervals (and from kInteriorPointIntervals), `automatic` uses the reduced
/// interior point. Side by side on the resampled Omega (20 / 33 / 50 / 70 / 100 points): 9.08 /
/// 16.5 / 42.6 / 81.1 / 217 ms, against IPOPT's 30.1 / 49.6 / 80.5 / 93.8 / 156 ms.
inline constexpr std::size_t kReducedIntervals = 60;

/// Settings of the optimizer.
struct BSpline5OptimizerOptions {
  BSpline5Ends ends;                                  //!< end derivatives (default: at rest)
  BSpline5Method method = BSpline5Method::automatic;  //!< the solver (the max-jerk problem: always SLSQP)
  double min_interval = 1e-3;                         //!< floor of every h_i [s] (for via points that do not move)
  int max_evaluations = 3000;                         //!< SLSQP objective evaluations, over all runs
  double relative_tolerance = 1e-7;  //!< stop when h (relative) or the objective (relative) changes less
};

/// The optimal spline and its report.
struct BSpline5Optimum {
  BSpline5 spline;                      //!< knots and control points
  JointTrajectory trajectory;           //!< the spline as profiles ("span" phases)
  std::vector<double> intervals{};      //!< h_i [s]
  std::vector<double> times{};          //!< via point times t_i, from 0 [s]
  double execution_time = 0;            //!< sum h_i [s]
  std::vector<double> jerk_integral{};  //!< int q_j'''^2 dt per joint
  double objective = 0;                 //!< W_T sum h + W_J sum_j int q_j'''^2 dt (max-jerk: the bound)
  std::vector<Peaks> peaks{};           //!< exact max |v|, |a|, |j| per joint (Profile::peaks)
  std::vector<ControlBounds> bounds{};  //!< max |control point| per joint (>= peaks)
  int iterations = 0;                   //!< SLSQP objective evaluations over all runs (with line-search points)
  int spline_solves = 0;                //!< interpolations, finite differences included
  double solve_time = 0;                //!< wall time of the whole call [s]
  std::string status{};                 //!< how the last SLSQP run stopped, e.g. "xtol_rel reached"
};

/// Optimal intervals for the via points (points[k][j]: joint j at via point k) under
/// per-joint limits (unset limits are not constrained). Errors name the field.
Result<BSpline5Optimum> optimize_bspline5(const std::vector<std::vector<double>>& points,
                                          const std::vector<Limits>& limits, const TimeJerkWeights& weights,
                                          const BSpline5OptimizerOptions& options = {});

/// The paper's other objective, the global minimum-jerk method it compares against: for a
/// given execution time T (e.g. an optimize_bspline5 optimum's), the intervals (sum h_i = T)
/// that minimize the largest jerk, as the B-spline bounds it: the largest |interior jerk
/// control point| over the joints (the convex hull: the true peak |q'''| is at most that;
/// BSpline5Optimum::peaks has the true one). The limits hold as in optimize_bspline5. Method:
/// SLSQP on the epigraph form, min s subject to (J_i / s)^2 <= 1, sum h = T and the limits,
/// from the least-time intervals (optimize_bspline5 with W_J = 0) stretched onto T, or from
/// `start` (intervals scaled onto T, e.g. the integral optimum's) when it keeps the limits and
/// bounds the jerk lower, restarted while it improves (only improvements are taken, so the
/// result's bound is at most its start's);
/// the result is rescaled onto sum h = T exactly and is the start when nothing better was
/// found. `objective` is the bound reached. Errors name the field (a T below what the limits
/// allow states that time).
Result<BSpline5Optimum> optimize_bspline5_max_jerk(const std::vector<std::vector<double>>& points,
                                                   const std::vector<Limits>& limits, double execution_time,
                                                   const BSpline5OptimizerOptions& options = {},
                                                   const std::vector<double>& start = {});

/// One point of the time/jerk trade-off.
struct ParetoPoint {
  TimeJerkWeights weights;
  double execution_time = 0;  //!< sum h_i [s]
  double jerk_integral = 0;   //!< sum_j int q_j'''^2 dt
};

/// optimize_bspline5 for each pair of weights, in the order given.
Result<std::vector<ParetoPoint>> pareto_sweep(const std::vector<std::vector<double>>& points,
                                              const std::vector<Limits>& limits,
                                              const std::vector<TimeJerkWeights>& weights,
                                              const BSpline5OptimizerOptions& options = {});

}  // namespace trajsim::planners
