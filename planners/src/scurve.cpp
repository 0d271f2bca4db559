// 7-segment S-curve: jerk-limited rest-to-rest motion under vmax, amax and jmax.
//
// A rest-to-rest S-curve is a ramp from rest up to a cruise velocity w, a
// cruise at w, and the mirror image of the ramp down to rest. The fastest ramp
// to w under amax and jmax (magnitudes; the sign of the move is applied when
// the phases are built) is
//   w >= amax^2/jmax: jerk jmax for tj = amax/jmax, acceleration amax for
//                     ta = w/amax - tj, jerk -jmax for tj; time w/amax + amax/jmax
//   w <  amax^2/jmax: jerk +-jmax for tj = sqrt(w/jmax) each, ta = 0, peak
//                     acceleration sqrt(w jmax); time 2 sqrt(w/jmax)
// and, its velocity being point-symmetric about the middle, it covers
// w (2 tj + ta) / 2. For a move of length d the total time is therefore
//   T(w) = w/amax + amax/jmax + d/w       (w >= amax^2/jmax)
//   T(w) = 2 sqrt(w/jmax) + d/w           (w <  amax^2/jmax)
// with w at most vmax and at most the velocity where the two ramps meet.
// dT/dw < 0 on that whole range (w^2 < d amax, resp. w^1.5 < d sqrt(jmax)/2),
// so the time-optimal profile takes the largest w, and a longer duration
// fixes a unique lower w: the fitting policy (see scurve.hpp).
#include "trajsim/planners/scurve.hpp"

#include "trajsim/planners/scurve_general.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <new>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace trajsim::planners {
namespace {

// phase names, in time order; all seven are always present, zero-length when unused
constexpr const char* kPhaseNames[7] = {"acc-jerk-in", "acc-const", "acc-jerk-out", "cruise",
                                        "dec-jerk-in", "dec-const", "dec-jerk-out"};

// a duration shorter than the minimum by rounding only is taken as the minimum (relative)
constexpr double kRoundTol = 1e-12;

// the three limits the S-curve needs, all present and positive
struct JerkLimits {
  double v = 0;     // vmax, per [s]
  double a = 0;     // amax, per [s^2]
  double j = 0;     // jmax, per [s^3]
  double vmin = 0;  // lower limits (negative); 0: -vmax, -amax
  double amin = 0;
};

// phase lengths of a symmetric rest-to-rest S-curve, and its cruise velocity (magnitudes)
struct Timing {
  double tj = 0;  // each of the four jerk phases [s]
  double ta = 0;  // each of the two constant-acceleration phases [s]
  double tc = 0;  // cruise [s]
  double w = 0;   // cruise (peak) velocity, per [s]
};

// phase lengths [s] in time order
std::array<double, 7> lengths(const Timing& t) { return {t.tj, t.ta, t.tj, t.tc, t.tj, t.ta, t.tj}; }

// total duration [s], summed in the order the phase starts are accumulated,
// so that it equals the built profile's duration() bit for bit
double total(const Timing& t) {
  double sum = 0;
  for (double len : lengths(t)) sum += len;
  return sum;
}

// the limits of a validated request, or the error naming the field; `rest` says whether
// the request is rest-to-rest (the closed forms of this file) or between arbitrary states
// (scurve_general.cpp)
Result<JerkLimits> check_request(const AxisRequest& request, bool& rest) {
  if (auto e = validation_error(request)) return *e;
  const AxisRequest& r = request;
  // (asymmetric limits: the closed forms of this file are symmetric, scurve_general takes them)
  rest = r.v0 == 0 && r.a0 == 0 && r.vf == 0 && r.af == 0 && !r.limits.vmin && !r.limits.amin;
  // the common case in one pass of comparisons; the loops below name what is wrong
  if (r.limits.vmax && r.limits.amax && r.limits.jmax && r.j0 == 0 && r.jf == 0 && std::isfinite(r.qf - r.q0)) {
    return JerkLimits{*r.limits.vmax, *r.limits.amax, *r.limits.jmax, r.limits.vmin.value_or(0),
                      r.limits.amin.value_or(0)};
  }
  const std::pair<const char*, const std::optional<double>*> limits[] = {
      {"vmax", &r.limits.vmax}, {"amax", &r.limits.amax}, {"jmax", &r.limits.jmax}};
  for (const auto& [name, x] : limits) {
    if (!x->has_value()) return Error{std::string(name) + ": required for the S-curve"};
  }
  const std::pair<const char*, double> jerks[] = {{"j0", r.j0}, {"jf", r.jf}};
  for (const auto& [name, x] : jerks) {
    if (x != 0) return invalid(name, x, "the S-curve starts and ends at zero jerk (j0 = jf = 0)");
  }
  if (!std::isfinite(r.qf - r.q0)) {
    return invalid("qf", r.qf, "too far from q0 = " + format_number(r.q0) + " (the move length overflows)");
  }
  return JerkLimits{*r.limits.vmax, *r.limits.amax, *r.limits.jmax, r.limits.vmin.value_or(0),
                    r.limits.amin.value_or(0)};
}

StateMove state_move(const AxisRequest& r) { return {r.q0, r.v0, r.a0, r.qf, r.vf, r.af}; }
KinematicLimits kinematic_limits(const JerkLimits& l) { return {l.v, l.a, l.j, l.vmin, l.amin}; }

// the fastest ramp from rest to cruise velocity w and back to zero acceleration; tc left 0
Timing ramp_to(double w, const JerkLimits& l) {
  Timing t;
  t.w = w;
  if (w * l.j >= l.a * l.a) {
    // amax reached: jerk-in, constant amax, jerk-out
    t.tj = l.a / l.j;
    t.ta = std::max(0.0, w / l.a - t.tj);
  } else {
    // amax not reached: two jerk phases, peak acceleration sqrt(w jmax)
    t.tj = std::sqrt(w / l.j);
  }
  return t;
}

// time-optimal timing of a move of length d >= 0 (closed form, no iteration)
Timing time_optimal(double d, const JerkLimits& l) {
  if (d == 0) return {};
  // cruise at vmax if both ramps to vmax fit in the move
  Timing t = ramp_to(l.v, l);
  const double ramps = 2 * t.tj + t.ta;  // both ramps cover w (2 tj + ta)
  if (l.v * ramps <= d) {
    t.tc = std::max(0.0, d / l.v - ramps);
    return t;
  }
  // no cruise: the ramps meet at the peak velocity w < vmax where w (2 tj + ta) = d
  const double knee = l.a * l.a / l.j;  // lowest velocity whose ramp reaches amax
  if (l.v >= knee && d * l.j * l.j >= 2 * l.a * l.a * l.a) {
    // amax reached: w^2/amax + w amax/jmax = d, positive root (cancellation-free form)
    const double w = 2 * d * l.a / (knee + std::sqrt(knee * knee + 4 * d * l.a));
    return ramp_to(std::min(w, l.v), l);
  }
  // amax not reached: 2 jmax tj^3 = d
  Timing n;
  n.tj = std::cbrt(d / (2 * l.j));
  n.w = l.j * n.tj * n.tj;
  return n;
}

// timing of a move of length d >= 0 fitted to duration T > total(opt): amax and jmax kept,
// the cruise velocity lowered to the unique w in (0, opt.w) with T(w) = T
Timing fitted(double d, double T, const Timing& opt, const JerkLimits& l) {
  Timing t;
  if (d == 0) {
    // nothing to move: hold the position, all the time is a cruise at zero velocity
    t.tc = T;
    return t;
  }
  const double knee = l.a * l.a / l.j;
  if (opt.w >= knee && T <= 2 * l.a / l.j + d * l.j / (l.a * l.a)) {
    // T <= T(knee) = 2 amax/jmax + d jmax/amax^2: w >= knee, amax still reached.
    // w/amax + amax/jmax + d/w = T, i.e. w^2 - b w + d amax = 0 with b = (T - amax/jmax) amax:
    // the smaller root (dT/dw < 0 needs w^2 < d amax), cancellation-free form
    const double b = (T - l.a / l.j) * l.a;
    const double w = 2 * d * l.a / (b + std::sqrt(std::max(0.0, b * b - 4 * d * l.a)));
    t = ramp_to(std::min(w, opt.w), l);
  } else {
    // w < knee: two jerk phases of tj = sqrt(w/jmax); 2 tj + d/(jmax tj^2) = T, i.e. the cubic
    //   2 tj^3 - T tj^2 + d/jmax = 0,
    // whose smallest positive root is wanted (dT/dw < 0 needs jmax tj^3 < d). Trigonometric
    // form: with sin(theta/2) = s = sqrt(27 d / (jmax T^3)) <= 1 and x = theta/6,
    //   tj = T/6 (1 + 2 cos(2x - 2 pi/3)) = 2T/3 sin(x) sin(2 pi/3 - x),
    // the product form being free of the cancellation of 1 + 2 cos(...) when T >> tj
    const double s = std::sqrt(27 * d / (l.j * T)) / T;  // no T^3: no overflow
    const double x = std::asin(std::min(1.0, s)) / 3;
    t.tj = (2 * T / 3) * std::sin(x) * std::sin(2 * std::numbers::pi / 3 - x);
    t.w = l.j * t.tj * t.tj;
  }
  // the cruise covers the rest of the move exactly; the total is T up to rounding
  t.tc = std::max(0.0, d / t.w - (2 * t.tj + t.ta));
  return t;
}

// state after time dt [s] (negative: before) under constant jerk j, per [s^3]
State advance(const State& s, double j, double dt) {
  return {s.q + dt * (s.v + dt * (s.a / 2 + dt * j / 6)), s.v + dt * (s.a + dt * j / 2), s.a + dt * j, 0};
}

void build_into(const AxisRequest& r, const Timing& t, double jmax, Profile& out) {
  const double sign = r.qf >= r.q0 ? 1.0 : -1.0;
  // a profile without jerk phases (zero-length move) applies no jerk at all
  const double j = t.tj > 0 ? sign * jmax : 0.0;
  const std::array<double, 7> len = lengths(t);
  const double jerk[7] = {j, 0, -j, 0, -j, 0, j};

  // boundary states in closed form: the acceleration half forward from the start, the
  // deceleration half backward from the end (its mirror image, with the same arithmetic,
  // so v and a match bit for bit at the end of the cruise and both ends are exact)
  State b[8];
  b[0] = {r.q0, 0, 0, 0};
  for (int k = 0; k < 3; ++k) b[k + 1] = advance(b[k], jerk[k], len[k]);
  b[7] = {r.qf, 0, 0, 0};
  for (int k = 6; k >= 4; --k) b[k] = advance(b[k + 1], jerk[k], -len[k]);

  // one phase per boundary state, starts accumulated in the order total() sums them; the
  // coefficients as Segment::from_state writes them, in place
  out.rewrite_cubic(7, AfterEnd::rest, [&](Segment* segs) {  // every S-curve ends at rest
    double start = 0;
    for (int k = 0; k < 7; ++k) {
      Segment& s = segs[k];
      s.name = kPhaseNames[k];
      s.start = start;
      s.duration = len[k];
      s.c = {b[k].q, b[k].v, b[k].a / 2, jerk[k] / 6, 0, 0, 0, 0};
      start += len[k];
    }
  });
}

// the S-curve for a checked request under its limits l, whose time-optimal timing is best,
// written into out: that one without a duration, else fitted to it (an error when it is
// shorter than the minimum)
// (duration: r's own, or the one it is planned to instead)
std::optional<Error> plan_checked_into(const AxisRequest& r, std::optional<double> duration, const JerkLimits& l,
                                       const Timing& best, Profile& out) {
  const double d = std::abs(r.qf - r.q0);
  const double T = duration.value_or(0), t_min = total(best);
  if (duration && T < t_min * (1 - kRoundTol)) {
    return invalid("duration", T,
                   "shorter than the minimum " + format_minimum(t_min) + " s for this move under vmax = " +
                       format_number(l.v) + ", amax = " + format_number(l.a) + ", jmax = " + format_number(l.j));
  }
  // at the minimum, or short of it by rounding only, the fitted profile is the time-optimal one
  build_into(r, !duration || T <= t_min ? best : fitted(d, T, best, l), l.j, out);
  return std::nullopt;
}

Result<Profile> plan_checked(const AxisRequest& r, const JerkLimits& l, const Timing& best) {
  Profile p;
  if (auto e = plan_checked_into(r, r.duration, l, best, p)) return *e;
  return p;
}

}  // namespace

Result<double> scurve_min_duration(const AxisRequest& r) {
  bool rest = true;
  auto limits = check_request(r, rest);
  if (!limits) return limits.error();
  if (rest) return total(time_optimal(std::abs(r.qf - r.q0), *limits));
  auto plan = plan_jerk_limited(state_move(r), kinematic_limits(*limits));
  if (!plan) return plan.error();
  return plan->durations.t_min;
}

Result<DurationSet> scurve_durations(const AxisRequest& r) {
  bool rest = true;
  auto limits = check_request(r, rest);
  if (!limits) return limits.error();
  if (rest) {
    // from rest every duration from the minimum on can be met (the cruise velocity lowered)
    DurationSet set;
    set.t_min = total(time_optimal(std::abs(r.qf - r.q0), *limits));
    return set;
  }
  auto plan = plan_jerk_limited(state_move(r), kinematic_limits(*limits));
  if (!plan) return plan.error();
  return plan->durations;
}

namespace {

// the general-state S-curve of a checked request, written into out: time-optimal, or fitted
// to `duration`
std::optional<Error> plan_general_into(const AxisRequest& r, const JerkLimits& l, const JerkLimitedPlan& plan,
                                       std::optional<double> duration, Profile& out) {
  // (the minimum itself: what fit_jerk_limited returns, without its copy)
  if (!duration || *duration == plan.durations.t_min) {
    plan.fastest.write_to(out);
    return std::nullopt;
  }
  PhaseProfile p;
  if (auto e = fit_jerk_limited_into(state_move(r), kinematic_limits(l), plan, *duration, p)) return e;
  p.write_to(out);
  return std::nullopt;
}

Result<Profile> plan_general(const AxisRequest& r, const JerkLimits& l, const JerkLimitedPlan& plan,
                             std::optional<double> duration) {
  Profile p;
  if (auto e = plan_general_into(r, l, plan, duration, p)) return *e;
  return p;
}

}  // namespace

Result<Profile> plan_scurve(const AxisRequest& r) {
  bool rest = true;
  auto limits = check_request(r, rest);
  if (!limits) return limits.error();
  if (rest) return plan_checked(r, *limits, time_optimal(std::abs(r.qf - r.q0), *limits));
  auto plan = plan_jerk_limited(state_move(r), kinematic_limits(*limits));
  if (!plan) return plan.error();
  return plan_general(r, *limits, *plan, r.duration);
}

bool plan_scurve_synchronized(const std::vector<AxisRequest>& axes, std::optional<double> duration,
                              std::vector<Profile>& out) {
  // the steps of plan_synchronized's general path, each request checked once
  out.resize(axes.size());
  if (duration) {
    // every axis fitted to the given duration: plan_scurve itself, which checks it once
    for (size_t i = 0; i < axes.size(); ++i) {
      AxisRequest r = axes[i];
      r.duration = duration;
      auto p = plan_scurve(r);
      if (!p) return false;
      out[i] = std::move(p).value();
    }
    return true;
  }
  // the common duration: the earliest one every axis allows from the slowest axis' minimum
  // on (the requests' own durations ignored); each axis' time-optimal timing (rest-to-rest)
  // or plan (general state) kept for the second pass, on the stack up to 8 axes
  // (the general plans in one vector, allocated only when an axis needs one: an array of
  // them on the stack was zeroed, kilobytes per call, whatever the axes)
  constexpr size_t kOnStack = 8;
  std::array<Timing, kOnStack> best_stack;
  std::vector<Timing> best_heap(axes.size() > kOnStack ? axes.size() : 0);
  Timing* best = best_heap.empty() ? best_stack.data() : best_heap.data();
  std::array<int, kOnStack> plan_stack;  // index into plans, -1 rest-to-rest
  std::vector<int> plan_heap(axes.size() > kOnStack ? axes.size() : 0);
  int* plan_of = plan_heap.empty() ? plan_stack.data() : plan_heap.data();
  // the general plans: up to kOnStack in raw storage, each default-initialized in place (a
  // vector's emplace_back() value-initializes: it zeroed the ~1.9 kB of each, and allocated)
  static_assert(std::is_trivially_destructible_v<JerkLimitedPlan>);
  alignas(JerkLimitedPlan) unsigned char plan_storage[kOnStack * sizeof(JerkLimitedPlan)];
  std::vector<JerkLimitedPlan> plans_heap;
  JerkLimitedPlan* plans = reinterpret_cast<JerkLimitedPlan*>(plan_storage);
  if (axes.size() > kOnStack) {
    plans_heap.resize(axes.size());
    plans = plans_heap.data();
  }
  size_t n_plans = 0;
  auto is_rest = [&](size_t i) -> bool { return plan_of[i] < 0; };
  double T = 0;
  bool blocked = false;
  for (size_t i = 0; i < axes.size(); ++i) {
    // (a request's own duration is ignored: checked without it)
    const AxisRequest* r = &axes[i];
    AxisRequest without_duration;
    if (r->duration) {
      without_duration = *r;
      without_duration.duration.reset();
      r = &without_duration;
    }
    bool rest = true;
    auto limits = check_request(*r, rest);
    if (!limits) return false;
    if (rest) {
      plan_of[i] = -1;
      best[i] = time_optimal(std::abs(axes[i].qf - axes[i].q0), *limits);
      T = std::max(T, total(best[i]));
    } else {
      plan_of[i] = static_cast<int>(n_plans);
      JerkLimitedPlan* plan = plans_heap.empty() ? new (plans + n_plans) JerkLimitedPlan : plans + n_plans;
      ++n_plans;
      if (plan_jerk_limited_into(state_move(axes[i]), kinematic_limits(*limits), *plan)) return false;
      T = std::max(T, plan->durations.t_min);
      blocked = blocked || plan->durations.blocked_count > 0;
    }
  }
  if (blocked) {
    std::vector<DurationSet> sets;
    for (size_t k = 0; k < n_plans; ++k) sets.push_back(plans[k].durations);
    T = earliest_common_duration(sets, T);
  }
  // zero (every axis standing still): each axis' own optimum; else T itself must be a valid
  // duration (a minimum over 1e15 s is not), checked once for all axes
  if (T > 0 && !supported_duration(T)) return false;
  std::optional<double> common = std::nullopt;
  if (T > 0) common = T;
  for (size_t i = 0; i < axes.size(); ++i) {
    const AxisRequest& r = axes[i];
    const JerkLimits l{*r.limits.vmax, *r.limits.amax, *r.limits.jmax, r.limits.vmin.value_or(0),
                       r.limits.amin.value_or(0)};
    const auto e = is_rest(i) ? plan_checked_into(r, common, l, best[i], out[i])
                              : plan_general_into(r, l, plans[plan_of[i]], common, out[i]);
    if (e) return false;
  }
  return true;
}

}  // namespace trajsim::planners
