// A MoveIt joint_limits.yaml: the limits a MoveIt configuration plans within, for a scenario's
// `profile.limits_file`.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

/// One joint's limits from the file; unset where the file has none.
struct FileJointLimits {
  std::optional<double> vmax;  //!< max_velocity, when has_velocity_limits [rad/s] or [m/s]
  std::optional<double> amax;  //!< max_acceleration, when has_acceleration_limits
  std::optional<double> jmax;  //!< max_jerk, when has_jerk_limits (MoveIt 2)
  int line = 0;                //!< the joint's line in the file, for messages
};

/// Parses MoveIt's joint_limits.yaml (moveit_setup_assistant's and ros2_control's form):
///     joint_limits:
///       shoulder_pan_joint:
///         has_velocity_limits: true
///         max_velocity: 3.15
///         has_acceleration_limits: true
///         max_acceleration: 5.0
///         has_jerk_limits: false
/// A limit counts only with its has_*_limits: true, and must then be positive. Other keys of
/// an entry (position and effort limits, soft limits) and the top level's scaling factors
/// (default_velocity_scaling_factor, ...) are MoveIt's own and left alone: the maxima are the
/// limits. Errors name the source, the line and the key path.
Result<std::map<std::string, FileJointLimits>> parse_moveit_joint_limits(const std::string& text,
                                                                         const std::string& source);

/// parse_moveit_joint_limits of a file (a regular file within 4 MiB); errors name the path.
Result<std::map<std::string, FileJointLimits>> load_moveit_joint_limits(const std::string& path);

}  // namespace trajsim::sim
