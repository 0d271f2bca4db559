// Jerk-limited moves between arbitrary states (see scurve_general.hpp for the profile cases).
//
// Everything is solved in normalized units, where amax = jmax = 1: time in amax/jmax [s],
// acceleration in amax, velocity in amax^2/jmax, position in amax^3/jmax^2. The equations
// below are written there (J = A = 1); the phases are scaled back when the profile is built.
//
// Profiles without a cruise, in the direction s = +1 (s = -1 is the mirror image: states
// negated), are jerk +1 for t1, 0 for t2 at a = p1, -1 for t3, 0 for t4 at a = p2, +1 for
// t5, with p1 = a0 + t1, p2 = p1 - t3, af = p2 + t5. The velocity change over the profile is
//   vf - v0 = (p1^2 - a0^2)/2 + p1 t2 + (p1^2 - p2^2)/2 + p2 t4 + (af^2 - p2^2)/2.
// With t = t3 as the unknown, the position condition becomes (derived with sympy, multiplied
// out; checked against the worked examples in tests/planners/scurve_general_test.cpp):
//   none (t2 = t4 = 0): h = vf - v0 + (a0^2 - af^2)/2, p1 = (t + h/t)/2, p2 = (h/t - t)/2,
//     12 t^4 + 24 (2 v0 + 2 vf - a0^2 - af^2) t^2 - 16 (3 pd + 3 a0 v0 - 3 af vf - a0^3 + af^3) t
//       - 3 (2 v0 - 2 vf - a0^2 + af^2)^2 = 0
//   acc0 (p1 = 1, t4 = 0): p2 = 1 - t, t2 = t^2 - 2 t + vf - v0 + (a0^2 - af^2)/2,
//     12 t^4 - 24 t^3 + 12 (1 + 2 vf - af^2) t^2 + c0 = 0
//   acc1 (p2 = -1, t2 = 0): p1 = t - 1, t4 = t^2 - 2 t + v0 - vf + (af^2 - a0^2)/2,
//     12 t^4 - 24 t^3 + 12 (1 + 2 v0 - a0^2) t^2 + c1 = 0
//   acc0_acc1 (p1 = 1, p2 = -1, t3 = 2): t4 = t2 + v0 - vf + (af^2 - a0^2)/2, and in t2
//     24 t2^2 + 24 (3 + 2 v0 - a0^2) t2 + c2 = 0
// with c0, c1, c2 written out in none_acc_candidates(). pd = qf - q0 (after the brake).
#include "trajsim/planners/scurve_general.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "poly_roots.hpp"

namespace trajsim::planners {
namespace {

// the request in full, for the "please report" messages: every digit, to reproduce it
std::string request_text(const StateMove& m, const KinematicLimits& l) {
  std::string t;
  for (auto [name, v] : {std::pair{"q0", m.q0},
                         {"v0", m.v0},
                         {"a0", m.a0},
                         {"qf", m.qf},
                         {"vf", m.vf},
                         {"af", m.af},
                         {"vmax", l.vmax},
                         {"amax", l.amax},
                         {"jmax", l.jmax},
                         {"vmin", l.vmin},
                         {"amin", l.amin}}) {
    if (v == 0 && name[1] == 'm') continue;  // vmin, amin unset
    t += (t.empty() ? "" : " ");
    t += name;
    t += " ";
    t += format_number(v);
  }
  return t;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// Tolerances of the normalized solver (units amax = jmax = 1):
// a phase length this far below zero is rounding, taken as zero; relative to the profile's scale
constexpr double kNegativeTime = 1e-12;
// limits: a and v within their limits times 1 + kLimitTol; rounding of the closed forms only
constexpr double kLimitTol = 1e-12;
// end state: residual relative to the move's scale (a wrong root misses by far more)
constexpr double kEndTol = 1e-9;
// a start beyond a limit by more than this factor is refused (see plan_jerk_limited_into)
constexpr double kFarBeyond = 1e6;
// a lower limit more than this factor from the upper one, either way, is refused (see
// far_beyond_error)
constexpr double kAsymmetry = 1e3;
// two extremal durations this close (relative) are one profile found by two cases
constexpr double kSameDuration = 1e-10;

const char* const kJerkNames[7] = {"acc-jerk-in", "acc-const", "acc-jerk-out", "cruise",
                                   "dec-jerk-in", "dec-const", "dec-jerk-out"};
const char* const kBrakeNames[2] = {"brake", "brake-const"};

// the normalized problem (after the brake): start (v0, a0), target (vf, af), distance pd,
// limits -Vd <= v <= Vu and -Ad <= a <= Au (all four positive; Au = 1 as given, the
// mirror image swaps them)
struct Norm {
  double v0 = 0, a0 = 0, vf = 0, af = 0, pd = 0;
  double Vu = 0, Vd = 0, Au = 1, Ad = 1;
};

Norm mirrored(const Norm& n) { return {-n.v0, -n.a0, -n.vf, -n.af, -n.pd, n.Vd, n.Vu, n.Ad, n.Au}; }

// seven phases of the normalized profile: lengths and jerks (+-1 or 0)
// (no default member initializers: every use writes all fourteen before reading, and the
// zeroing of the candidate arrays was the largest cost of a plan)
struct Seven {
  std::array<double, 7> t;
  std::array<double, 7> j;
  double total;
};

// velocity change from (v, a) to (w, b) in the least time under -Ad <= a <= Au, |j| <= 1:
// jerk +1, 0 (at a = Au), -1 up to a peak p = sqrt(w - v + (a^2 + b^2)/2) >= max(a, b), or
// the mirror image down to a valley (at most Ad deep); the faster of the two valid ones.
// Writes three phases.
bool velocity_change(const Norm& n, double v, double a, double w, double b, double* t, double* j) {
  const double dv = w - v, s2 = 0.5 * (a * a + b * b);
  double best = kInf;
  for (int sign : {1, -1}) {
    const double x = sign * dv + s2;  // p^2 of this pattern, in its own orientation
    if (x < -kNegativeTime * (std::abs(dv) + s2)) continue;
    const double p = std::sqrt(std::max(0.0, x));
    const double as = sign * a, bs = sign * b;  // start and end acceleration, oriented
    // (rounding only: a pattern just outside its range would miss w by the square of the gap)
    if (p < std::max(as, bs) - 1e-14 * (p + std::abs(as) + std::abs(bs))) continue;
    const double L = sign > 0 ? n.Au : n.Ad;  // the plateau's limit in this orientation
    double t1, t2, t3;
    if (p <= L) {
      t1 = p - as;
      t2 = 0;
      t3 = p - bs;
    } else {
      t1 = L - as;
      t2 = (x - L * L) / L;  // (L^2 - as^2)/2 + L t2 + (L^2 - bs^2)/2 = sign dv
      t3 = L - bs;
    }
    t1 = std::max(0.0, t1);
    t3 = std::max(0.0, t3);
    const double total = t1 + t2 + t3;
    if (total < best) {
      best = total;
      t[0] = t1;
      t[1] = t2;
      t[2] = t3;
      j[0] = sign;
      j[1] = 0;
      j[2] = -sign;
    }
  }
  return best < kInf;
}

// integrates a normalized profile and checks it: phase lengths >= 0, -Ad <= a <= Au,
// -Vd <= v <= Vu (also inside the phases, where a crosses zero), and the end state. Negative lengths by
// rounding are set to zero.
bool valid(Seven& s, const Norm& n) {
  double scale_t = 0;
  for (double x : s.t) scale_t += std::abs(x);
  for (double& x : s.t) {
    if (!(x > 0)) {
      if (x < -kNegativeTime * scale_t) return false;
      x = 0;  // (also -0: a phase table printing "-0")
    }
  }
  // rounding of the velocities in play (a braked start may be far beyond the limits)
  const double vtol = std::max({n.Vu, n.Vd, std::abs(n.v0), std::abs(n.vf)}) * kLimitTol;
  const double a_hi = n.Au * (1 + kLimitTol), a_lo = -n.Ad * (1 + kLimitTol);
  // v may be beyond a limit only on the side where the start (a brake's end) is, and only
  // come back from there: the allowance shrinks with it, and is gone once v is inside
  double over = std::max(0.0, n.v0 - n.Vu), under = std::max(0.0, -n.v0 - n.Vd);
  auto velocity_ok = [&](double vv) {
    const double e_over = vv - n.Vu, e_under = -vv - n.Vd;
    if (e_over <= vtol && e_under <= vtol) {
      over = under = 0;
      return true;
    }
    if (e_over > over + vtol || e_under > under + vtol) return false;
    over = std::max(0.0, e_over);
    under = std::max(0.0, e_under);
    return true;
  };
  double p = 0, v = n.v0, a = n.a0, total = 0;
  // (the velocities the profile has, not vmax: a move far below vmax is measured by its own)
  double a_peak = std::max(std::abs(n.a0), std::abs(n.af)), v_peak = std::max(std::abs(n.v0), std::abs(n.vf));
  for (int k = 0; k < 7; ++k) {
    const double t = s.t[k], j = s.j[k];
    if (t == 0) continue;
    // the cruise holds a = 0 exactly, as build_into makes it (the rounding residue of the
    // phases before it, over a long cruise, drifted v past the tolerance: a braked start
    // 185 units away, cruising 1192 time units)
    if (k == 3 && j == 0 && std::abs(a) <= 1e-9) a = 0;
    const double a1 = a + j * t;
    // velocity extremum inside the phase
    if (j != 0 && (a < 0) != (a1 < 0) && a != 0 && a1 != 0) {
      if (!velocity_ok(v - a * a / (2 * j))) return false;
    }
    p += t * (v + t * (a / 2 + t * j / 6));
    v += t * (a + t * j / 2);
    a = a1;
    total += t;
    if (a > a_hi || a < a_lo || !velocity_ok(v)) return false;
    a_peak = std::max(a_peak, std::abs(a));
    v_peak = std::max(v_peak, std::abs(v));
  }
  // relative to the profile's own scales (no absolute floor: with amax^2/jmax far from vmax
  // the normalized numbers are tiny, and an absolute tolerance accepted anything)
  const double ps = std::max(std::abs(n.pd), v_peak * total);
  if (std::abs(a - n.af) > kEndTol * a_peak || std::abs(v - n.vf) > kEndTol * v_peak ||
      std::abs(p - n.pd) > kEndTol * ps) {
    return false;
  }
  s.total = total;
  return true;
}

// what one direction of step one found: up to 12 candidates
struct Candidates {
  std::array<Seven, 16> c;
  std::array<int, 16> dir;
  int n = 0;
  void add(const Seven& s, int d) {
    if (n < static_cast<int>(c.size())) {
      c[n] = s;
      dir[n++] = d;
    }
  }
};

// the cruise profile at v = Vu (direction +1): velocity change, cruise, velocity change
void cruise_candidate(const Norm& n, int dir, Candidates& out) {
  Seven s;
  if (!velocity_change(n, n.v0, n.a0, n.Vu, 0, &s.t[0], &s.j[0])) return;
  if (!velocity_change(n, n.Vu, 0, n.vf, n.af, &s.t[4], &s.j[4])) return;
  // displacement of the two velocity changes
  double p = 0, v = n.v0, a = n.a0;
  for (int k = 0; k < 7; ++k) {
    if (k == 3) continue;
    const double t = s.t[k], j = s.j[k];
    p += t * (v + t * (a / 2 + t * j / 6));
    v += t * (a + t * j / 2);
    a += j * t;
    if (k == 2) {
      v = n.Vu;  // the cruise starts exactly at Vu, a = 0
      a = 0;
    }
  }
  s.t[3] = (n.pd - p) / n.Vu;
  s.j[3] = 0;
  if (s.t[3] < 0) return;
  if (valid(s, n)) out.add(s, dir);
}

// the roots of the quartic c on [0, hi] whose derivative's real roots in (0, hi) are
// crit[0..nc-1] (any order): the knots of detail::roots_between
void quartic_roots(const double* c, double lo, double hi, double* crit, int nc, detail::RootList& out) {
  if (!(lo <= hi)) return;
  // (insertion sort of at most three)
  for (int i = 1; i < nc; ++i) {
    for (int k = i; k > 0 && crit[k] < crit[k - 1]; --k) std::swap(crit[k], crit[k - 1]);
  }
  double knots[5];
  int n = 0;
  knots[n++] = lo;
  for (int i = 0; i < nc; ++i) {
    if (crit[i] > lo && crit[i] < hi) knots[n++] = crit[i];
  }
  knots[n++] = hi;
  detail::roots_between(c, 4, knots, n, out);
}

// the real cube root of a: an estimate from the exponent's bits (within 4 %), then three
// Halley steps y (y^3 + 2a) / (2 y^3 + a), each tripling the correct digits (4e-2, 6e-5,
// 2e-13, rounding): a fifth of libm's cbrt here, whose exactness the Newton step after it
// does not need. Outside [1e-300, 1e300], and for 0, libm's.
inline double fast_cbrt(double a) {
  const double m = std::abs(a);
  if (!(m >= 1e-300 && m <= 1e300)) return std::cbrt(a);
  std::uint64_t bits;
  std::memcpy(&bits, &m, sizeof bits);
  // the exponent divided by three: (bits - bias) / 3 + bias, in the integer representation
  bits = bits / 3 + 0x2A9F7893782DA1CEull;
  double y;
  std::memcpy(&y, &bits, sizeof y);
  for (int i = 0; i < 3; ++i) {
    const double y3 = y * y * y;
    y *= (y3 + 2 * m) / (2 * y3 + m);
  }
  return std::copysign(y, a);
}

// the real roots of x^3 + p x + q (a depressed cubic), refined by a Newton step each
int depressed_cubic_roots(double p, double q, double* x) {
  int n = 0;
  const double disc = q * q / 4 + p * p * p / 27;
  if (disc > 0) {
    const double sq = std::sqrt(disc);
    // Cardano, the sum of the two real cube roots without cancellation
    const double u = fast_cbrt(-q / 2 - std::copysign(sq, q));
    x[n++] = u != 0 ? u - p / (3 * u) : 0.0;
  } else if (p < 0) {
    // three real roots: the largest in trigonometric form, the other two from the quadratic
    // left after dividing it out, x^2 + r x + (r^2 + p) = 0 (one cos instead of three)
    const double m = 2 * std::sqrt(-p / 3);
    const double arg = std::clamp(3 * q / (p * m), -1.0, 1.0);
    const double r = m * std::cos(std::acos(arg) / 3);
    x[n++] = r;
    const double disc2 = std::max(0.0, -3 * r * r - 4 * p);
    const double sq = std::sqrt(disc2);
    const double big = -0.5 * (r + std::copysign(sq, r));  // cancellation-free pair
    x[n++] = big;
    x[n++] = big != 0 ? (r * r + p) / big : 0.0;
  } else {
    x[n++] = 0;
  }
  for (int i = 0; i < n; ++i) {
    const double f = x[i] * (x[i] * x[i] + p) + q, d = 3 * x[i] * x[i] + p;
    if (d != 0) x[i] -= f / d;
  }
  return n;
}

// the real roots of t (2 t^2 - 3 A t + k): the critical points of the acc0/acc1 quartics
int acc_critical_points(double A, double k, double* x) {
  int n = 0;
  x[n++] = 0;
  const double disc = 9 * A * A - 8 * k;
  if (disc >= 0) {
    const double sq = std::sqrt(disc);
    x[n++] = (3 * A + sq) / 4;
    x[n++] = 2 * k / (3 * A + sq);  // (3 A - sq)/4 without cancellation
  }
  return n;
}

// [lo, hi] narrowed to the side of the gap (below, above) it reaches: a search interval
// that lies on one side of the gap keeps only that side; one on neither side becomes empty
// (lo > hi); one on both is kept whole
inline void outside_gap(double below, double above, double& lo, double& hi) {
  if (above > hi) hi = std::min(hi, below);
  if (below < lo) lo = std::max(lo, above);
}

// the profiles without a cruise (direction +1): none, acc0, acc1, acc0_acc1
void none_acc_candidates(const Norm& n, int dir, Candidates& out) {
  const double v0 = n.v0, a0 = n.a0, vf = n.vf, af = n.af, pd = n.pd, A1 = n.Au, A2 = n.Ad;
  const double a02 = a0 * a0, af2 = af * af, a03 = a02 * a0, af3 = af2 * af, a04 = a02 * a02, af4 = af2 * af2;
  const double h = vf - v0 + 0.5 * (a02 - af2);
  // the part of the acc0, acc1 and acc0_acc1 constant terms without the limits
  const double c_free = -3 * a04 + 3 * af4 + 12 * a02 * v0 - 12 * af2 * vf - 12 * v0 * v0 + 12 * vf * vf;
  // jerk pattern +1, 0, -1, (cruise 0), (-1 merged into t3: 0), 0, +1
  auto make = [&](double t1, double t2, double t3, double t4, double t5) {
    Seven s;
    s.t = {t1, t2, t3, 0, 0, t4, t5};
    s.j = {1, 0, -1, 0, -1, 0, 1};
    if (valid(s, n)) out.add(s, dir);
  };
  detail::RootList roots;
  // t3 = p1 - p2 <= Au + Ad
  const double tmax = (A1 + A2) * (1 + 1e-9);
  // none: the peaks p1 = (t + h/t)/2 <= Au and p2 = (h/t - t)/2 >= -Ad bound t > 0 to where
  // t^2 - 2 Au t + h <= 0 and t^2 - 2 Ad t - h <= 0 (widened by 1e-9 against rounding; the
  // lower roots without cancellation); no such t, no quartic to solve
  const double du = A1 * A1 - h, dd = A2 * A2 + h, widen = 1e-9 * (A1 + A2);
  const double su = std::sqrt(std::max(0.0, du)), sd = std::sqrt(std::max(0.0, dd));
  if (du >= -widen * A1 && dd >= -widen * A2) {
    const double t_lo = std::max({0.0, a0 - af, h / (A1 + su), -h / (A2 + sd)}) - widen;
    const double t_hi = std::min({tmax, A1 + su, A2 + sd}) + widen;
    const double e = 2 * v0 - 2 * vf - a02 + af2;
    const double c[5] = {-3 * e * e, -16 * (3 * pd + 3 * a0 * v0 - 3 * af * vf - a03 + af3),
                         24 * (2 * v0 + 2 * vf - a02 - af2), 0, 12};
    // c' = 48 t^3 + 2 c[2] t + c[1]: a depressed cubic
    double crit[3];
    const int nc = depressed_cubic_roots(c[2] / 24, c[1] / 48, crit);
    // (t = p1 - p2 >= a0 - af: p1 >= a0, p2 <= af)
    quartic_roots(c, std::max(0.0, t_lo), t_hi, crit, nc, roots);
    for (int i = 0; i < roots.n; ++i) {
      const double t = roots.x[i];
      if (!(t > 0)) continue;
      const double p1 = 0.5 * (t + h / t), p2 = 0.5 * (h / t - t);
      make(p1 - a0, 0, t, 0, af - p2);
    }
  }
  roots.n = 0;
  {  // acc0: p1 = Au
    const double c0 = c_free + A1 * (8 * a03 - 24 * a0 * v0 - 8 * af3 + 24 * af * vf - 24 * pd) +
                      A1 * A1 * (6 * af2 - 6 * a02 + 12 * v0 - 12 * vf);
    const double c[5] = {c0, 0, 12 * (A1 * A1 + 2 * vf - af2), -24 * A1, 12};
    // c' = 24 t (2 t^2 - 3 Au t + k), k = c[2]/12
    double crit[3];
    const int nc = acc_critical_points(A1, c[2] / 12, crit);
    // t5 = af - Au + t >= 0; t2 >= 0 where t^2 - 2 Au t + h >= 0, outside (h/(Au + su), Au + su)
    // when du > 0: a piece of [lo, tmax] on neither side of it is not searched
    double lo = std::max(0.0, A1 - af - 1e-9), hi = tmax;
    if (du > 0) outside_gap(h / (A1 + su) + widen, A1 + su - widen, lo, hi);
    quartic_roots(c, lo, hi, crit, nc, roots);
    for (int i = 0; i < roots.n; ++i) {
      const double t = roots.x[i];
      make(A1 - a0, (t * t - 2 * A1 * t + h) / A1, t, 0, af - (A1 - t));
    }
  }
  roots.n = 0;
  {  // acc1: p2 = -Ad
    const double c1 = -c_free + A2 * (8 * a03 - 24 * a0 * v0 - 8 * af3 + 24 * af * vf - 24 * pd) +
                      A2 * A2 * (6 * a02 - 6 * af2 - 12 * v0 + 12 * vf);
    const double c[5] = {c1, 0, 12 * (A2 * A2 + 2 * v0 - a02), -24 * A2, 12};
    double crit[3];
    const int nc = acc_critical_points(A2, c[2] / 12, crit);
    // t1 = t - Ad - a0 >= 0; t4 >= 0 where t^2 - 2 Ad t - h >= 0, outside (-h/(Ad + sd), Ad + sd)
    // when dd > 0 (as for acc0)
    double lo = std::max(0.0, A2 + a0 - 1e-9), hi = tmax;
    if (dd > 0) outside_gap(-h / (A2 + sd) + widen, A2 + sd - widen, lo, hi);
    quartic_roots(c, lo, hi, crit, nc, roots);
    for (int i = 0; i < roots.n; ++i) {
      const double t = roots.x[i];
      make(t - A2 - a0, 0, t, (t * t - 2 * A2 * t - h) / A2, af + A2);
    }
  }
  roots.n = 0;
  {  // acc0_acc1: p1 = Au, p2 = -Ad
    const double A12 = A1 + A2;
    const double c2 = -c_free + 12 * A1 * A1 * A12 * A12 + A1 * (A1 + 2 * A2) * (24 * v0 - 12 * a02) +
                      A2 * (8 * a03 - 24 * a0 * v0 - 8 * af3 + 24 * af * vf - 24 * pd) +
                      A2 * A2 * (12 * v0 + 12 * vf - 6 * a02 - 6 * af2);
    const double c[3] = {c2, 12 * A12 * (2 * A1 * A1 + A1 * A2 - a02 + 2 * v0), 12 * A1 * A12};
    detail::roots_in(c, 2, 0, kInf, roots);
    for (int i = 0; i < roots.n; ++i) {
      const double t2 = roots.x[i];
      make(A1 - a0, t2, A12, (A1 * A1 - A2 * A2 + A1 * t2 - h) / A2, af + A2);
    }
  }
}

void candidates_one_direction(const Norm& n, int dir, Candidates& out) {
  cruise_candidate(n, dir, out);
  none_acc_candidates(n, dir, out);
}

// the brake (normalized, at most two phases), Ruckig's: full jerk toward the limit until
// the acceleration is at its limit or the velocity back at its limit, then full
// acceleration until the velocity is.
struct Brake {
  double t[2] = {0, 0};
  double j[2] = {0, 0};
  double a_hold = 0;  // the acceleration the second phase holds
};

// velocity too high (or about to be): jerk -1 to a = -Ad unless v reaches Vu first (or the
// point from which bringing a back to 0 would end at -Vd), then hold -Ad
void velocity_brake(const Norm& n, double v0, double a0, Brake& b) {
  b.j[0] = -1;
  const double t_amin = a0 + n.Ad;
  const double t_vmax = a0 + std::sqrt(std::max(0.0, a0 * a0 + 2 * (v0 - n.Vu)));
  const double t_vmin = a0 + std::sqrt(std::max(0.0, a0 * a0 / 2 + (v0 + n.Vd)));
  const double t_v = std::min(t_vmax, t_vmin);
  if (t_amin < t_v) {
    const double v_amin = v0 + t_amin * (a0 - t_amin / 2);
    b.t[0] = std::max(0.0, t_amin);
    // held until v = Vu, or until the jerk back to a = 0 would end at -Vd
    b.t[1] = std::max(0.0, std::min((v_amin - n.Vu) / n.Ad, (v_amin + n.Vd) / n.Ad - n.Ad / 2));
    b.a_hold = -n.Ad;
  } else {
    b.t[0] = std::max(0.0, t_v);
  }
}

// acceleration above Au: jerk -1 to a = Au (or a velocity brake when v will overshoot Vu)
void acceleration_brake(const Norm& n, double v0, double a0, Brake& b) {
  const double t_amax = a0 - n.Au;
  const double v_amax = v0 + t_amax * (a0 - t_amax / 2);
  const double v_azero = v0 + a0 * a0 / 2;
  if (v_azero > n.Vu) {
    velocity_brake(n, v0, a0, b);
    return;
  }
  b.j[0] = -1;
  b.t[0] = t_amax;
  if (v_amax < -n.Vd) {
    // still far below -Vd at a = Au: hold a = Au until v is back (not past the point where
    // the final jerk-down would overshoot Vu)
    b.t[1] = std::max(0.0, std::min((-n.Vd - v_amax) / n.Au, (n.Vu - v_amax) / n.Au - n.Au / 2));
    b.a_hold = n.Au;
  }
}

// the brake of the start (v0, a0) of n
Brake brake_for(const Norm& n) {
  const double v0 = n.v0, a0 = n.a0;
  Brake b;
  auto mirror = [](Brake m) {
    for (double& x : m.j) x = -x;
    m.a_hold = -m.a_hold;
    return m;
  };
  if (a0 > n.Au) {
    acceleration_brake(n, v0, a0, b);
  } else if (a0 < -n.Ad) {
    acceleration_brake(mirrored(n), -v0, -a0, b);
    b = mirror(b);
  } else if ((v0 > n.Vu && v0 - a0 * a0 / 2 > -n.Vd) || (a0 > 0 && v0 + a0 * a0 / 2 > n.Vu)) {
    velocity_brake(n, v0, a0, b);
  } else if ((v0 < -n.Vd && v0 + a0 * a0 / 2 < n.Vu) || (a0 < 0 && v0 - a0 * a0 / 2 < -n.Vd)) {
    velocity_brake(mirrored(n), -v0, -a0, b);
    b = mirror(b);
  }
  return b;
}

// the scales of the normalization
struct Units {
  double t = 1, a = 1, v = 1, p = 1, j = 1;
};

Units units_of(const KinematicLimits& l) {
  Units u;
  u.j = l.jmax;
  u.a = l.amax;
  u.t = l.amax / l.jmax;
  u.v = l.amax * u.t;
  u.p = u.v * u.t;
  return u;
}

// state after dt [s] at constant jerk j
State advance(const State& s, double j, double dt) {
  return {s.q + dt * (s.v + dt * (s.a / 2 + dt * j / 6)), s.v + dt * (s.a + dt * j / 2), s.a + dt * j, j};
}

// the physical profile: brake phases, then the seven phases (normalized lengths and jerks)
void build_into(const StateMove& m, const Units& u, const Brake& br, const Seven& s, PhaseProfile& p) {
  p.start[0] = 0;
  State cur{m.q0, m.v0, m.a0, 0};
  int k = 0;
  auto push = [&](double t_norm, double j_norm) {
    p.t[k] = t_norm * u.t;
    p.j[k] = j_norm * u.j;
    cur.j = p.j[k];
    p.b[k] = cur;
    p.start[k + 1] = p.start[k] + p.t[k];
    cur = advance(cur, p.j[k], p.t[k]);
    ++k;
  };
  if (br.t[0] > 0 || br.t[1] > 0) {
    push(br.t[0], br.j[0]);
    if (br.t[1] > 0) {
      cur.a = br.a_hold * u.a;  // the hold starts exactly at the limit
      push(br.t[1], 0);
    }
    p.brake_phases = k;
  }
  for (int i = 0; i < 7; ++i) {
    // the cruise holds a = 0 exactly: the rounding residue of the phases before it, over a
    // long cruise, would drift the velocity (found by fuzz_planners: a 1e24 s cruise)
    if (i == 3 && s.j[3] == 0 && s.t[3] > 0 && std::abs(cur.a) <= 1e-9 * u.a) cur.a = 0;
    push(s.t[i], s.j[i]);
  }
  p.count = k;
  p.brake_phases = (br.t[0] > 0 || br.t[1] > 0) ? p.brake_phases : 0;
  cur.j = 0;
  p.b[k] = cur;
}

// the normalized problem after the brake, or the error for a target outside the limits
struct Prepared {
  Units u;
  Norm n;
  Brake br;
  double t_brake = 0;  // [s]
};

// "vmax = 2" for symmetric limits, "[vmin, vmax] = [-1, 2]" for asymmetric ones
// (appended piece by piece: GCC 12 warns, -Wstringop-overflow, on chained operator+)
std::string limits_text(char name, double lo, double hi, bool symmetric) {
  std::string s;
  if (symmetric) {
    s.push_back(name);
    s.append("max = ");
  } else {
    s.append("[");
    s.push_back(name);
    s.append("min, ");
    s.push_back(name);
    s.append("max] = [");
    s.append(format_number(lo));
    s.append(", ");
  }
  s.append(format_number(hi));
  if (!symmetric) s.append("]");
  return s;
}

// kept in JerkLimitedPlan::prepared for the fits
static_assert(std::is_trivially_copyable_v<Prepared> &&
              sizeof(Prepared) == sizeof(std::declval<JerkLimitedPlan>().prepared));

std::optional<Error> target_error(const StateMove& m, const KinematicLimits& l) {
  const double vlo = l.v_lower(), alo = l.a_lower();
  const bool vsym = vlo == -l.vmax, asym = alo == -l.amax;
  const char* beyond_v = vsym ? "exceeds " : "outside ";
  const char* beyond_a = asym ? "exceeds " : "outside ";
  if (m.vf > l.vmax || m.vf < vlo) return invalid("vf", m.vf, beyond_v + limits_text('v', vlo, l.vmax, vsym));
  if (m.af > l.amax || m.af < alo) return invalid("af", m.af, beyond_a + limits_text('a', alo, l.amax, asym));
  // reachable within the velocity limits: the velocity before a target acceleration af is
  // vf - af|af|/(2 jmax)
  const double v_before = m.vf - m.af * std::abs(m.af) / (2 * l.jmax);
  if (v_before > l.vmax || v_before < vlo) {
    return invalid("af", m.af,
                   "the target cannot be reached within " + limits_text('v', vlo, l.vmax, vsym) +
                       " (the velocity before it, vf - af|af|/(2 jmax) = " + format_number(v_before) + ", " +
                       (vsym ? "exceeds it)" : "is outside)"));
  }
  return std::nullopt;
}

Prepared prepare(const StateMove& m, const KinematicLimits& l) {
  Prepared pr;
  pr.u = units_of(l);
  const Units& u = pr.u;
  Norm& n = pr.n;
  n.Vu = l.vmax / u.v;
  n.Vd = -l.v_lower() / u.v;
  n.Au = 1;
  n.Ad = -l.a_lower() / u.a;
  n.v0 = m.v0 / u.v;
  n.a0 = m.a0 / u.a;
  n.vf = m.vf / u.v;
  n.af = m.af / u.a;
  n.pd = (m.qf - m.q0) / u.p;
  // the brake, and the state it leaves (clamped to the limits it reaches, against rounding)
  pr.br = brake_for(n);
  const Brake& br = pr.br;
  double p = 0, v = n.v0, a = n.a0;
  for (int k = 0; k < 2; ++k) {
    const double t = br.t[k], j = br.j[k];
    if (k == 1 && t > 0) a = br.a_hold;
    p += t * (v + t * (a / 2 + t * j / 6));
    v += t * (a + t * j / 2);
    a += j * t;
  }
  n.pd -= p;
  // a brake may end above vmax with the acceleration taking it back down (when the velocity
  // band is too narrow to reach vmax without overshooting vmin); only rounding is clamped
  if (std::abs(v - n.Vu) <= kLimitTol * n.Vu) v = std::min(v, n.Vu);
  if (std::abs(v + n.Vd) <= kLimitTol * n.Vd) v = std::max(v, -n.Vd);
  n.v0 = v;
  n.a0 = std::clamp(a, -n.Ad, n.Au);
  pr.t_brake = (br.t[0] + br.t[1]) * u.t;
  return pr;
}

// ---- fitting to a duration (normalized; Tn the time after the brake) ----

// a fitted candidate: valid, and of the duration asked for
bool fits(Seven& s, const Norm& n, double Tn) { return valid(s, n) && std::abs(s.total - Tn) <= kEndTol * Tn; }

// displacement residual of the cruise at w: the two time-optimal velocity changes and a
// cruise for the rest of Tn (negative when they take longer than Tn: continued for the
// bracketing, rejected by fits())
double cruise_residual(const Norm& n, double Tn, double w, Seven& s) {
  if (!velocity_change(n, n.v0, n.a0, w, 0, &s.t[0], &s.j[0]) ||
      !velocity_change(n, w, 0, n.vf, n.af, &s.t[4], &s.j[4])) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double p = 0, v = n.v0, a = n.a0, t12 = 0;
  for (int k = 0; k < 7; ++k) {
    if (k == 3) continue;
    const double t = s.t[k], j = s.j[k];
    p += t * (v + t * (a / 2 + t * j / 6));
    v += t * (a + t * j / 2);
    a += j * t;
    t12 += t;
    if (k == 2) {
      v = w;
      a = 0;
    }
  }
  s.t[3] = Tn - t12;
  s.j[3] = 0;
  return p + w * s.t[3] - n.pd;
}

// a position residual this small is a root: 1e-5 of what fits() accepts at the end state
double residual_tol(const Norm& n, double Tn) {
  return 1e-14 * (std::abs(n.pd) + (std::abs(n.v0) + std::abs(n.vf) + std::max(n.Vu, n.Vd)) * Tn);
}

// the root of g on [lo, hi] (g(lo) = glo and g(hi) = ghi of opposite signs) by the
// Anderson-Bjorck variant of regula falsi, which converges superlinearly and keeps the
// bracket: done when
// |g| <= tol or the bracket is down to rounding; NaN inside the bracket stops it where it is
template <class G>
double bracketed_root(G g, double lo, double hi, double glo, double ghi, double tol) {
  if (std::abs(glo) <= tol) return lo;
  if (std::abs(ghi) <= tol) return hi;
  int side = 0;
  for (int it = 0; it < 100; ++it) {
    double x = (lo * ghi - hi * glo) / (ghi - glo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    if (x <= lo || x >= hi) break;
    const double gx = g(x);
    if (std::isnan(gx)) break;
    if (std::abs(gx) <= tol) return x;
    // Anderson-Bjorck: the end kept twice in a row has its value scaled by 1 - g(x)/g(old),
    // or halved (Illinois) when that is not positive
    if ((gx < 0) == (glo < 0)) {
      if (side == -1) {
        const double m = 1 - gx / glo;
        ghi *= m > 0 ? m : 0.5;
      }
      lo = x;
      glo = gx;
      side = -1;
    } else {
      if (side == 1) {
        const double m = 1 - gx / ghi;
        glo *= m > 0 ? m : 0.5;
      }
      hi = x;
      ghi = gx;
      side = 1;
    }
    if (hi - lo <= 4e-16 * std::max(std::abs(lo), std::abs(hi))) break;
  }
  return std::abs(glo) <= std::abs(ghi) ? lo : hi;
}

// one time-optimal velocity change between (v, a) and (w, b), one of a and b zero, in
// closed form: its duration and displacement (the residual's inner loop; the phases
// themselves come from velocity_change at the root)
inline void change_time_distance(const Norm& n, double v, double a, double w, double b, double& T, double& D,
                                 double& P) {
  const double sigma = (w - v) >= 0.5 * (a * std::abs(a) + b * std::abs(b)) ? 1.0 : -1.0;
  const double as = sigma * a, bs = sigma * b;
  const double x = std::max(0.0, sigma * (w - v) + 0.5 * (as * as + bs * bs));
  const double p = std::sqrt(x), L = sigma > 0 ? n.Au : n.Ad;
  double t1, t2, t3, peak;
  if (p <= L) {
    t1 = std::max(0.0, p - as);
    t2 = 0;
    t3 = std::max(0.0, p - bs);
    peak = p;
  } else {
    t1 = L - as;
    t2 = (x - L * L) / L;
    t3 = L - bs;
    peak = L;
  }
  const double j = sigma, ap = sigma * peak;
  // phase 1 at jerk j from (v, a), phase 2 at a = ap, phase 3 at jerk -j
  double d = t1 * (v + t1 * (a / 2 + t1 * j / 6));
  double v1 = v + t1 * (a + t1 * j / 2);
  d += t2 * (v1 + t2 * ap / 2);
  v1 += t2 * ap;
  d += t3 * (v1 + t3 * (ap / 2 - t3 * j / 6));
  T = t1 + t2 + t3;
  D = d;
  P = peak;
}

// cruise_residual without the phases, and its derivative in w: with the cruise velocity w
// at one end of a velocity change, d(D - w T)/dw = P/2 - T, P the change's peak |a| (p, or
// the limit L on a plateau). (Unsaturated, ending at (w, 0) with jerk s: T = 2p - s a,
// dp/dw = s/(2p) and D = v t1 + a t1^2/2 + s t1^3/6 + w p - s p^3/6, so dD/dw = s w/p + p/2
// and dT/dw = s/p; on a plateau dT/dw = s/L and dD/dw = s w/L + L/2; the change starting
// from (w, 0) is the same by time reversal.) So the residual
//   g(w) = (D1 - w T1) + (D2 - w T2) + w Tn - pd   has   g'(w) = Tn - T1 - T2 + (P1 + P2)/2,
// the cruise time plus half the peaks: positive at every valid root.
inline double cruise_residual_fast(const Norm& n, double Tn, double w, double* dg = nullptr) {
  double T1, D1, P1, T2, D2, P2;
  change_time_distance(n, n.v0, n.a0, w, 0, T1, D1, P1);
  change_time_distance(n, w, 0, n.vf, n.af, T2, D2, P2);
  const double tc = Tn - T1 - T2;
  if (dg) *dg = tc + 0.5 * (P1 + P2);
  return D1 + D2 + w * tc - n.pd;
}

// the root of g on [lo, hi] (g(lo) = glo and g(hi) = ghi of opposite signs) by Newton
// steps from the secant's guess, each kept inside the bracket (the bracket's secant, or its
// middle, when a step leaves it); gd(x, &d) returns g(x) and writes g'(x). Done when
// |g| <= tol, or after a step of at most `last_step` (quadratic convergence: the next step
// would be of its square, below rounding; the caller checks the end state), or when the
// bracket is down to rounding; NaN stops it where it is.
template <class GD>
double newton_bracketed(GD gd, double lo, double hi, double glo, double ghi, double tol, double last_step) {
  if (std::abs(glo) <= tol) return lo;
  if (std::abs(ghi) <= tol) return hi;
  double x = (lo * ghi - hi * glo) / (ghi - glo);
  for (int it = 0; it < 100; ++it) {
    if (!(x > lo && x < hi)) x = (lo * ghi - hi * glo) / (ghi - glo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    if (x <= lo || x >= hi) break;
    double d = 0;
    const double gx = gd(x, &d);
    if (std::isnan(gx)) break;
    if (std::abs(gx) <= tol) return x;
    if ((gx < 0) == (glo < 0)) {
      lo = x;
      glo = gx;
    } else {
      hi = x;
      ghi = gx;
    }
    if (hi - lo <= 4e-16 * std::max(std::abs(lo), std::abs(hi))) break;
    const double next = d != 0 ? x - gx / d : lo - 1;  // (outside: the secant next)
    if (std::abs(next - x) <= last_step && next > lo && next < hi) return next;
    x = next;
  }
  return std::abs(glo) <= std::abs(ghi) ? lo : hi;
}

// a cruise at the velocity w in [-Vd, Vu] that makes Tn: the residual sampled on a grid and at
// the velocities where a velocity change switches its pattern (there the time and the
// displacement go like the square root of the distance to the switch: the bracket is then
// solved in u with w = switch +- u^2, where the residual is smooth), each sign change
// refined by bracketed_root
bool fit_cruise(const Norm& n, double Tn, int grid, Seven& out) {
  constexpr int kMaxGrid = 32;
  std::array<double, kMaxGrid + 4> w{};
  std::array<bool, kMaxGrid + 4> kink{};
  int nw = 0;
  for (int k = 0; k <= grid; ++k) w[nw++] = -n.Vd + (n.Vu + n.Vd) * k / grid;
  const double kinks[3] = {n.v0 + n.a0 * std::abs(n.a0) / 2, n.vf - n.af * std::abs(n.af) / 2, 0.0};
  for (int i = 0; i < 2; ++i) {
    if (kinks[i] > -n.Vd && kinks[i] < n.Vu) w[nw++] = kinks[i];
  }
  std::sort(w.begin(), w.begin() + nw);
  for (int k = 0; k < nw; ++k) {
    for (int i = 0; i < 2; ++i)
      kink[k] = kink[k] || std::abs(w[k] - kinks[i]) <= 1e-15 * (n.Vu + n.Vd + std::abs(kinks[i]));
  }
  Seven s;
  double g_prev = cruise_residual_fast(n, Tn, w[0]);
  for (int k = 1; k < nw; ++k) {
    const double gk = cruise_residual_fast(n, Tn, w[k]);
    if (std::isnan(g_prev) || std::isnan(gk) || !(g_prev == 0 || (g_prev < 0) != (gk < 0))) {
      g_prev = gk;
      continue;
    }
    // w(u) on [0, 1]: linear, or quadratic from the kink end
    const double wa = w[k - 1], wb = w[k];
    const int mode = kink[k - 1] ? 1 : (kink[k] ? 2 : 0);
    auto w_of = [&](double u) {
      if (mode == 1) return wa + (wb - wa) * u * u;
      if (mode == 2) return wb - (wb - wa) * (1 - u) * (1 - u);
      return wa + (wb - wa) * u;
    };
    auto dw_du = [&](double u) {
      if (mode == 1) return 2 * (wb - wa) * u;
      if (mode == 2) return 2 * (wb - wa) * (1 - u);
      return wb - wa;
    };
    auto g = [&](double u, double* d) {
      double dg_dw = 0;
      const double r = cruise_residual_fast(n, Tn, w_of(u), &dg_dw);
      *d = dg_dw * dw_du(u);
      return r;
    };
    const double root = newton_bracketed(g, 0.0, 1.0, g_prev, gk, residual_tol(n, Tn), 1e-9);
    cruise_residual(n, Tn, w_of(root), s);
    if (s.t[3] >= -kNegativeTime * Tn && fits(s, n, Tn)) {
      out = s;
      return true;
    }
    g_prev = gk;
  }
  return false;
}

// jerk +1, -1, +1 (direction +1) with plateaus of zero jerk below the limit: t1 at jerk +1
// up to p1, t2 at p1, t3 = y at jerk -1 down to p2, t4 at p2, t5 at jerk +1 up to af. The
// duration condition is t2 + 2 y + t4 = K = Tn - af + a0 and the velocity condition is linear
// in the plateau accelerations, which leaves one equation in y (sympy, written out below):
//   (a) no second plateau (t4 = 0, t2 = K - 2y): p1 = (h + y^2)/K and
//       3 y^2 (K - y)^2 + c = 0, i.e. y (K - y) = sqrt(-c/3);
//   (b) no first plateau (t2 = 0, t4 = K - 2y): p2 = (h - y^2)/K, the same equation;
//   (e) two equal plateaus (t2 = t4 = K/2 - y): p1 = h/K + y/2 and
//       3 K^2 y (K - y) + ce = 0;
//   (c) the first plateau at the upper limit (p1 = Au), the second free: a quadratic in y;
//   (d) the second plateau at the lower limit (p2 = -Ad), the first free: a quadratic in y;
// with h = vf - v0 + (a0^2 - af^2)/2 and c, ce as below.
bool fit_plateau_one_direction(const Norm& n, double Tn, Seven& out) {
  const double a0 = n.a0, v0 = n.v0, af = n.af, vf = n.vf, pd = n.pd, T = Tn;
  const double K = T - af + a0;
  const double h = vf - v0 + 0.5 * (a0 * a0 - af * af);
  auto attempt = [&](std::array<double, 7> t) {
    Seven s;
    s.t = t;
    s.j = {1, 0, -1, 0, -1, 0, 1};
    if (!fits(s, n, Tn)) return false;
    out = s;
    return true;
  };
  // y in [0, K] with y (K - y) = r: y = K/2 -+ sqrt(K^2/4 - r), the smaller root cancellation-free
  auto solve_product = [&](double r, double* y) {
    const double d = K * K / 4 - r;
    if (r < 0 || d < -1e-14 * K * K) return 0;
    const double sq = std::sqrt(std::max(0.0, d));
    y[0] = r / (K / 2 + sq);
    y[1] = K / 2 + sq;
    return 2;
  };
  if (K > 0) {
    const double a02 = a0 * a0, K2 = K * K;
    const double c = -3 * K2 * a02 + 3 * K2 * h + 6 * K2 * v0 + 2 * K * a02 * a0 - 3 * K * a02 * af - 6 * K * a0 * v0 +
                     K * af * af * af + 6 * K * af * h + 6 * K * af * v0 - 6 * K * pd - 3 * h * h;
    double y[2];
    const int ny = c <= 0 ? solve_product(std::sqrt(-c / 3), y) : 0;
    for (int i = 0; i < ny; ++i) {
      const double p1 = (h + y[i] * y[i]) / K;  // (a)
      if (attempt({p1 - a0, K - 2 * y[i], y[i], 0, 0, 0, af - p1 + y[i]})) return true;
      const double p2 = (h - y[i] * y[i]) / K;  // (b)
      if (attempt({p2 + y[i] - a0, 0, y[i], 0, 0, K - 2 * y[i], af - p2})) return true;
    }
    const double af2 = af * af;
    const double ce = -6 * K2 * a02 - 6 * K2 * af2 + 12 * K2 * v0 + 12 * K2 * vf + 8 * K * a02 * a0 - 24 * K * a0 * v0 -
                      8 * K * af2 * af + 24 * K * af * vf - 24 * K * pd - 3 * a02 * a02 + 6 * a02 * af2 +
                      12 * a02 * v0 - 12 * a02 * vf - 3 * af2 * af2 - 12 * af2 * v0 + 12 * af2 * vf - 12 * v0 * v0 +
                      24 * v0 * vf - 12 * vf * vf;
    const int ne = solve_product(-ce / (3 * K2), y);
    for (int i = 0; i < ne; ++i) {
      const double p1 = h / K + y[i] / 2, tp = K / 2 - y[i];  // (e)
      if (attempt({p1 - a0, tp, y[i], 0, 0, tp, af - p1 + y[i]})) return true;
    }
  }
  // (c) and (d), derived with sympy (Au = A1, Ad = A2), coefficients of y^0, y^1, y^2
  const double A1 = n.Au, A2 = n.Ad;
  double qc[3], qd[3];
  qc[0] = A1 * (-12 * A1 * af * af + af * (12 * af * af - 24 * vf)) +
          T * (-12 * A1 * A1 * T - 24 * A1 * v0 + A1 * (24 * A1 * af - 12 * af * af + 24 * vf) +
               a0 * (-24 * A1 * A1 + 12 * A1 * a0)) +
          a0 * (A1 * (24 * A1 * af - 12 * af * af + 24 * vf) +
                a0 * (A1 * (-12 * A1 - 12 * af) + a0 * (12 * A1 - 3 * a0) + 6 * af * af - 12 * vf)) +
          af * af * (-3 * af * af + 12 * vf) +
          v0 * (24 * A1 * af + a0 * (-24 * A1 + 12 * a0) - 12 * af * af - 12 * v0 + 24 * vf) - 12 * vf * vf;
  qc[1] = A1 * (-12 * A1 * af + 24 * af * af - 24 * vf) +
          T * (12 * A1 * T + A1 * (12 * A1 - 24 * af) + a0 * (24 * A1 - 12 * a0) + 24 * v0) +
          a0 * (A1 * (12 * A1 - 24 * af) + a0 * (-4 * a0 + 12 * af)) + af * (-8 * af * af + 24 * vf) - 24 * pd +
          v0 * (24 * A1 - 24 * af);
  qc[2] = -12 * A1 * T + 12 * A1 * af + a0 * (-12 * A1 + 6 * a0) - 6 * af * af - 12 * v0 + 12 * vf;
  qd[0] = A2 * (-12 * A2 * af * af + af * (-12 * af * af + 24 * vf)) +
          T * (-12 * A2 * A2 * T + 24 * A2 * v0 + A2 * (24 * A2 * af + 12 * af * af - 24 * vf) +
               a0 * (-24 * A2 * A2 - 12 * A2 * a0)) +
          a0 * (A2 * (24 * A2 * af + 12 * af * af - 24 * vf) +
                a0 * (A2 * (-12 * A2 + 12 * af) + a0 * (-12 * A2 - 3 * a0) + 6 * af * af - 12 * vf)) +
          af * af * (-3 * af * af + 12 * vf) +
          v0 * (-24 * A2 * af + a0 * (24 * A2 + 12 * a0) - 12 * af * af - 12 * v0 + 24 * vf) - 12 * vf * vf;
  qd[1] = A2 * (-12 * A2 * af + 24 * vf) +
          T * (12 * A2 * T + 24 * A2 * a0 + A2 * (12 * A2 - 24 * af) - 12 * af * af + 24 * vf) +
          a0 * (A2 * (12 * A2 - 24 * af) + a0 * (24 * A2 + 8 * a0) - 12 * af * af + 24 * vf) + 4 * af * af * af -
          24 * pd + v0 * (-24 * A2 - 24 * a0);
  qd[2] = -12 * A2 * T + 12 * A2 * af + a0 * (-12 * A2 - 6 * a0) + 6 * af * af + 12 * v0 - 12 * vf;
  detail::RootList roots;
  const double ymax = (A1 + A2) * (1 + 1e-9);
  detail::roots_in(qc, 2, 0, ymax, roots);
  for (int i = 0; i < roots.n; ++i) {  // (c)
    const double y = roots.x[i];
    if (!(y > 0)) continue;
    const double t2 = (-2 * A1 * T - 2 * A1 * a0 + 2 * A1 * af + 2 * T * y + a0 * a0 + 2 * a0 * y - af * af -
                       2 * af * y - 2 * v0 + 2 * vf - 2 * y * y) /
                      (2 * y);
    const double t4 = (2 * A1 * T + 2 * A1 * a0 - 2 * A1 * af - a0 * a0 + af * af + 2 * v0 - 2 * vf - 2 * y * y) /
                      (2 * y);
    if (attempt({A1 - a0, t2, y, 0, 0, t4, af - A1 + y})) return true;
  }
  roots.n = 0;
  detail::roots_in(qd, 2, 0, ymax, roots);
  for (int i = 0; i < roots.n; ++i) {  // (d)
    const double y = roots.x[i];
    if (!(y > 0)) continue;
    const double t2 = (2 * A2 * T + 2 * A2 * a0 - 2 * A2 * af + a0 * a0 - af * af - 2 * v0 + 2 * vf - 2 * y * y) /
                      (2 * y);
    const double t4 = (-2 * A2 * T - 2 * A2 * a0 + 2 * A2 * af + 2 * T * y - a0 * a0 + 2 * a0 * y + af * af -
                       2 * af * y + 2 * v0 - 2 * vf - 2 * y * y) /
                      (2 * y);
    if (attempt({y - A2 - a0, t2, y, 0, 0, t4, af + A2})) return true;
  }
  return false;
}

// the first fitting candidate among the roots of residual(x, s) on [lo, hi]: sampled on a
// grid, each sign change refined by bracketed_root (residual NaN: no profile at x)
template <class F>
bool sampled_fit(F residual, double lo, double hi, int grid, const Norm& n, double Tn, Seven& out) {
  Seven s;
  double x_prev = lo, g_prev = residual(x_prev, s);
  for (int k = 1; k <= grid; ++k) {
    const double xk = lo + (hi - lo) * k / grid, gk = residual(xk, s);
    if (!std::isnan(g_prev) && !std::isnan(gk) && (g_prev == 0 || (g_prev < 0) != (gk < 0))) {
      const double x = bracketed_root([&](double y) { return residual(y, s); }, x_prev, xk, g_prev, gk,
                                      residual_tol(n, Tn));
      residual(x, s);
      if (fits(s, n, Tn)) {
        out = s;
        return true;
      }
    }
    x_prev = xk;
    g_prev = gk;
  }
  return false;
}

// position residual of the phases in s (their lengths may be negative: continued for the
// bracketing, rejected by fits())
double position_residual(const Norm& n, const Seven& s) {
  double p = 0, v = n.v0, a = n.a0;
  for (int k = 0; k < 7; ++k) {
    const double t = s.t[k], j = s.j[k];
    p += t * (v + t * (a / 2 + t * j / 6));
    v += t * (a + t * j / 2);
    a += j * t;
  }
  return p - n.pd;
}

// Profiles whose plateau is not where the closed forms above put it (direction +1), each
// with one unknown sampled and solved on a bracket, the others from the duration and the velocity
// condition (a quadratic, both branches sigma = +-1):
//   jerk +1, -1, +1, -1 without plateaus (between an extremal profile of one direction and
//   one of the other): a0 -> p1 -> p2 -> p3 -> af with p1 - p2 + p3 = M = (Tn + a0 + af)/2
//   and p1^2 - p2^2 + p3^2 = G = vf - v0 + (a0^2 + af^2)/2, sampled over p2;
//   jerk -1 to a plateau p1 below a0, -1 for y, +1 to af (a start at the limit slowed down):
//   p1^2 + (Tn - a0 - af) p1 + (a0^2 + af^2)/2 + v0 - vf - y^2 = 0, sampled over y;
//   jerk +1 for p2 + y - a0, -1 for y, a plateau at p2, -1 to af (its mirror in time):
//   p2^2 - (Tn + a0 + af) p2 + (a0^2 + af^2)/2 - v0 + vf - y^2 = 0, sampled over y;
//   jerk +1, -1, +1, -1 with its first or last peak at the limit, held there (a start moving fast
//   toward the target that must slow down, dip and brake at the limit: between the cruise
//   fits, which end when the cruise shrinks to nothing, and the plateau fits), sampled over
//   the dip p2, or with both peaks held there, sampled over how the plateaus share their
//   time (derived below). (Missing until the via-point S-curve met them: 115 of 4,717,204
//   random fits found no profile before, 21 with the one-peak cases, 0 with all three.)
bool fit_other_one_direction(const Norm& n, double Tn, int grid, Seven& out) {
  const double a0 = n.a0, af = n.af, v0 = n.v0, vf = n.vf, A1 = n.Au, A2 = n.Ad;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int sigma : {1, -1}) {
    auto udud = [&](double p2, Seven& s) {
      const double M = 0.5 * (Tn + a0 + af), G = vf - v0 + 0.5 * (a0 * a0 + af * af);
      const double q = M + p2, disc = -q * q + 2 * p2 * p2 + 2 * G;
      if (disc < 0) return nan;
      const double p1 = 0.5 * (q + sigma * std::sqrt(disc)), p3 = q - p1;
      s.t = {p1 - a0, 0, p1 - p2, 0, p3 - p2, 0, p3 - af};
      s.j = {1, 0, -1, 0, 1, 0, -1};
      return position_residual(n, s);
    };
    if (sampled_fit(udud, -A2, A1, grid, n, Tn, out)) return true;
    auto slowed_start = [&](double y, Seven& s) {
      const double B = Tn - a0 - af, disc = B * B - 4 * (0.5 * (a0 * a0 + af * af) + v0 - vf - y * y);
      if (disc < 0) return nan;
      const double p1 = 0.5 * (-B + sigma * std::sqrt(disc));
      s.t = {a0 - p1, Tn - a0 - af + 2 * p1 - 2 * y, y, 0, 0, 0, af - p1 + y};
      s.j = {-1, 0, -1, 0, -1, 0, 1};
      return position_residual(n, s);
    };
    if (sampled_fit(slowed_start, 0, A1 + A2, grid, n, Tn, out)) return true;
    auto slowed_end = [&](double y, Seven& s) {
      const double B = Tn + a0 + af, disc = B * B - 4 * (0.5 * (a0 * a0 + af * af) - v0 + vf - y * y);
      if (disc < 0) return nan;
      const double p2 = 0.5 * (B + sigma * std::sqrt(disc));
      s.t = {p2 + y - a0, 0, y, 0, 0, Tn - 2 * p2 - 2 * y + a0 + af, p2 - af};
      s.j = {1, 0, -1, 0, -1, 0, -1};
      return position_residual(n, s);
    };
    if (sampled_fit(slowed_end, 0, A1 + A2, grid, n, Tn, out)) return true;
  }
  // the acceleration held at the limit Au next to a plateau below it, both on the same side of
  // the jerk's one switch: jerk +1 to Au, held, -1 for y down to p2 = Au - y, held, -1 on to
  // af; or, its mirror in time, +1 to p1 = Au - y, held, +1 for y up to Au, held, -1 to af.
  // In both the plateaus share S = Tn - 2 Au + a0 + af and the velocity condition
  //   Au^2 - (a0^2 + af^2)/2 + Au t_Au + p t_p = vf - v0
  // gives the plateau below the limit t_p = (Au S - R)/y, R = vf - v0 - Au^2 + (a0^2 + af^2)/2;
  // sampled over y. (Found by the asymmetric dense-grid test: 4 of 5,935,707 fits just above
  // t_min, a start near amin and a target near amax, had no profile before: the shape between
  // a cruise's end and a plateau leaving the limit.)
  {
    const double S = Tn - 2 * A1 + a0 + af, R = vf - v0 - A1 * A1 + 0.5 * (a0 * a0 + af * af);
    const double y_lo = 1e-9 * (A1 + A2);  // (t_p is infinite at y = 0)
    auto held_then_lower = [&](double y, Seven& s) {
      const double tp = (A1 * S - R) / y;
      s.t = {A1 - a0, S - tp, y, 0, 0, tp, A1 - y - af};
      s.j = {1, 0, -1, 0, -1, 0, -1};
      return position_residual(n, s);
    };
    if (sampled_fit(held_then_lower, y_lo, A1 + A2, grid, n, Tn, out)) return true;
    auto lower_then_held = [&](double y, Seven& s) {
      const double tp = (A1 * S - R) / y;
      s.t = {A1 - y - a0, tp, y, 0, 0, S - tp, A1 - af};
      s.j = {1, 0, 1, 0, -1, 0, -1};
      return position_residual(n, s);
    };
    if (A1 - a0 > y_lo && sampled_fit(lower_then_held, y_lo, A1 - a0, grid, n, Tn, out)) return true;
  }
  // jerk +1, -1, +1, -1 with the first or the last peak at the limit Au and a plateau there:
  // with the plateau's length from the duration, the velocity condition is, in both (sympy),
  //   (p - Au)^2 - (p2 - Au)^2 = K = vf - v0 + Au^2 - Au (Tn + a0 + af) + (a0^2 + af^2)/2
  // for the other peak p (<= Au: the root Au - sqrt), sampled over the dip p2
  const double K = vf - v0 + A1 * A1 - A1 * (Tn + a0 + af) + 0.5 * (a0 * a0 + af * af);
  // the peak is real for p2 <= Au - sqrt(-K): sampled up to that edge, where the root often
  // lies (sampled past it, the last finite sample and the first NaN hide the sign change)
  const double hi = K < 0 ? A1 - std::sqrt(-K) : A1;
  if (!(hi > -A2)) return false;
  // (sampled on [-Ad, hi] only: a negative d there is rounding at the edge)
  auto last_at_limit = [&](double p2, Seven& s) {
    const double d = std::max(0.0, K + (p2 - A1) * (p2 - A1));
    const double p1 = A1 - std::sqrt(d);
    s.t = {p1 - a0, 0, p1 - p2, 0, A1 - p2, Tn - 2 * p1 + 2 * p2 - 2 * A1 + a0 + af, A1 - af};
    s.j = {1, 0, -1, 0, 1, 0, -1};
    return position_residual(n, s);
  };
  if (sampled_fit(last_at_limit, -A2, hi, grid, n, Tn, out)) return true;
  auto first_at_limit = [&](double p2, Seven& s) {
    const double d = std::max(0.0, K + (p2 - A1) * (p2 - A1));
    const double p3 = A1 - std::sqrt(d);
    s.t = {A1 - a0, Tn - 2 * A1 + a0 + af + 2 * p2 - 2 * p3, A1 - p2, 0, p3 - p2, 0, p3 - af};
    s.j = {1, 0, -1, 0, 1, 0, -1};
    return position_residual(n, s);
  };
  if (sampled_fit(first_at_limit, -A2, hi, grid, n, Tn, out)) return true;
  // both peaks at the limit, each held: the duration and the velocity condition then fix the
  // dip at the edge p2 = Au - sqrt(-K) and the plateaus' sum S = Tn - 4 Au + a0 + af + 2 p2; the
  // first plateau's share x of S is sampled
  if (K > 0) return false;
  const double S = Tn - 4 * A1 + a0 + af + 2 * hi;
  if (!(S >= 0)) return false;
  auto both_at_limit = [&](double x, Seven& s) {
    s.t = {A1 - a0, x, A1 - hi, 0, A1 - hi, S - x, A1 - af};
    s.j = {1, 0, -1, 0, 1, 0, -1};
    return position_residual(n, s);
  };
  return sampled_fit(both_at_limit, 0, S, grid, n, Tn, out);
}

bool fit_plateau(const Norm& n, double Tn, Seven& out) {
  if (fit_plateau_one_direction(n, Tn, out)) return true;
  if (!fit_plateau_one_direction(mirrored(n), Tn, out)) return false;
  for (double& j : out.j) j = -j;
  return true;
}

bool fit_other(const Norm& n, double Tn, int grid, Seven& out) {
  if (fit_other_one_direction(n, Tn, grid, out)) return true;
  if (!fit_other_one_direction(mirrored(n), Tn, grid, out)) return false;
  for (double& j : out.j) j = -j;
  return true;
}

// every fitting case, the sampled ones on a coarse grid first (the cruise: only its ends
// and the pattern switches; then 8 intervals) and on a fine one (32) only when nothing was
// found: a root a coarse grid steps over (two close sign changes) is caught by a finer one
bool fit_any(const Norm& n, double Tn, Seven& out) {
  return fit_cruise(n, Tn, 1, out) || fit_plateau(n, Tn, out) || fit_cruise(n, Tn, 8, out) ||
         fit_other(n, Tn, 8, out) || fit_cruise(n, Tn, 32, out) || fit_other(n, Tn, 32, out);
}

}  // namespace

State PhaseProfile::at(double t) const {
  if (!(t > 0) || count == 0) {
    State s = b[0];
    s.j = 0;
    return s;
  }
  if (t >= start[count]) return b[count];
  // the last phase starting at or before t
  int k = static_cast<int>(std::upper_bound(start.begin() + 1, start.begin() + count, t) - start.begin()) - 1;
  const double dt = t - start[k];
  const State& s = b[k];
  const double jj = j[k];
  return {s.q + dt * (s.v + dt * (s.a / 2 + dt * jj / 6)), s.v + dt * (s.a + dt * jj / 2), s.a + dt * jj, jj};
}

const char* PhaseProfile::name(int k) const {
  if (k < brake_phases) return kBrakeNames[k];
  const int i = k - brake_phases;
  return i < 7 ? kJerkNames[i] : "?";
}

Profile PhaseProfile::to_profile() const {
  Profile p;
  write_to(p);
  return p;
}

void PhaseProfile::write_to(Profile& out) const {
  // phases of constant jerk: cubic segments
  out.rewrite_cubic(static_cast<size_t>(count), AfterEnd::frozen, [this](Segment* segs) {
    for (int k = 0; k < count; ++k) {
      Segment& s = segs[k];
      s.name = k < brake_phases ? kBrakeNames[k] : kJerkNames[k - brake_phases];
      s.start = start[k];
      s.duration = t[k];
      s.c = {b[k].q, b[k].v, b[k].a / 2, j[k] / 6, 0, 0, 0, 0};
    }
  });
}

bool DurationSet::allows(double T) const {
  if (T < t_min) return false;
  for (int i = 0; i < blocked_count; ++i) {
    if (T > blocked[i][0] && T < blocked[i][1]) return false;
  }
  return true;
}

double earliest_common_duration(const std::vector<DurationSet>& sets, double from) {
  // the candidates: from itself and every blocked interval's right end after it, ascending
  double best = from;
  for (int pass = 0; pass < 16; ++pass) {
    bool moved = false;
    for (const DurationSet& s : sets) {
      for (int i = 0; i < s.blocked_count; ++i) {
        if (best > s.blocked[i][0] && best < s.blocked[i][1]) {
          best = s.blocked[i][1];
          moved = true;
        }
      }
    }
    if (!moved) return best;
  }
  return best;
}

Result<JerkLimitedPlan> plan_jerk_limited(const StateMove& m, const KinematicLimits& l) {
  JerkLimitedPlan plan;
  if (auto e = plan_jerk_limited_into(m, l, plan)) return *e;
  return plan;
}

namespace {

std::optional<Error> far_beyond_error(const StateMove& m, const KinematicLimits& l) {
  const double vlo = l.v_lower(), alo = l.a_lower();
  // limits so asymmetric that a state within them is far beyond the other side, in the units
  // of amax and jmax the solver works in (found by fuzz_planners: amin = -0.5 against amax =
  // 1e-13, a0 = -0.124 within them, planned 2.8e19 s and ending 3.5e12 away from the
  // target). Within a ratio R of each other, a start at the far limit leaves a residue of
  // ~R eps in the acceleration, held over a plateau of up to ~R in velocity: R^2 eps, 1e-10
  // of the move at R = 1e3, below the end states' 1e-9
  // (symmetric limits, the usual case: nothing to check)
  if (l.vmin != 0 || l.amin != 0) {
    const std::pair<const char*, double> minima[] = {{"vmin", vlo}, {"amin", alo}};
    const double maxima[] = {l.vmax, l.amax};
    for (int k = 0; k < 2; ++k) {
      const double lo = -minima[k].second, hi = maxima[k];
      if (lo > kAsymmetry * hi || lo * kAsymmetry < hi) {
        return invalid(minima[k].first, minima[k].second,
                       std::string(lo > hi ? "more than 1000 times " : "less than 1/1000 of ") +
                           (k == 0 ? "vmax = " : "amax = ") + format_number(hi) +
                           " in magnitude (too asymmetric to plan exactly)");
      }
    }
  }
  if (m.v0 > kFarBeyond * l.vmax || m.v0 < kFarBeyond * vlo) {
    const bool up = m.v0 > 0;
    return invalid("v0", m.v0,
                   std::string("more than 1e6 times ") + (up ? "vmax = " : "vmin = ") +
                       format_number(up ? l.vmax : vlo) + " (too far to brake exactly)");
  }
  if (m.a0 > kFarBeyond * l.amax || m.a0 < kFarBeyond * alo) {
    const bool up = m.a0 > 0;
    return invalid("a0", m.a0,
                   std::string("more than 1e6 times ") + (up ? "amax = " : "amin = ") +
                       format_number(up ? l.amax : alo) + " (too far to brake exactly)");
  }
  // the velocity the start is bound for (where a reaches zero at full jerk)
  const double v_bound = m.v0 + m.a0 * std::abs(m.a0) / (2 * l.jmax);
  if (v_bound > kFarBeyond * l.vmax || v_bound < kFarBeyond * vlo) {
    const bool up = v_bound > 0;
    return invalid("a0", m.a0,
                   "leads to a velocity v0 + a0|a0|/(2 jmax) = " + format_number(v_bound) +
                       std::string(", more than 1e6 times ") + (up ? "vmax = " : "vmin = ") +
                       format_number(up ? l.vmax : vlo) + " (too far to brake exactly)");
  }
  return std::nullopt;
}

}  // namespace

std::optional<Error> plan_jerk_limited_into(const StateMove& m, const KinematicLimits& l, JerkLimitedPlan& plan) {
  if (auto e = target_error(m, l)) return *e;
  // a start far beyond a limit (on its own side): the brake's rounding (relative to v0, a0)
  // would be more than the limits' own rounding allowance (found by fuzz_planners: v0 = -4e13
  // under vmax = 32.5 ended 6e-5 above vmax; a0 = -9.2e5 under amin = -1.2e-4, 4.6e-6 above;
  // a0 = 7.8e10 under amax = 1.6e11 and jmax = 1.5, bound for v = 2e21, 4.8e5 below vmin = -0.3)
  if (auto e = far_beyond_error(m, l)) return *e;
  const Prepared pr = prepare(m, l);
  plan.prepared = std::bit_cast<decltype(plan.prepared)>(pr);
  const Units& u = pr.u;
  const Norm& n = pr.n;
  const Brake& br = pr.br;
  const double t_brake = pr.t_brake;

  Candidates cands;
  candidates_one_direction(n, 1, cands);
  const int n_up = cands.n;
  candidates_one_direction(mirrored(n), -1, cands);
  for (int i = n_up; i < cands.n; ++i) {
    for (double& j : cands.c[i].j) j = -j;
  }
  if (cands.n == 0) {
    return Error{
        "scurve: no jerk-limited profile found for this move (a numerical failure; please report the request: " +
        request_text(m, l) + ")"};
  }
  // extremal durations ascending, a profile found by two cases once
  std::array<int, 16> order{};
  for (int i = 0; i < cands.n; ++i) {
    // insertion sort (a handful of candidates)
    int k = i;
    while (k > 0 && cands.c[order[k - 1]].total > cands.c[i].total) {
      order[k] = order[k - 1];
      --k;
    }
    order[k] = i;
  }
  std::array<int, 16> uniq{};
  int nu = 0;
  for (int i = 0; i < cands.n; ++i) {
    const double d = cands.c[order[i]].total;
    if (nu > 0) {
      const double prev = cands.c[uniq[nu - 1]].total;
      if (d - prev <= kSameDuration * d) continue;
    }
    uniq[nu++] = order[i];
  }
  build_into(m, u, br, cands.c[uniq[0]], plan.fastest);
  plan.durations = DurationSet{};
  plan.durations.t_min = plan.fastest.duration();
  // [d0, d1] U [d2, d3] U ... U [d_last, inf): blocked (d1, d2), (d3, d4); an even count (a
  // touching pair at the minimum) blocks (d0, d1)
  int first = (nu % 2 == 1) ? 1 : 0;
  for (int i = first; i + 1 < nu && plan.durations.blocked_count < 2; i += 2) {
    const Seven& right = cands.c[uniq[i + 1]];
    const int b = plan.durations.blocked_count++;
    plan.durations.blocked[b] = {t_brake + cands.c[uniq[i]].total * u.t, t_brake + right.total * u.t};
    build_into(m, u, br, right, plan.after_blocked[b]);
    plan.durations.blocked[b][1] = plan.after_blocked[b].duration();
    if (i == 0) plan.durations.blocked[b][0] = plan.durations.t_min;
  }
  return std::nullopt;
}

}  // namespace trajsim::planners

namespace trajsim::planners {
namespace {

// a duration shorter than an allowed one by rounding only is taken as it (relative)
constexpr double kRoundTol = 1e-12;

// find_jerk_limited of a checked and prepared problem, into out: whether one was found
bool find_prepared(const StateMove& m, const Prepared& pr, double T, PhaseProfile& out) {
  const double Tn = (T - pr.t_brake) / pr.u.t;
  if (!(Tn >= 0)) return false;
  Seven s;
  if (!fit_any(pr.n, Tn, s)) return false;
  build_into(m, pr.u, pr.br, s, out);
  return true;
}

std::string allowed_durations(const DurationSet& d) {
  // appended piece by piece: GCC 12 warns (-Wstringop-overflow) on the chained operator+
  std::string s = "[";
  s.append(format_minimum(d.t_min));
  for (int i = 0; i < d.blocked_count; ++i) {
    s.append(", ");
    s.append(format_number(d.blocked[i][0]));
    s.append("] and [");
    s.append(format_minimum(d.blocked[i][1]));
  }
  s.append(", inf)");
  return s;
}

}  // namespace

Result<PhaseProfile> fit_jerk_limited(const StateMove& m, const KinematicLimits& l, const JerkLimitedPlan& plan,
                                      double T) {
  PhaseProfile p;
  if (auto e = fit_jerk_limited_into(m, l, plan, T, p)) return *e;
  return p;
}

std::optional<Error> fit_jerk_limited_into(const StateMove& m, const KinematicLimits& l, const JerkLimitedPlan& plan,
                                           double T, PhaseProfile& out) {
  const DurationSet& d = plan.durations;
  if (T < d.t_min * (1 - kRoundTol)) {
    return invalid("duration", T, "shorter than the minimum " + format_minimum(d.t_min) + " s of this move");
  }
  if (T <= d.t_min) {
    out = plan.fastest;
    return std::nullopt;
  }
  for (int i = 0; i < d.blocked_count; ++i) {
    const double left = d.blocked[i][0], right = d.blocked[i][1];
    if (std::abs(T - right) <= kRoundTol * right || (T < right && T > right * (1 - kRoundTol))) {
      out = plan.after_blocked[i];
      return std::nullopt;
    }
    if (T > left * (1 + kRoundTol) && T < right) {
      return invalid("duration", T,
                     "inside a blocked interval of this move: its durations are " + allowed_durations(d) + " s");
    }
  }
  if (find_prepared(m, std::bit_cast<Prepared>(plan.prepared), T, out)) return std::nullopt;
  return Error{"duration = " + format_number(T) +
               ": no jerk-limited profile found for this duration (a numerical failure; please report the request: " +
               request_text(m, l) + ")"};
}

std::optional<PhaseProfile> find_jerk_limited(const StateMove& m, const KinematicLimits& l, double T) {
  if (target_error(m, l) || far_beyond_error(m, l)) {
    return std::nullopt;
  }
  PhaseProfile p;
  if (find_prepared(m, prepare(m, l), T, p)) return p;
  return std::nullopt;
}

}  // namespace trajsim::planners
