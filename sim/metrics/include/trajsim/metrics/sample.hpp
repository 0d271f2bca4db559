// Sample: one recorded instant of a run, streamed from the Runner to its sinks
// (the HDF5 recorder, the metrics). Sinks copy what they keep: the spans point
// into the runner's buffers and are valid only during the call.
#pragma once

#include <Eigen/Core>
#include <span>

namespace trajsim::sim {

/// One instant of a run. Joint arrays have the robot's dof() entries, in
/// actuator order; units are [rad] / [m] and their rates, [N·m] / [N].
struct Sample {
  double t = 0;                      //!< time since the start of the move [s]
  std::span<const double> q_ref;     //!< reference position
  std::span<const double> qd_ref;    //!< reference velocity
  std::span<const double> qdd_ref;   //!< reference acceleration
  std::span<const double> qddd_ref;  //!< reference jerk
  /// measured position: the true state (what the encoders read, but for a scenario's sensor noise)
  std::span<const double> q;
  std::span<const double> qd;       //!< measured velocity, likewise the true state
  std::span<const double> torque;   //!< applied actuator torque, after saturation
  std::span<const bool> saturated;  //!< per actuator: the command was clipped at its limit
  /// The passive joints' positions, their springs' deflection (Robot::passive_joints() order,
  /// [rad] or [m]); empty for a rigid robot
  std::span<const double> deflection;
  Eigen::Vector3d tool_ref = Eigen::Vector3d::Zero();  //!< tool position the reference implies [m]
  Eigen::Vector3d tool = Eigen::Vector3d::Zero();      //!< simulated tool position [m]
  /// The tool's accelerometer: the tool site's proper acceleration (gravity included, as
  /// MuJoCo's accelerometer sensor reads it) in the tool site's frame [m/s^2]
  Eigen::Vector3d tool_acc = Eigen::Vector3d::Zero();
};

/// Receives the samples of a run in time order, at a constant sample period.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void add(const Sample& s) = 0;
};

}  // namespace trajsim::sim
