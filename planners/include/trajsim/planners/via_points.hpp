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

/// The state of every joint at each via point: q[k][i], v[k][i], a[k][i] at via point k.
struct ViaStates {
  std::vector<std::vector<double>> q, v, a;
};

/// Time-stamped samples of a trajectory made elsewhere (a user's own planner): at times[k]
/// the positions q[k], and optionally the velocities v[k] and accelerations a[k] (each either
/// empty or one row per sample, one column per joint).
struct Samples {
  std::vector<double> times;  //!< strictly increasing, times[0] = 0 [s]
  ViaStates states;           //!< q (required), v, a (optional: empty, or given at every sample)
};

/// The trajectory through the samples by the interpolant their data determine exactly, on
/// each interval between two samples (phases "samples"):
///  - q, v and a: the quintic Hermite matching q, v, a at both ends (C2; a quintic, e.g. a
///    quintic move sampled anywhere, is reproduced exactly);
///  - q and v: the cubic Hermite matching q and v at both ends (C1: the acceleration steps at
///    the samples, as ROS's joint_trajectory_controller interpolates such a trajectory);
///  - q only: the clamped cubic spline through the points (plan_cubic_spline: C2, at rest at
///    both ends; ROS would interpolate linearly, with velocity steps a controller cannot track).
/// Errors name the sample and the joint.
Result<JointTrajectory> plan_samples(const Samples& samples);

/// The states of `traj` at `times` (e.g. a bspline5 optimum at its via times); magnitudes
/// below 1e-15 (a zero, rounded) are written as 0.
ViaStates via_states(const JointTrajectory& traj, const std::vector<double>& times);

/// Jerk-limited segments through via states: between via points k and k + 1, the
/// time-optimal synchronized S-curve from (q, v, a)[k] to (q, v, a)[k + 1] (plan_synchronized,
/// Family::scurve: each joint within its vmax, amax, jmax, all arriving together at the
/// earliest duration every joint can take). The path passes every via point exactly, with the
/// given velocity and acceleration; between them it is what the time-optimal segments make
/// of it. What MoveIt's Ruckig smoothing does with a time-parameterized trajectory's waypoints.
/// Each segment takes no longer than any motion between the same states within the same
/// limits (e.g. the trajectory the states came from). A via velocity or acceleration of at most
/// 1e-9 times its limit in magnitude is taken as 0 (a joint at rest, rounded). Errors name the
/// segment and the joint.
/// With `times` set, it receives the time of each via point on the result [s].
Result<JointTrajectory> plan_scurve_via(const ViaStates& via, const std::vector<Limits>& limits,
                                        std::vector<double>* times = nullptr);

}  // namespace trajsim::planners
