// Robot: an immutable MuJoCo model plus the metadata trajsim needs (joint
// names and limits, the tool site). Runs share the model and own their mjData.
//
// Conventions every trajsim model follows (checked when loading, every problem reported at
// once: model_inspection.hpp, `trajsim inspect`):
//   - each controlled joint (hinge or slide) is driven by one torque motor:
//     an actuator with a joint transmission, gear 1, fixed gain 1, no bias and
//     no activation, whatever its name; the controlled joints are listed in
//     model order, each with its actuator (JointInfo::actuator_id). Other
//     hinges and slides are passive;
//   - a symmetric ctrlrange [-effort, effort] is the effort limit; an
//     actuator without ctrllimited has no limit (+inf);
//   - velocity limits are MJCF custom numerics <numeric name="velocity_limit:JOINT"
//     data="V"/> in [rad/s] or [m/s]; a joint without one has no limit (+inf);
//   - the tool is a site named "tool", or as the loader is told (a scenario's `tool:` key).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/model/model_inspection.hpp"
#include "trajsim/model/urdf_import.hpp"

namespace trajsim::sim {

/// Deletes an mjData; the deleter of DataPtr.
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

/// The mutable state of one run, owned by that run.
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// What a controlled joint moves: an angle or a distance.
enum class JointType { revolute, prismatic };

/// One controlled (actuated) joint and its limits. Units are [rad] for
/// revolute joints and [m] for prismatic ones (and their rates and efforts).
struct JointInfo {
  /// Joint name (its actuator's may differ).
  std::string name;
  /// Revolute (MuJoCo hinge) or prismatic (MuJoCo slide).
  JointType type = JointType::revolute;
  /// Index of the joint in mjModel (jnt_*).
  int joint_id = -1;
  /// Index of the joint's position in mjData::qpos.
  int qpos_adr = -1;
  /// Index of the joint's velocity in mjData::qvel (and qfrc_*, dof_*).
  int dof_adr = -1;
  /// Index of the joint's motor in mjData::ctrl.
  int actuator_id = -1;
  /// Lower position limit in [rad] or [m]; -inf when the joint is unlimited.
  double lower = 0.0;
  /// Upper position limit in [rad] or [m]; +inf when the joint is unlimited.
  double upper = 0.0;
  /// Velocity limit in [rad/s] or [m/s]; +inf when the model states none.
  double velocity_limit = 0.0;
  /// Effort limit |tau| <= effort_limit in [N·m] or [N]; +inf when unlimited.
  double effort_limit = 0.0;
};

/// One passive joint (a hinge or slide without a motor): a spring and damper of
/// a flexible joint or a flexible link. Units are those of its type: [rad] or [m].
struct PassiveJointInfo {
  /// Joint name.
  std::string name;
  /// Revolute (MuJoCo hinge) or prismatic (MuJoCo slide).
  JointType type = JointType::revolute;
  /// Index of the joint in mjModel (jnt_*).
  int joint_id = -1;
  /// Index of the joint's position in mjData::qpos.
  int qpos_adr = -1;
  /// Index of the joint's velocity in mjData::qvel (and qfrc_*, dof_*).
  int dof_adr = -1;
  /// Spring stiffness (mjModel::jnt_stiffness) in [N·m/rad] or [N/m].
  double stiffness = 0.0;
  /// Viscous damping (mjModel::dof_damping) in [N·m·s/rad] or [N·s/m].
  double damping = 0.0;
};

/// The tool site's name unless a scenario's `tool:` key says otherwise.
inline constexpr const char* kDefaultToolSite = "tool";

/// An immutable robot model. Copies are cheap and share the same mjModel.
class Robot {
 public:
  /// Loads a robot from a file, by extension: ".xml" is MJCF (mj_loadXML),
  /// ".urdf" goes through import_urdf_file; the tool is the site named `tool_site`. Errors
  /// name the file, and a model that breaks the conventions gets every problem at once
  /// (model_inspection.hpp).
  static Result<Robot> load(const std::string& path, const std::string& tool_site = kDefaultToolSite);

  /// What the model in the file offers and lacks (trajsim inspect): compiled, not checked.
  /// Errors: the file cannot be read or compiled.
  static Result<ModelReport> inspect(const std::string& path, const std::string& tool_site = kDefaultToolSite);

  /// Compiles MJCF text. Relative file names in it resolve against the working
  /// directory; `source` names the text in errors and is the fallback name.
  static Result<Robot> from_mjcf_string(const std::string& xml, const std::string& source = "MJCF string",
                                        const std::string& tool_site = kDefaultToolSite);

  /// Compiles MJCF text whose assets are held in memory (the URDF importer's
  /// output), through MuJoCo's virtual file system: nothing touches the disk.
  static Result<Robot> from_mjcf(const MjcfModel& mjcf, const std::string& source = "MJCF model",
                                 const std::string& tool_site = kDefaultToolSite);

  /// A copy of this robot carrying a point mass [kg] at the tool site, merged
  /// into the tool's body (mass, centre of mass and inertia by the parallel-axis
  /// theorem; derived constants recomputed with mj_setConst). mass = 0 returns *this.
  Result<Robot> with_payload(double mass) const;

  /// A copy of this robot whose passive joints have the given spring stiffness
  /// [N·m/rad] or [N/m] and damping [N·m·s/rad] or [N·s/m], one entry each per
  /// passive joint in passive_joints() order (finite, >= 0). Only
  /// mjModel::jnt_stiffness and dof_damping change.
  Result<Robot> with_passive_parameters(const std::vector<double>& stiffness, const std::vector<double>& damping) const;

  /// Whether any two of the model's geoms can ever touch: an explicit <pair>, or two geoms
  /// of different bodies whose masks pass MuJoCo's test (contype_a & conaffinity_b or
  /// contype_b & conaffinity_a non-zero). Conservative: <exclude> and the parent-child filter
  /// are not consulted, so a pair they drop still counts. The URDF import's collision geoms
  /// (contype 1, conaffinity 0) touch none of each other: the UR5 has no such pair; nor do the
  /// shipped SCARA models (their geoms are contype 0).
  bool geoms_can_collide() const;

  /// A copy whose contact detection is on (MuJoCo's default) or off (mjDSBL_CONTACT: no
  /// mj_collision, no contact constraints). The same robot when it already is.
  Result<Robot> with_contacts(bool enabled) const;

  /// Whether contact detection is on (mjDSBL_CONTACT not set).
  bool contacts_enabled() const;

  /// A copy whose links collide with each other, adjacent ones excluded: every geom of a
  /// moving or fixed link that has a collision filter (contype or conaffinity set) gets its
  /// body's own bit as contype and every other body's bit but its neighbours' as conaffinity
  /// (its nearest ancestor with collision geoms, and the bodies whose nearest such ancestor it
  /// is: the bodies between, e.g. a flexible joint's rotor, have none), so that two geoms meet
  /// only when their links are not joined by one joint, a spring or a weld (also below a body
  /// welded to the world, which MuJoCo's parent filter passes), and contact detection on. Refused for a model of more than 31 such bodies (one bit each).
  Result<Robot> with_self_collision() const;

  /// What touches at the joint position q (one value per joint): "" when nothing, else e.g.
  /// "shoulder_link and forearm_link touch (29.8 mm deep; 5 contacts)".
  std::string touching_at(const std::vector<double>& q) const;

  /// The model name (MJCF <mujoco model>, URDF <robot name>), else the file stem.
  const std::string& name() const { return name_; }

  /// The compiled model, shared by every copy of this Robot.
  const mjModel* model() const { return model_.get(); }

  /// The compiled model as a shared pointer, for holders that outlive this Robot.
  const std::shared_ptr<const mjModel>& shared_model() const { return model_; }

  /// Creates a fresh mjData for one run: the reference pose qpos0, zero
  /// velocity, mj_forward already run (site and body poses are valid).
  DataPtr make_data() const;

  /// The controlled joints, in model order.
  const std::vector<JointInfo>& joints() const { return joints_; }

  /// Number of controlled joints (== actuators, == mjModel::nu).
  int dof() const { return static_cast<int>(joints_.size()); }

  /// The passive hinge and slide joints (the compliance), in model order; empty
  /// for a rigid robot. Other joint kinds (free, ball) are not the robot's.
  const std::vector<PassiveJointInfo>& passive_joints() const { return passive_; }

  /// Names of the controlled joints, in order.
  std::vector<std::string> joint_names() const;

  /// Lower position limits in [rad] or [m] (-inf where unlimited).
  Eigen::VectorXd lower_limits() const;
  /// Upper position limits in [rad] or [m] (+inf where unlimited).
  Eigen::VectorXd upper_limits() const;
  /// Velocity limits in [rad/s] or [m/s] (+inf where not stated).
  Eigen::VectorXd velocity_limits() const;
  /// Effort limits in [N·m] or [N] (+inf where unlimited).
  Eigen::VectorXd effort_limits() const;

  /// Id of the tool site in mjModel (site_* arrays, mjData::site_xpos).
  int tool_site_id() const { return tool_site_id_; }
  /// Name of the tool site ("tool" unless the loader was given another).
  const std::string& tool_site_name() const { return tool_site_name_; }

 private:
  Robot() = default;
  // takes ownership of `m`, checks the conventions, reads the metadata
  static Result<Robot> from_model(mjModel* m, const std::string& source, const std::string& fallback_name,
                                  const std::string& tool_site);

  std::shared_ptr<const mjModel> model_;
  std::string name_;
  std::vector<JointInfo> joints_;
  std::vector<PassiveJointInfo> passive_;
  int tool_site_id_ = -1;
  std::string tool_site_name_;
};

}  // namespace trajsim::sim
