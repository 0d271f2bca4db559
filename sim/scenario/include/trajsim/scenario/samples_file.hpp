// A trajectory file: time-stamped joint samples a user's own planner wrote, for the `samples`
// profile (profile: {type: samples, file: traj.csv}).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/planners/via_points.hpp"

namespace trajsim::sim {

/// The most samples a trajectory file holds (a 1 kHz trajectory of 1000 s).
inline constexpr std::size_t kMaxSamples = 1000000;

/// A trajectory file's contents: the joints its columns name and the samples, times from 0.
struct SamplesFile {
  std::vector<std::string> joints;  //!< NAME of each q:NAME column, in order
  planners::Samples samples;        //!< times shifted so that the first sample is t = 0
};

/// Parses a trajectory CSV. Lines starting with '#' and blank lines are skipped; the first other
/// line is the header, then one line per sample:
///     t,q:J1,...,q:Jn[,qd:J1,...,qd:Jn[,qdd:J1,...,qdd:Jn]]
/// t in [s], strictly increasing (the first sample is the start of the move: times are shifted
/// to begin at 0); positions in [rad] or [m], velocities per [s], accelerations per [s^2]; the
/// velocity and acceleration columns, when present, name the same joints in the same order. At
/// least two samples, at most kMaxSamples. Errors name the source, the line, the column and the
/// rule ("traj.csv:7: column 3 (q:elbow): 'x' is not a number").
Result<SamplesFile> parse_samples_csv(std::string_view text, const std::string& source);

/// Parses a ROS JointTrajectory as YAML (trajectory_msgs/JointTrajectory, as `ros2 topic echo`
/// or a saved message prints it; a `header` is ignored):
///     joint_names: [J1, ..., Jn]
///     points:
///       - positions: [...]          # n values
///         velocities: [...]         # n values, or [] (then at every point)
///         accelerations: [...]      # likewise; given only with velocities
///         time_from_start: {sec: 0, nanosec: 0}   # ROS 2; ROS 1's {secs, nsecs}; or seconds
/// The same samples as a CSV's (times shifted to begin at 0, strictly increasing, 2 to
/// kMaxSamples points); errors name the source, the line and the key path.
Result<SamplesFile> parse_joint_trajectory_yaml(const std::string& text, const std::string& source);

/// A trajectory file by its extension: .yaml or .yml a ROS JointTrajectory, anything else a
/// CSV (a regular file within 512 MiB); errors name the path.
Result<SamplesFile> load_samples_file(const std::string& path);

}  // namespace trajsim::sim
