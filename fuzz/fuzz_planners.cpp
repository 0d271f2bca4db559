// libFuzzer target: the point-to-point planner factories fed arbitrary requests
// (any double, NaN, inf, 1e300, denormals; limits set or not; a duration or not).
// A factory may refuse (an Error), but what it returns must be right:
//   - the duration is finite and >= 0, every sampled state finite;
//   - the ends hold the requested positions and velocities (and accelerations for
//     quintic/septic), to 1e-6 of the move's scale;
//   - consecutive phases join in q and v, and in a too except for the trapezoid (its
//     acceleration steps at phase boundaries by design);
//   - trapezoid and S-curve stay within their limits (1e-6 relative), and so do the
//     polynomials when no duration was imposed (they then pick the shortest within them);
//     a trapezoid or S-curve starting beyond its limits begins with brake phases, after
//     which it stays within the limits or within the state the brake left (never beyond);
//   - the S-curve also meets a0 and af (it plans between arbitrary states), and keeps
//     asymmetric limits (vmin, amin) on both sides when they are given.
// (The other families refuse vmin and amin.)
// A violation aborts with the request printed, so libFuzzer keeps the input.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

#include "fuzz_bytes.hpp"
#include "trajsim/planners/planner.hpp"
#include "trajsim/planners/profile.hpp"

namespace {

using namespace trajsim::planners;

using trajsim::fuzz::Bytes;

[[noreturn]] void violated(const char* what, Family f, const AxisRequest& r, double got, double want) {
  std::fprintf(stderr,
               "%s: %s got %.17g want %.17g\n  q0 %.17g qf %.17g v0 %.17g vf %.17g a0 %.17g af %.17g duration %s%.17g"
               " vmax %s%.17g amax %s%.17g jmax %s%.17g vmin %s%.17g amin %s%.17g\n",
               name(f), what, got, want, r.q0, r.qf, r.v0, r.vf, r.a0, r.af, r.duration ? "" : "(unset) ",
               r.duration.value_or(0), r.limits.vmax ? "" : "(unset) ", r.limits.vmax.value_or(0),
               r.limits.amax ? "" : "(unset) ", r.limits.amax.value_or(0), r.limits.jmax ? "" : "(unset) ",
               r.limits.jmax.value_or(0), r.limits.vmin ? "" : "(unset) ", r.limits.vmin.value_or(0),
               r.limits.amin ? "" : "(unset) ", r.limits.amin.value_or(0));
  std::abort();
}

void near(const char* what, Family f, const AxisRequest& r, double got, double want, double scale) {
  if (!(std::abs(got - want) <= 1e-6 * scale)) violated(what, f, r, got, want);
}

// the signed range of v (order 1) or a (order 2) over a segment of degree <= 3: the ends
// and, for v, the vertex where a crosses zero
void signed_range(const Segment& s, int order, double& lo, double& hi) {
  const State a = s.eval_cubic(0), b = s.eval_cubic(s.duration);
  const double x0 = order == 1 ? a.v : a.a, x1 = order == 1 ? b.v : b.a;
  lo = std::min({lo, x0, x1});
  hi = std::max({hi, x0, x1});
  if (order == 1 && s.c[3] != 0) {
    const double tau = -s.c[2] / (3 * s.c[3]);  // a(tau) = 2 c2 + 6 c3 tau = 0
    if (tau > 0 && tau < s.duration) {
      const double v = s.eval_cubic(tau).v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const Family f = static_cast<Family>(in.byte() % 5);
  const uint8_t flags = in.byte();
  AxisRequest r;
  r.q0 = in.number();
  r.qf = in.number();
  if (flags & 1) r.v0 = in.number();
  if (flags & 2) r.vf = in.number();
  if (flags & 4) r.a0 = in.number();
  if (flags & 4) r.af = in.number();
  if (flags & 8) r.duration = in.number();
  if (flags & 16) r.limits.vmax = in.number();
  if (flags & 32) r.limits.amax = in.number();
  if (flags & 64) r.limits.jmax = in.number();
  if (flags & 128) {
    r.limits.vmin = in.number();
    r.limits.amin = in.number();
  }

  const auto p = plan(f, r);
  if (!p) return 0;  // refused: the error says why (not checked here)
  const double T = p->duration();
  if (!(std::isfinite(T) && T >= 0)) violated("duration", f, r, T, 0);
  if (r.duration) near("fitted duration", f, r, T, *r.duration, std::max(1.0, *r.duration));

  // scales per derivative: the largest of the values and of what the higher
  // derivatives make of them over the move (a velocity of 1e-185 over 3 s moves
  // the position by 3e-185, whatever q0 and qf are)
  const Peaks pk = p->peaks();
  const double js = pk.jerk;
  const double as = std::max({pk.acceleration, std::abs(r.a0), std::abs(r.af), js * T});
  const double vs = std::max({pk.velocity, std::abs(r.v0), std::abs(r.vf), as * T, 1e-300});
  const double qs = std::max({std::abs(r.q0), std::abs(r.qf), vs * T, 1e-300});
  if (!std::isfinite(pk.velocity) || !std::isfinite(pk.acceleration) || !std::isfinite(pk.jerk)) {
    violated("finite peaks", f, r, pk.velocity + pk.acceleration + pk.jerk, 0);
  }

  const State s0 = p->at(0), s1 = p->at(T);
  near("q(0)", f, r, s0.q, r.q0, qs);
  near("q(T)", f, r, s1.q, r.qf, qs);
  near("v(0)", f, r, s0.v, r.v0, vs);
  near("v(T)", f, r, s1.v, r.vf, vs);
  if (f == Family::quintic || f == Family::septic || f == Family::scurve) {
    near("a(0)", f, r, s0.a, r.a0, std::max(as, 1e-300));
    near("a(T)", f, r, s1.a, r.af, std::max(as, 1e-300));
  }
  const auto& segs = p->segments();
  for (size_t i = 0; i + 1 < segs.size(); ++i) {
    const State a = segs[i].eval(segs[i].duration), b = segs[i + 1].eval(0);
    near("phase boundary q", f, r, a.q, b.q, qs);
    near("phase boundary v", f, r, a.v, b.v, vs);
    if (f != Family::trapezoidal) near("phase boundary a", f, r, a.a, b.a, std::max(as, 1e-300));
  }
  for (int k = 0; k <= 64; ++k) {
    const State s = p->at(T * k / 64);
    if (!std::isfinite(s.q) || !std::isfinite(s.v) || !std::isfinite(s.a) || !std::isfinite(s.j)) {
      violated("finite state", f, r, s.q, 0);
    }
  }

  const bool keeps_limits = f == Family::trapezoidal || f == Family::scurve || !r.duration;
  if (keeps_limits) {
    // after the brake phases of a start beyond the limits: the limits, or what the brake
    // left when that is more (its velocity still coming back)
    size_t first = 0;
    while (first < segs.size() && std::strncmp(segs[first].name, "brake", 5) == 0) ++first;
    Peaks after;
    const State braked = first < segs.size() ? segs[first].eval(0) : s1;
    for (size_t i = first; i < segs.size(); ++i) {
      if (segs[i].duration == 0 && T > 0) continue;
      after.velocity = std::max(after.velocity, segment_peak(segs[i], 1));
      after.acceleration = std::max(after.acceleration, segment_peak(segs[i], 2));
      after.jerk = std::max(after.jerk, segment_peak(segs[i], 3));
    }
    const auto within = [&](const char* what, double peak, const std::optional<double>& limit, double left) {
      if (limit && !(peak <= std::max(*limit, left) * (1 + 1e-6))) violated(what, f, r, peak, *limit);
    };
    // (magnitudes: with asymmetric limits the larger side; each side is checked below)
    auto larger = [](const std::optional<double>& hi, const std::optional<double>& lo) {
      return hi && lo ? std::optional<double>(std::max(*hi, -*lo)) : hi;
    };
    within("peak velocity", after.velocity, larger(r.limits.vmax, r.limits.vmin), first > 0 ? std::abs(braked.v) : 0.0);
    within("peak acceleration", after.acceleration, larger(r.limits.amax, r.limits.amin),
           first > 0 ? std::abs(braked.a) : 0.0);
    if (f != Family::trapezoidal) within("peak jerk", pk.jerk, r.limits.jmax, 0.0);
    if (f == Family::scurve && (r.limits.vmin || r.limits.amin)) {
      // asymmetric limits, each side on its own (beyond one only where the brake left it)
      double vlo = INFINITY, vhi = -INFINITY, alo = INFINITY, ahi = -INFINITY;
      for (size_t i = first; i < segs.size(); ++i) {
        if (segs[i].duration == 0 && T > 0) continue;
        signed_range(segs[i], 1, vlo, vhi);
        signed_range(segs[i], 2, alo, ahi);
      }
      const double vmin = r.limits.vmin.value_or(-*r.limits.vmax), amin = r.limits.amin.value_or(-*r.limits.amax);
      const double vs_ = std::max(*r.limits.vmax, -vmin), as_ = std::max(*r.limits.amax, -amin);
      const bool braked_ = first > 0;
      if (!(vhi <= std::max(*r.limits.vmax, braked_ ? braked.v : -INFINITY) + 1e-6 * vs_)) {
        violated("velocity above vmax", f, r, vhi, *r.limits.vmax);
      }
      if (!(vlo >= std::min(vmin, braked_ ? braked.v : INFINITY) - 1e-6 * vs_)) {
        violated("velocity below vmin", f, r, vlo, vmin);
      }
      if (!(ahi <= std::max(*r.limits.amax, braked_ ? braked.a : -INFINITY) + 1e-6 * as_)) {
        violated("acceleration above amax", f, r, ahi, *r.limits.amax);
      }
      if (!(alo >= std::min(amin, braked_ ? braked.a : INFINITY) - 1e-6 * as_)) {
        violated("acceleration below amin", f, r, alo, amin);
      }
    }
  }
  return 0;
}
