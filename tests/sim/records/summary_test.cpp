// Summary: the summary.json contract of docs/ARCHITECTURE.md (exact keys and
// order), round trips, the non-finite and null policies, error paths, and
// metric lookup by dotted path.
#include "trajsim/records/summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace trajsim::sim {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a fully populated summary with distinct, non-round values (so a swapped
// field cannot compare equal by accident)
Summary sample_summary() {
  Summary s;
  s.scenario = "pick_place";
  s.robot = "ur5";
  s.profile = "scurve";
  s.controller = "computed_torque";
  s.duration = 1.2345678901234567;
  s.ok = true;
  s.tracking.joint_rms = {1.1e-4, 2.2e-4, 3.3e-4};
  s.tracking.joint_max = {4.4e-4, 5.5e-4, 6.6e-4};
  s.tracking.tool_rms = 7.7e-5;
  s.tracking.tool_max = 8.8e-5;
  s.torque.peak = {120.5, 60.25, 0.1};
  s.torque.rms = {40.1, 20.2, 0.05};
  s.torque.peak_fraction = {0.8033333333333333, 0.4016666666666667, 0.0};
  s.torque.saturated_time = 0.013;
  s.torque.energy = 310.71828;
  s.settling.settled = true;
  s.settling.time = 0.347;
  s.settling.band = 1e-4;
  s.settling.overshoot = 2.5e-3;
  s.settling.residual_pp = 4.75e-3;
  s.settling.frequency = 7.25;
  s.settling.arrival = 0.0125;
  s.settling.peak_deviation = 3.5e-3;
  s.settling.offset = 2.5e-7;
  return s;
}

std::vector<std::string> keys(const ordered_json& j) {
  std::vector<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.push_back(it.key());
  return k;
}

// the error message of a failed parse, or a test failure
std::string parse_error(const json& j) {
  auto r = summary_from_json(j);
  if (r.ok()) {
    ADD_FAILURE() << "parsed, expected an error";
    return {};
  }
  return r.error().message;
}

json as_json(const Summary& s) { return json::parse(summary_text(s)); }

TEST(SummaryJson, KeysAndOrderAreDesigns) {
  const ordered_json j = to_json(sample_summary());
  // docs/ARCHITECTURE.md "summary.json", in its order
  EXPECT_EQ(keys(j), (std::vector<std::string>{"scenario", "robot", "profile", "controller", "duration", "ok", "error",
                                               "tracking", "torque", "settling"}));
  EXPECT_EQ(keys(j["tracking"]), (std::vector<std::string>{"joint_rms", "joint_max", "tool_rms", "tool_max"}));
  EXPECT_EQ(keys(j["torque"]), (std::vector<std::string>{"peak", "rms", "peak_fraction", "saturated_time", "energy"}));
  EXPECT_EQ(keys(j["settling"]), (std::vector<std::string>{"settled", "time", "band", "overshoot", "residual_pp",
                                                           "frequency", "arrival", "peak_deviation", "offset"}));
  // and the text keeps that order
  const std::string text = summary_text(sample_summary());
  EXPECT_LT(text.find("\"scenario\""), text.find("\"robot\""));
  EXPECT_LT(text.find("\"tracking\""), text.find("\"torque\""));
  EXPECT_LT(text.find("\"torque\""), text.find("\"settling\""));
  EXPECT_EQ(text, j.dump(2));
}

TEST(SummaryJson, TypesAreDesigns) {
  const ordered_json j = to_json(sample_summary());
  EXPECT_TRUE(j["scenario"].is_string());
  EXPECT_TRUE(j["duration"].is_number_float());
  EXPECT_TRUE(j["ok"].is_boolean());
  EXPECT_TRUE(j["error"].is_null());
  EXPECT_TRUE(j["tracking"]["joint_rms"].is_array());
  EXPECT_EQ(j["tracking"]["joint_rms"].size(), 3u);
  EXPECT_TRUE(j["settling"]["settled"].is_boolean());
  EXPECT_TRUE(j["settling"]["time"].is_number());
  EXPECT_TRUE(j["settling"]["frequency"].is_number());
}

TEST(SummaryJson, RoundTripIsExact) {
  // nlohmann writes the shortest text that reads back as the same double
  const Summary s = sample_summary();
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // straight from the ordered_json too
  auto direct = summary_from_json(to_json(s));
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  EXPECT_EQ(*direct, s);
}

TEST(SummaryJson, FailedRunWithNullsRoundTrips) {
  Summary s = sample_summary();
  s.ok = false;
  s.error = "t = 0.412 s: MuJoCo warning: bad qacc";
  s.settling.settled = false;
  s.settling.time.reset();
  s.settling.frequency.reset();
  const ordered_json j = to_json(s);
  EXPECT_EQ(j["error"], "t = 0.412 s: MuJoCo warning: bad qacc");
  EXPECT_TRUE(j["settling"]["time"].is_null());
  EXPECT_TRUE(j["settling"]["frequency"].is_null());
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  EXPECT_FALSE(back->settling.time.has_value());
}

TEST(SummaryJson, ClosedLoopModesAndVibrationRoundTrip) {
  // model.closed_loop_modes (goal, start, dominant) and the top-level "vibration" group
  // come out with their keys and read back to the same struct
  Summary s = sample_summary();
  ClosedLoopSummary cl;
  cl.goal = {{13.3, 46.5}, {13.4, 46.6}, {0.0737, 0.057}, {0.59, 0.10}};
  cl.start = {{15.0}, {15.1}, {0.08}, {0.5}};
  cl.dominant_frequency = 13.3;
  cl.dominant_natural_frequency = 13.4;
  cl.dominant_damping_ratio = 0.0737;
  s.model = ModelSummary{{"shoulder_spring"}, {25000}, {6}, {0}, {13.5}, {15.2}, {59.5}, cl};
  s.vibration = VibrationSummary{13.3, 0.0737, 1.2e-3, 5e-9, 6.19};
  const ordered_json j = to_json(s);
  EXPECT_EQ(keys(j["model"]["closed_loop_modes"]), (std::vector<std::string>{"goal", "start", "dominant"}));
  EXPECT_EQ(keys(j["model"]["closed_loop_modes"]["goal"]),
            (std::vector<std::string>{"frequency", "natural_frequency", "damping_ratio", "tool_gain"}));
  EXPECT_EQ(keys(j["vibration"]),
            (std::vector<std::string>{"frequency", "damping_ratio", "amplitude", "amplitude_end", "decay_rate"}));
  EXPECT_DOUBLE_EQ(j["model"]["closed_loop_modes"]["dominant"]["damping_ratio"].get<double>(), 0.0737);
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // a check's dotted path reaches them
  auto zeta = metric_value(j, "model.closed_loop_modes.dominant.damping_ratio");
  ASSERT_TRUE(zeta.ok());
  EXPECT_DOUBLE_EQ(**zeta, 0.0737);
}

TEST(SummaryJson, ModelIsOptionalAndRoundTrips) {
  // "model" (the plant's compliance) comes after "settling" when set, and may be absent
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("model"));
  s.model = ModelSummary{{"shoulder_spring", "elbow_spring"},
                         {25000, 8000},
                         {15, 4},
                         {0, 1.5e-4},
                         {13.527635645462, 46.671746154613},
                         {15.204691877049, 34.428292629575},
                         {59.516550476045, 77.705775747512},
                         std::nullopt};
  const ordered_json j = to_json(s);
  EXPECT_EQ(keys(j).back(), "model");
  EXPECT_EQ(keys(j["model"]),
            (std::vector<std::string>{"passive_joints", "stiffness", "damping", "static_deflection",
                                      "natural_frequencies", "natural_frequencies_start", "natural_frequencies_free"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // a rigid robot's model: empty lists
  s.model = ModelSummary{};
  back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // when present, every key is required, one entry per passive joint
  json bad = json::parse(summary_text(Summary(sample_summary())));
  bad["model"] = to_json(Summary{s}).value("model", ordered_json::object());
  bad["model"]["passive_joints"] = {"a"};
  EXPECT_EQ(parse_error(bad), "model.stiffness: 0 entries, expected 1 (as model.passive_joints)");
  bad["model"].erase("damping");
  EXPECT_EQ(parse_error(bad), "model.damping: missing");
  bad["model"]["damping"] = {1};
  bad["model"]["passive_joints"] = {3};
  EXPECT_EQ(parse_error(bad), "model.passive_joints[0]: expected a string, got number");
}

TEST(SummaryJson, PathGroupsAreOptionalAndRoundTrip) {
  // "path", "planner" and "measured_jerk" (path scenarios) follow the base keys; absent otherwise
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("path"));
  EXPECT_FALSE(to_json(s).contains("planner"));
  const size_t joints = s.tracking.joint_rms.size();
  s.path = PathMetrics{33, 1.039e-3, 2.631e-4, 1.0391e-3, 2.6312e-4};
  PlannerSummary p;
  p.times = {0, 0.25, 0.5};
  p.execution_time = 0.5;
  p.jerk_integral.assign(joints, 12.5);
  p.peak_velocity.assign(joints, 0.87);
  p.peak_acceleration.assign(joints, 2.76);
  p.peak_jerk.assign(joints, 15.99);
  p.min_manipulability = 0.0512;
  p.min_manipulability_time = 1.25;
  p.optimizer = {1.0, 1e-3, "integral", 4.16, 172, 3500, 0.42, "ftol_rel reached"};
  s.planner = p;
  s.measured_jerk = MeasuredJerk{std::vector<double>(joints, 16.0), std::vector<double>(joints, 12.6)};
  const ordered_json j = to_json(s);
  const auto k = keys(j);
  EXPECT_EQ(std::vector<std::string>(k.end() - 3, k.end()),
            (std::vector<std::string>{"path", "planner", "measured_jerk"}));
  EXPECT_EQ(keys(j["path"]), (std::vector<std::string>{"via_points", "max_deviation", "rms_deviation",
                                                       "reference_max_deviation", "reference_rms_deviation"}));
  EXPECT_EQ(keys(j["planner"]["optimizer"]),
            (std::vector<std::string>{"weight_time", "weight_jerk", "jerk_objective", "objective", "iterations",
                                      "spline_solves", "solve_time", "status"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // check reads them by dotted path
  EXPECT_EQ(*metric_value(j, "path.max_deviation").value(), 1.039e-3);
  EXPECT_EQ(*metric_value(j, "planner.peak_jerk").value(), 15.99);
  // when present, every key is required, one entry per joint
  json bad = json::parse(summary_text(s));
  bad["path"].erase("rms_deviation");
  EXPECT_EQ(parse_error(bad), "path.rms_deviation: missing");
  bad = json::parse(summary_text(s));
  bad["planner"]["peak_jerk"] = {1.0};
  EXPECT_EQ(parse_error(bad),
            "planner.peak_jerk: 1 entries, expected " + std::to_string(joints) + " (as tracking.joint_rms)");
  bad = json::parse(summary_text(s));
  bad["planner"]["optimizer"].erase("status");
  EXPECT_EQ(parse_error(bad), "planner.optimizer.status: missing");
  bad = json::parse(summary_text(s));
  bad["measured_jerk"]["integral"] = {1.0, 2.0};
  EXPECT_EQ(parse_error(bad),
            "measured_jerk.integral: 2 entries, expected " + std::to_string(joints) + " (as tracking.joint_rms)");
}

TEST(SummaryJson, DisturbancesAreOptionalAndRoundTrip) {
  // "disturbances" comes last when set; its parts may be null or empty
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("disturbances"));
  DisturbanceSummary d;
  d.sensor_noise = DisturbanceSummary::Noise{{1e-4, 2e-4, 0}, {1e-3, 1e-3, 1e-3}, 18446744073709551615ull};
  d.torque_impulses = {{1, "shoulder", 0.5, 0.01, 20, 10, 0.2}, {0, "base", 0.25, 0.0015, -3.5, 2, -0.007}};
  d.payload_change = DisturbanceSummary::PayloadChange{0.8, 2.0, 0.8};
  d.stop = DisturbanceSummary::Stop{0.5, "jerk_limited", 1.0167, 0.35, {0.26, -0.086, 0.0}, 0.2036};
  s.disturbances = d;
  const ordered_json j = to_json(s);
  EXPECT_EQ(keys(j).back(), "disturbances");
  EXPECT_EQ(keys(j["disturbances"]),
            (std::vector<std::string>{"sensor_noise", "torque_impulses", "payload_change", "stop"}));
  EXPECT_EQ(keys(j["disturbances"]["stop"]), (std::vector<std::string>{"time", "brake", "planned_duration", "stop_time",
                                                                       "joint_distance", "tool_distance"}));
  EXPECT_EQ(keys(j["disturbances"]["torque_impulses"][0]),
            (std::vector<std::string>{"joint", "name", "time", "duration", "torque", "steps", "impulse"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  auto direct = summary_from_json(j);  // signed integers straight from to_json
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  EXPECT_EQ(*direct, s);
  // nothing applied: nulls and an empty list; a change the run never reached
  s.disturbances = DisturbanceSummary{};
  s.disturbances->payload_change = DisturbanceSummary::PayloadChange{9.0, 1.0, std::nullopt};
  EXPECT_TRUE(to_json(s)["disturbances"]["sensor_noise"].is_null());
  EXPECT_TRUE(to_json(s)["disturbances"]["payload_change"]["applied_at"].is_null());
  EXPECT_TRUE(to_json(s)["disturbances"]["stop"].is_null());
  back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // summaries written before the stop disturbance have no "stop": read as none
  json older = as_json(s);
  older["disturbances"].erase("stop");
  back = summary_from_json(older);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // when present, every key is required
  json bad = as_json(s);
  bad["disturbances"].erase("torque_impulses");
  EXPECT_EQ(parse_error(bad), "disturbances.torque_impulses: missing");
  bad = as_json(s);
  bad["disturbances"]["sensor_noise"] = {{"position", {1, 2, 3}}, {"velocity", {1, 2}}, {"seed", 1}};
  EXPECT_EQ(parse_error(bad), "disturbances.sensor_noise.velocity: 2 entries, expected 3 (as tracking.joint_rms)");
  bad["disturbances"]["sensor_noise"]["seed"] = -1;
  EXPECT_EQ(parse_error(bad), "disturbances.sensor_noise.seed: expected a whole number >= 0, got number");
  bad = as_json(s);
  bad["disturbances"]["stop"] = {{"time", 0.5}, {"brake", "jerk_limited"}, {"planned_duration", 1}, {"stop_time", 0.3}};
  EXPECT_EQ(parse_error(bad), "disturbances.stop.joint_distance: missing");
}

TEST(SummaryJson, VerdictIsOptionalAndRoundTrips) {
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("verdict"));
  s.verdict = Verdict{true,
                      0.25,
                      0.125,
                      true,
                      true,
                      0.01,
                      true,
                      "payload 0.5 kg believed, 1 kg carried",
                      true,
                      "joint 1 (b) velocity 1.62 > vmax 1.5",
                      {"torque_saturated", "not_settled", "tracking_error", "model_mismatch", "reference_over_limits"}};
  const ordered_json j = to_json(s);
  EXPECT_EQ(keys(j["verdict"]),
            (std::vector<std::string>{"torque_saturated", "saturated_time", "saturated_fraction", "not_settled",
                                      "tracking_error", "tool_error_bound", "model_mismatch", "mismatch",
                                      "reference_over_limits", "over_limits", "flags"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  // a clean run: no flag, an empty list
  s.verdict = Verdict{};
  back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  EXPECT_TRUE(to_json(s)["verdict"]["flags"].empty());
  json bad = as_json(s);
  bad["verdict"].erase("not_settled");
  EXPECT_EQ(parse_error(bad), "verdict.not_settled: missing");
  bad = as_json(s);
  bad["verdict"]["flags"] = {1};
  EXPECT_EQ(parse_error(bad), "verdict.flags[0]: expected a name");
}

TEST(SummaryJson, ShaperIsOptionalAndRoundTrips) {
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("shaper"));
  s.shaper = ShaperSummary{{0.25, 0.5, 0.25}, {0.0, 0.0510204, 0.1020408}, 0.1020408};
  const ordered_json j = to_json(s);
  EXPECT_EQ(keys(j["shaper"]), (std::vector<std::string>{"amplitude", "time", "duration"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  json bad = as_json(s);
  bad["shaper"]["time"] = {0, 1};
  EXPECT_EQ(parse_error(bad), "shaper.time: 2 entries, expected 3 (as shaper.amplitude)");
  bad = as_json(s);
  bad["shaper"].erase("duration");
  EXPECT_EQ(parse_error(bad), "shaper.duration: missing");
}

TEST(SummaryJson, JointsAreOptionalAndRoundTrip) {
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("joints"));
  s.joints = JointsSummary{{"shoulder", "elbow", "lift"}, {"rad", "rad", "m"}};
  const ordered_json j = to_json(s);
  // after the header, before the metric groups
  EXPECT_EQ(keys(j), (std::vector<std::string>{"scenario", "robot", "profile", "controller", "duration", "ok", "error",
                                               "joints", "tracking", "torque", "settling"}));
  EXPECT_EQ(keys(j["joints"]), (std::vector<std::string>{"names", "units"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  json bad = as_json(s);
  bad["joints"]["names"] = {"a", "b"};
  EXPECT_EQ(parse_error(bad), "joints.names: 2 entries, expected 3 (as tracking.joint_rms)");
  bad = as_json(s);
  bad["joints"]["units"][2] = "mm";
  EXPECT_EQ(parse_error(bad), "joints.units[2]: 'mm', expected rad or m");
}

// summaries written before the transient's figures: their overshoot was the largest |d| over
// the hold window, which is now peak_deviation; the others read as absent
TEST(SummaryJson, OlderSettlingGroupsReadTheirOvershootAsThePeak) {
  json old = as_json(sample_summary());
  for (const char* k : {"arrival", "peak_deviation", "offset"}) old["settling"].erase(k);
  auto back = parse_summary(old.dump());
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->settling.peak_deviation, 2.5e-3);
  EXPECT_EQ(back->settling.overshoot, 2.5e-3);
  EXPECT_FALSE(back->settling.arrival.has_value());
  EXPECT_EQ(back->settling.offset, 0.0);
}

TEST(SummaryJson, ReferenceIsOptionalAndRoundTrips) {
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("reference"));
  s.reference = ReferenceSummary{{1.5, 0.75}, {6.0, 3.6}, {0.0, 0.0}, "traj.csv", 103, "quintic Hermite (q, qd, qdd)"};
  const ordered_json j = to_json(s);
  EXPECT_EQ(keys(j["reference"]), (std::vector<std::string>{"peak_velocity", "peak_acceleration", "peak_jerk",
                                                            "samples_file", "samples", "interpolation"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  json bad = as_json(s);
  bad["reference"].erase("peak_jerk");
  EXPECT_EQ(parse_error(bad), "reference.peak_jerk: missing");
}

// record: the pair's binding (#16 class 3), written last, optional when reading; its byte
// count a whole number, and text that is not UTF-8 elsewhere in the summary never throws
TEST(SummaryJson, RecordIsLastOptionalAndRoundTrips) {
  Summary s = sample_summary();
  EXPECT_FALSE(to_json(s).contains("record"));
  s.record = RunRecord{25951444, std::string(64, 'a'), std::string(64, 'b')};
  const ordered_json j = to_json(s);
  EXPECT_EQ(keys(j).back(), "record");
  EXPECT_EQ(keys(j["record"]), (std::vector<std::string>{"run_h5_bytes", "run_h5_sha256", "inputs_sha256"}));
  auto back = parse_summary(summary_text(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, s);
  json bad = as_json(s);
  bad["record"]["run_h5_bytes"] = 1.5;
  EXPECT_EQ(parse_error(bad), "record.run_h5_bytes: expected a whole number of bytes");
  bad = as_json(s);
  bad["record"].erase("inputs_sha256");
  EXPECT_EQ(parse_error(bad), "record.inputs_sha256: missing");
  s.robot = std::string("b\xe4") + "d";  // Latin-1 \u00e4: written as U+FFFD, not an exception
  EXPECT_EQ(nlohmann::json::parse(summary_text(s))["robot"].get<std::string>(), std::string("b\xef\xbf\xbd") + "d");
}

TEST(SummaryJson, NonFiniteNumbersAreWrittenAsNullAndReadAsNaN) {
  Summary s = sample_summary();
  s.tracking.tool_rms = kNaN;
  s.torque.peak[1] = kInf;
  s.torque.energy = -kInf;
  s.settling.time = kNaN;
  const ordered_json j = to_json(s);
  EXPECT_TRUE(j["tracking"]["tool_rms"].is_null());
  EXPECT_TRUE(j["torque"]["peak"][1].is_null());
  EXPECT_TRUE(j["torque"]["energy"].is_null());
  EXPECT_TRUE(j["settling"]["time"].is_null());
  const std::string text = summary_text(s);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  // the text is valid JSON and reads back: null -> NaN in non-nullable fields
  auto back = parse_summary(text);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(std::isnan(back->tracking.tool_rms));
  EXPECT_TRUE(std::isnan(back->torque.peak[1]));
  EXPECT_EQ(back->torque.peak[0], s.torque.peak[0]);
  EXPECT_TRUE(std::isnan(back->torque.energy));
  EXPECT_FALSE(back->settling.time.has_value());
}

TEST(SummaryJson, IntegersAreAcceptedAsNumbers) {
  // hand-written files: "duration": 2 is a number
  json j = as_json(sample_summary());
  j["duration"] = 2;
  j["torque"]["peak"] = {1, 2, 3};
  auto s = summary_from_json(j);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->duration, 2.0);
  EXPECT_EQ(s->torque.peak, (std::vector<double>{1, 2, 3}));
}

TEST(SummaryJson, UnknownKeysAreIgnored) {
  json j = as_json(sample_summary());
  j["trajsim_version"] = "0.3.0";
  j["settling"]["note"] = 1;
  auto s = summary_from_json(j);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(*s, sample_summary());
}

TEST(SummaryJson, ErrorsNameTheKeyPath) {
  const json good = as_json(sample_summary());
  json j = good;
  j["settling"].erase("time");
  EXPECT_EQ(parse_error(j), "settling.time: missing");
  j = good;
  j.erase("tracking");
  EXPECT_EQ(parse_error(j), "tracking: missing");
  j = good;
  j.erase("scenario");
  EXPECT_EQ(parse_error(j), "scenario: missing");
  j = good;
  j["torque"]["peak"][1] = "x";
  EXPECT_EQ(parse_error(j), "torque.peak[1]: expected a number, got string");
  j = good;
  j["ok"] = 1;
  EXPECT_EQ(parse_error(j), "ok: expected a boolean, got number");
  j = good;
  j["error"] = 3;
  EXPECT_EQ(parse_error(j), "error: expected a string or null, got number");
  j = good;
  j["settling"]["frequency"] = "7 Hz";
  EXPECT_EQ(parse_error(j), "settling.frequency: expected a number or null, got string");
  j = good;
  j["torque"] = json::array();
  EXPECT_EQ(parse_error(j), "torque: expected an object, got array");
  j = good;
  j["tracking"]["joint_max"] = 0.1;
  EXPECT_EQ(parse_error(j), "tracking.joint_max: expected an array of numbers, got number");
  j = good;
  j["torque"]["rms"] = {1.0, 2.0};
  EXPECT_EQ(parse_error(j), "torque.rms: 2 entries, expected 3 (as tracking.joint_rms)");
  EXPECT_EQ(parse_error(json::array()), "summary: expected an object, got array");
  // the first problem is the one reported
  j = good;
  j.erase("robot");
  j["settling"].erase("band");
  EXPECT_EQ(parse_error(j), "robot: missing");
}

TEST(SummaryJson, SyntaxErrorsAreReportedNotThrown) {
  auto r = parse_summary("{\"scenario\": ");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("summary: ", 0), 0u) << r.error().message;
}

TEST(SummaryJson, MakeSummaryFillsHeaderAndMetrics) {
  const Summary ref = sample_summary();
  const Metrics m{ref.tracking, ref.torque, ref.settling};
  const SummaryHeader h{"pick_place", "ur5", "scurve", "computed_torque", ref.duration};
  EXPECT_EQ(make_summary(h, m), ref);
  const Summary failed = make_summary(h, m, "diverged");
  EXPECT_FALSE(failed.ok);
  EXPECT_EQ(failed.error, "diverged");
}

// ---------------------------------------------------------------- metric_value

// the value at a path, or a test failure naming the error
std::optional<double> value_at(const ordered_json& j, const std::string& path) {
  auto r = metric_value(j, path);
  if (!r.ok()) {
    ADD_FAILURE() << path << ": " << r.error().message;
    return std::nullopt;
  }
  return *r;
}

std::string error_at(const ordered_json& j, const std::string& path) {
  auto r = metric_value(j, path);
  if (r.ok()) {
    ADD_FAILURE() << path << ": found, expected an error";
    return {};
  }
  return r.error().message;
}

TEST(SummaryMetricValue, NumbersBoolsNullsAndArrays) {
  Summary s = sample_summary();
  const ordered_json j = to_json(s);
  EXPECT_EQ(value_at(j, "settling.time"), 0.347);
  EXPECT_EQ(value_at(j, "duration"), s.duration);
  EXPECT_EQ(value_at(j, "settling.settled"), 1.0);
  // arrays reduce to their max
  EXPECT_EQ(value_at(j, "torque.peak_fraction"), 0.8033333333333333);
  EXPECT_EQ(value_at(j, "tracking.joint_max"), 6.6e-4);
  // one entry
  EXPECT_EQ(value_at(j, "torque.peak[1]"), 60.25);
  // null
  s.settling.settled = false;
  s.settling.time.reset();
  const ordered_json unsettled = to_json(s);
  EXPECT_EQ(value_at(unsettled, "settling.settled"), 0.0);
  EXPECT_EQ(value_at(unsettled, "settling.time"), std::nullopt);
  // the plain json type works the same
  auto r = metric_value(json::parse(summary_text(sample_summary())), "settling.frequency");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, 7.25);
}

TEST(SummaryMetricValue, ArraysSkipNullEntries) {
  Summary s = sample_summary();
  s.torque.peak = {kNaN, 3.0, 2.0};
  EXPECT_EQ(value_at(to_json(s), "torque.peak"), 3.0);
  EXPECT_EQ(value_at(to_json(s), "torque.peak[0]"), std::nullopt);
  s.torque.peak = {kNaN, kNaN, kNaN};
  EXPECT_EQ(value_at(to_json(s), "torque.peak"), std::nullopt);
  s.torque.peak.clear();
  EXPECT_EQ(value_at(to_json(s), "torque.peak"), std::nullopt);
}

TEST(SummaryMetricValue, ErrorsNameThePath) {
  const ordered_json j = to_json(sample_summary());
  EXPECT_EQ(error_at(j, "settling.bogus"),
            "settling.bogus: missing (settling has: settled, time, band, overshoot, residual_pp, frequency, arrival, "
            "peak_deviation, offset)");
  EXPECT_EQ(error_at(j, "nothing"),
            "nothing: missing (summary has: scenario, robot, profile, controller, duration, ok, error, tracking, "
            "torque, settling)");
  EXPECT_EQ(error_at(j, "tracking"),
            "tracking: is an object, name one of its keys: joint_rms, joint_max, "
            "tool_rms, tool_max");
  EXPECT_EQ(error_at(j, "scenario"), "scenario: is string, not a number");
  EXPECT_EQ(error_at(j, "settling.time.x"), "settling.time: is number, has no key \"x\"");
  EXPECT_EQ(error_at(j, "torque.peak[3]"), "torque.peak[3]: index out of range (3 entries)");
  EXPECT_EQ(error_at(j, "torque.energy[0]"), "torque.energy[0]: torque.energy is number, not an array");
  for (const std::string bad : {"", "a..b", ".a", "a.", "torque.peak[", "torque.peak[x]", "torque[0].peak"}) {
    EXPECT_NE(error_at(j, bad).find("metric path \"" + bad + "\""), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace trajsim::sim
