// Trapezoidal velocity profile: time-optimal under vmax and amax.
#pragma once

#include <optional>
#include <vector>

#include "trajsim/planners/profile.hpp"
#include "trajsim/planners/request.hpp"
#include "trajsim/planners/scurve_general.hpp"

namespace trajsim::planners {

/// The shortest duration [s] of a trapezoidal profile from (q0, v0) to (qf, vf)
/// under vmax and amax (both required; |vf| <= vmax; |v0| > vmax is first braked at
/// amax to vmax, phase "brake").
Result<double> trapezoidal_min_duration(const AxisRequest& r);

/// The durations [s] the move can take: [t_min, inf) without at most one blocked
/// interval (a moving start reaches the target at t_min, or by turning back after a
/// later time, but not in between). r.duration is ignored.
Result<DurationSet> trapezoidal_durations(const AxisRequest& r);

/// A trapezoidal profile (phases "accel", "cruise", "decel"): time-optimal when
/// r.duration is unset (triangular when vmax is not reached), otherwise fitted
/// to r.duration with both ramps at amax and the lowest cruise velocity that
/// makes it; a duration inside a blocked interval is an error. a0, af, j0, jf must be
/// zero. A start beyond vmax is braked first (phase "brake" before the three).
Result<Profile> plan_trapezoidal(const AxisRequest& r);

/// What plan_synchronized(Family::trapezoidal, axes, duration) gives, its profiles bit
/// for bit, each request checked once, written into `out` (resized to the axes, each
/// profile's storage reused). False when any request or the common duration is invalid
/// (`out` then holds nothing meaningful): plan_synchronized then takes the general path,
/// which names the axis.
bool plan_trapezoidal_synchronized(const std::vector<AxisRequest>& axes, std::optional<double> duration,
                                   std::vector<Profile>& out);

}  // namespace trajsim::planners
