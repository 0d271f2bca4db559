// Summary: summary.json as a struct, 1:1 with the keys of docs/ARCHITECTURE.md
// "summary.json", its JSON form (keys in that order), parsing it back (for compare/check),
// and reading one metric by a dotted path (for check).
//
// Non-finite numbers: JSON has none, and nlohmann would silently write NaN as
// null. The policy is explicit: a non-finite value in a numeric field (NaN,
// ±inf) is written as null, and a null read back into a field that is not
// nullable (every number except settling.time and settling.frequency) becomes
// NaN. Metrics never produce non-finite values from finite samples, so a null
// there means the simulation fed NaN or inf into the metrics.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/metrics/metrics.hpp"
#include "trajsim/metrics/measured_jerk.hpp"
#include "trajsim/metrics/path_deviation.hpp"

namespace trajsim::sim {

/// "model": the plant's compliance, for robots with passive joints (flexible
/// joints and links). Frequencies are undamped, by linearisation about rest
/// (see compliance.hpp: vibration_modes), with the plant's payload.
/// Closed-loop modes (modal.hpp) as parallel arrays, ascending in frequency.
struct ModeTable {
  std::vector<double> frequency;          //!< damped [Hz]
  std::vector<double> natural_frequency;  //!< [Hz]
  std::vector<double> damping_ratio;
  std::vector<double> tool_gain;  //!< [m/rad]

  bool operator==(const ModeTable&) const = default;
};

/// model.closed_loop_modes: plant + controller linearized at rest at the goal and the
/// start; `dominant` is the goal's mode the tool shows most plainly (dominant_tool_mode).
struct ClosedLoopSummary {
  ModeTable goal, start;
  std::optional<double> dominant_frequency, dominant_natural_frequency, dominant_damping_ratio;

  bool operator==(const ClosedLoopSummary&) const = default;
};

/// vibration: the ring-down of the hold window (vibration.hpp, ring_down), and the
/// closed-loop prediction beside it.
struct VibrationSummary {
  double frequency = 0;  //!< [Hz]
  double damping_ratio = 0;
  double amplitude = 0;      //!< envelope at the end of the move [m]
  double amplitude_end = 0;  //!< envelope at the end of the hold window [m]
  double decay_rate = 0;     //!< [1/s]

  bool operator==(const VibrationSummary&) const = default;
};

/// record: what binds summary.json to its run. summary.json is the pair's commit record
/// (written after run.h5, by commit_with_record): a run is complete only when the run.h5 beside
/// it has these bytes and this digest, and a sweep adopts a run only when its inputs digest is
/// the one its plan gives that run.
struct RunRecord {
  std::uintmax_t run_h5_bytes = 0;  //!< the size of the run.h5 written with this summary
  std::string run_h5_sha256;        //!< its SHA-256 (records/sha256.hpp), hex
  /// SHA-256 of what the run was made from: the scenario text (overrides applied), the
  /// profile and the robot's compiled model (run_inputs_sha256, or a sweep's per-run digest).
  std::string inputs_sha256;

  bool operator==(const RunRecord&) const = default;
};

struct ModelSummary {
  /// The passive joints, in model order.
  std::vector<std::string> passive_joints;
  /// Their spring stiffness [N·m/rad] or [N/m], as simulated.
  std::vector<double> stiffness;
  /// Their damping [N·m·s/rad] or [N·s/m], as simulated.
  std::vector<double> damping;
  /// Their static deflection at rest at the goal [rad] or [m] (the sag that the
  /// settling target includes).
  std::vector<double> static_deflection;
  /// Natural frequencies [Hz], ascending, motors locked, at rest at the goal
  /// (where the residual vibration rings).
  std::vector<double> natural_frequencies;
  /// The same at rest at the start.
  std::vector<double> natural_frequencies_start;
  /// Natural frequencies [Hz] with the motors free (constant torque, rotor
  /// inertia only), at the goal. Locked and free are the limits of an infinitely
  /// stiff and of no motor-side position loop; a real loop's vibration need be
  /// at neither (see compliance.hpp, Motors).
  std::vector<double> natural_frequencies_free;
  std::optional<ClosedLoopSummary> closed_loop;  //!< "closed_loop_modes"; absent in older summaries

  bool operator==(const ModelSummary&) const = default;
};

/// "planner.optimizer": the bspline5 time/jerk optimization that set the via
/// point times (planners/bspline5_optimizer.hpp). The same for every profile of
/// a path scenario: cubic_spline and lspb run at the bspline5 optimum's times.
struct OptimizerSummary {
  double weight_time = 0;  //!< W_T [1/s]
  double weight_jerk = 0;  //!< W_J [s^5/rad^2]
  /// "integral" or "max" (scenario profile.jerk_objective); optional when reading (older
  /// summaries: "integral")
  std::string jerk_objective = "integral";
  /// integral: W_T sum h + W_J sum_j int (d3q_j/dt3)^2 dt at the optimum; max: the largest
  /// |jerk control point| reached [rad/s^3]
  double objective = 0;
  int iterations = 0;     //!< SLSQP objective evaluations over all its runs
  int spline_solves = 0;  //!< B-spline interpolations (finite differences included)
  double solve_time = 0;  //!< wall time of the optimization [s] (varies from run to run)
  std::string status;     //!< how SLSQP stopped

  bool operator==(const OptimizerSummary&) const = default;
};

/// Samples of the singularity scan along a path scenario's reference.
inline constexpr int kManipulabilitySamples = 2000;

/// "planner": the reference of a path scenario, from the planned profiles (exact,
/// not sampled).
/// shaper: the impulses A_i at t_i the reference is sum_i A_i q(t - t_i) of, and t_last.
struct ShaperSummary {
  std::vector<double> amplitude;  //!< A_i, summing to 1
  std::vector<double> time;       //!< t_i [s], from 0
  double duration = 0;            //!< t_last [s]: how much longer the shaped move is

  bool operator==(const ShaperSummary&) const = default;
};

/// reference: what the controller was asked to follow, and the peaks the verdict held to the
/// limits (run_scenario's reference_peaks), per joint.
struct ReferenceSummary {
  std::vector<double> peak_velocity;      //!< [rad/s] or [m/s]
  std::vector<double> peak_acceleration;  //!< [rad/s^2] or [m/s^2]
  std::vector<double> peak_jerk;          //!< [rad/s^3] or [m/s^3]; 0 where not held to a limit
  std::string samples_file;               //!< the samples profile's trajectory file; "" otherwise
  int samples = 0;                        //!< its samples (0 otherwise)
  /// between them: "quintic Hermite (q, qd, qdd)", "cubic Hermite (q, qd)", "clamped cubic
  /// spline (q)"; "" otherwise
  std::string interpolation;

  bool operator==(const ReferenceSummary&) const = default;
};

struct PlannerSummary {
  std::vector<double> times;  //!< via point times [s], from 0
  double execution_time = 0;  //!< the move duration [s]
  /// Per joint, int (d3q/dt3)^2 dt of the reference [rad^2/s^5]: piecewise polynomial
  /// segments only; LSPB's acceleration steps (jerk impulses) are not counted.
  std::vector<double> jerk_integral;
  std::vector<double> peak_velocity;      //!< per joint max |v| [rad/s]
  std::vector<double> peak_acceleration;  //!< per joint max |a| [rad/s^2]
  std::vector<double> peak_jerk;          //!< per joint max |j| [rad/s^3] (LSPB: 0 between its steps)
  /// The least manipulability of the UR5 along the reference [m^3] (the IK checks the via
  /// points only), over kManipulabilitySamples + 1 evenly spaced times, and its time [s].
  double min_manipulability = 0;
  double min_manipulability_time = 0;
  OptimizerSummary optimizer;

  bool operator==(const PlannerSummary&) const = default;
};

/// "disturbances": the faults the run was put under (scenario `disturbances:`,
/// scenario.hpp), as applied.
struct DisturbanceSummary {
  /// "sensor_noise": the encoder noise's standard deviations, per joint.
  struct Noise {
    std::vector<double> position;  //!< [rad] or [m]
    std::vector<double> velocity;  //!< [rad/s] or [m/s]
    std::uint64_t seed = 0;
    bool operator==(const Noise&) const = default;
  };
  /// One entry of "torque_impulses".
  struct Impulse {
    int joint = 0;        //!< controlled joint index
    std::string name;     //!< its name
    double time = 0;      //!< start [s]
    double duration = 0;  //!< [s], as given
    double torque = 0;    //!< [N·m] or [N]
    long steps = 0;       //!< physics steps it acted on
    double impulse = 0;   //!< torque * steps * timestep [N·m·s] or [N·s]: what the plant received
    bool operator==(const Impulse&) const = default;
  };
  /// "payload_change".
  struct PayloadChange {
    double time = 0;                   //!< [s], as given
    double mass = 0;                   //!< [kg], the payload from then on
    std::optional<double> applied_at;  //!< start of the first step with it [s]; null: the run ended before
    bool operator==(const PayloadChange&) const = default;
  };
  /// "stop": the reference braked to rest part-way (planners/stop.hpp).
  struct Stop {
    double time = 0;                     //!< when the brake began [s], as given
    std::string brake;                   //!< "jerk_limited" or "acceleration_limited"
    double planned_duration = 0;         //!< the move as planned, without the stop [s]
    double stop_time = 0;                //!< from `time` until every joint is at rest [s]
    std::vector<double> joint_distance;  //!< per joint, rest - position at `time` [rad] or [m]
    /// Straight-line distance of the reference's tool from `time` to rest [m] (the tool of
    /// the kinematic model, undeflected).
    double tool_distance = 0;
    bool operator==(const Stop&) const = default;
  };
  std::optional<Noise> sensor_noise;            //!< null when not given
  std::vector<Impulse> torque_impulses;         //!< empty when none
  std::optional<PayloadChange> payload_change;  //!< null when not given
  std::optional<Stop> stop;                     //!< null when not given (absent in older summaries)

  bool operator==(const DisturbanceSummary&) const = default;
};

/// "verdict": what is wrong with a run that completed. `ok` keeps its meaning (no numerical
/// failure); these flags say whether the run did what was asked (run_scenario's judge_run).
struct Verdict {
  bool torque_saturated = false;  //!< an actuator command was clipped at some control update
  double saturated_time = 0;      //!< [s], torque.saturated_time
  double saturated_fraction = 0;  //!< saturated_time / (move + hold)
  bool not_settled = false;       //!< the tool did not stay within the band by the hold's end
  bool tracking_error = false;    //!< tracking.tool_max over tool_error_bound
  double tool_error_bound = 0;    //!< [m], the scenario's `tool_error_bound`
  bool model_mismatch = false;    //!< the controller's model is not the plant (see mismatch)
  std::string mismatch;           //!< what differs, e.g. "payload 0.5 kg believed, 1 kg carried"; "" when none
  /// The reference passes one of the scenario's limits by more than kLimitTolerance (see
  /// over_limits); a limit the profile's family does not take (jmax for the trapezoid, LSPB
  /// and topp) is not checked. Absent from older summary.json files: read as false.
  bool reference_over_limits = false;
  std::string over_limits;         //!< e.g. "joint 1 (shoulder_lift_joint) velocity 1.62 > vmax 1.5"; "" when none
  std::vector<std::string> flags;  //!< the raised flags' names, in the order above
  /// How far above a limit a reference may pass before reference_over_limits: relative, 1e-3
  /// (topp's grid lets its acceleration pass amax by up to 7e-4 between grid points).
  static constexpr double kLimitTolerance = 1e-3;
  bool operator==(const Verdict&) const = default;
};

/// "joints": the actuated joints, in the order of every per-joint list of the summary.
struct JointsSummary {
  std::vector<std::string> names;  //!< the model's joint names
  std::vector<std::string> units;  //!< each joint's position unit: "rad" (revolute) or "m" (prismatic)
  bool operator==(const JointsSummary&) const = default;
};

/// The contents of summary.json; units SI (see the metric groups for each field).
struct Summary {
  /// Scenario name.
  std::string scenario;
  /// Robot name.
  std::string robot;
  /// Profile name (`cubic`, `quintic`, ...).
  std::string profile;
  /// Controller name.
  std::string controller;
  /// The move duration T [s].
  double duration = 0.0;
  /// True when the run completed; false when it failed (see `error`).
  bool ok = false;
  /// Why the run failed; unset (JSON null) when ok.
  std::optional<std::string> error;
  /// "joints": run_scenario always writes it; optional when reading (older summaries).
  std::optional<JointsSummary> joints;
  /// "tracking": errors over the move [0, T].
  TrackingMetrics tracking;
  /// "torque": actuator effort over [0, T + hold].
  TorqueMetrics torque;
  /// "settling": tool motion in the hold window.
  SettlingMetrics settling;
  /// "model": the plant's compliance; written when set (run_scenario always sets
  /// it: empty lists for a rigid robot), and optional when reading.
  std::optional<ModelSummary> model;
  /// "path": deviation from the intended curve; path scenarios only.
  std::optional<PathMetrics> path;
  /// "planner": the via-point plan; path scenarios only.
  std::optional<PlannerSummary> planner;
  /// "shaper": the input shaper the reference was convolved with (planners/shaper.hpp); shaped
  /// runs only.
  std::optional<ShaperSummary> shaper;
  /// "measured_jerk": the simulated joints' jerk over the move; path scenarios only.
  std::optional<MeasuredJerk> measured_jerk;
  /// "disturbances": scenarios with a `disturbances:` block only.
  std::optional<DisturbanceSummary> disturbances;
  /// "vibration": null when the hold window has no ringing (or absent: older summaries)
  std::optional<VibrationSummary> vibration;
  /// "reference": run_scenario always writes it; optional when reading (older summaries).
  std::optional<ReferenceSummary> reference;
  /// "verdict": run_scenario always writes it; optional when reading (older summaries).
  std::optional<Verdict> verdict;
  /// "record": run_scenario always writes it; optional when reading (older summaries, and
  /// summaries built in memory). Readers that adopt a run from disk require it.
  std::optional<RunRecord> record;

  bool operator==(const Summary&) const = default;
};

/// The header fields of a Summary that the metrics do not know.
struct SummaryHeader {
  std::string scenario;    //!< scenario name
  std::string robot;       //!< robot name
  std::string profile;     //!< profile name
  std::string controller;  //!< controller name
  double duration = 0.0;   //!< the move duration T [s]
};

/// A Summary from a run's header and metrics: ok unless `error` is given.
Summary make_summary(const SummaryHeader& header, const Metrics& metrics,
                     std::optional<std::string> error = std::nullopt);

/// summary.json as JSON, keys in the order of docs/ARCHITECTURE.md "summary.json"; non-finite numbers as null.
nlohmann::ordered_json to_json(const Summary& s);

/// JSON text (`indent` spaces; -1: one line) that never throws on text that is not UTF-8 (a
/// robot or joint name, a comment, a path read from a file may hold any bytes): such bytes
/// become U+FFFD. Every JSON file trajsim writes goes through it.
std::string json_text(const nlohmann::ordered_json& j, int indent = 2);
std::string json_text(const nlohmann::json& j, int indent = 2);

/// json_text(to_json(s)): the text of summary.json.
std::string summary_text(const Summary& s);

/// Reads a Summary back. Every key is required except "model", "path",
/// "planner", "measured_jerk" and "disturbances" (when present, all their keys are); unknown keys are ignored; errors name the key path and the problem, e.g.
/// "settling.time: missing", "torque.peak[1]: expected a number, got string",
/// "torque.rms: 2 entries, expected 3 (as torque.peak)".
Result<Summary> summary_from_json(const nlohmann::json& j);
/// The same for an ordered_json (what to_json returns).
Result<Summary> summary_from_json(const nlohmann::ordered_json& j);

/// Parses the text of summary.json; a syntax error is reported, not thrown.
Result<Summary> parse_summary(std::string_view text);

/// One metric of a summary by its dotted path, for `check`: "settling.time",
/// "tracking.tool_max", "torque.peak_fraction", or one entry "torque.peak[2]".
/// A number is returned as is, a bool as 1 or 0, null as unset. An array is
/// reduced to its max over the non-null entries (unset when it has none): the
/// worst joint or actuator, which is what a "<= limit" check needs. Errors
/// name the path: a missing key (with the keys that exist), an index out of
/// range, a string, or an object (name one of its fields).
Result<std::optional<double>> metric_value(const nlohmann::json& summary, const std::string& dotted_path);
/// The same for an ordered_json (what to_json returns).
Result<std::optional<double>> metric_value(const nlohmann::ordered_json& summary, const std::string& dotted_path);

}  // namespace trajsim::sim
