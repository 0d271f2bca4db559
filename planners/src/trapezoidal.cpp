// Trapezoidal velocity profile from (q0, v0) to (qf, vf): ramps at +-amax and a cruise.
//
// A profile is three phases: a ramp from v0 to the cruise velocity vc, a
// cruise at vc, a ramp from vc to vf, both ramps at amax. Its displacement
// for a given total time T is
//   D(vc) = vc T - [(vc - v0)|vc - v0| + (vc - vf)|vc - vf|] / (2 amax),
// and dD/dvc = T - t1 - t3 = t2 >= 0: D is monotone in vc, so a duration
// fixes vc uniquely, and it is the lowest cruise velocity that makes it.
//
// A start beyond vmax (|v0| > vmax) is first braked at amax to vmax (phase "brake"), the
// fastest return into the limits; the rest is planned from there.
//
// Allowed durations. For a duration T the reachable displacements form the interval
// [D(vlo), D(vhi)] (vlo, vhi the lowest and highest feasible cruise velocities), whose ends
// are not monotone in T when the axis moves: from v0 = vf = -vmax, the largest displacement
// -vmax T + amax T^2/4 first falls. The durations where dq leaves the interval are the
// extremal profiles: in the frame where the move goes up (dq, v0, vf negated otherwise) a
// ramp to the peak vp = +-sqrt(amax dq + (v0^2 + vf^2)/2) >= max(v0, vf) and back, the +
// root capped at vmax with a cruise. Sorted, d0 < d1 < d2 bound [d0, d1] U [d2, inf).
#include "trajsim/planners/trapezoidal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <new>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace trajsim::planners {
namespace {

struct Plan {
  double vc = 0;                  // cruise velocity
  double t1 = 0, t2 = 0, t3 = 0;  // ramp, cruise, ramp durations [s]
};

double total(const Plan& p) { return p.t1 + p.t2 + p.t3; }

// relative tolerance for branch decisions at exact boundaries (rounding only)
constexpr double kRoundTol = 1e-12;

std::optional<Error> check_request(const AxisRequest& r) {
  if (!r.limits.vmax) return Error{"vmax: required for the trapezoidal profile"};
  if (!r.limits.amax) return Error{"amax: required for the trapezoidal profile"};
  if (r.limits.vmin || r.limits.amin) {
    return invalid(r.limits.vmin ? "vmin" : "amin", r.limits.vmin ? *r.limits.vmin : *r.limits.amin,
                   "the trapezoidal profile takes symmetric limits only (asymmetric ones: the scurve profile)");
  }
  const std::pair<const char*, double> zeros[] = {{"a0", r.a0}, {"af", r.af}, {"j0", r.j0}, {"jf", r.jf}};
  for (const auto& [name, x] : zeros) {
    if (x != 0) return invalid(name, x, "the trapezoidal profile starts and ends at zero acceleration and jerk");
  }
  const double vmax = *r.limits.vmax;
  if (std::abs(r.vf) > vmax) return invalid("vf", r.vf, "exceeds vmax = " + format_number(vmax));
  return std::nullopt;
}

// the brake of a start beyond vmax: amax against v0 until |v| = vmax
struct Brake {
  double t = 0;   // [s]
  double a = 0;   // its acceleration
  double dq = 0;  // the distance it covers
};

// the brake, and the request from its end (q0 and v0 moved there)
Brake brake_of(AxisRequest& r) {
  Brake b;
  const double vmax = *r.limits.vmax, amax = *r.limits.amax;
  if (std::abs(r.v0) <= vmax) return b;
  const double v1 = std::copysign(vmax, r.v0);
  b.a = -std::copysign(amax, r.v0);
  b.t = (std::abs(r.v0) - vmax) / amax;
  b.dq = 0.5 * (r.v0 + v1) * b.t;
  r.q0 += b.dq;
  r.v0 = v1;
  return b;
}

// time-optimal plan in the frame where the move goes "up" (dq >= direct-ramp distance):
// ramp up to vp = sqrt(amax dq + (v0^2 + vf^2) / 2) >= max(v0, vf), cruise at vmax if vp exceeds it
Plan optimal_up(double dq, double v0, double vf, double vmax, double amax) {
  const double m = std::max(v0, vf);
  const double squares = 0.5 * (v0 * v0 + vf * vf);
  double x = amax * dq + squares;
  // at the boundary dq = direct-ramp distance, x = m^2: the direct ramp, even when m < 0;
  // "at" is x's own rounding, a few ulps of its terms (1e-12 relative to m^2 took a move of
  // 0.025 at v0 = vf = 1.6e11, amax = 1.6e11 for no move at all: found by fuzz_planners)
  const double x_rounding = 8 * std::numeric_limits<double>::epsilon() * (std::abs(amax * dq) + squares);
  double vp = (m < 0 && x <= m * m + x_rounding) ? m : std::sqrt(std::max(x, m * m));
  Plan p;
  if (vp <= vmax) {
    p.vc = vp;
  } else {
    p.vc = vmax;
    const double ramps = (2 * vmax * vmax - v0 * v0 - vf * vf) / (2 * amax);
    p.t2 = std::max(0.0, (dq - ramps) / vmax);
  }
  p.t1 = std::max(0.0, (p.vc - v0) / amax);
  p.t3 = std::max(0.0, (p.vc - vf) / amax);
  return p;
}

Plan optimal(const AxisRequest& r) {
  const double dq = r.qf - r.q0, a = *r.limits.amax, vmax = *r.limits.vmax;
  // displacement of a single ramp from v0 straight to vf
  const double direct = 0.5 * (r.v0 + r.vf) * std::abs(r.vf - r.v0) / a;
  const double tol = kRoundTol * std::max({std::abs(dq), std::abs(direct), 1e-300});
  std::optional<Plan> best;
  if (dq >= direct - tol) best = optimal_up(dq, r.v0, r.vf, vmax, a);
  if (dq <= direct + tol) {
    // the mirrored problem (positions and velocities negated) goes up
    Plan down = optimal_up(-dq, -r.v0, -r.vf, vmax, a);
    down.vc = -down.vc;
    if (!best || total(down) < total(*best)) best = down;
  }
  return *best;
}

// displacement of the plan with cruise velocity vc in total time T
double displacement(double vc, double T, double v0, double vf, double a) {
  return vc * T - ((vc - v0) * std::abs(vc - v0) + (vc - vf) * std::abs(vc - vf)) / (2 * a);
}

// the cruise velocity that covers dq in exactly T, if any within [-vmax, vmax]
std::optional<Plan> fitted(const AxisRequest& r, double T) {
  const double dq = r.qf - r.q0, a = *r.limits.amax, vmax = *r.limits.vmax;
  const double v0 = r.v0, vf = r.vf;
  // feasible cruise velocities: t1 + t3 = (|vc - v0| + |vc - vf|) / a <= T
  if (std::abs(v0 - vf) > a * T * (1 + kRoundTol)) return std::nullopt;
  const double vlo = std::max(-vmax, 0.5 * (v0 + vf - a * T));
  const double vhi = std::min(vmax, 0.5 * (v0 + vf + a * T));
  if (vlo > vhi) return std::nullopt;
  const double dlo = displacement(vlo, T, v0, vf, a), dhi = displacement(vhi, T, v0, vf, a);
  const double tol = kRoundTol * std::max({std::abs(dq), std::abs(dlo), std::abs(dhi), vmax * T});
  if (dq < dlo - tol || dq > dhi + tol) return std::nullopt;

  // D is piecewise quadratic with breaks at v0 and vf; solve on each piece, keep the root inside it
  const double b1 = std::min(v0, vf), b2 = std::max(v0, vf);
  const double s = 0.5 * (v0 * v0 + vf * vf);
  // (at most three, on the stack: a vector here was a heap allocation per fitted axis)
  double candidates[3];
  int n_candidates = 0;
  {  // vc >= b2: vc^2 - (v0 + vf + aT) vc + s + a dq = 0, the root below the vertex
    // (a negative discriminant here is rounding: reachability was checked above)
    const double B = v0 + vf + a * T, disc = std::max(0.0, B * B - 4 * (s + a * dq));
    if (B + std::sqrt(disc) != 0) candidates[n_candidates++] = 2 * (s + a * dq) / (B + std::sqrt(disc));
  }
  {  // vc <= b1: vc^2 - (v0 + vf - aT) vc + s - a dq = 0, the root above the vertex
    const double B = v0 + vf - a * T, disc = std::max(0.0, B * B - 4 * (s - a * dq));
    candidates[n_candidates++] = 0.5 * (B + std::sqrt(disc));
  }
  {  // b1 <= vc <= b2: D is linear, slope T - |vf - v0| / a
    const double slope = T - (b2 - b1) / a;
    if (slope > 0) candidates[n_candidates++] = (dq - (b2 - b1) * (v0 + vf) / (2 * a)) / slope;
  }
  double vc = std::clamp(0.5 * (vlo + vhi), vlo, vhi), err = INFINITY;
  for (int i = 0; i < n_candidates; ++i) {
    const double cc = std::clamp(candidates[i], vlo, vhi);
    const double e = std::abs(displacement(cc, T, v0, vf, a) - dq);
    if (e < err) {
      err = e;
      vc = cc;
    }
  }
  // safeguard: D is monotone on [vlo, vhi], so bisection always finds the root
  if (err > tol) {
    double lo = vlo, hi = vhi;
    for (int it = 0; it < 200 && lo < hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (displacement(mid, T, v0, vf, a) < dq ? lo : hi) = mid;
    }
    vc = 0.5 * (lo + hi);
  }
  Plan p;
  p.vc = vc;
  p.t1 = std::abs(vc - v0) / a;
  p.t3 = std::abs(vc - vf) / a;
  p.t2 = std::max(0.0, T - p.t1 - p.t3);
  return p;
}

// the profile of plan p from r (after the brake b, when there is one: r is then its end)
void build_into(const AxisRequest& r, const Plan& p, const Brake& b, Profile& out) {
  const double a = *r.limits.amax;
  const double a1 = p.vc >= r.v0 ? a : -a, a3 = r.vf >= p.vc ? a : -a;
  const bool braked = b.t > 0;
  // ending at rest, the decel phase's -a is not the state after the move
  out.rewrite_cubic(braked ? 4 : 3, r.vf == 0 ? AfterEnd::rest : AfterEnd::frozen, [&](Segment* segs) {
    double t0 = 0;
    if (braked) {
      // from the original start: r.q0 and r.v0 are the brake's end
      const double v_start = r.v0 - b.a * b.t;
      *segs++ = Segment::from_state("brake", 0, b.t, State{r.q0 - b.dq, v_start, b.a, 0});
      t0 = b.t;
    }
    State s{r.q0, r.v0, a1, 0};
    segs[0] = Segment::from_state("accel", t0, p.t1, s);
    s = {r.q0 + 0.5 * (r.v0 + p.vc) * p.t1, p.vc, 0, 0};
    segs[1] = Segment::from_state("cruise", t0 + p.t1, p.t2, s);
    s = {s.q + p.vc * p.t2, p.vc, a3, 0};
    segs[2] = Segment::from_state("decel", t0 + p.t1 + p.t2, p.t3, s);
  });
}

Profile build(const AxisRequest& r, const Plan& p, const Brake& b = {}) {
  Profile out;
  build_into(r, p, b, out);
  return out;
}

// the extremal profiles' durations from r (within vmax), ascending, one per profile
int extremal_durations(const AxisRequest& r, double* d) {
  const double dq0 = r.qf - r.q0, a = *r.limits.amax, vmax = *r.limits.vmax;
  int n = 0;
  for (double sgn : {1.0, -1.0}) {
    const double dq = sgn * dq0, v0 = sgn * r.v0, vf = sgn * r.vf;
    const double m = std::max(v0, vf), x = a * dq + 0.5 * (v0 * v0 + vf * vf);
    if (x < -kRoundTol * (a * std::abs(dq) + v0 * v0 + vf * vf)) continue;
    for (double root : {1.0, -1.0}) {
      double vp = root * std::sqrt(std::max(0.0, x));
      if (vp < m) {
        // the direct ramp (x = m^2) by rounding only
        if (vp < m - 1e-9 * (std::abs(m) + vmax)) continue;
        vp = m;
      }
      double T;
      if (vp <= vmax) {
        T = (2 * vp - v0 - vf) / a;
      } else if (root > 0) {
        T = (2 * vmax - v0 - vf) / a + (dq - (2 * vmax * vmax - v0 * v0 - vf * vf) / (2 * a)) / vmax;
      } else {
        continue;
      }
      d[n++] = std::max(0.0, T);
      if (x == 0) break;  // both roots the same
    }
  }
  // insertion sort of at most four (std::sort here draws a false -Warray-bounds from GCC 12)
  for (int i = 1; i < n; ++i) {
    for (int k = i; k > 0 && d[k] < d[k - 1]; --k) std::swap(d[k], d[k - 1]);
  }
  int u = 0;
  for (int i = 0; i < n; ++i) {
    if (u > 0 && d[i] - d[u - 1] <= 1e-10 * std::max(1.0, d[i])) continue;
    d[u++] = d[i];
  }
  return u;
}

}  // namespace

Result<double> trapezoidal_min_duration(const AxisRequest& request) {
  auto checked = validate(request);
  if (!checked) return checked.error();
  AxisRequest r = *checked;
  if (auto e = check_request(r)) return *e;
  const Brake b = brake_of(r);
  return b.t + total(optimal(r));
}

Result<DurationSet> trapezoidal_durations(const AxisRequest& request) {
  auto checked = validate(request);
  if (!checked) return checked.error();
  AxisRequest r = *checked;
  if (auto e = check_request(r)) return *e;
  const Brake b = brake_of(r);
  DurationSet set;
  set.t_min = b.t + total(optimal(r));
  double d[4];
  const int n = extremal_durations(r, d);
  // [d0, d1] U [d2, inf): blocked (d1, d2) when there are three
  if (n == 3) {
    set.blocked_count = 1;
    set.blocked[0] = {b.t + d[1], b.t + d[2]};
  }
  return set;
}

Result<Profile> plan_trapezoidal(const AxisRequest& request) {
  auto checked = validate(request);
  if (!checked) return checked.error();
  AxisRequest r = *checked;
  if (auto e = check_request(r)) return *e;
  const Brake b = brake_of(r);
  const Plan best = optimal(r);
  if (!r.duration) return build(r, best, b);

  const double T = *r.duration - b.t, t_min = total(best);
  if (T < t_min * (1 - kRoundTol)) {
    return invalid("duration", *r.duration,
                   "shorter than the minimum " + format_minimum(b.t + t_min) + " s for this move under vmax and amax");
  }
  auto p = fitted(r, std::max(T, t_min));
  if (!p) {
    double d[4];
    if (extremal_durations(r, d) == 3 && T > d[1] && T < d[2]) {
      // appended piece by piece (GCC 12's -Wstringop-overflow on chained operator+)
      std::string rule = "inside the blocked interval of this move: its durations are [";
      rule.append(format_minimum(b.t + d[0]));
      rule.append(", ");
      rule.append(format_number(b.t + d[1]));
      rule.append("] and [");
      rule.append(format_minimum(b.t + d[2]));
      rule.append(", inf) s");
      return invalid("duration", *r.duration, rule);
    }
    return invalid("duration", *r.duration,
                   "no trapezoidal profile with ramps at amax joins v0 to vf over the move "
                   "in exactly this time (the start velocity carries it too far)");
  }
  return build(r, *p, b);
}

bool plan_trapezoidal_synchronized(const std::vector<AxisRequest>& axes, std::optional<double> duration,
                                   std::vector<Profile>& out) {
  // the steps of plan_synchronized's general path (trapezoidal_durations, then
  // plan_trapezoidal at the common duration), each request checked once
  struct Axis {
    AxisRequest r;  // from the brake's end
    Brake b;
    Plan best;
  };
  // on the stack up to 8 axes (a heap block per call otherwise), in raw storage: each axis
  // constructed from its request in place (an array of them was first zeroed, ~2 kB per
  // call whatever the axes, then assigned)
  constexpr size_t kOnStack = 8;
  static_assert(std::is_trivially_destructible_v<Axis>);
  alignas(Axis) unsigned char on_stack[kOnStack * sizeof(Axis)];
  std::vector<Axis> on_heap;
  if (axes.size() > kOnStack) on_heap.resize(axes.size());
  Axis* plan = on_heap.empty() ? reinterpret_cast<Axis*>(on_stack) : on_heap.data();
  std::vector<DurationSet> sets;
  double T = 0;
  for (size_t i = 0; i < axes.size(); ++i) {
    Axis& a = on_heap.empty() ? *new (plan + i) Axis{axes[i], Brake{}, Plan{}} : plan[i];
    if (!on_heap.empty()) a.r = axes[i];
    a.r.duration.reset();
    if (validation_error(a.r) || check_request(a.r)) return false;
    a.b = brake_of(a.r);
    a.best = optimal(a.r);
    T = std::max(T, a.b.t + total(a.best));
    if (duration) continue;
    double d[4];
    if (extremal_durations(a.r, d) == 3) {
      DurationSet set;
      set.t_min = a.b.t + total(a.best);
      set.blocked_count = 1;
      set.blocked[0] = {a.b.t + d[1], a.b.t + d[2]};
      sets.push_back(set);
    }
  }
  if (duration) {
    T = *duration;
  } else if (!sets.empty()) {
    T = earliest_common_duration(sets, T);
  }
  // a duration of zero (every axis standing still) is each axis' own optimum; else T must be
  // a valid duration, checked once for all axes
  if (T > 0 && !supported_duration(T)) return false;
  std::optional<double> common = std::nullopt;
  if (T > 0) common = T;
  out.resize(axes.size());
  for (size_t i = 0; i < axes.size(); ++i) {
    const Axis& a = plan[i];
    if (!common) {
      build_into(a.r, a.best, a.b, out[i]);
      continue;
    }
    const double Tr = T - a.b.t, t_min = total(a.best);
    if (Tr < t_min * (1 - kRoundTol)) return false;
    auto p = fitted(a.r, std::max(Tr, t_min));
    if (!p) return false;
    build_into(a.r, *p, a.b, out[i]);
  }
  return true;
}

}  // namespace trajsim::planners
