// Time-optimal path parameterization by reachability analysis (TOPP-RA).
//
// The path q(s), s in [0, L], is given (a joint trajectory whose time is s). A motion along it
// is s(t); with sd = ds/dt, sdd = d2s/dt2 the joints move with
//     qd = q'(s) sd,   qdd = q'(s) sdd + q''(s) sd^2,   tau = a(s) sdd + b(s) sd^2 + c(s)
// (PathDynamics). In x = sd^2 and u = sdd every constraint is linear: dx/ds = 2 u, and
//     velocity      q'_j^2 x <= vmax_j^2
//     acceleration  -amax_j <= q'_j u + q''_j x <= amax_j
//     torque        -tau_j  <= a_j u + b_j x + c_j <= tau_j.
// The grid s_i = i L / N (i = 0..N) holds x_i; interval i has the constant u_i, so
// x_i+1 = x_i + 2 (s_i+1 - s_i) u_i exactly and the time across it is
// 2 (s_i+1 - s_i) / (sqrt x_i + sqrt x_i+1) (constant acceleration in s). The constraints of
// interval i hold at s_i for (u_i, x_i) (collocation) and, with interpolation, also at s_i+1
// for (u_i, x_i+1).
//
// Backward pass (the controllable sets): K_N = {0} (at rest at the end); K_i is the set of x_i
// for which some u_i satisfies interval i's constraints and lands in K_i+1. Interval i's
// constraints and x_i + 2 Delta u_i in K_i+1 are half-planes alpha u + gamma x <= beta in the
// (u, x) plane; K_i is the polygon's projection on x: an exact two-variable linear program,
// solved here by eliminating u (Fourier–Motzkin: every pair of a row bounding u from above,
// alpha_p > 0, and one bounding it from below, alpha_n < 0, gives
// (alpha_p gamma_n - alpha_n gamma_p) x <= alpha_p beta_n - alpha_n beta_p, no division by
// alpha; a row with alpha = 0 bounds x directly). The projection of a convex polygon is an
// interval, and these bounds are exactly it.
//
// Forward pass: x_0 = 0 (must lie in K_0); on each interval the greatest u_i the constraints
// allow with x_i fixed and x_i+1 in K_i+1 (a one-variable program: the least of the rows' upper
// bounds on u). Because x_i lies in K_i, such a u_i exists, and the greedy choice is time-optimal
// (Pham & Pham 2018, Theorem 2). Rounding is kept out of the recurrence by clamping x_i+1 into
// K_i+1 and taking u_i = (x_i+1 - x_i) / (2 Delta).
//
// The result q(s(t)): on each piece of an interval within one segment of the path (a cubic in
// s for a spline), the segment's polynomial composed with s(t) = s_a + sd_a t + u t^2 / 2:
// exact, of degree <= 6.
#include "trajsim/planners/topp.hpp"

#include "trajsim/planners/request.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace trajsim::planners {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// the shortest path segment, relative to the path's length, a plan takes
constexpr double kShortestSegment = 1e-12;
// the least path speed across an interval, relative to the fastest its controllable sets allow
// there, that is not a stop (see the forward pass)
constexpr double kRestSpeed = 1e-6;
// the largest position magnitude a path may have (the point-to-point planners' range)
constexpr double kLargestPosition = 1e15;

// alpha u + gamma x <= beta
struct HalfPlane {
  double alpha, gamma, beta;
};

// the constraint rows of one grid point, in (u, x) of an interval starting or ending there
struct PointRows {
  std::vector<HalfPlane> rows;  // acceleration and torque rows (alpha u + gamma x <= beta)
  double xmax = kInf;           // velocity bound on x (min_j vmax_j^2 / q'_j^2)
};

// path_state along increasing s, the segment search resumed where it stopped
struct PathCursor {
  const Profile* profile;
  std::size_t k = 0;
  State at(double s) {
    const auto& segs = profile->segments();
    while (k + 1 < segs.size() && segs[k + 1].start <= s) ++k;
    return segs[k].eval(s - segs[k].start);
  }
};

void add_pair(std::vector<HalfPlane>& rows, double alpha, double gamma, double value, double limit) {
  // -limit <= alpha u + gamma x + value <= limit
  if (!std::isfinite(limit)) return;
  rows.push_back({alpha, gamma, limit - value});
  rows.push_back({-alpha, -gamma, limit + value});
}

// bound x by g x <= r into [lo, hi]; false when no x satisfies it
bool bound_x(long double g, long double r, long double scale, double& lo, double& hi) {
  if (g > 0) {
    hi = std::min(hi, static_cast<double>(r / g));
  } else if (g < 0) {
    lo = std::max(lo, static_cast<double>(r / g));
  } else if (r < -1e-12L * scale) {
    return false;
  }
  return true;
}

// the projection on x of the polygon {(u, x): rows}, intersected with [lo, hi] (in, out);
// false when empty. The pairs' products are taken in long double: its exponent range holds the
// product of any two doubles, where a double's underflows for rows of very different scales
// (a fuzzer case: q' = 2e-109 and q'' = 4e-215 on a path 4e107 long multiply to a denormal, and
// the controllable set's bound came out 0.94 % too high). Scaling each row by a power of two
// instead only moves the underflow to other products (the next fuzzer case, tests/planners/
// topp_test.cpp). On x86-64 long double has a 64-bit mantissa; the bounds then differ from
// the double products' in their last bits (durations of 2,983 random plans: 338 differ by
// more than 1e-12 relative, 92 by more than 1e-9, two degenerate ones with near-zero path
// speed by 29 % and 73 %), at no cost measured (a 6-joint plan on 1000 intervals: 1.38-1.50
// ms either way, three runs of 100 plans of each, alternating).
bool project_on_x(const std::vector<HalfPlane>& rows, double& lo, double& hi) {
  for (const HalfPlane& p : rows) {
    if (p.alpha == 0) {
      if (!bound_x(p.gamma, p.beta, std::abs(p.beta), lo, hi)) return false;
      continue;
    }
    if (p.alpha < 0) continue;
    const long double pa = p.alpha, pg = p.gamma, pb = p.beta;
    for (const HalfPlane& n : rows) {
      if (!(n.alpha < 0)) continue;
      const long double g = pa * n.gamma - n.alpha * pg;
      const long double r = pa * n.beta - n.alpha * pb;
      if (!bound_x(g, r, std::abs(pa * n.beta) + std::abs(n.alpha * pb), lo, hi)) return false;
    }
  }
  if (lo > hi) {
    if (lo - hi > 1e-12 * std::max(1.0, std::abs(hi))) return false;
    hi = lo;  // a single point, split by rounding
  }
  return true;
}

// the greatest u with alpha u <= beta - gamma x over rows (kInf when none bounds it). x lies in
// K_i, so some u satisfies every row; when rounding says otherwise (the least upper bound below
// the greatest lower one: x at the bound of K_i that a row with a tiny alpha sets, where beta -
// gamma x is zero in exact arithmetic and its rounding over alpha any number at all), each row
// is allowed the rounding of its own terms, 4 eps (|beta| + |gamma x|), and the bounds taken
// again
constexpr double kEps = std::numeric_limits<double>::epsilon();
double greatest_u(const std::vector<HalfPlane>& rows, double x) {
  const auto bounds = [&](double eps) {
    double lb = -kInf, ub = kInf;
    for (const HalfPlane& r : rows) {
      if (r.alpha == 0) continue;
      const double bound = (r.beta - r.gamma * x + eps * (std::abs(r.beta) + std::abs(r.gamma * x))) / r.alpha;
      if (r.alpha > 0) {
        ub = std::min(ub, bound);
      } else {
        lb = std::max(lb, bound);
      }
    }
    return std::pair{lb, ub};
  };
  const auto [lb, ub] = bounds(0);
  if (ub >= lb) return ub;
  return bounds(4 * kEps).second;
}

std::string at_s(double s) { return "s = " + format_number(s); }

// the polynomial sum c_k r^k for r(tau) = r0 + r1 tau + r2 tau^2, as coefficients in tau
std::array<double, kMaxDegree + 1> compose(const std::array<double, kMaxDegree + 1>& c, int degree, double r0,
                                           double r1, double r2) {
  std::array<double, kMaxDegree + 1> out{};
  // Horner: out = c_degree; out = out * r + c_k
  out[0] = c[degree];
  int deg = 0;
  for (int k = degree - 1; k >= 0; --k) {
    std::array<double, kMaxDegree + 1> next{};
    for (int m = 0; m <= deg; ++m) {
      next[m] += out[m] * r0;
      next[m + 1] += out[m] * r1;
      next[m + 2] += out[m] * r2;
    }
    next[0] += c[k];
    out = next;
    deg += 2;
  }
  return out;
}

int degree_of(const std::array<double, kMaxDegree + 1>& c) {
  int n = kMaxDegree;
  while (n > 0 && c[n] == 0) --n;
  return n;
}

std::optional<Error> check_inputs(const JointTrajectory& path, const ToppLimits& limits, const ToppOptions& options) {
  const std::size_t n = path.size();
  if (n == 0) return Error{"path: no joints"};
  if (!(path.duration() > 0) || !std::isfinite(path.duration())) {
    return invalid("path duration", path.duration(), "the path parameter's range must be positive and finite");
  }
  for (std::size_t j = 0; j < n; ++j) {
    for (const Segment& seg : path.axis(j).segments()) {
      // a segment too short beside the path has no meaning in doubles (its cubic's coefficients
      // grow as the inverse cube of its length: 1e305 for via points 1e-154 s apart)
      if (!(seg.duration >= kShortestSegment * path.duration())) {
        return Error{"path: joint " + std::to_string(j) + ": a segment of " + format_number(seg.duration) +
                     " at s = " + format_number(seg.start) + " on a path of " + format_number(path.duration()) +
                     " (shorter than " + format_number(kShortestSegment) + " of it: via points too close in time)"};
      }
      if (!std::all_of(seg.c.begin(), seg.c.end(), [](double c) { return std::isfinite(c); })) {
        return Error{"path: joint " + std::to_string(j) + ": a segment's coefficients are not finite"};
      }
      // the point-to-point planners' range of positions (request.hpp's validation)
      for (const double at : {0.0, seg.duration}) {
        const double q = seg.eval(at).q;
        if (!(std::abs(q) <= kLargestPosition)) {
          return invalid("path: joint " + std::to_string(j) + " position at s = " + format_number(seg.start + at), q,
                         "beyond +-1e15 (the range every planner takes)");
        }
      }
      if (degree_of(seg.c) > 3) {
        return Error{"path: joint " + std::to_string(j) + ": a segment of degree " + std::to_string(degree_of(seg.c)) +
                     "; a TOPP path takes cubic segments (a spline through via points)"};
      }
    }
  }
  const auto check = [&](const std::vector<double>& v, const char* name, bool optional) -> std::optional<Error> {
    if (optional && v.empty()) return std::nullopt;
    if (v.size() != n) {
      return Error{std::string(name) + ": " + std::to_string(v.size()) + " entries for " + std::to_string(n) +
                   " joints"};
    }
    for (std::size_t j = 0; j < n; ++j) {
      // the point-to-point planners' range (validation_error), or no limit
      if (!(v[j] == kInf || supported_duration(v[j]))) {
        return invalid(std::string(name) + "[" + std::to_string(j) + "]", v[j],
                       "must be between 1e-15 and 1e15, or inf (no limit)");
      }
    }
    return std::nullopt;
  };
  if (auto e = check(limits.vmax, "vmax", false)) return e;
  if (auto e = check(limits.amax, "amax", false)) return e;
  if (auto e = check(limits.torque, "torque", true)) return e;
  if (!limits.torque.empty()) {
    if (options.dynamics == nullptr) return Error{"torque: torque limits need the robot's dynamics (none given)"};
    if (options.dynamics->size() != n) {
      return Error{"torque: the dynamics have " + std::to_string(options.dynamics->size()) + " joints, the path " +
                   std::to_string(n)};
    }
  }
  if (options.grid < 2 || options.grid > kMaxToppGrid) {
    return invalid("grid", static_cast<double>(options.grid),
                   "the grid takes 2 to " + std::to_string(kMaxToppGrid) + " intervals");
  }
  return std::nullopt;
}

// sd at s within the interval [s0, s1] of constant u from x0 to x1 (x linear in s), from the
// nearer end: x0 + 2 u (s - s0) near s1 would lose x1 to cancellation when x1 << x0
double speed_within(double s0, double s1, double x0, double x1, double u, double s) {
  return std::sqrt(std::max(0.0, s - s0 <= s1 - s ? x0 + 2 * u * (s - s0) : x1 - 2 * u * (s1 - s)));
}

}  // namespace

State path_state(const Profile& axis, double s) {
  const auto& segs = axis.segments();
  std::size_t k = 0;
  while (k + 1 < segs.size() && segs[k + 1].start <= s) ++k;
  return segs[k].eval(s - segs[k].start);
}

double ToppPlan::time_at(double at) const {
  if (!(at > s.front())) return 0.0;
  if (at >= s.back()) return t.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), at) - s.begin()) - 1;
  const double sd = speed_within(s[i], s[i + 1], x[i], x[i + 1], u[i], at);
  // from the nearer grid point (constant acceleration: the distance over the mean speed)
  if (at - s[i] <= s[i + 1] - at) return t[i] + 2 * (at - s[i]) / (std::sqrt(x[i]) + sd);
  return t[i + 1] - 2 * (s[i + 1] - at) / (sd + std::sqrt(x[i + 1]));
}

Result<ToppPlan> plan_topp(const JointTrajectory& path, const ToppLimits& limits, const ToppOptions& options) {
  if (auto e = check_inputs(path, limits, options)) return *e;
  const std::size_t n = path.size(), N = options.grid;
  const double L = path.duration();
  const bool interpolate = options.discretization == ToppDiscretization::interpolation;

  ToppPlan plan;
  plan.s.resize(N + 1);
  for (std::size_t i = 0; i <= N; ++i) plan.s[i] = i == N ? L : L * static_cast<double>(i) / static_cast<double>(N);

  // the constraint rows of every grid point
  std::vector<PointRows> points(N + 1);
  {
    std::vector<PathCursor> cursors;
    for (std::size_t j = 0; j < n; ++j) cursors.push_back({&path.axis(j)});
    std::vector<double> q(n), dq(n), ddq(n), a(n), b(n), c(n);
    for (std::size_t i = 0; i <= N; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const State st = cursors[j].at(plan.s[i]);
        q[j] = st.q;
        dq[j] = st.v;
        ddq[j] = st.a;
      }
      PointRows& p = points[i];
      p.rows.reserve(4 * n);
      for (std::size_t j = 0; j < n; ++j) {
        if (std::isfinite(limits.vmax[j]) && dq[j] != 0) {
          // (vmax / q')^2, not vmax^2 / q'^2: a small q' squared would underflow
          const double r = limits.vmax[j] / std::abs(dq[j]);
          p.xmax = std::min(p.xmax, r * r);
        }
        add_pair(p.rows, dq[j], ddq[j], 0.0, limits.amax[j]);
      }
      if (!limits.torque.empty()) {
        options.dynamics->coefficients(q.data(), dq.data(), ddq.data(), a.data(), b.data(), c.data());
        for (std::size_t j = 0; j < n; ++j) {
          if (!std::isfinite(a[j]) || !std::isfinite(b[j]) || !std::isfinite(c[j])) {
            return Error{"dynamics: joint " + std::to_string(j) + " at " + at_s(plan.s[i]) + ": not finite"};
          }
          add_pair(p.rows, a[j], b[j], c[j], limits.torque[j]);
        }
        if (i == 0 || i == N) {
          // at rest there (x = 0, and u = 0 before the start and after the end): gravity held
          for (std::size_t j = 0; j < n; ++j)
            if (std::abs(c[j]) > limits.torque[j]) {
              return Error{std::string(i == 0 ? "start" : "end") + ": joint " + std::to_string(j) +
                           " needs |tau| = " + format_number(std::abs(c[j])) + " to hold still, above its limit " +
                           format_number(limits.torque[j])};
            }
        }
      }
    }
  }

  // backward: the controllable sets
  plan.lower.assign(N + 1, 0.0);
  plan.upper.assign(N + 1, 0.0);
  std::vector<HalfPlane> stage;
  const auto stage_rows = [&](std::size_t i) {
    const double two_delta = 2 * (plan.s[i + 1] - plan.s[i]);
    stage = points[i].rows;
    if (interpolate) {
      // at s_i+1 the interval's u with x_i+1 = x + 2 Delta u
      for (const HalfPlane& r : points[i + 1].rows) stage.push_back({r.alpha + two_delta * r.gamma, r.gamma, r.beta});
      if (std::isfinite(points[i + 1].xmax)) stage.push_back({two_delta, 1.0, points[i + 1].xmax});
    }
    return two_delta;
  };
  for (std::size_t i = N; i-- > 0;) {
    const double two_delta = stage_rows(i);
    // x + 2 Delta u in K_i+1
    stage.push_back({two_delta, 1.0, plan.upper[i + 1]});
    stage.push_back({-two_delta, -1.0, -plan.lower[i + 1]});
    double lo = 0, hi = points[i].xmax;
    if (!project_on_x(stage, lo, hi)) {
      return Error{"no motion along the path at " + at_s(plan.s[i]) +
                   " can reach the end within the limits (the controllable set is empty)"};
    }
    if (!std::isfinite(hi)) {
      return Error{"no limit bounds the path speed at " + at_s(plan.s[i]) +
                   " (give finite vmax, amax or torque limits for the joints that move)"};
    }
    plan.lower[i] = lo;
    plan.upper[i] = hi;
  }
  if (plan.lower[0] > 0) {
    return Error{"the path cannot start from rest within the limits (the least reachable sd^2 at s = 0 is " +
                 format_number(plan.lower[0]) + ")"};
  }

  // forward: the greatest acceleration that stays controllable
  plan.x.assign(N + 1, 0.0);
  plan.u.assign(N, 0.0);
  plan.t.assign(N + 1, 0.0);
  for (std::size_t i = 0; i < N; ++i) {
    const double two_delta = stage_rows(i);
    stage.push_back({two_delta, 1.0, plan.upper[i + 1]});
    const double x = plan.x[i];
    const double u = greatest_u(stage, x);
    const double next = std::clamp(x + two_delta * u, plan.lower[i + 1], plan.upper[i + 1]);
    plan.x[i + 1] = i + 1 == N ? 0.0 : next;
    plan.u[i] = (plan.x[i + 1] - x) / two_delta;
    // At rest (or all but: the rounding of a stop) at both ends, the interval's constant u
    // cannot move along it: the motion stops at a grid point and would have to start and stop
    // again within one interval. The scheme cannot draw that (its time, 2 Delta / speed, is
    // infinite, or ~1e8 s from a residue of 1e-19), a finer grid can. "All but" is relative
    // to the fastest the controllable sets allow there.
    const double speed = std::sqrt(x) + std::sqrt(plan.x[i + 1]);
    const double fastest = std::sqrt(plan.upper[i]) + std::sqrt(plan.upper[i + 1]);
    if (!(speed > kRestSpeed * fastest)) {  // fastest >= speed: also a speed of 0
      return Error{"the path speed is zero from " + at_s(plan.s[i]) + " to " + at_s(plan.s[i + 1]) +
                   ": the motion stops at a grid point and cannot go on within one interval (give more grid "
                   "intervals; " +
                   std::to_string(N) + " now)"};
    }
    plan.t[i + 1] = plan.t[i] + two_delta / speed;
  }

  if (!supported_duration(plan.t[N])) {
    return Error{"the motion would take " + format_number(plan.t[N]) +
                 " s: beyond what a plan may take (1e-15 to 1e15 s; limits and path too far apart in scale)"};
  }

  // q(s(t)) per joint
  std::vector<Profile> axes;
  axes.reserve(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto& segs = path.axis(j).segments();
    std::vector<Segment> out;
    out.reserve(N + segs.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double s0 = plan.s[i], s1 = plan.s[i + 1], x0 = plan.x[i], x1 = plan.x[i + 1], u = plan.u[i];
      double start = plan.t[i];
      while (k + 1 < segs.size() && segs[k + 1].start <= s0) ++k;
      for (std::size_t m = k; m < segs.size(); ++m) {
        const Segment& seg = segs[m];
        const double seg_end = m + 1 < segs.size() ? segs[m + 1].start : L;
        const double a = std::max(s0, seg.start), b = std::min(s1, seg_end);
        if (b > a) {
          // constant acceleration from a to b: the time 2 (b - a) / (sd_a + sd_b), no difference
          // of two times (which cancels when a piece is short beside its interval)
          const double sda = speed_within(s0, s1, x0, x1, u, a), sdb = speed_within(s0, s1, x0, x1, u, b);
          Segment piece;
          piece.name = "topp";
          piece.start = start;
          piece.duration = 2 * (b - a) / (sda + sdb);
          start += piece.duration;
          piece.c = compose(seg.c, 3, a - seg.start, sda, u / 2);
          const State s0 = piece.eval(0), s1 = piece.eval(piece.duration);
          const bool finite = std::all_of(piece.c.begin(), piece.c.end(), [](double c) { return std::isfinite(c); }) &&
                              std::isfinite(s0.v) && std::isfinite(s0.a) && std::isfinite(s1.q) &&
                              std::isfinite(s1.v) && std::isfinite(s1.a);
          if (!finite) {
            return Error{"path: joint " + std::to_string(j) + " at " + at_s(a) +
                         ": its motion overflows (a path segment of length " + format_number(seg.duration) +
                         " with coefficients up to " +
                         format_number(std::max({std::abs(seg.c[1]), std::abs(seg.c[2]), std::abs(seg.c[3])})) +
                         ": via points too close in time)"};
          }
          out.push_back(piece);
        }
        if (seg_end >= s1) break;
      }
    }
    axes.emplace_back(std::move(out), AfterEnd::rest);
  }
  plan.trajectory = JointTrajectory(std::move(axes));
  return plan;
}

}  // namespace trajsim::planners
