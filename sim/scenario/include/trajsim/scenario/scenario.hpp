// Scenario: one move on one robot, read from YAML and validated once.
//
// The YAML maps 1:1 onto these structs (see scenarios/ur5_p2p.yaml for a
// commented example). Joint values are in [rad] (revolute) or [m] (prismatic);
// every other quantity is SI.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/planners/shaper.hpp"
#include "trajsim/planners/stop.hpp"
#include "trajsim/scenario/cartesian_path.hpp"
#include "trajsim/scenario/joint_limits_file.hpp"
#include "trajsim/scenario/samples_file.hpp"

namespace trajsim::sim {

/// One input shaper of `profile.shaper` (planners/shaper.hpp): its design and the mode it is
/// designed for, a frequency given or a closed-loop mode of the model.
struct ShaperSpec {
  /// The design; unset, the entry is only the design target of profile names with a suffix
  /// (`trapezoidal+zvd`), and profiles named without one are not shaped.
  std::optional<planners::ShaperType> type;
  std::optional<double> frequency_hz;  //!< the mode's natural frequency [Hz], or
  double damping_ratio = 0;            //!< its damping ratio in [0, 1) (with frequency_hz)
  /// or the model's closed-loop mode at the goal (summary.json model.closed_loop_modes):
  /// 1, 2, ... in ascending frequency, or 0 for the dominant one (`mode: dominant`)
  std::optional<int> mode;
};

/// A profile name as --profile, --profiles and checks take it: a family, optionally with a
/// shaper design after a '+' (`trapezoidal+zvd`: the trapezoid shaped by ZVD designed on the
/// scenario's `profile.shaper` targets, or on the dominant closed-loop mode without them).
struct ProfileName {
  std::string family;
  std::optional<planners::ShaperType> shaper;
};

/// The longest scenario or sweep name [bytes].
inline constexpr std::size_t kMaxNameLength = 100;

/// A scenario's or sweep's name becomes one directory under the output root, so it must be
/// one safe path component: 1 to kMaxNameLength bytes of printable text (no control bytes,
/// valid UTF-8), no '/' or '\\', not "." or "..". The error reads "`what` = 'NAME': why".
std::optional<Error> check_output_name(const std::string& what, const std::string& name);

/// Splits `name` at its '+'. Errors: an unknown shaper after it (the family is checked by
/// the planner that takes it).
Result<ProfileName> parse_profile_name(std::string_view name);

/// The motion profile and its limits (`profile:`).
struct ProfileSpec {
  std::string type = "quintic";          //!< a profile name (trajsim plan --profile)
  std::optional<double> duration;        //!< fixed move duration [s]; unset: minimum under the limits
  std::vector<double> vmax, amax, jmax;  //!< per joint (a scalar in YAML applies to all); empty: unset
  /// Path scenarios: W_T of the bspline5 time/jerk objective [1/s] (planners/bspline5_optimizer.hpp), > 0.
  double weight_time = 1.0;
  /// Path scenarios: W_J, per unit of sum_j int (q_j''')^2 dt [s^5/rad^2], >= 0.
  double weight_jerk = 1e-3;
  /// Path scenarios, `profile.jerk_objective`: "integral" (the time/jerk optimum of the weights)
  /// or "max" (at that optimum's execution time, the intervals of least maximum jerk:
  /// planners::optimize_bspline5_max_jerk); every via-point family uses the times it gives.
  std::string jerk_objective = "integral";
  /// Path scenarios, `profile.torque_fraction`: the topp profile plans within this fraction of
  /// every joint's effort limit (0 < f <= 1; e.g. 0.9 leaves 10 % to the feedback).
  double torque_fraction = 1.0;
  /// `profile.file` (the samples profile): the trajectory file, resolved against the scenario's
  /// directory, and what it holds (samples_file.hpp); empty and unset otherwise.
  std::string file;
  std::optional<SamplesFile> samples;
  /// `profile.limits_file`: a MoveIt joint_limits.yaml, resolved against the scenario's
  /// directory, and its limits by joint name (joint_limits_file.hpp). A joint's limit from the
  /// file applies where the profile's own vmax / amax / jmax is not given.
  std::string limits_file;
  std::map<std::string, FileJointLimits> file_limits;
  /// `shaper:` (a mapping, or a list of them for several modes: their shapers convolved).
  std::vector<ShaperSpec> shaper;
};

/// The controllers (the registry): a controller is a value here with one name, its
/// `controller.type` in a scenario and its name in run.h5, summary.json and the tables.
/// controller_name() is a switch without a default, as is make_controller's dispatch
/// (physics/controller.hpp), so a value added here and missed there is a compiler warning
/// (-Wswitch); every list of names comes from kControllers.
enum class ControllerType {
  computed_torque,  //!< computed torque (inverse dynamics of the controller's model)
  pd,               //!< PD with gravity compensation
  servo,            //!< the drive's cascade: P position, PI velocity, feed-forward (ServoController)
};

/// Every controller, in the order messages list them.
inline constexpr ControllerType kControllers[] = {ControllerType::computed_torque, ControllerType::pd,
                                                  ControllerType::servo};

/// "computed_torque", "pd", "servo".
const char* controller_name(ControllerType type);

/// The controller named `name`, if there is one.
std::optional<ControllerType> controller_from_name(std::string_view name);

/// The registry's names joined by `separator`, for messages: "computed_torque, pd, servo".
std::string controller_names(std::string_view separator = ", ");

/// The controller and its gains (`controller:`).
struct ControllerSpec {
  ControllerType type = ControllerType::computed_torque;  //!< `controller.type`, a name of kControllers
  /// Proportional gains per joint: [1/s^2] for computed torque (they multiply the
  /// error inside M(q)), [N·m/rad] or [N/m] for PD. Not used by the servo.
  std::vector<double> kp;
  /// Derivative gains per joint: [1/s] for computed torque, [N·m·s/rad] or [N·s/m] for PD.
  std::vector<double> kd;
  /// The servo's loop bandwidths [Hz], every joint: position (P), velocity (PI) and the
  /// velocity loop's integral corner; velocity above the other two.
  double position_bandwidth = 0;
  double velocity_bandwidth = 0;
  double integral_bandwidth = 0;
  /// Payload mass the controller's model assumes at the tool [kg] (mismatch when it
  /// differs from the plant's `payload.mass`).
  double payload_mass = 0;
};

/// A payload rigidly attached at the tool site (`payload:`).
struct PayloadSpec {
  double mass = 0;  //!< [kg], a point mass at the tool site
};

/// One passive joint's values (`compliance.joints.NAME`), overriding the group's.
struct JointComplianceSpec {
  std::string name;                 //!< a passive joint of the robot (checked when the robot is loaded)
  int line = 0;                     //!< line in the scenario file, for messages
  std::optional<double> stiffness;  //!< [N·m/rad] or [N/m], > 0
  std::optional<double> damping;    //!< [N·m·s/rad] or [N·s/m], >= 0
};

/// The passive joints' springs and dampers (`compliance:`): a flexible joint's
/// transmission, a flexible link's hinges. Unset values keep the model's. The
/// robot's passive joints are listed, with the resulting natural frequencies,
/// in summary.json's "model".
struct ComplianceSpec {
  bool present = false;  //!< the scenario has a `compliance:` block
  int line = 0;          //!< its line, for messages
  /// Stiffness [N·m/rad] or [N/m], > 0: one value for every passive joint, or one
  /// per passive joint in model order; empty: unset.
  std::vector<double> stiffness;
  int stiffness_line = 0;
  /// Damping [N·m·s/rad] or [N·s/m], >= 0, as `stiffness`.
  std::vector<double> damping;
  int damping_line = 0;
  /// Instead of `stiffness`: every passive joint gets k_i = M_ii (2 pi f)^2, so that
  /// it alone (every other joint locked) rings at f [Hz]; M_ii is its diagonal of
  /// the mass matrix at the start, undeflected. Exact for a single passive joint
  /// (the validation oscillator: k = m w^2).
  std::optional<double> frequency_hz;
  /// Instead of `damping`: c_i = 2 zeta sqrt(k_i M_ii), the damping ratio zeta in
  /// [0, 1) of each joint alone (the oscillator: c = 2 zeta m w).
  std::optional<double> damping_ratio;
  /// Per joint values, applied last.
  std::vector<JointComplianceSpec> joints;
};

/// Zero-mean Gaussian white noise on what the controller reads
/// (`disturbances.sensor_noise`): at every control update each controlled joint's
/// encoder position and velocity get an independent draw. The recorded samples
/// keep the true state.
struct SensorNoiseSpec {
  int line = 0;  //!< line in the scenario file, for messages
  /// Standard deviation [rad] or [m], >= 0: one value for every joint, or one per joint.
  std::vector<double> position{0.0};
  /// Standard deviation [rad/s] or [m/s], >= 0, as `position`.
  std::vector<double> velocity{0.0};
  /// Seed of the noise generator: the same seed gives the same run, bit for bit.
  std::uint64_t seed = 0;
};

/// A rectangular generalized-force pulse on one controlled joint
/// (`disturbances.torque_impulses[i]`), added to the plant (mjData::qfrc_applied)
/// and unknown to the controller. It acts on the physics steps k whose start time
/// t_k = k timestep lies in [time, time + duration), both ends compared with a
/// tolerance of 1e-9 timestep (so that times on the step grid land on it): a
/// 10 ms pulse at 1 ms steps acts on exactly 10 steps, whatever the rounding.
struct TorqueImpulseSpec {
  int line = 0;            //!< line in the scenario file, for messages
  int joint = -1;          //!< index of the controlled joint (0-based), or -1 when given by name
  std::string joint_name;  //!< the joint's name when given by name (resolved against the robot)
  double time = 0;         //!< start [s], >= 0
  double duration = 0;     //!< [s], > 0
  double torque = 0;       //!< [N·m] or [N], finite
};

/// The plant's payload becomes `mass` at `time` (`disturbances.payload_change`):
/// from the first physics step starting at or after it (same tolerance as
/// TorqueImpulseSpec) the plant steps with a point mass of `mass` at the tool site
/// instead of `payload.mass`. The controller keeps believing
/// controller.payload_mass, and the reference (its tool position) knows nothing of it.
struct PayloadChangeSpec {
  int line = 0;     //!< line in the scenario file, for messages
  double time = 0;  //!< [s], >= 0
  double mass = 0;  //!< [kg], >= 0, replacing payload.mass
};

/// The reference stops at `time` (`disturbances.stop`): from there every joint brakes to
/// rest from its current state, time-optimally within profile.amax (and jmax), and the run's
/// move ends when the last joint is at rest (planners/stop.hpp). `brake` unset: by the
/// profile's family, acceleration_limited for those whose references step in acceleration
/// (trapezoidal, lspb, cubic), jerk_limited for the others.
struct StopSpec {
  int line = 0;                          //!< line in the scenario file, for messages
  double time = 0;                       //!< [s], > 0, within the planned move
  std::optional<planners::Brake> brake;  //!< unset: by the family
};

/// Faults to compare controllers under (`disturbances:`); every part optional.
struct DisturbanceSpec {
  bool present = false;  //!< the scenario has a `disturbances:` block
  std::optional<SensorNoiseSpec> sensor_noise;
  std::vector<TorqueImpulseSpec> torque_impulses;
  std::optional<PayloadChangeSpec> payload_change;
  std::optional<StopSpec> stop;
};

/// How `--render` films the runs (`render:`); the command line overrides the
/// size and the rate. See render_run.hpp for what each camera mode does.
struct RenderSpec {
  std::string camera = "auto";     //!< "auto", "fixed" or "track_tool"
  std::vector<double> lookat;      //!< fixed: the point looked at [m], world frame (3 values)
  double distance = 0;             //!< camera to lookat [m]; 0: fitted to the robot's sweep
  std::optional<double> azimuth;   //!< about world +z [deg]; unset: facing the tool path
  double elevation = -25;          //!< above the horizontal [deg], in (-90, 90)
  int width = 1280, height = 720;  //!< [px], even
  double fps = 30;                 //!< frames per second of run time
  double robot_alpha = 1;          //!< opacity of the robot in (0, 1]; below 1 it is see-through
};

/// One line of `checks:` (used by `trajsim check`).
struct CheckSpec {
  int line = 0;  //!< line in the scenario file, for messages
  // a bound on one profile's metric
  /// a dotted path into summary.json, e.g. "settling.time", or one of the
  /// comparison's columns "move_time", "cycle_time" (move_time + settling.time)
  std::string metric;
  std::string profile;  //!< the profile whose summary is checked
  std::optional<double> min, max;
  // a comparison between two profiles
  std::string compare;       //!< the metric compared (as `metric`)
  std::string lower, than;   //!< `lower`'s value must be below `than`'s
  std::optional<double> by;  //!< ... by at least this fraction of `than`'s
};

/// Whether the plant's contacts are computed (`contacts:`): `auto` (default) computes them only
/// when some pair of the model's geoms can touch (Robot::geoms_can_collide: the contype /
/// conaffinity masks, explicit pairs), `on` always (MuJoCo's default), `off` never. With
/// nothing able to touch, `auto` and `on` give the same run bit for bit; `auto` skips
/// mj_collision's work. `self`: the links collide with each other, adjacent links excluded
/// (Robot::with_self_collision), none touching at the start.
enum class ContactMode { automatic, on, off, self };

/// A validated scenario.
struct Scenario {
  std::string name;           //!< `name:`, default: the file stem
  std::string path;           //!< the file it came from ("" for text)
  std::string text;           //!< the YAML text as read (stored in run.h5)
  std::string robot;          //!< robot file, resolved against the scenario's directory
  std::string tool = "tool";  //!< `tool:` the robot's site that is the tool (default "tool")
  std::vector<double> start;  //!< start joint position (path scenarios: the first joint via point)
  std::vector<double> goal;   //!< goal joint position (path scenarios: the last joint via point)
  /// `path:` (a Cartesian via-point path instead of start/goal), and what it
  /// resolved to when present: via points, the intended curve, the joint via points.
  PathSpec path_spec;
  std::optional<CartesianPath> cartesian;
  ProfileSpec profile;
  ControllerSpec controller;
  PayloadSpec payload;
  ComplianceSpec compliance;
  DisturbanceSpec disturbances;
  RenderSpec render;
  double timestep = 0.001;                        //!< physics step [s]
  double control_period = 0.001;                  //!< controller update period [s], a multiple of timestep
  double hold = 1.0;                              //!< window after the move [s]
  double band = 1e-4;                             //!< settling band on the tool [m]
  ContactMode contacts = ContactMode::automatic;  //!< `contacts: auto | on | off | self`
  /// The tool tracking error over the move beyond which summary.json's verdict flags the run
  /// (`tool_error_bound`, [m], > 0; default 10 mm).
  double tool_error_bound = 0.01;
  std::vector<CheckSpec> checks;
  /// The line of each key given, at the top level and one mapping down ("hold",
  /// "profile.vmax"), for messages found after parsing (where()).
  std::map<std::string, int> lines;
};

/// Where a message about `key` points: "FILE:LINE" with the line of `key` (a dotted path,
/// "profile.vmax" or "start"), else of its first component ("profile"), else "FILE" alone
/// (a key not in the file: a default). Errors found with the robot or the planner use it.
std::string where(const Scenario& s, const std::string& key);

/// Reads and validates a scenario file. Errors read "FILE:LINE: KEY.PATH: what is
/// wrong (the value and the rule)"; unknown keys are errors (typos such as `vmaxx`).
Result<Scenario> load_scenario(const std::string& path);

/// The same from YAML text; `source` names it in errors, `base_dir` resolves `robot`.
Result<Scenario> parse_scenario(const std::string& text, const std::string& source, const std::string& base_dir = ".");

/// Checks what needs the robot: joint counts, gains, limits within the joint limits,
/// the disturbances' joint indices and per-joint lists.
/// `joints` is the robot's dof; `lower`/`upper` its position limits.
std::optional<Error> check_against_robot(const Scenario& s, int joints, const std::vector<double>& lower,
                                         const std::vector<double>& upper);

}  // namespace trajsim::sim
