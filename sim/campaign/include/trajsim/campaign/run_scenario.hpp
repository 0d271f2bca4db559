// run_scenario: a whole run from a scenario — plan, simulate the move and the
// hold window, record run.h5, compute the metrics, write summary.json.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/shaper.hpp"
#include "trajsim/planners/via_points.hpp"
#include "trajsim/model/robot.hpp"
#include "trajsim/scenario/scenario.hpp"
#include "trajsim/records/summary.hpp"
#include "trajsim/io/directory_lock.hpp"
#include "trajsim/io/interrupted.hpp"
#include "trajsim/io/version.hpp"  // kTrajsimVersion, written into run.h5

namespace trajsim::sim {

/// Per joint limits of the scenario's plan: the profile block's; a limit it does not give comes
/// from profile.limits_file (MoveIt's joint_limits.yaml, by joint name) when that gives it; a
/// joint still without vmax takes the robot's velocity limit (when the model states one).
std::vector<planners::Limits> scenario_limits(const Scenario& s, const Robot& robot);

/// Every joint profile.limits_file names is one of the robot's (a misspelt name would leave that
/// joint's limits out unnoticed). The error names the file's line and the robot's joints.
std::optional<Error> check_limits_file(const Scenario& s, const Robot& robot);

/// The profiles of a path scenario (via-point families): cubic_spline, lspb, bspline5.
std::vector<std::string> path_profiles();

/// The plan of a path scenario.
struct PathPlan {
  planners::JointTrajectory trajectory;  //!< the reference the arm tracks
  planners::BSpline5Optimum optimum;     //!< the bspline5 optimum whose via times every profile uses
  PlannerSummary report;                 //!< summary.json "planner"
};

/// LSPB blend at each via point [s]: kLspbBlendFraction of the shorter adjacent
/// interval (the only one at the ends). With 1/2, neighbouring blends use at most
/// 3/4 of an end interval and 1/2 of an interior one: they never overlap.
inline constexpr double kLspbBlendFraction = 0.5;

/// The topp profile of a path scenario: the cubic spline through the via points at `via`'s
/// times (the cubic_spline profile's path), time-optimal along it within the limits' vmax and
/// amax and profile.torque_fraction of the robot's effort limits with the plant's payload
/// (RobotPathDynamics: rigid-body torques, no viscous friction), on kDefaultToppGrid
/// intervals, interpolation scheme. With `times` set, it receives the time at which the result
/// passes each via point [s]. Errors name the key.
Result<planners::JointTrajectory> plan_topp_path(const Scenario& s, const Robot& robot, const planners::ViaPoints& via,
                                                 const std::vector<planners::Limits>& limits,
                                                 std::vector<double>* times = nullptr);

/// Plans a path scenario's joint via points with `profile` (path_profiles()).
/// Timing policy: bspline5 takes its intervals from the time/jerk optimizer
/// (weights profile.weight_time / weight_jerk, limits scenario_limits);
/// cubic_spline and lspb pass the via points at the same times, so all three
/// run for the same execution time; scurve passes them with the optimum's velocities and
/// accelerations there, time-optimally between them (planners::plan_scurve_via: never longer,
/// at its own via times, which the report gives). Errors name the key.
/// `profile` may carry a shaper (parse_profile_name); the report is of the shaped reference.
Result<PathPlan> plan_path(const Scenario& s, const Robot& robot, const std::string& profile,
                           const ClosedLoopSummary* modes = nullptr);

/// The input shaper a run of `profile` uses: none when neither the name's suffix nor typed
/// `profile.shaper` entries ask for one; else every entry's design (the suffix's type, if
/// any, in place of the entry's; no entries and a suffix: one on the dominant mode) on its
/// frequency or on the closed-loop mode it names in `modes` (the goal's), convolved in order.
/// Errors name the key: a mode the model lacks, no modes (a rigid robot), an unstable mode.
Result<std::optional<planners::Shaper>> scenario_shaper(const Scenario& s, const ProfileName& profile,
                                                        const ClosedLoopSummary* modes);

/// The profile whose reference is a trajectory made elsewhere (`profile: {type: samples, file:
/// traj.csv}`: scenario/samples_file.hpp).
inline constexpr const char* kSamplesProfile = "samples";

/// The samples profile's reference: the trajectory file through planners::plan_samples (the
/// interpolant its columns determine), its q:NAME columns the robot's joints in order. Errors
/// name the key and the file.
Result<planners::JointTrajectory> plan_samples_of(const Scenario& s, const Robot& robot);

/// Plans the scenario's move on the robot with the given profile name: the samples profile, a point-to-point
/// family for start/goal scenarios, a via-point family (plan_path) for path scenarios, then
/// shapes it (scenario_shaper; `modes` are needed for shapers designed on a mode). Limits
/// are scenario_limits(). Errors name the key.
Result<planners::JointTrajectory> plan_scenario(const Scenario& s, const Robot& robot, const std::string& profile,
                                                const ClosedLoopSummary* modes = nullptr);

/// Per joint int (d^3 q/dt^3)^2 dt of a trajectory, exact for its polynomial
/// segments (5-point Gauss–Legendre: exact to degree 9, septics' jerk squared is 8).
std::vector<double> jerk_squared_integral(const planners::JointTrajectory& traj);

/// The fewest control samples a move may have (run_scenario refuses a control_period longer
/// than the move / this): fewer leave the tracking metrics nothing to measure.
inline constexpr int kMinMoveSamples = 10;

/// SHA-256 of the robot's compiled model (mj_saveModel's bytes): equal for equal models,
/// whatever files they were built from; a changed URDF, MJCF or mesh changes it.
std::string robot_model_sha256(const Robot& robot);

/// SHA-256 of what a stand-alone run is made of: the scenario's text (with any overrides
/// applied), the profile name and robot_model_sha256 of its robot (before the scenario's
/// payload, which is in the text). summary.json's record.inputs_sha256.
std::string run_inputs_sha256(const Scenario& s, const std::string& profile, const std::string& robot_sha256);

/// The largest run.h5 a run may write [bytes]: 4 GiB, some 3.5 hours of a UR5 recorded at
/// 1 kHz. A longer recording is refused before anything runs, as is one larger than the
/// free space where it would be written (#16 class 5).
inline constexpr double kMaxRunH5Bytes = 4.0 * (1ull << 30);

/// The most physics steps a run takes, (move + hold) / timestep: 2·10^7, some ten minutes of
/// the SCARA's 33 µs steps (5.5 hours simulated at 1 ms). More is refused before anything
/// runs, naming the timestep (#16 classes 5 and 10).
inline constexpr double kMaxPhysicsSteps = 2e7;

/// What one run produced.
struct RunReport {
  Summary summary;         //!< also written to <out_dir>/summary.json
  std::string out_dir;     //!< where run.h5 and summary.json are
  double simulated_s = 0;  //!< simulated time [s] (move + hold)
  double wall_s = 0;       //!< wall-clock time of the simulation loop [s]
  /// RunOptions::cancel stopped the simulation: nothing was written (summary unset).
  bool cancelled = false;
  /// out_dir's lock (DirectoryLock), held as long as a copy of this pointer lives: a caller
  /// that goes on writing there (the pictures of `run --render`) keeps it.
  std::shared_ptr<const DirectoryLock> lock;
};

/// How run_scenario runs; the defaults run one scenario on its own.
struct RunOptions {
  /// The robot the scenario names, already loaded: the runs of a sweep share its
  /// mjModel, which is only read. nullptr: loaded from Scenario::robot.
  const Robot* robot = nullptr;
  /// Check everything that can be wrong with the input, then return without
  /// simulating or writing anything (a sweep checks every run before the first starts).
  bool validate_only = false;
  /// When it turns true the simulation stops at its next control update and
  /// nothing is written (RunReport::cancelled; an output directory it created
  /// and left empty is removed).
  const std::atomic<bool>* cancel = nullptr;
  /// The run's identity as its caller knows it, written as summary.json's
  /// record.inputs_sha256 (a sweep: its plan's digest for this run, sweep_run_inputs_sha256).
  /// Empty: run_inputs_sha256 of the scenario, the profile and the robot.
  std::string inputs_sha256;
  /// run.h5's compression (H5RecorderOptions::deflate_level): shuffle + deflate at level 1 by
  /// default (bench/README.md: the size and write time measured against 0, uncompressed).
  int h5_deflate_level = 1;
};

/// The verdict on a completed run (summary.json "verdict"): torque saturation (any clipped
/// command: its time and fraction of move + hold), not settled, the tool's tracking error over
/// the move beyond s.tool_error_bound, and a controller model that is not the plant (the
/// payload it believes against the one carried, or a payload change it is not told of), and
/// `over_limits` (reference_over_limits: "" when the reference keeps the limits).
Verdict judge_run(const Summary& summary, const Scenario& s, const std::string& over_limits = "");

/// The peaks the verdict holds a reference to, per joint: the trajectory's exact ones
/// (Profile::peaks); for the samples profile the file's own velocities and accelerations where it
/// gives them (the interpolant between samples overshoots a little: a quintic between 10 ms
/// samples of a jerk-limited motion passes its amax by 0.23 % and its jerk by up to 1.7x) and no
/// jerk; for a family that takes no jerk limit (trapezoidal, lspb, topp) no jerk.
std::vector<planners::Peaks> reference_peaks(const planners::JointTrajectory& traj, const Scenario& s,
                                             const std::string& family);

/// Where peaks pass the limits by more than Verdict::kLimitTolerance (each joint's vmax, amax and
/// jmax, where set; a zero peak is not checked), as "joint 1 (NAME) velocity 1.62 > vmax 1.5;
/// ..."; "" when they keep them.
std::string reference_over_limits(const std::vector<planners::Peaks>& peaks,
                                  const std::vector<planners::Limits>& limits, const std::vector<std::string>& names);

/// Runs the scenario with `profile` (empty: the scenario's own) and writes
/// <out_dir>/run.h5 and <out_dir>/summary.json as one unit (commit_with_record: summary.json
/// records run.h5's size and SHA-256, and is renamed last). The directory is locked for the
/// run (DirectoryLock): a second process writing it is refused. Bad input (the
/// scenario against the robot, an infeasible plan) is an Error and writes
/// nothing; a run that fails in physics (instability) still writes both files,
/// with "ok": false and the reason.
Result<RunReport> run_scenario(const Scenario& s, const std::string& profile, const std::string& out_dir,
                               const RunOptions& options = {});

}  // namespace trajsim::sim
