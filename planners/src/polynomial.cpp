// Polynomials through boundary conditions, solved in normalized time s = t / T.
//
// With q(t) = sum_k b_k s^k, d^m q/dt^m = T^-m d^m q/ds^m. The conditions at
// s = 0 give b_m = T^m q^(m)(0) / m! directly; those at s = 1 leave a small
// linear system for the upper half of the coefficients, which is well
// conditioned on [0, 1] whatever T is. Finally c_k = b_k / T^k.
#include "trajsim/planners/polynomial.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace trajsim::planners {
namespace {

const char* family_name(int degree) { return degree == 3 ? "cubic" : degree == 5 ? "quintic" : "septic"; }

// k! / (k - m)!
double falling(int k, int m) {
  double f = 1;
  for (int i = 0; i < m; ++i) f *= k - i;
  return f;
}

std::optional<Error> check_request(int degree, const AxisRequest& r) {
  if (degree != 3 && degree != 5 && degree != 7) {
    throw std::logic_error("plan_polynomial: degree must be 3, 5 or 7");
  }
  // conditions the degree cannot honour must not be silently dropped
  const std::string name = family_name(degree);
  if (r.limits.vmin || r.limits.amin) {
    return invalid(r.limits.vmin ? "vmin" : "amin", r.limits.vmin ? *r.limits.vmin : *r.limits.amin,
                   "asymmetric limits are taken by the scurve profile only, not by the " + name + " polynomial");
  }
  if (degree < 5 && (r.a0 != 0 || r.af != 0)) {
    return invalid(r.a0 != 0 ? "a0" : "af", r.a0 != 0 ? r.a0 : r.af,
                   "the " + name + " polynomial cannot match an acceleration (use quintic or septic)");
  }
  if (degree < 7 && (r.j0 != 0 || r.jf != 0)) {
    return invalid(r.j0 != 0 ? "j0" : "jf", r.j0 != 0 ? r.j0 : r.jf,
                   "the " + name + " polynomial cannot match a jerk (use septic)");
  }
  return std::nullopt;
}

// the polynomial over duration T, unchecked against limits
Profile solve(int degree, const AxisRequest& r, double T) {
  const int half = (degree + 1) / 2;  // conditions per end: q, v[, a[, j]]
  const double start[4] = {r.q0, r.v0, r.a0, r.j0};
  const double end[4] = {r.qf, r.vf, r.af, r.jf};

  Segment seg;
  seg.name = "move";
  seg.start = 0;
  seg.duration = T;
  // at rest after T when the move ends at rest and asks no end acceleration or jerk
  // (the cubic's a(T) is not a boundary condition; a quintic's or septic's is)
  const AfterEnd after = r.vf == 0 && r.af == 0 && r.jf == 0 ? AfterEnd::rest : AfterEnd::frozen;
  if (T == 0) {  // a zero-length move holds q0
    seg.c[0] = r.q0;
    return Profile({seg}, after);
  }

  // b_0..b_{half-1} from the start conditions
  std::array<double, kMaxDegree + 1> b{};
  double tpow = 1, fact = 1;
  for (int m = 0; m < half; ++m) {
    if (m > 0) fact *= m;
    b[m] = tpow * start[m] / fact;
    tpow *= T;
  }
  // sum_k falling(k, m) b_k = T^m end[m] - (known lower part), for m < half
  // at most 4 x 4: fixed-capacity storage, no heap allocation
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  Matrix A(half, half);
  Vector rhs(half);
  tpow = 1;
  for (int m = 0; m < half; ++m) {
    double known = 0;
    for (int k = m; k < half; ++k) known += falling(k, m) * b[k];
    rhs(m) = tpow * end[m] - known;
    for (int k = half; k <= degree; ++k) A(m, k - half) = falling(k, m);
    tpow *= T;
  }
  const Vector upper = A.fullPivLu().solve(rhs);
  for (int k = half; k <= degree; ++k) b[k] = upper(k - half);

  // back to physical time
  double scale = 1;
  for (int k = 0; k <= degree; ++k) {
    seg.c[k] = b[k] / scale;
    scale *= T;
  }
  return Profile({seg}, after);
}

// the fraction by which a peak may exceed its limit: the rounding of evaluating it (the
// coefficients' cancellation costs ~1e-14 relative). A fixed duration is accepted up to
// kLimitSlack; the shortest duration is searched within a tenth of it, so that what it
// finds passes the same test with room to spare
constexpr double kLimitSlack = 1e-12;
constexpr double kSearchSlack = 1e-13;

// largest peak / limit over the limits that are set (0 when none is)
double limit_ratio(const Profile& p, const Limits& lim) {
  if (!lim.vmax && !lim.amax && !lim.jmax) return 0;
  const Peaks pk = p.peaks();
  double ratio = 0;
  if (lim.vmax) ratio = std::max(ratio, pk.velocity / *lim.vmax);
  if (lim.amax) ratio = std::max(ratio, pk.acceleration / *lim.amax);
  if (lim.jmax) ratio = std::max(ratio, pk.jerk / *lim.jmax);
  return ratio;
}

// the shortest feasible duration: the first feasible point of a log grid
// (ratio 1.1, from 1e-3 to 1e6 times the move's time scale), then bisection to
// the crossing. Rest to rest the peaks fall monotonically with T, so this is
// exact; with other boundary conditions a feasible window narrower than one
// grid step could be missed. NaN: no feasible duration; -1: feasible however
// short (no minimum). Assumes checked input.
double min_duration_unchecked(int degree, const AxisRequest& r) {
  const Limits& lim = r.limits;
  const bool at_rest = r.v0 == 0 && r.vf == 0 && r.a0 == 0 && r.af == 0 && r.j0 == 0 && r.jf == 0;
  const double dq = std::abs(r.qf - r.q0);
  if (at_rest && dq == 0) return 0;
  // characteristic time of the move, to place the grid
  double tc = 0;
  const double speeds[2] = {std::abs(r.v0), std::abs(r.vf)};
  if (lim.vmax) tc = std::max({tc, dq / *lim.vmax});
  if (lim.amax) tc = std::max({tc, std::sqrt(dq / *lim.amax), speeds[0] / *lim.amax, speeds[1] / *lim.amax});
  if (lim.jmax)
    tc = std::max({tc, std::cbrt(dq / *lim.jmax), std::sqrt(speeds[0] / *lim.jmax), std::sqrt(speeds[1] / *lim.jmax)});
  if (!(tc > 0)) tc = 1;
  // within the limits up to the rounding of the peaks (the slack a fixed duration is
  // allowed below): a boundary value equal to its limit (a0 = amax) peaks on the limit
  // for every T, and a strict test would bisect on the rounding noise
  auto feasible = [&](double t) { return limit_ratio(solve(degree, r, t), lim) <= 1 + kSearchSlack; };
  double lo = tc * 1e-3, hi = lo;
  bool found = false;
  if (feasible(lo)) {  // already feasible: the crossing lies in (0, lo]
    // ... unless the limits do not bound the duration at all: between two velocities
    // with dq = 0 and only vmax, the peak velocity is the same however short the
    // move (found by fuzz/fuzz_planners.cpp: the bisection ran T down to overflow)
    // The test allows 1e-9 over the limit: a peak that sits exactly on the limit for every
    // T (the septic from rest to a = amax with dq = 0 peaks at the end, a = af, however
    // short; found by fuzz/fuzz_planners.cpp) rounds to either side of it, and a bisection
    // on that noise ran T down to a denormal that overflowed the coefficients
    if (limit_ratio(solve(degree, r, tc * 1e-12), lim) <= 1 + 1e-9) return -1;
    hi = lo;
    lo = 0;
    found = true;
  }
  for (int i = 0; i < 218 && !found; ++i) {  // 1.1^218 ~ 1e9
    hi = lo * 1.1;
    found = feasible(hi);
    if (!found) lo = hi;
  }
  if (!found) return std::nan("");
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (feasible(mid)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

}  // namespace

Result<double> polynomial_min_duration(int degree, const AxisRequest& request) {
  auto checked = validate(request);
  if (!checked) return checked.error();
  const AxisRequest& r = *checked;
  if (auto e = check_request(degree, r)) return *e;
  if (!r.limits.vmax && !r.limits.amax && !r.limits.jmax) {
    return Error{std::string("duration: required for the ") + family_name(degree) +
                 " polynomial unless a limit (vmax, amax or jmax) is given"};
  }
  const double t = min_duration_unchecked(degree, r);
  if (t < 0) {
    return Error{std::string("limits: vmax/amax/jmax do not bound the ") + family_name(degree) +
                 " polynomial's duration from below here (its peaks stay within them however short the move); "
                 "give amax or jmax, or a duration"};
  }
  if (std::isnan(t)) {
    return Error{std::string("limits: no duration up to 1e6 times the move's time scale keeps the ") +
                 family_name(degree) + " polynomial within vmax/amax/jmax for these boundary conditions"};
  }
  return t;
}

Result<Profile> plan_polynomial(int degree, const AxisRequest& request) {
  auto checked = validate(request);
  if (!checked) return checked.error();
  const AxisRequest& r = *checked;
  if (auto e = check_request(degree, r)) return *e;
  if (!r.duration) {
    auto t = polynomial_min_duration(degree, r);
    if (!t) return t.error();
    Profile p = solve(degree, r, *t);
    // c_k = b_k / T^k: a last guard that no minimum so short that T^k underflows gets out
    for (double c : p.segments().front().c) {
      if (!std::isfinite(c)) {
        return Error{std::string("limits: the ") + family_name(degree) + " polynomial's minimum duration (" +
                     format_minimum(*t) + " s) is too short to represent its coefficients; give a duration"};
      }
    }
    return p;
  }
  Profile p = solve(degree, r, *r.duration);
  // a fixed duration that breaks a given limit is an error that says the minimum
  if (limit_ratio(p, r.limits) > 1 + kLimitSlack) {
    const double t_min = min_duration_unchecked(degree, r);
    return invalid("duration", *r.duration,
                   std::string("the ") + family_name(degree) + " polynomial exceeds vmax/amax/jmax; " +
                       (std::isnan(t_min) || t_min < 0 ? std::string("no duration satisfies them")
                                                       : "the minimum is " + format_minimum(t_min) + " s"));
  }
  return p;
}

std::vector<double> polynomial_coefficients(const Profile& p, int degree) {
  const Segment& s = p.segments().front();
  return std::vector<double>(s.c.begin(), s.c.begin() + degree + 1);
}

}  // namespace trajsim::planners
