// RobotPathDynamics: a robot's inverse dynamics along a path, from its MuJoCo model, in the form
// the time-optimal path parameterization takes (planners::PathDynamics).
#pragma once

#include <memory>
#include <vector>

#include "trajsim/model/robot.hpp"
#include "trajsim/planners/topp.hpp"

namespace trajsim::sim {

/// tau = a sdd + b sd^2 + c for the robot's controlled joints at a path point (q, q', q''): three
/// mj_inverse evaluations of the model (c at rest, a + c with qacc = q', b + c with qvel = q' and
/// qacc = q''), so a = M(q) q' with the armature, b = M(q) q'' + C(q, q') q', c = g(q), payload
/// and all. Left out, and said so wherever a TOPP plan is reported: passive forces (the joints'
/// viscous damping, which is proportional to sd and cannot be written in this form, and
/// springs), contacts and constraints (joint limits). Passive joints (a compliant robot's springs
/// and flexible links) are held at their reference position qpos0, at rest: the torque the
/// motors would need if the springs were rigid, which is what they need on average.
class RobotPathDynamics final : public planners::PathDynamics {
 public:
  explicit RobotPathDynamics(const Robot& robot);
  ~RobotPathDynamics() override;
  RobotPathDynamics(const RobotPathDynamics&) = delete;
  RobotPathDynamics& operator=(const RobotPathDynamics&) = delete;

  std::size_t size() const override { return joints_.size(); }
  void coefficients(const double* q, const double* dq, const double* ddq, double* a, double* b, double* c) override;

  /// The joint torques at joint positions q, velocities qd and accelerations qdd (one
  /// mj_inverse, the same exclusions): the direct form a check of a plan uses.
  void torque(const double* q, const double* qd, const double* qdd, double* tau);

 private:
  // qpos = qpos0 with the controlled joints at q; qvel, qacc zero
  void set_point(const double* q);

  std::vector<JointInfo> joints_;
  mjModel* model_ = nullptr;  // the robot's model with passive forces, contacts and constraints off
  DataPtr data_;
};

}  // namespace trajsim::sim
