#include "trajsim/planners/bspline5_optimizer.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <array>
#include <nlopt.hpp>
#include <optional>
#include <string>

#include "bspline5_internal.hpp"
#include "bspline5_lifted.hpp"
#include "bspline5_reduced.hpp"

namespace trajsim::planners {
namespace {

// limits are tightened by this (relative) inside the optimizer, so that SLSQP's
// own constraint tolerance never shows as a violation of the user's limits
constexpr double kLimitMargin = 1e-7;
// a point is accepted as feasible when every (x / L)^2 - 1 <= this: |x| <= L (1 + 5e-8),
// still below the user's limit by the margin
constexpr double kFeasibleTol = 1e-7;
// central-difference step, relative to h: cbrt(machine epsilon) balances truncation and rounding
constexpr double kFdStep = 6e-6;
// uniform scalings tried to make a start point feasible (one suffices for rest-to-rest moves)
constexpr int kMaxScalings = 60;
// SLSQP runs at most (the first and its restarts)
constexpr int kMaxRuns = 8;
// SLSQP's limit: it took 4 s at 97 intervals and 153 s at 299 (O(n^3) per iteration, iterations
// growing with n); as the interior point's fallback too
constexpr std::size_t kMaxSlsqpIntervals = 200;

constexpr double kInf = std::numeric_limits<double>::infinity();

// the fixed data of one problem
struct Problem {
  Eigen::MatrixXd points;      // (n + 1) x joints
  Eigen::MatrixXd start, end;  // 3 x joints: v, a, j
  // per kind (v, a, j), per joint: the tightened limit, or infinity when unset
  std::array<std::vector<double>, 3> limit;
  // the same as given, for messages and the end values
  std::array<std::vector<double>, 3> raw_limit;
  TimeJerkWeights weights;
  size_t joints() const { return static_cast<size_t>(points.cols()); }
  size_t intervals() const { return static_cast<size_t>(points.rows()) - 1; }
};

using detail::times_of;

// The first and last control point of each derivative are the end conditions themselves
// (the knots are clamped: V_0 = v(0), A_0 = a(0), ...), fixed whatever h is and checked
// once against the limits, so the constraints and scalings cover the interior ones only.

// the objective and the constraint values (x / L)^2 - 1, one per interior control point and limit
struct Evaluation {
  double objective = 0;
  std::vector<double> constraints;
  double worst = -kInf;  // the largest constraint value (<= kFeasibleTol: feasible)
};

Evaluation evaluate(const Problem& p, const std::vector<double>& h, int& solves) {
  ++solves;
  const BSpline5 s = detail::solve_bspline5(times_of(h), p.points, p.start, p.end);
  Evaluation e;
  double total = 0;
  for (double x : h) total += x;
  const auto jerk = s.jerk_squared_integral();
  double jerk_sum = 0;
  for (double x : jerk) jerk_sum += x;
  e.objective = p.weights.time * total + p.weights.jerk * jerk_sum;
  for (int kind = 0; kind < 3; ++kind) {
    const Eigen::MatrixXd d = s.derivative_control_points(kind + 1);
    for (size_t j = 0; j < p.joints(); ++j) {
      const double lim = p.limit[kind][j];
      if (!std::isfinite(lim)) continue;
      for (Eigen::Index i = 1; i + 1 < d.rows(); ++i) {
        const double r = d(i, static_cast<Eigen::Index>(j)) / lim;
        e.constraints.push_back(r * r - 1);
        e.worst = std::max(e.worst, r * r - 1);
      }
    }
  }
  return e;
}

// the smallest uniform scaling factor of h that meets every limit, from the control
// points' ratios to their limits: exact when the spline is a pure time scaling
double scaling_needed(const Problem& p, const std::vector<double>& h, int& solves) {
  ++solves;
  const BSpline5 s = detail::solve_bspline5(times_of(h), p.points, p.start, p.end);
  double f = 0;
  for (int kind = 0; kind < 3; ++kind) {
    const Eigen::MatrixXd d = s.derivative_control_points(kind + 1);
    for (size_t j = 0; j < p.joints(); ++j) {
      double peak = 0;
      for (Eigen::Index i = 1; i + 1 < d.rows(); ++i)
        peak = std::max(peak, std::abs(d(i, static_cast<Eigen::Index>(j))));
      const double ratio = peak / p.limit[kind][j];
      f = std::max(f, kind == 0 ? ratio : kind == 1 ? std::sqrt(ratio) : std::cbrt(ratio));
    }
  }
  return f;
}

// SLSQP's view: scaled variables x = h / scale, objective / f0; caches the last point
struct Evaluator {
  const Problem* problem = nullptr;
  std::vector<double> scale;
  double f0 = 1;
  int solves = 0;
  int evaluations = 0;
  // the last point and its values (and derivatives, when asked for)
  std::vector<double> x_last;
  Evaluation value;
  bool have_gradient = false;
  std::vector<double> grad_objective;                // n
  std::vector<std::vector<double>> grad_constraint;  // constraints x n
  // the best feasible point seen
  std::vector<double> best_x;
  double best_f = kInf;

  std::vector<double> h_of(const std::vector<double>& x) const {
    std::vector<double> h(x.size());
    for (size_t i = 0; i < x.size(); ++i) h[i] = x[i] * scale[i];
    return h;
  }

  void at(const std::vector<double>& x, bool gradient) {
    if (x != x_last) {
      x_last = x;
      value = evaluate(*problem, h_of(x), solves);
      have_gradient = false;
      if (value.worst <= kFeasibleTol && value.objective < best_f) {
        best_f = value.objective;
        best_x = x;
      }
    }
    if (gradient && !have_gradient) {
      // central differences in h, one pair of solves per interval
      const size_t n = x.size(), c = value.constraints.size();
      grad_objective.assign(n, 0.0);
      grad_constraint.assign(c, std::vector<double>(n, 0.0));
      std::vector<double> h = h_of(x);
      for (size_t k = 0; k < n; ++k) {
        const double hk = h[k], step = kFdStep * hk;
        h[k] = hk + step;
        const Evaluation up = evaluate(*problem, h, solves);
        h[k] = hk - step;
        const Evaluation down = evaluate(*problem, h, solves);
        h[k] = hk;
        // d/dx_k = scale_k d/dh_k
        const double f = scale[k] / (2 * step);
        grad_objective[k] = (up.objective - down.objective) * f / f0;
        for (size_t i = 0; i < c; ++i) grad_constraint[i][k] = (up.constraints[i] - down.constraints[i]) * f;
      }
      have_gradient = true;
    }
  }
};

double objective_cb(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* ev = static_cast<Evaluator*>(data);
  ++ev->evaluations;
  ev->at(x, !grad.empty());
  if (!grad.empty()) grad = ev->grad_objective;
  return ev->value.objective / ev->f0;
}

void constraints_cb(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* ev = static_cast<Evaluator*>(data);
  ev->at(std::vector<double>(x, x + n), grad != nullptr);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = ev->value.constraints[i];
    if (grad != nullptr) {
      for (unsigned k = 0; k < n; ++k) grad[i * n + k] = ev->grad_constraint[i][k];
    }
  }
}

const char* status_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol_rel reached";
    case nlopt::XTOL_REACHED: return "xtol_rel reached";
    case nlopt::MAXEVAL_REACHED: return "max_evaluations reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return "stopped";
  }
}

// one SLSQP run from x (x becomes its result), and how it stopped: NLopt reports some stops
// by exceptions
std::string run_slsqp(nlopt::opt& opt, std::vector<double>& x) {
  double f_opt = 0;
  try {
    return status_name(opt.optimize(x, f_opt));
  } catch (const nlopt::roundoff_limited&) {
    return "roundoff limited";
  } catch (const nlopt::forced_stop&) {
    return "forced stop";
  } catch (const std::runtime_error& e) {
    return std::string("failure: ") + e.what();
  }
}

std::string joint_field(const char* name, size_t j) { return std::string(name) + " joint " + std::to_string(j); }

// input checks, then the problem with tightened limits
Result<Problem> make_problem(const std::vector<std::vector<double>>& points, const std::vector<Limits>& limits,
                             const TimeJerkWeights& weights, const BSpline5OptimizerOptions& o) {
  if (points.size() < 2) return Error{"points: at least two via points (start and end) are required"};
  if (points.size() > kMaxOptimizedViaPoints) {
    return Error{"points: " + std::to_string(points.size()) + " via points; the bspline5 optimizer takes at most " +
                 std::to_string(kMaxOptimizedViaPoints) + " (a bound on its time and memory)"};
  }
  const size_t joints = points[0].size();
  if (joints == 0) return Error{"points: via points have no joints"};
  Problem p;
  p.points.resize(static_cast<Eigen::Index>(points.size()), static_cast<Eigen::Index>(joints));
  for (size_t k = 0; k < points.size(); ++k) {
    if (points[k].size() != joints) {
      return Error{"via point " + std::to_string(k) + ": " + std::to_string(points[k].size()) + " joints, expected " +
                   std::to_string(joints)};
    }
    for (size_t j = 0; j < joints; ++j) {
      if (!std::isfinite(points[k][j])) {
        return invalid("via point " + std::to_string(k) + " joint " + std::to_string(j), points[k][j],
                       "must be finite");
      }
      p.points(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = points[k][j];
    }
  }
  if (limits.size() != joints) {
    return Error{"limits: " + std::to_string(limits.size()) + " for " + std::to_string(joints) + " joints"};
  }
  const char* names[3] = {"vmax", "amax", "jmax"};
  for (size_t j = 0; j < joints; ++j) {
    const std::optional<double>* values[3] = {&limits[j].vmax, &limits[j].amax, &limits[j].jmax};
    for (int k = 0; k < 3; ++k) {
      if (!values[k]->has_value()) {
        p.limit[k].push_back(kInf);
        p.raw_limit[k].push_back(kInf);
        continue;
      }
      const double x = **values[k];
      if (!(std::isfinite(x) && x > 0)) return invalid(joint_field(names[k], j), x, "must be a positive finite number");
      p.limit[k].push_back(x * (1 - kLimitMargin));
      p.raw_limit[k].push_back(x);
    }
  }
  if (!(std::isfinite(weights.time) && weights.time > 0)) {
    return invalid(
        "weights.time", weights.time,
        "must be positive and finite (without a time weight the jerk term alone stretches the move forever)");
  }
  if (!(std::isfinite(weights.jerk) && weights.jerk >= 0)) {
    return invalid("weights.jerk", weights.jerk, "must be non-negative and finite");
  }
  p.weights = weights;
  if (!(std::isfinite(o.min_interval) && o.min_interval > 0)) {
    return invalid("min_interval", o.min_interval, "must be a positive finite number");
  }
  if (o.max_evaluations < 1) return invalid("max_evaluations", o.max_evaluations, "must be at least 1");
  if (!(o.relative_tolerance > 0 && o.relative_tolerance < 1)) {
    return invalid("relative_tolerance", o.relative_tolerance, "must be in (0, 1)");
  }
  auto em = detail::end_matrices(o.ends, joints);
  if (!em) return em.error();
  p.start = em->first;
  p.end = em->second;
  // a given end derivative is itself a control point of its derivative spline: within the limit
  for (size_t j = 0; j < joints; ++j) {
    for (int k = 0; k < 3; ++k) {
      for (int side = 0; side < 2; ++side) {
        const double x = (side == 0 ? p.start : p.end)(k, static_cast<Eigen::Index>(j));
        if (std::abs(x) > p.raw_limit[k][j]) {
          return invalid(
              std::string(side == 0 ? "ends.start." : "ends.end.") + "vaj"[k] + " joint " + std::to_string(j), x,
              "exceeds " + std::string(names[k]) + " (the end value is a control point of the bound)");
        }
      }
    }
  }
  return p;
}

// the lower bounds of the intervals: the fastest joint's velocity limit, and the floor
std::vector<double> lower_bounds(const Problem& p, double min_interval) {
  std::vector<double> lower(p.intervals());
  for (size_t i = 0; i < lower.size(); ++i) {
    double w = 0;
    for (size_t j = 0; j < p.joints(); ++j) {
      const auto r = static_cast<Eigen::Index>(i), c = static_cast<Eigen::Index>(j);
      if (std::isfinite(p.limit[0][j])) w = std::max(w, std::abs(p.points(r + 1, c) - p.points(r, c)) / p.limit[0][j]);
    }
    lower[i] = std::max(w, min_interval);
  }
  return lower;
}

// the lower bounds scaled uniformly until the tightest limit is just met; unset when no
// scaling does
std::optional<std::vector<double>> feasible_start(const Problem& p, std::vector<double> h, int& solves) {
  for (int it = 0; it < kMaxScalings; ++it) {
    const double f = scaling_needed(p, h, solves);
    if (f <= 1) return h;
    for (double& x : h) x *= f * (1 + 1e-12);
  }
  return std::nullopt;
}

// the optimum's report at intervals h (its objective is the caller's)
BSpline5Optimum make_optimum(const Problem& p, const std::vector<double>& h, int solves, int evaluations,
                             const std::string& status, std::chrono::steady_clock::time_point clock_start) {
  BSpline5 spline = detail::solve_bspline5(times_of(h), p.points, p.start, p.end);
  JointTrajectory traj = spline.to_trajectory();
  BSpline5Optimum out{.spline = spline, .trajectory = traj};
  out.intervals = h;
  out.times = times_of(h);
  out.execution_time = out.times.back();
  out.jerk_integral = spline.jerk_squared_integral();
  for (const auto& axis : traj.axes()) out.peaks.push_back(axis.peaks());
  out.bounds = spline.control_bounds();
  out.iterations = evaluations;
  out.spline_solves = solves + 1;
  out.status = status;
  out.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return out;
}

}  // namespace

Result<BSpline5Optimum> optimize_bspline5(const std::vector<std::vector<double>>& points,
                                          const std::vector<Limits>& limits, const TimeJerkWeights& weights,
                                          const BSpline5OptimizerOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  auto problem = make_problem(points, limits, weights, options);
  if (!problem) return problem.error();
  const Problem& p = *problem;
  const size_t n = p.intervals();

  const std::vector<double> lower = lower_bounds(p, options.min_interval);
  int solves = 0;
  auto start = feasible_start(p, lower, solves);
  if (!start)
    return Error{"ends: no uniform time scaling of the via points meets the limits with these end derivatives"};
  const std::vector<double> h0 = *start;

  const bool automatic = options.method == BSpline5Method::automatic;
  const bool reduced = options.method == BSpline5Method::reduced_interior_point ||
                       (automatic && n >= kInteriorPointIntervals && n < kReducedIntervals);
  const bool interior_point = reduced || options.method == BSpline5Method::interior_point ||
                              (automatic && n >= kInteriorPointIntervals);
  if (interior_point) {
    // an interior point's result is re-solved as the spline itself and checked against the
    // limits like any other point (IPOPT keeps the lifted equalities to 1e-10; the reduced
    // one's iterates are splines already)
    const detail::LiftedProblem lp{p.points, p.start, p.end, p.limit, p.weights, lower};
    const double tol = options.relative_tolerance * 1e-2;
    const Evaluation at_start = evaluate(p, h0, solves);
    detail::LiftedSolution found;
    std::string status;
    bool usable = false;
    const auto attempt = [&](bool use_reduced, const std::string& name) {
      found = use_reduced ? detail::solve_reduced(lp, h0, tol, options.max_evaluations)
                          : detail::solve_lifted(lp, h0, tol, options.max_evaluations);
      solves += 1;
      const Evaluation e = evaluate(p, found.h, solves);
      usable = e.worst <= kFeasibleTol && e.objective <= at_start.objective;
      status = (status.empty() ? "" : status + "; then ") + name + ": " + found.status;
      return found.solved && usable;
    };
    const auto report = [&](const std::vector<double>& h, const std::string& text) {
      auto out = make_optimum(p, h, solves, found.iterations, text, clock_start);
      out.objective = weights.time * out.execution_time;
      for (double v : out.jerk_integral) out.objective += weights.jerk * v;
      return out;
    };
    // the reduced interior point first where it is chosen, IPOPT on the lifted problem should
    // it not converge (or when chosen)
    if (reduced && attempt(true, "interior point")) return report(found.h, status);
    if (attempt(false, "IPOPT")) return report(found.h, status);
    // too large for SLSQP to take over: the better feasible point of the two
    if (n >= kMaxSlsqpIntervals) {
      return usable ? report(found.h, status) : report(h0, status + "; the feasible start returned");
    }
    // not solved, or not feasible once re-solved: SLSQP from the start, as with method slsqp
  } else if (n >= kMaxSlsqpIntervals) {
    return Error{"method: slsqp takes fewer than " + std::to_string(kMaxSlsqpIntervals) + " intervals (" +
                 std::to_string(n) + " given; its work grows as their cube): use interior_point or automatic"};
  }

  // SLSQP runs on x = h / h_start, restarted from its result while that still improves
  // the objective: with finite-difference gradients its quasi-Newton model can stall in a
  // curved valley (a tiny step ends the run by xtol); a fresh start resumes it
  std::vector<double> h = h0;
  double f_best = kInf;
  std::string status;
  int evaluations = 0;
  for (int run = 0; run < kMaxRuns && evaluations < options.max_evaluations; ++run) {
    Evaluator ev;
    ev.problem = &p;
    ev.scale = h;
    ev.solves = solves;
    std::vector<double> lb(n), x(n, 1.0);
    for (size_t i = 0; i < n; ++i) lb[i] = std::min(1.0, lower[i] / h[i]);
    ev.at(x, false);
    ev.f0 = std::max(ev.value.objective, 1e-300);
    const double f_start = ev.value.objective;
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n));
    opt.set_lower_bounds(lb);
    opt.set_min_objective(objective_cb, &ev);
    const size_t m = ev.value.constraints.size();
    if (m > 0) opt.add_inequality_mconstraint(constraints_cb, &ev, std::vector<double>(m, 0.0));
    opt.set_xtol_rel(options.relative_tolerance);
    opt.set_ftol_rel(options.relative_tolerance * 1e-2);
    opt.set_maxeval(options.max_evaluations - evaluations);
    status = run_slsqp(opt, x);
    evaluations += ev.evaluations;
    solves = ev.solves;
    // the returned point if feasible, else the best feasible point visited (the start is one)
    ev.at(x, false);
    const std::vector<double> best = (ev.value.worst <= kFeasibleTol && ev.value.objective <= ev.best_f) ? x
                                                                                                         : ev.best_x;
    h = ev.h_of(best);
    f_best = ev.best_f;
    if (!(f_best < f_start * (1 - options.relative_tolerance))) break;
  }

  auto out = make_optimum(p, h, solves, evaluations, status, clock_start);
  out.objective = weights.time * out.execution_time;
  for (double v : out.jerk_integral) out.objective += weights.jerk * v;
  return out;
}

namespace {

// The max-jerk problem's view: x = (h / h_start, s / s_start), s the epigraph variable of the
// largest |interior jerk control point|; constraints (d / s)^2 - 1 <= 0 per jerk control point,
// then the limits' (evaluate); sum h = T apart (sum_constraint_cb).
// the interior jerk control points of every joint, joint by joint (the first and last are the
// end conditions, fixed)
std::vector<double> interior_jerk(const BSpline5& s) {
  const Eigen::MatrixXd d = s.derivative_control_points(3);
  std::vector<double> jerk;
  for (Eigen::Index j = 0; j < d.cols(); ++j) {
    for (Eigen::Index i = 1; i + 1 < d.rows(); ++i) jerk.push_back(d(i, j));
  }
  return jerk;
}

struct MaxJerkEvaluator {
  const Problem* problem = nullptr;
  std::vector<double> scale;  // n + 1
  int solves = 0, evaluations = 0;
  std::vector<double> x_last;
  std::vector<double> constraints;  // the jerk bounds', then the limits'
  std::vector<double> jerk_last;    // the interior jerk control points at x_last
  bool have_gradient = false;
  std::vector<std::vector<double>> grad;  // constraints x (n + 1)

  size_t n() const { return scale.size() - 1; }
  std::vector<double> h_of(const std::vector<double>& x) const {
    std::vector<double> h(n());
    for (size_t i = 0; i < n(); ++i) h[i] = x[i] * scale[i];
    return h;
  }
  // the interior jerk control points, and the limits' constraint values, at h
  std::pair<std::vector<double>, std::vector<double>> raw(const std::vector<double>& h) {
    ++solves;
    const BSpline5 s = detail::solve_bspline5(times_of(h), problem->points, problem->start, problem->end);
    return {interior_jerk(s), evaluate(*problem, h, solves).constraints};
  }
  void at(const std::vector<double>& x, bool gradient) {
    const double s = x[n()] * scale[n()];
    if (x != x_last) {
      x_last = x;
      have_gradient = false;
      auto [jerk, limits] = raw(h_of(x));
      constraints.clear();
      for (double d : jerk) constraints.push_back((d / s) * (d / s) - 1);
      constraints.insert(constraints.end(), limits.begin(), limits.end());
      jerk_last = std::move(jerk);
    }
    if (gradient && !have_gradient) {
      // central differences in h (one pair of solves per interval); analytic in s
      std::vector<double> h = h_of(x);
      const std::vector<double>& jerk = jerk_last;
      const size_t limits = constraints.size() - jerk.size();
      grad.assign(constraints.size(), std::vector<double>(n() + 1, 0.0));
      for (size_t k = 0; k < n(); ++k) {
        const double hk = h[k], step = kFdStep * hk;
        h[k] = hk + step;
        const auto up = raw(h);
        h[k] = hk - step;
        const auto down = raw(h);
        h[k] = hk;
        const double f = scale[k] / (2 * step);
        for (size_t i = 0; i < jerk.size(); ++i) {
          grad[i][k] = 2 * jerk[i] / (s * s) * (up.first[i] - down.first[i]) * f;
        }
        for (size_t i = 0; i < limits; ++i) grad[jerk.size() + i][k] = (up.second[i] - down.second[i]) * f;
      }
      for (size_t i = 0; i < jerk.size(); ++i) grad[i][n()] = -2 * jerk[i] * jerk[i] / (s * s * s) * scale[n()];
      have_gradient = true;
    }
  }
};

double max_jerk_objective_cb(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* ev = static_cast<MaxJerkEvaluator*>(data);
  ++ev->evaluations;
  if (!grad.empty()) {
    std::fill(grad.begin(), grad.end(), 0.0);
    grad.back() = 1;
  }
  return x.back();
}

void max_jerk_constraints_cb(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* ev = static_cast<MaxJerkEvaluator*>(data);
  ev->at(std::vector<double>(x, x + n), grad != nullptr);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = ev->constraints[i];
    if (grad != nullptr) {
      for (unsigned k = 0; k < n; ++k) grad[i * n + k] = ev->grad[i][k];
    }
  }
}

// sum h = T, relative: (sum_i x_i h_start_i - T) / T
struct SumData {
  std::vector<double> scale;  // n + 1 (the last, s's, is not summed)
  double total = 0;
};

double sum_constraint_cb(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto* d = static_cast<const SumData*>(data);
  double sum = 0;
  for (size_t i = 0; i + 1 < x.size(); ++i) sum += x[i] * d->scale[i];
  if (!grad.empty()) {
    for (size_t i = 0; i + 1 < x.size(); ++i) grad[i] = d->scale[i] / d->total;
    grad.back() = 0;
  }
  return (sum - d->total) / d->total;
}

// the largest |interior jerk control point| at h
double jerk_bound(const Problem& p, const std::vector<double>& h, int& solves) {
  ++solves;
  double m = 0;
  for (double d : interior_jerk(detail::solve_bspline5(times_of(h), p.points, p.start, p.end))) {
    m = std::max(m, std::abs(d));
  }
  return m;
}

}  // namespace

Result<BSpline5Optimum> optimize_bspline5_max_jerk(const std::vector<std::vector<double>>& points,
                                                   const std::vector<Limits>& limits, double execution_time,
                                                   const BSpline5OptimizerOptions& options,
                                                   const std::vector<double>& start) {
  const auto clock_start = std::chrono::steady_clock::now();
  auto problem = make_problem(points, limits, TimeJerkWeights{1, 0}, options);
  if (!problem) return problem.error();
  const Problem& p = *problem;
  if (!(std::isfinite(execution_time) && execution_time > 0)) {
    return invalid("execution_time", execution_time, "must be a positive finite number");
  }
  const size_t n = p.intervals();
  if (n >= kMaxSlsqpIntervals) {
    return Error{"points: " + std::to_string(points.size()) +
                 " via points; the max-jerk optimizer (SLSQP) takes at most " + std::to_string(kMaxSlsqpIntervals) +
                 " (its work grows as the cube of the count)"};
  }
  const std::vector<double> lower = lower_bounds(p, options.min_interval);
  // the start: the least-time intervals (optimize_bspline5 without a jerk weight) stretched
  // onto T, which shrinks every derivative's control points, so the limits still hold; or the
  // given start onto T, when it keeps the limits and bounds the jerk lower
  auto fastest = optimize_bspline5(points, limits, TimeJerkWeights{1, 0}, options);
  if (!fastest) return fastest.error();
  int solves = fastest->spline_solves;
  std::optional<std::vector<double>> h_start;
  // (a T equal to the least time to 1e-8 is accepted: shrinking by that raises the jerk by 3e-8,
  // within the limits' 1e-7 margin)
  if (fastest->execution_time <= execution_time * (1 + 1e-8)) {
    h_start = fastest->intervals;
    for (double& x : *h_start) x *= execution_time / fastest->execution_time;
  }
  if (!start.empty()) {
    if (start.size() != n)
      return Error{"start: " + std::to_string(start.size()) + " intervals for " + std::to_string(n)};
    std::vector<double> g = start;
    double sum = 0;
    for (double x : g) {
      if (!(std::isfinite(x) && x > 0)) return invalid("start interval", x, "must be a positive finite number");
      sum += x;
    }
    for (double& x : g) x *= execution_time / sum;
    if (evaluate(p, g, solves).worst <= kFeasibleTol &&
        (!h_start || jerk_bound(p, g, solves) < jerk_bound(p, *h_start, solves))) {
      h_start = g;
    }
  }
  if (!h_start) {
    return invalid("execution_time", execution_time,
                   "below the least time the limits allow through these via points (" +
                       format_number(fastest->execution_time) + " s)");
  }
  std::vector<double> h = *h_start;

  // SLSQP on x = (h / h_start, s / s_start), restarted from its result while that improves
  std::string status;
  int evaluations = 0;
  double best_s = jerk_bound(p, h, solves);
  for (int run = 0; run < kMaxRuns && evaluations < options.max_evaluations; ++run) {
    MaxJerkEvaluator ev;
    ev.problem = &p;
    ev.scale = h;
    ev.scale.push_back(std::max(best_s, 1e-300));
    ev.solves = solves;
    std::vector<double> lb(n + 1, 0.0), x(n + 1, 1.0);
    for (size_t i = 0; i < n; ++i) lb[i] = std::min(1.0, lower[i] / h[i]);
    x[n] = 1 + 1e-9;  // s just above the bound: the start is feasible
    ev.at(x, false);
    SumData sum{ev.scale, execution_time};
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(n + 1));
    opt.set_lower_bounds(lb);
    opt.set_min_objective(max_jerk_objective_cb, &ev);
    // NLopt returns the best point within these tolerances: with 0, every point but the
    // start violates an active constraint by rounding (~1e-12) and the start comes back
    opt.add_inequality_mconstraint(max_jerk_constraints_cb, &ev,
                                   std::vector<double>(ev.constraints.size(), kFeasibleTol / 10));
    opt.add_equality_constraint(sum_constraint_cb, &sum, 1e-10);
    opt.set_xtol_rel(options.relative_tolerance);
    opt.set_ftol_rel(options.relative_tolerance * 1e-2);
    opt.set_maxeval(options.max_evaluations - evaluations);
    status = run_slsqp(opt, x);
    evaluations += ev.evaluations;
    solves = ev.solves;
    // the result put back on sum h = T exactly (SLSQP holds the equality to its tolerance),
    // accepted when it keeps the limits and lowers the bound
    std::vector<double> hx = ev.h_of(x);
    double sum_x = 0;
    for (double v : hx) sum_x += v;
    for (double& v : hx) v *= execution_time / sum_x;
    const Evaluation lim = evaluate(p, hx, solves);
    const double s_x = jerk_bound(p, hx, solves);
    if (!(lim.worst <= kFeasibleTol && s_x < best_s)) break;
    const bool improved = s_x < best_s * (1 - options.relative_tolerance);
    h = hx;
    best_s = s_x;
    if (!improved) break;
  }
  auto out = make_optimum(p, h, solves, evaluations, status, clock_start);
  out.objective = best_s;
  return out;
}

Result<std::vector<ParetoPoint>> pareto_sweep(const std::vector<std::vector<double>>& points,
                                              const std::vector<Limits>& limits,
                                              const std::vector<TimeJerkWeights>& weights,
                                              const BSpline5OptimizerOptions& options) {
  std::vector<ParetoPoint> out;
  for (size_t k = 0; k < weights.size(); ++k) {
    auto r = optimize_bspline5(points, limits, weights[k], options);
    if (!r) return in_context("weights[" + std::to_string(k) + "]", r.error());
    double jerk = 0;
    for (double v : r->jerk_integral) jerk += v;
    out.push_back({weights[k], r->execution_time, jerk});
  }
  return out;
}

}  // namespace trajsim::planners
