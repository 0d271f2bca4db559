// Jerk-limited (third-order) moves between arbitrary states of one axis: start (q0, v0, a0),
// target (qf, vf, af), limits vmax, amax, jmax with optional asymmetric minima vmin, amin.
// (Second order: trapezoidal.hpp.)
//
// Time-optimal moves. A start state outside the limits (v0 or a0 beyond a limit, or a
// velocity that will overshoot vmax whatever the jerk: a0 > 0 and v0 + a0^2/(2 jmax) > vmax,
// or the mirror image below vmin)
// is first brought back into them by a brake of at most two phases at full jerk and full
// acceleration toward the limit (the brake Ruckig uses: along it the violation decreases
// monotonically, and it is the fastest way back inside); from the braked state the move is
// time-optimal. Within the limits the time-optimal profile is, in one of the two directions
// (jerk sign s = +1 or -1), one of
//   - a cruise at v = vmax (s = +1) or vmin (s = -1): the time-optimal velocity change to
//     (vmax, 0), the cruise, the time-optimal velocity change from there to (vf, af);
//   - jerk s, -s, s with the first and last plateaus of zero jerk (at a = amax and a = amin
//     for s = +1, the other way round for s = -1) present or not: the four cases "none",
//     "acc0", "acc1", "acc0_acc1". With
//     the time-optimal jerk switching at most twice (Pontryagin: the jerk's switching function
//     is a quadratic in t between constraint arcs), this is every profile without a cruise.
// Each case's unknown phase length is a root of a quartic (or a quadratic for acc0_acc1),
// derived in closed form in scurve_general.cpp; every valid candidate of every case and both
// directions is kept, not only the fastest: they are the extremal durations of the move.
//
// Durations. From a state in motion the set of durations a move can take is [t_min, inf)
// without up to two open intervals (the "blocked intervals": an axis moving toward the target
// too fast reaches it at t_min, or by turning back after some later time, but not in between).
// Sorted, the extremal durations d0 < d1 < d2 < ... bound it: [d0, d1] U [d2, d3] U ... U
// [d_last, inf). Multi-axis synchronization takes the earliest duration no axis blocks.
//
// Fitted moves. A move fitted to a duration T (an allowed one) keeps the limits; its profile
// is, tried in this order: the extremal profile when T is an extremal duration; a cruise at
// the velocity w that makes T (the two velocity changes time-optimal); jerk s, -s, s with
// plateaus of zero jerk below the limits (one plateau, two equal ones, or one at the limit
// and the other free); jerk s, -s, s, -s without plateaus (between an extremal profile of
// one direction and one of the other), or with its first or last peak held at the limit; a
// start or end plateau below a0 or af; a plateau at the limit beside one below it, on the
// same side of the jerk's switch. Each has one unknown, a root of a quadratic or of an
// equation sampled and bisected on a bracket.
// Coverage, measured (not proven; tests/planners/scurve_general_test.cpp): of 10^6 random
// moves, 4,717,204 fits at allowed durations (symmetric limits) and 4,609,514 (asymmetric)
// all found a profile, and so did 6,070,773 and 5,935,150 fits on a dense grid of durations
// just above t_min; a miss is reported as an error naming the duration.
//
// After the end. A profile holds its end state: q, v and a as at the target, jerk 0 (as
// Profile does). A non-zero target velocity or acceleration is not integrated on: the move
// that follows is planned from that state (it is what a plan with vf, af is for).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "trajsim/planners/profile.hpp"
#include "trajsim/planners/request.hpp"

namespace trajsim::planners {

/// Limits of one axis: vmin <= v <= vmax, amin <= a <= amax, |j| <= jmax. The maxima are
/// positive, the minima negative; a minimum left at 0 is the negative maximum (symmetric
/// limits, the usual case).
struct KinematicLimits {
  double vmax = 0;  //!< velocity limit, per [s]
  double amax = 0;  //!< acceleration limit, per [s^2]
  double jmax = 0;  //!< jerk limit, per [s^3] (unused by second-order moves)
  double vmin = 0;  //!< lower velocity limit (< 0), per [s]; 0: -vmax
  double amin = 0;  //!< lower acceleration limit (< 0), per [s^2]; 0: -amax
  double v_lower() const { return vmin < 0 ? vmin : -vmax; }
  double a_lower() const { return amin < 0 ? amin : -amax; }
};

/// One axis' move between two states: start (q0, v0, a0), target (qf, vf, af).
struct StateMove {
  double q0 = 0;  //!< start position
  double v0 = 0;  //!< start velocity, per [s]
  double a0 = 0;  //!< start acceleration, per [s^2]
  double qf = 0;  //!< target position
  double vf = 0;  //!< target velocity, per [s]
  double af = 0;  //!< target acceleration, per [s^2]
};

/// A profile of constant-jerk phases as flat data: phase k lasts t[k] [s] at jerk j[k]
/// (per [s^3]) from the state b[k] at time start[k]; b[count] is the end state. Up to two
/// brake phases come first ("brake", "brake-const"), then seven: "acc-jerk-in", "acc-const",
/// "acc-jerk-out", "cruise", "dec-jerk-in", "dec-const", "dec-jerk-out" (zero-length ones
/// kept, as in plan_scurve; in a profile of the other direction or between the two, a
/// phase's jerk sign is its own, the names only say its place).
struct PhaseProfile {
  static constexpr int kMaxPhases = 9;
  int count = 0;         //!< phases in use
  int brake_phases = 0;  //!< leading brake phases (0, 1 or 2)
  // (entries beyond count are unset: not zeroed, which cost more than planning)
  std::array<double, kMaxPhases> t;          //!< phase durations [s]
  std::array<double, kMaxPhases> j;          //!< phase jerks, per [s^3]
  std::array<double, kMaxPhases + 1> start;  //!< phase start times [s]; start[count] = duration
  std::array<State, kMaxPhases + 1> b;       //!< state at each phase start (j = phase jerk)

  /// Total duration [s].
  double duration() const { return start[count]; }
  /// Exact q, v, a, j at time t [s]: the start state before 0, the end state (jerk 0) after
  /// the end; NaN holds the start.
  State at(double t) const;
  /// Phase names, in order (static strings).
  const char* name(int k) const;
  /// The same motion as a Profile (one Segment per phase).
  Profile to_profile() const;
  /// to_profile() written into `out`, reusing its storage.
  void write_to(Profile& out) const;
};

/// Durations a move can take: [t_min, inf) without `blocked` open intervals.
struct DurationSet {
  double t_min = 0;  //!< the time-optimal duration [s]
  int blocked_count = 0;
  std::array<std::array<double, 2>, 2> blocked{};  //!< open intervals (left, right) [s]

  /// Whether a move of duration T [s] exists.
  bool allows(double T) const;
};

/// Everything step one finds: the time-optimal profile, the allowed durations, and the
/// profile of each blocked interval's right end (the earliest duration after it).
struct JerkLimitedPlan {
  PhaseProfile fastest;
  DurationSet durations;
  std::array<PhaseProfile, 2> after_blocked;  //!< for durations.blocked[i][1]
  /// (internal: the problem step one solved, checked, braked and normalized; the fits of
  /// fit_jerk_limited start from it instead of doing all that again)
  std::array<double, 20> prepared;
};

/// The time-optimal jerk-limited move and its allowed durations. Errors: a target state
/// outside the limits (|vf| > vmax, |af| > amax, or a target that cannot be reached without
/// exceeding vmax: its velocity at zero acceleration, vf - af|af|/(2 jmax), is out of range),
/// a start more than 1e6 times beyond a limit, a minimum more than 1000 times its maximum
/// in magnitude or less than 1/1000 of it (too far, or too asymmetric, to plan exactly), or
/// no profile found (a numerical failure, reported, never expected).
Result<JerkLimitedPlan> plan_jerk_limited(const StateMove& m, const KinematicLimits& l);

/// plan_jerk_limited written into `plan` (no copy of its profiles): the error, or nothing.
std::optional<Error> plan_jerk_limited_into(const StateMove& m, const KinematicLimits& l, JerkLimitedPlan& plan);

/// The jerk-limited move fitted to duration T [s]; the plan from plan_jerk_limited(m, l).
/// Errors: T below the minimum or inside a blocked interval (the message says the allowed
/// durations), or no profile found.
Result<PhaseProfile> fit_jerk_limited(const StateMove& m, const KinematicLimits& l, const JerkLimitedPlan& plan,
                                      double T);

/// fit_jerk_limited written into `out` (no copy of the profile): the error, or nothing.
std::optional<Error> fit_jerk_limited_into(const StateMove& m, const KinematicLimits& l, const JerkLimitedPlan& plan,
                                           double T, PhaseProfile& out);

/// A profile of exactly duration T [s] found by the fitting cases, without consulting the
/// allowed durations: what fit_jerk_limited does for a T it allows. For tests: there must be
/// none below t_min nor inside a blocked interval.
std::optional<PhaseProfile> find_jerk_limited(const StateMove& m, const KinematicLimits& l, double T);

/// The earliest duration [s] at or after `from` that every set allows (the synchronized
/// duration of several axes when `from` is their largest t_min).
double earliest_common_duration(const std::vector<DurationSet>& sets, double from);

}  // namespace trajsim::planners
