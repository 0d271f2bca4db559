// 7-segment S-curve: jerk-limited motion under vmax, amax and jmax.
//
// Rest-to-rest moves (v0 = vf = a0 = af = 0) are planned by the closed forms of
// scurve.cpp (below); moves between arbitrary states (any v0, a0, vf, af; j0 = jf = 0) by
// plan_jerk_limited / fit_jerk_limited (scurve_general.hpp), whose profile may start with
// up to two brake phases ("brake", "brake-const") before the seven. The profile always
// has the seven phases, in order, "acc-jerk-in", "acc-const", "acc-jerk-out",
// "cruise", "dec-jerk-in", "dec-const", "dec-jerk-out"; a phase the move does not
// need (no constant acceleration when amax is not reached, no cruise when vmax is
// not reached) is kept with zero length, so the phase table has a stable shape.
// Jerk phases apply +-jmax; a zero-length move applies no jerk at all.
#pragma once

#include <optional>
#include <vector>

#include "trajsim/planners/profile.hpp"
#include "trajsim/planners/request.hpp"
#include "trajsim/planners/scurve_general.hpp"

namespace trajsim::planners {

/// The shortest duration [s] of an S-curve for the request under its vmax, amax
/// and jmax (all three required). Errors name the missing or infeasible field.
/// Equals plan_scurve(r).duration() bit for bit when r.duration is unset.
Result<double> scurve_min_duration(const AxisRequest& r);

/// An S-curve for the request: time-optimal when r.duration is unset, otherwise
/// fitted to r.duration (which must be at least the minimum; the error says the
/// minimum). Phases carry the jerk of each of the seven segments.
///
/// Fitting policy (time synchronization within the limits, as the trapezoid):
/// amax and jmax stay the limits the ramps use, and the cruise velocity is
/// lowered to the one value that makes the duration. The duration decreases
/// strictly with the cruise velocity, so that value is unique. When it falls
/// below amax^2/jmax the ramps no longer reach amax: each is two jerk phases
/// with peak acceleration sqrt(v jmax). A zero-length move fitted to a duration
/// holds q0 in a cruise at zero velocity. A duration shorter than the minimum by
/// rounding only (1e-12 relative) gives the time-optimal profile.
Result<Profile> plan_scurve(const AxisRequest& r);

/// The durations [s] the move can take: [t_min, inf), without the blocked intervals of a
/// start in motion (none from rest). r.duration is ignored.
Result<DurationSet> scurve_durations(const AxisRequest& r);

/// What plan_synchronized(Family::scurve, axes, duration) gives, its profiles bit
/// for bit, with each request checked once instead of twice (the general path
/// checks it for the minimum duration and again for the fitted plan), written into
/// `out` (resized to the axes, each profile's storage reused). False when any request
/// or the common duration is invalid (`out` then holds nothing meaningful):
/// plan_synchronized then takes the general path, which names the axis and the field.
bool plan_scurve_synchronized(const std::vector<AxisRequest>& axes, std::optional<double> duration,
                              std::vector<Profile>& out);

}  // namespace trajsim::planners
