// Trajectories through via points over N joints: cubic spline and LSPB.
#pragma once

#include <cstddef>

#include <optional>
#include <vector>

#include "trajsim/planners/joint_trajectory.hpp"

namespace trajsim::planners {

/// Via points of an N-joint path: points[k][i] is joint i at via point k, reached at times[k].
/// The most via points a plan takes (start and end included): far more than any path needs,
/// and few enough that the linear solves of a spline through them stay within milliseconds
/// and megabytes (#16 class 5: a bounded input).
inline constexpr std::size_t kMaxViaPoints = 10000;

struct ViaPoints {
  std::vector<double> times;                //!< strictly increasing, times[0] = 0 [s]
  std::vector<std::vector<double>> points;  //!< one row per via point, one column per joint
};

/// The checks every via-point planner makes first (cubic spline, LSPB, bspline5): at least
/// two points, one time per point, times[0] = 0 and strictly increasing, the same number of
/// joints in every point, everything finite. The error names the field, the value and the rule.
std::optional<Error> check_via_points(const ViaPoints& via);

/// Clamped cubic spline: passes every via point at its time, with velocity
/// v0[i] / vf[i] at the ends (zero when empty) and continuous acceleration at
/// every interior point. Phases are the intervals, named "spline".
Result<JointTrajectory> plan_cubic_spline(const ViaPoints& via, std::vector<double> v0 = {},
                                          std::vector<double> vf = {});

/// Linear segments with parabolic blends (LSPB): starts and ends at rest on the
/// first and last points; blends[k] > 0 is the blend length at via point k [s].
/// The end blends lie inside the motion ([0, b0] and [T - bn, T]); interior
/// blends are centred on times[k], so the path passes near, not through,
/// interior points (off by (v_out - v_in) b / 8). Phases: "blend", "linear".
/// A single blend value applies to every point.
Result<JointTrajectory> plan_lspb(const ViaPoints& via, std::vector<double> blends);

}  // namespace trajsim::planners
