// run_scenario end to end: outputs exist and agree, runs are bit-identical, bad input writes nothing.
#include "trajsim/campaign/run_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "trajsim/planners/bspline5.hpp"
#include "trajsim/records/h5_recorder.hpp"
#include "trajsim/scenario/sweep_plan.hpp"
#include "trajsim/physics/path_dynamics.hpp"
#include "trajsim/physics/runner.hpp"
#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/planners/topp.hpp"
#include "trajsim/planners/via_points.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

std::string source_dir() {
  const char* s = std::getenv("TRAJSIM_SOURCE_DIR");
  return s ? s : TRAJSIM_DEFAULT_SOURCE_DIR;
}

Scenario ur5_short() {
  auto s = load_scenario(source_dir() + "/scenarios/ur5_p2p.yaml").value();
  s.hold = 0.2;  // keep the test quick
  return s;
}

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(RunScenarioTest, WritesRunAndSummaryThatAgree) {
  const std::string out = temp_dir("run");
  auto r = run_scenario(ur5_short(), "quintic", out);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->summary.ok);
  auto run = read_run_h5(out + "/run.h5");
  ASSERT_TRUE(run) << run.error().message;
  // 1 kHz samples over move + hold, both ends included
  const double T = r->summary.duration;
  EXPECT_EQ(run->rows(), static_cast<size_t>(std::llround((T + 0.2) / 0.001)) + 1);
  EXPECT_EQ(run->q.cols, 6u);
  EXPECT_EQ(run->attributes.profile, "quintic");
  EXPECT_EQ(run->attributes.controller, "pd");
  EXPECT_EQ(run->attributes.scenario, ur5_short().text);
  EXPECT_EQ(run->attributes.joint_names,
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                                      "wrist_2_joint", "wrist_3_joint"}));
  EXPECT_EQ(run->attributes.joint_units, std::vector<std::string>(6, "rad"));
  ASSERT_TRUE(run->attributes.move_duration);
  EXPECT_EQ(*run->attributes.move_duration, T);
  // the summary's max tracking error is the max over the recorded move samples
  double max0 = 0;
  for (size_t k = 0; k < run->rows(); ++k) {
    if (run->time[k] <= T) max0 = std::max(max0, std::abs(run->q_ref(k, 0) - run->q(k, 0)));
  }
  EXPECT_DOUBLE_EQ(r->summary.tracking.joint_max[0], max0);
  auto summary = parse_summary(read(out + "/summary.json"));
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(*summary, r->summary);
  // nothing temporary left beside them
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_TRUE(e.path().filename() == "run.h5" || e.path().filename() == "summary.json") << e.path();
  }
}

TEST(RunScenarioTest, SameScenarioTwiceGivesBitIdenticalDatasets) {
  const std::string a = temp_dir("det_a"), b = temp_dir("det_b");
  ASSERT_TRUE(run_scenario(ur5_short(), "scurve", a));
  ASSERT_TRUE(run_scenario(ur5_short(), "scurve", b));
  const auto ra = read_run_h5(a + "/run.h5").value(), rb = read_run_h5(b + "/run.h5").value();
  EXPECT_EQ(ra.time, rb.time);
  EXPECT_EQ(ra.q.values, rb.q.values);
  EXPECT_EQ(ra.qd.values, rb.qd.values);
  EXPECT_EQ(ra.torque.values, rb.torque.values);
  EXPECT_EQ(ra.tool.values, rb.tool.values);
  EXPECT_EQ(read(a + "/summary.json"), read(b + "/summary.json"));
  EXPECT_EQ(read(a + "/run.h5"), read(b + "/run.h5")) << "file bytes too (object timestamps are off)";
}

TEST(RunScenarioTest, CompressedRunsHoldTheSameData) {
  // run.h5 is shuffled and deflated by default; the data is the uncompressed run's, value for
  // value, in fewer bytes (ur5_p2p with a 0.2 s hold: measured 2.3x smaller)
  const std::string packed = temp_dir("deflated"), plain = temp_dir("uncompressed");
  ASSERT_TRUE(run_scenario(ur5_short(), "scurve", packed));
  RunOptions off;
  off.h5_deflate_level = 0;
  ASSERT_TRUE(run_scenario(ur5_short(), "scurve", plain, off));
  const auto a = read_run_h5(packed + "/run.h5").value(), b = read_run_h5(plain + "/run.h5").value();
  EXPECT_EQ(a.attributes, b.attributes);
  EXPECT_EQ(a.time, b.time);
  for (auto table : {&RunData::q_ref, &RunData::qd_ref, &RunData::qdd_ref, &RunData::qddd_ref, &RunData::q,
                     &RunData::qd, &RunData::torque, &RunData::tool_ref, &RunData::tool, &RunData::tool_acc}) {
    EXPECT_EQ((a.*table).values, (b.*table).values);
    EXPECT_EQ((a.*table).rows, (b.*table).rows);
  }
  EXPECT_EQ(a.saturated.values, b.saturated.values);
  EXPECT_LT(fs::file_size(packed + "/run.h5") * 3, fs::file_size(plain + "/run.h5") * 2);
}

TEST(RunScenarioTest, ContactsOffWhereNothingCanTouchIsTheSameRun) {
  // scara_p2p: no geom pair can touch, so `auto` turns mj_collision off; `on` runs it (and
  // finds nothing). Every recorded value is the same (measured: the runner's instructions
  // 237.9 M -> 155.9 M)
  Scenario s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  s.hold = 0.2;
  const std::string a = temp_dir("contacts_auto"), b = temp_dir("contacts_on");
  auto ra = run_scenario(s, "scurve", a);
  ASSERT_TRUE(ra) << ra.error().message;
  s.contacts = ContactMode::on;
  auto rb = run_scenario(s, "scurve", b);
  ASSERT_TRUE(rb) << rb.error().message;
  const auto da = read_run_h5(a + "/run.h5").value(), db = read_run_h5(b + "/run.h5").value();
  for (auto table :
       {&RunData::q_ref, &RunData::q, &RunData::qd, &RunData::torque, &RunData::tool, &RunData::tool_acc}) {
    EXPECT_EQ((da.*table).values, (db.*table).values);
  }
  Summary sa = ra->summary, sb = rb->summary;
  sa.record.reset();
  sb.record.reset();
  EXPECT_EQ(sa, sb);
}

TEST(RunScenarioTest, TheVerdictFlagsWhatWentWrong) {
  // judge_run on summaries by hand: each flag from its own metric
  Scenario s = ur5_short();
  Summary m;
  m.duration = 1.0;
  m.settling.settled = true;
  m.tracking.tool_max = 0.005;
  EXPECT_TRUE(judge_run(m, s).flags.empty());
  m.torque.saturated_time = 0.3;  // of move 1.0 + hold 0.2
  m.settling.settled = false;
  m.tracking.tool_max = 0.02;
  s.payload.mass = 1.0;  // the controller believes 0.5 kg
  const Verdict v = judge_run(m, s);
  EXPECT_EQ(v.flags, (std::vector<std::string>{"torque_saturated", "not_settled", "tracking_error", "model_mismatch"}));
  EXPECT_DOUBLE_EQ(v.saturated_fraction, 0.25);
  EXPECT_EQ(v.tool_error_bound, 0.01);
  EXPECT_EQ(v.mismatch, "payload 0.5 kg believed, 1 kg carried");
  s.tool_error_bound = 0.05;
  EXPECT_FALSE(judge_run(m, s).tracking_error);
  // a real run: the summary carries it, and the clean default raises nothing
  auto r = run_scenario(ur5_short(), "scurve", temp_dir("verdict"));
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_TRUE(r->summary.verdict);
  EXPECT_TRUE(r->summary.verdict->flags.empty()) << r->summary.verdict->flags.front();
}

TEST(RunScenarioTest, ZeroNoiseIsNoNoise) {
  // a disturbances block whose noise is all zero leaves the run bit for bit as without it
  const std::string a = temp_dir("noise_none"), b = temp_dir("noise_zero");
  Scenario zero = ur5_short();
  zero.disturbances.present = true;
  zero.disturbances.sensor_noise = SensorNoiseSpec{};
  ASSERT_TRUE(run_scenario(ur5_short(), "scurve", a));
  auto r = run_scenario(zero, "scurve", b);
  ASSERT_TRUE(r) << r.error().message;
  const auto ra = read_run_h5(a + "/run.h5").value(), rb = read_run_h5(b + "/run.h5").value();
  EXPECT_EQ(ra.q.values, rb.q.values);
  EXPECT_EQ(ra.qd.values, rb.qd.values);
  EXPECT_EQ(ra.torque.values, rb.torque.values);
  // the summary says so: the same metrics, and the group
  const auto ja = nlohmann::json::parse(read(a + "/summary.json"));
  auto jb = nlohmann::json::parse(read(b + "/summary.json"));
  EXPECT_FALSE(ja.contains("disturbances"));
  ASSERT_TRUE(jb.contains("disturbances"));
  EXPECT_EQ(jb["disturbances"]["sensor_noise"]["position"], nlohmann::json(std::vector<double>(6, 0.0)));
  jb.erase("disturbances");
  EXPECT_EQ(ja, jb);
}

TEST(RunScenarioTest, DisturbancesAreAppliedAndRecorded) {
  // a 10 ms, 20 N m pulse on the elbow at 0.3 s and 2 kg more payload at 0.5 s, with noise
  Scenario s = ur5_short();
  DisturbanceSpec& d = s.disturbances;
  d.present = true;
  d.sensor_noise = SensorNoiseSpec{0, {1e-4}, {1e-3}, 5};
  TorqueImpulseSpec pulse;
  pulse.joint_name = "elbow_joint";
  pulse.time = 0.3;
  pulse.duration = 0.01;
  pulse.torque = 20;
  d.torque_impulses = {pulse};
  d.payload_change = PayloadChangeSpec{0, 0.5, 2.0};
  const std::string out = temp_dir("disturbed"), clean = temp_dir("undisturbed");
  auto r = run_scenario(s, "scurve", out);
  ASSERT_TRUE(r) << r.error().message;
  auto u = run_scenario(ur5_short(), "scurve", clean);
  ASSERT_TRUE(u) << u.error().message;
  ASSERT_TRUE(r->summary.ok) << *r->summary.error;
  ASSERT_TRUE(r->summary.disturbances);
  const DisturbanceSummary& ds = *r->summary.disturbances;
  ASSERT_EQ(ds.torque_impulses.size(), 1u);
  EXPECT_EQ(ds.torque_impulses[0].joint, 2);
  EXPECT_EQ(ds.torque_impulses[0].name, "elbow_joint");
  EXPECT_EQ(ds.torque_impulses[0].steps, 10);
  EXPECT_NEAR(ds.torque_impulses[0].impulse, 0.2, 1e-12);  // 20 N m x 10 steps x 1 ms
  ASSERT_TRUE(ds.payload_change && ds.payload_change->applied_at);
  EXPECT_NEAR(*ds.payload_change->applied_at, 0.5, 1e-12);
  EXPECT_EQ(ds.sensor_noise->position, std::vector<double>(6, 1e-4));
  EXPECT_EQ(ds.sensor_noise->seed, 5u);
  // summary.json reads back to the same
  auto back = parse_summary(read(out + "/summary.json"));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->disturbances, r->summary.disturbances);
  // and the faults show: PD + gravity compensation believing 0.5 kg holds 2 kg with a
  // static offset, so the tool never settles (measured: overshoot 4.8 mm against 1.6 mm)
  EXPECT_TRUE(u->summary.settling.settled);
  EXPECT_FALSE(r->summary.settling.settled);
  EXPECT_GT(r->summary.settling.overshoot, 2 * u->summary.settling.overshoot);
}

TEST(RunScenarioTest, BadInputWritesNothing) {
  const std::string out = temp_dir("bad");
  Scenario s = ur5_short();
  s.goal[2] = 4.0;  // the elbow's limit is pi
  auto r = run_scenario(s, "quintic", out);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("goal[2] = 4: outside the joint's limits"), std::string::npos) << r.error().message;
  EXPECT_FALSE(fs::exists(out));
  s = ur5_short();
  s.robot = "/nonexistent/arm.urdf";
  r = run_scenario(s, "quintic", out);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("/nonexistent/arm.urdf"), std::string::npos) << r.error().message;
  EXPECT_FALSE(fs::exists(out));
  r = run_scenario(ur5_short(), "lspb", out);
  ASSERT_FALSE(r);
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunScenarioTest, AControlPeriodNearTheMoveLengthIsRefused) {
  // #16 class 9: a control period longer than the move recorded one sample and reported a zero
  // tracking error; fewer than kMinMoveSamples samples over the move are refused, before any file
  Scenario s = ur5_short();
  auto plan = plan_scenario(s, Robot::load(s.robot).value(), "quintic");
  ASSERT_TRUE(plan) << plan.error().message;
  s.timestep = plan->duration() / 4;  // the physics step may not exceed the control period
  s.control_period = plan->duration() / 4;
  const std::string out = temp_dir("coarse_control");
  auto r = run_scenario(s, "quintic", out);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("control_period: "), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("gives fewer than 10 control samples over the"), std::string::npos)
      << r.error().message;
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
}

TEST(RunScenarioTest, AnUnstableRunIsReportedNotHidden) {
  // the SCARA with unlimited motors under an absurdly stiff PD at a coarse step: the
  // discrete loop diverges (kp h^2 / inertia >> 1); the run ends early with ok = false
  // and both files are written
  const std::string dir = temp_dir("unstable");
  fs::create_directories(dir);
  std::string xml = read(source_dir() + "/models/scara/scara.xml");
  for (size_t at; (at = xml.find("ctrllimited=\"true\"")) != std::string::npos;)
    xml.replace(at, 18, "ctrllimited=\"false\"");
  const std::string robot = dir + "/scara_unlimited.xml";
  std::ofstream(robot) << xml;
  auto s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  s.robot = robot;
  s.controller.kp = {1e9};
  s.controller.kd = {1e3};
  s.timestep = s.control_period = 0.005;
  auto r = run_scenario(s, "quintic", dir + "/out");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->summary.ok);
  ASSERT_TRUE(r->summary.error);
  EXPECT_NE(r->summary.error->find("t = "), std::string::npos) << *r->summary.error;
  EXPECT_TRUE(fs::exists(dir + "/out/summary.json"));
  EXPECT_TRUE(fs::exists(dir + "/out/run.h5"));
}

// the Omega with a short hold (the metrics of the move do not depend on it)
Scenario omega_short() {
  auto s = load_scenario(source_dir() + "/scenarios/omega_ur5.yaml").value();
  s.hold = 0.1;
  return s;
}

// the robot's tool (MuJoCo, the URDF model) at the reference of each via time
std::vector<double> via_point_misses(const Scenario& s, const planners::JointTrajectory& traj,
                                     const std::vector<double>& times) {
  const Robot robot = Robot::load(s.robot).value();
  auto scratch = robot.make_data();
  std::vector<double> out;
  for (size_t k = 0; k < times.size(); ++k) {
    std::vector<double> q;
    for (const auto& st : traj.at(times[k])) q.push_back(st.q);
    out.push_back((tool_position(robot, scratch.get(), q) - s.cartesian->glyph.via[k]).norm());
  }
  return out;
}

TEST(RunScenarioTest, OmegaBspline5UnderComputedTorque) {
  const Scenario s = omega_short();
  const std::string out = temp_dir("omega");
  auto r = run_scenario(s, "bspline5", out);
  ASSERT_TRUE(r) << r.error().message;
  const Summary& m = r->summary;
  ASSERT_TRUE(m.ok) << m.error.value_or("");
  ASSERT_TRUE(m.path);
  ASSERT_TRUE(m.planner);
  EXPECT_EQ(m.controller, "computed_torque");
  EXPECT_EQ(m.path->via_points, 33);

  // the move is the optimizer's: its duration is the last via time; measured 3.4675 s,
  // within 1 % (the optimum of SLSQP to its relative tolerance 1e-7, on any machine)
  EXPECT_NEAR(m.duration, m.planner->times.back(), 1e-12);
  EXPECT_NEAR(m.duration, 3.4675, 0.035);
  // the limits (1 rad/s, 4 rad/s^2, 30 rad/s^3) hold on the exact peaks of the reference
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_LE(m.planner->peak_velocity[i], 1.0 + 1e-9) << "joint " << i;
    EXPECT_LE(m.planner->peak_acceleration[i], 4.0 + 1e-9) << "joint " << i;
    EXPECT_LE(m.planner->peak_jerk[i], 30.0 + 1e-9) << "joint " << i;
  }
  // away from singularities between the via points too, where the IK does not look (it holds
  // the points to path.min_manipulability = 1e-3 m^3): measured 0.046 m^3 at t = 1.34 s
  EXPECT_GT(m.planner->min_manipulability, 1e-3);
  EXPECT_GE(m.planner->min_manipulability_time, 0.0);
  EXPECT_LE(m.planner->min_manipulability_time, m.duration);
  // int jerk^2 two ways: Gauss-Legendre over the Profile's segments (run_scenario) and over
  // the B-spline's own basis (planners): both exact for a quadratic jerk, so rounding only
  const Robot robot = Robot::load(s.robot).value();
  const PathPlan plan = plan_path(s, robot, "bspline5").value();
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(m.planner->jerk_integral[i], plan.optimum.jerk_integral[i], 1e-9 * (1 + plan.optimum.jerk_integral[i]));
  }
  // the reference passes every Cartesian via point: the model's tool (MuJoCo) at each via time,
  // against the IK's target (DH); B-spline interpolation and both kinematics are exact to rounding
  for (double miss : via_point_misses(s, plan.trajectory, plan.optimum.times)) EXPECT_LT(miss, 1e-9);

  // computed torque with the exact model: the tool tracks to discretization only
  // (measured 9.1e-8 m; 3x margin)
  EXPECT_LT(m.tracking.tool_max, 3e-7);
  // a distance is 1-Lipschitz: |d(tool) - d(tool_ref)| <= |tool - tool_ref|, so the simulated
  // deviation differs from the reference's by at most the tool tracking error
  EXPECT_LE(std::abs(m.path->max_deviation - m.path->reference_max_deviation), m.tracking.tool_max + 1e-15);
  EXPECT_LE(std::abs(m.path->rms_deviation - m.path->reference_rms_deviation), m.tracking.tool_max + 1e-15);
  // measured 1.039 mm max and 0.263 mm RMS, the spline's departure from the chords of the
  // glyph between via points (largest at the feet's sharp corners); 5 % (the optimum's times
  // move them, by far less)
  EXPECT_NEAR(m.path->max_deviation, 1.039e-3, 0.05 * 1.039e-3);
  EXPECT_NEAR(m.path->rms_deviation, 0.2631e-3, 0.05 * 0.2631e-3);
  // simulated jerk against planned (independent: second differences of the measured velocity
  // vs the exact reference): computed torque with the exact model follows the reference's jerk,
  // averaged over the control period (measured 15.99 both, to four digits); 2 %
  ASSERT_TRUE(m.measured_jerk);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(m.measured_jerk->peak[i], m.planner->peak_jerk[i], 0.02 * m.planner->peak_jerk[i] + 0.05) << i;
    EXPECT_NEAR(m.measured_jerk->integral[i], m.planner->jerk_integral[i], 0.02 * m.planner->jerk_integral[i] + 0.05)
        << i;
  }
  // summary.json round-trips the new groups
  auto summary = parse_summary(read(out + "/summary.json"));
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(*summary, m);
}

TEST(RunScenarioTest, OmegaProfilesShareTheOptimumsTimes) {
  const Scenario s = omega_short();
  const Robot robot = Robot::load(s.robot).value();
  const PathPlan b = plan_path(s, robot, "bspline5").value();
  const PathPlan c = plan_path(s, robot, "cubic_spline").value();
  const PathPlan l = plan_path(s, robot, "lspb").value();
  // equal execution time, the optimizer's report on every profile
  EXPECT_NEAR(c.trajectory.duration(), b.trajectory.duration(), 1e-12);
  EXPECT_NEAR(l.trajectory.duration(), b.trajectory.duration(), 1e-12);
  EXPECT_EQ(c.report.times, b.report.times);
  EXPECT_EQ(l.report.optimizer.iterations, b.report.optimizer.iterations);
  // the cubic spline interpolates the via points too; LSPB passes near, not through, the
  // interior ones (its blends are centred on them) but starts and ends on the path
  for (double miss : via_point_misses(s, c.trajectory, c.report.times)) EXPECT_LT(miss, 1e-9);
  const auto lspb_miss = via_point_misses(s, l.trajectory, l.report.times);
  EXPECT_LT(lspb_miss.front(), 1e-9);
  EXPECT_LT(lspb_miss.back(), 1e-9);
  EXPECT_GT(*std::max_element(lspb_miss.begin(), lspb_miss.end()), 1e-5);
  // LSPB's jerk is zero between its acceleration steps; the others' is not
  EXPECT_EQ(*std::max_element(l.report.peak_jerk.begin(), l.report.peak_jerk.end()), 0.0);
  EXPECT_GT(*std::max_element(c.report.peak_jerk.begin(), c.report.peak_jerk.end()), 1.0);
  // the S-curve through the optimum's via states: every via point passed at its own times,
  // no longer than the optimum (each segment is time-optimal between the states the optimum
  // joins within the same limits), every joint within vmax, amax, jmax
  const PathPlan sc = plan_path(s, robot, "scurve").value();
  ASSERT_EQ(sc.report.times.size(), b.report.times.size());
  for (double miss : via_point_misses(s, sc.trajectory, sc.report.times)) EXPECT_LT(miss, 1e-9);
  EXPECT_LE(sc.trajectory.duration(), b.trajectory.duration() * (1 + 1e-12));
  RecordProperty("scurve_via_s", std::to_string(sc.trajectory.duration()));
  for (size_t k = 1; k < sc.report.times.size(); ++k) {
    EXPECT_LE(sc.report.times[k] - sc.report.times[k - 1],
              (b.report.times[k] - b.report.times[k - 1]) * (1 + 1e-9) + 1e-12)
        << "segment " << k - 1;
  }
  const auto limits = scenario_limits(s, robot);
  for (size_t i = 0; i < limits.size(); ++i) {
    EXPECT_LE(sc.report.peak_velocity[i], *limits[i].vmax * (1 + 1e-9)) << "joint " << i;
    EXPECT_LE(sc.report.peak_acceleration[i], *limits[i].amax * (1 + 1e-9)) << "joint " << i;
    EXPECT_LE(sc.report.peak_jerk[i], *limits[i].jmax * (1 + 1e-9)) << "joint " << i;
  }
  // a point-to-point profile on a path scenario, and the reverse, are errors naming the key
  auto p2p = run_scenario(s, "quintic", temp_dir("omega_p2p"));
  ASSERT_FALSE(p2p);
  EXPECT_NE(p2p.error().message.find("profile.type: 'quintic' is not a via-point profile"), std::string::npos);
  auto via = run_scenario(ur5_short(), "bspline5", temp_dir("p2p_via"));
  ASSERT_FALSE(via);
  EXPECT_NE(via.error().message.find("via-point profiles need a `path:` block"), std::string::npos)
      << via.error().message;
}

}  // namespace
}  // namespace trajsim::sim

namespace trajsim::sim {
namespace {

// The bspline5 optimum of the shipped Omega (33 via points, 6 joints) by all three methods: the
// reduced interior point (the default at 32 intervals) and IPOPT on the lifted problem reach
// SLSQP's objective (the issue asks 1e-6 relative; measured: the interior points 2.8e-11 below
// it and equal to 12 digits), and their via times differ from SLSQP's by 3.2e-6 s at most.
TEST(RunScenarioTest, AllOptimizerMethodsReachTheOmegasOptimum) {
  const Scenario s = load_scenario(source_dir() + "/scenarios/omega_ur5.yaml").value();
  const Robot robot = Robot::load(s.robot).value();
  const auto limits = scenario_limits(s, robot);
  const planners::TimeJerkWeights w{s.profile.weight_time, s.profile.weight_jerk};
  planners::BSpline5OptimizerOptions automatic, ip, sq;
  ip.method = planners::BSpline5Method::interior_point;
  sq.method = planners::BSpline5Method::slsqp;
  const auto r = planners::optimize_bspline5(s.cartesian->joints, limits, w, automatic).value();
  const auto a = planners::optimize_bspline5(s.cartesian->joints, limits, w, ip).value();
  const auto b = planners::optimize_bspline5(s.cartesian->joints, limits, w, sq).value();
  std::printf(
      "Omega optimum: reduced interior point %.12f (%d iterations, %s), IPOPT %.12f (%d iterations, %s), SLSQP "
      "%.12f (%d evaluations)\n",
      r.objective, r.iterations, r.status.c_str(), a.objective, a.iterations, a.status.c_str(), b.objective,
      b.iterations);
  EXPECT_NEAR(r.objective, b.objective, 1e-6 * b.objective);
  EXPECT_NEAR(a.objective, b.objective, 1e-6 * b.objective);
  EXPECT_NEAR(r.objective, a.objective, 1e-7 * a.objective);
  double worst_r = 0, worst_a = 0;
  for (size_t i = 0; i < a.times.size(); ++i) {
    worst_r = std::max(worst_r, std::abs(r.times[i] - b.times[i]));
    worst_a = std::max(worst_a, std::abs(a.times[i] - b.times[i]));
  }
  std::printf("largest difference of the via times from SLSQP's: reduced %.2e s, IPOPT %.2e s\n", worst_r, worst_a);
  EXPECT_LT(worst_r, 1e-4);
  EXPECT_LT(worst_a, 1e-4);
  EXPECT_EQ(r.status, "interior point: solved");
  EXPECT_EQ(a.status, "IPOPT: solved");
}

// topp on the Omega path against TOPP-RA's own C++ library (tests/data/toppra/README.md: the
// same path, model, payload and limits; both discretizations, three grids, the scenario's
// limits and the torque-bound ones). Measured: equal to 1.3e-11 relative at worst (collocation,
// 4000 intervals; the interpolation rows to 4.7e-13). Asserted: 1e-9 (the issue asks 0.5 %). And plan_path's topp is the
// interpolation row of the default grid, passes the via points at the times it reports, keeps
// within vmax and amax but between grid points (measured: 4.1e-5 above vmax, 7.1e-4 above amax;
// asserted 1e-4 and 1e-3) and is faster than bspline5 at the same limits.
TEST(RunScenarioTest, ToppAgreesWithToppraOnTheOmegaPath) {
  const Scenario s = load_scenario(source_dir() + "/scenarios/omega_ur5.yaml").value();
  const Robot robot = Robot::load(s.robot).value();
  const auto limits = scenario_limits(s, robot);
  // the times the reference was made with: SLSQP's optimum (the interior point's, the default
  // at 33 points since, differs from it by up to 3.2e-6 s in the via times)
  planners::BSpline5OptimizerOptions slsqp;
  slsqp.method = planners::BSpline5Method::slsqp;
  const auto opt = planners::optimize_bspline5(s.cartesian->joints, limits,
                                               {s.profile.weight_time, s.profile.weight_jerk}, slsqp)
                       .value();
  const auto path = planners::plan_cubic_spline({opt.times, s.cartesian->joints}).value();
  const Robot loaded = robot.with_payload(s.payload.mass).value();
  RobotPathDynamics dyn(loaded);
  const auto effort = loaded.effort_limits();
  std::ifstream csv(source_dir() + "/tests/data/toppra/omega_ur5_durations.csv");
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  double interpolation_1000 = 0;
  while (std::getline(csv, line)) {
    std::istringstream ss(line);
    std::string vmax, amax, scheme, grid, duration;
    std::getline(ss, vmax, ',');
    std::getline(ss, amax, ',');
    std::getline(ss, scheme, ',');
    std::getline(ss, grid, ',');
    std::getline(ss, duration, ',');
    const std::size_t n = limits.size();
    const planners::ToppLimits lim{std::vector<double>(n, std::stod(vmax)),
                                   std::vector<double>(n, std::stod(amax)),
                                   {effort.begin(), effort.end()}};
    const auto disc = scheme == "collocation" ? planners::ToppDiscretization::collocation
                                              : planners::ToppDiscretization::interpolation;
    auto plan = planners::plan_topp(path, lim, {std::stoul(grid), disc, &dyn});
    ASSERT_TRUE(plan) << line << ": " << plan.error().message;
    const double T = std::stod(duration);
    EXPECT_NEAR(plan->trajectory.duration(), T, 1e-9 * T) << line;
    if (vmax == "1" && scheme == "interpolation" && grid == "1000") interpolation_1000 = T;
    ++rows;
  }
  EXPECT_EQ(rows, 12);
  // plan_path's path is at the default method's times (the interior point at 32 intervals),
  // up to 3.2e-6 s from SLSQP's: measured 3.5e-8 relative from the reference's duration
  const PathPlan t = plan_path(s, robot, "topp").value();
  EXPECT_NEAR(t.trajectory.duration(), interpolation_1000, 1e-6 * interpolation_1000);
  ASSERT_EQ(t.report.times.size(), opt.times.size());
  for (double miss : via_point_misses(s, t.trajectory, t.report.times)) EXPECT_LT(miss, 1e-9);
  for (size_t i = 0; i < limits.size(); ++i) {
    EXPECT_LE(t.report.peak_velocity[i], *limits[i].vmax * (1 + 1e-4)) << "joint " << i;
    EXPECT_LE(t.report.peak_acceleration[i], *limits[i].amax * (1 + 1e-3)) << "joint " << i;
  }
  EXPECT_LT(t.trajectory.duration(), plan_path(s, robot, "bspline5")->trajectory.duration());
}

// A trajectory written by another tool (scenarios/ur5_samples.yaml: Ruckig's plan of ur5_p2p's
// move, sampled every 10 ms with q, qd, qdd) against trajsim's own S-curve between the same
// states within the same limits: both are time-optimal and jerk-limited, so the durations agree
// (to Ruckig's rounding) and, time-synchronized alike, the motions too. Measured: durations equal
// to 2.2e-16 s, the references within 1.4e-7 rad and 5.5e-5 rad/s of each other (the quintic
// between 10 ms samples of a jerk-limited motion). Asserted 1e-12 s, 1e-5 rad and 5e-4 rad/s.
TEST(RunScenarioTest, ATrajectoryFromRuckigFollowsTrajsimsOwnScurve) {
  const Scenario s = load_scenario(source_dir() + "/scenarios/ur5_samples.yaml").value();
  const Robot robot = Robot::load(s.robot).value();
  const auto samples = plan_scenario(s, robot, "samples").value();
  const auto scurve = plan_scenario(s, robot, "scurve").value();
  EXPECT_NEAR(samples.duration(), scurve.duration(), 1e-12);
  RecordProperty("duration_difference", format_number(samples.duration() - scurve.duration()));
  double dq = 0, dv = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = samples.duration() * k / 2000;
    const auto a = samples.at(t), b = scurve.at(t);
    for (std::size_t j = 0; j < a.size(); ++j) {
      dq = std::max(dq, std::abs(a[j].q - b[j].q));
      dv = std::max(dv, std::abs(a[j].v - b[j].v));
    }
  }
  RecordProperty("max_position_difference", format_number(dq));
  RecordProperty("max_velocity_difference", format_number(dv));
  EXPECT_LT(dq, 1e-5);
  EXPECT_LT(dv, 5e-4);
  // the columns must be the robot's joints in its order
  Scenario swapped = s;
  std::swap(swapped.profile.samples->joints[0], swapped.profile.samples->joints[1]);
  auto bad = plan_scenario(swapped, robot, "samples");
  ASSERT_FALSE(bad);
  EXPECT_NE(
      bad.error().message.find("the columns name the joints shoulder_lift_joint, shoulder_pan_joint, elbow_joint"),
      std::string::npos)
      << bad.error().message;
}

// The verdict checks every reference against the scenario's limits: Ruckig's trajectory keeps
// ur5_samples' (its samples' velocity peaks at vmax 1.5, acceleration at amax 6: within the 0.1 %
// tolerance), not a vmax of 1.2; a trapezoid is not held to jmax (it takes no jerk limit), an
// S-curve is and keeps it.
TEST(RunScenarioTest, TheVerdictFlagsAReferenceOverTheLimits) {
  Scenario s = load_scenario(source_dir() + "/scenarios/ur5_samples.yaml").value();
  const Robot robot = Robot::load(s.robot).value();
  const auto traj = plan_scenario(s, robot, "samples").value();
  const auto names = robot.joint_names();
  EXPECT_EQ(reference_over_limits(reference_peaks(traj, s, "samples"), scenario_limits(s, robot), names), "");
  // the interpolant itself overshoots: held to its own peaks, amax and jmax would be passed
  EXPECT_NE(reference_over_limits(reference_peaks(traj, s, "scurve"), scenario_limits(s, robot), names), "");
  s.profile.vmax = {1.2};
  const std::string over = reference_over_limits(reference_peaks(traj, s, "samples"), scenario_limits(s, robot), names);
  EXPECT_NE(over.find("joint 0 (shoulder_pan_joint) velocity 1.5 > vmax 1.2"), std::string::npos) << over;
  Summary m;
  m.settling.settled = true;
  const Verdict v = judge_run(m, s, over);
  EXPECT_TRUE(v.reference_over_limits);
  EXPECT_EQ(v.flags, (std::vector<std::string>{"reference_over_limits"}));
  // a trapezoid's acceleration steps are jerk impulses: no finite peak to hold to jmax, and the
  // check leaves jmax out for it; an S-curve at these limits keeps all three
  s.profile.vmax = {1.5};
  const auto trap = plan_scenario(s, robot, "trapezoidal").value();
  EXPECT_EQ(reference_over_limits(reference_peaks(trap, s, "trapezoidal"), scenario_limits(s, robot), names), "");
  const auto sc = plan_scenario(s, robot, "scurve").value();
  EXPECT_EQ(reference_over_limits(reference_peaks(sc, s, "scurve"), scenario_limits(s, robot), names), "");
}

// MoveIt's limits (profile.limits_file) fill in what the profile block leaves out, by joint
// name; the block's own values win; a joint the robot lacks is an error naming the file's line
TEST(RunScenarioTest, LimitsFromAMoveItFileFillWhatTheProfileLeavesOut) {
  Scenario s = ur5_short();
  const Robot robot = Robot::load(s.robot).value();
  s.profile.vmax.clear();
  s.profile.amax = {6.0, 6.0, 6.0, 6.0, 6.0, 6.0};
  s.profile.jmax.clear();
  s.profile.limits_file = "/cfg/joint_limits.yaml";
  s.profile.file_limits["elbow_joint"] = FileJointLimits{2.0, 3.0, 40.0, 7};
  s.profile.file_limits["wrist_1_joint"] = FileJointLimits{std::nullopt, 4.0, std::nullopt, 12};
  const auto l = scenario_limits(s, robot);
  EXPECT_EQ(l[2].vmax, 2.0);   // the file's
  EXPECT_EQ(l[2].amax, 6.0);   // the block's, not the file's 3
  EXPECT_EQ(l[2].jmax, 40.0);  // the file's
  EXPECT_EQ(l[3].vmax, M_PI);  // neither: the model's velocity limit
  EXPECT_FALSE(l[3].jmax);     // none anywhere
  EXPECT_EQ(l[0].vmax, M_PI);  // a joint the file leaves out
  EXPECT_FALSE(check_limits_file(s, robot));
  s.profile.file_limits["elbow"] = FileJointLimits{1.0, std::nullopt, std::nullopt, 19};
  auto e = check_limits_file(s, robot);
  ASSERT_TRUE(e);
  EXPECT_NE(e->message.find("profile.limits_file: /cfg/joint_limits.yaml:19: joint 'elbow' is not one of the robot's "
                            "(shoulder_pan_joint, shoulder_lift_joint, elbow_joint,"),
            std::string::npos)
      << e->message;
  auto run = run_scenario(s, "", temp_dir("limits_file_bad"));
  ASSERT_FALSE(run);
  EXPECT_NE(run.error().message.find("joint 'elbow' is not one of the robot's"), std::string::npos);
}

TEST(RunScenarioTest, TheMaxJerkObjectiveKeepsTheTimeAndLowersTheJerkBound) {
  // profile.jerk_objective: max re-times the via points at the integral optimum's execution
  // time for the least largest jerk control point (planners::optimize_bspline5_max_jerk)
  Scenario s = omega_short();
  const Robot robot = Robot::load(s.robot).value();
  const PathPlan integral = plan_path(s, robot, "bspline5").value();
  s = with_override(s, "profile.jerk_objective", "max").value();
  const PathPlan mx = plan_path(s, robot, "bspline5").value();
  EXPECT_NEAR(mx.report.execution_time, integral.report.execution_time, 1e-12 * integral.report.execution_time);
  EXPECT_EQ(mx.report.optimizer.jerk_objective, "max");
  EXPECT_EQ(integral.report.optimizer.jerk_objective, "integral");
  double bound_i = 0, bound_m = 0;
  for (const auto& b : integral.optimum.bounds) bound_i = std::max(bound_i, b.jerk);
  for (const auto& b : mx.optimum.bounds) bound_m = std::max(bound_m, b.jerk);
  EXPECT_LE(bound_m, bound_i);
  EXPECT_DOUBLE_EQ(mx.report.optimizer.objective, bound_m);
  // every via-point family takes the re-timed via points
  const PathPlan c = plan_path(s, robot, "cubic_spline").value();
  EXPECT_EQ(c.report.times, mx.report.times);
  auto bad = with_override(s, "profile.jerk_objective", "peak");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("profile.jerk_objective: 'peak' is not an objective (integral, max)"),
            std::string::npos)
      << bad.error().message;
}

TEST(RunScenarioTest, AStopBrakesTheReferenceToRestAndSettlesThere) {
  // ur5_p2p's S-curve cruises the shoulder pan at vmax = 1.5 rad/s from 0.35 s to past 0.6 s;
  // stopped at 0.5 s, the jerk-limited brake (the S-curve's default) takes vmax / amax +
  // amax / jmax = 0.25 + 0.1 = 0.35 s on that joint and runs vmax (vmax / amax + amax / jmax)
  // / 2 = 0.2625 rad (a brake symmetric in time about its middle); the others are slower and
  // stop sooner. acceleration_limited: vmax / amax = 0.25 s and 0.1875 rad.
  for (const auto& [brake, stop_time, distance] :
       {std::tuple{std::optional<planners::Brake>{}, 0.35, 0.2625},
        std::tuple{std::optional<planners::Brake>{planners::Brake::acceleration_limited}, 0.25, 0.1875}}) {
    Scenario s = ur5_short();
    s.disturbances.present = true;
    s.disturbances.stop = StopSpec{0, 0.5, brake};
    const std::string out = temp_dir("stopped");
    auto r = run_scenario(s, "scurve", out);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_TRUE(r->summary.ok) << *r->summary.error;
    ASSERT_TRUE(r->summary.disturbances && r->summary.disturbances->stop);
    const auto& st = *r->summary.disturbances->stop;
    EXPECT_EQ(st.brake, brake ? "acceleration_limited" : "jerk_limited");
    EXPECT_NEAR(st.stop_time, stop_time, 1e-12);
    EXPECT_NEAR(st.joint_distance[0], distance, 1e-12);
    EXPECT_NEAR(r->summary.duration, 0.5 + stop_time, 1e-12);
    EXPECT_NEAR(st.planned_duration, 1.0166666666666666, 1e-9);  // ur5_p2p's S-curve, unstopped
    EXPECT_GT(st.tool_distance, 0.05);
    // the recorded reference: the planned one until 0.5 s, then at rest short of the goal
    auto run = read_run_h5(out + "/run.h5");
    ASSERT_TRUE(run) << run.error().message;
    const size_t last = run->rows() - 1;
    EXPECT_EQ(run->qd_ref(last, 0), 0);
    EXPECT_LT(run->q_ref(last, 0), ur5_short().goal[0] - 0.1);
    // the settling target is the rest pose: the PD-held rigid arm settles there
    EXPECT_TRUE(r->summary.settling.settled);
    EXPECT_LT(r->summary.settling.overshoot, 0.01);
    auto back = parse_summary(read(out + "/summary.json"));
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->disturbances, r->summary.disturbances);
  }
  // a stop after the move is refused, naming the key and the move
  Scenario late = ur5_short();
  late.disturbances.present = true;
  late.disturbances.stop = StopSpec{7, 1.5, std::nullopt};
  auto r = run_scenario(late, "scurve", temp_dir("stopped_late"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(":7: disturbances.stop: stop time = 1.5 s: must be after the start and before "
                                   "the end of the 1.0166666666666"),
            std::string::npos)
      << r.error().message;
}

TEST(RunScenarioTest, ShaperOnTheDominantModeStopsItsRinging) {
  // the strain-wave SCARA under its servo rings at its one tool mode (12.71 Hz, zeta 0.070 at
  // the goal); `trapezoidal+zvd` designs ZVD on that mode as summary.json reports it. The
  // shaper's length is one damped period 1 / (f_n sqrt(1 - zeta^2)) = 1 / f_d of the mode; the
  // move is that much longer; the ring-down's envelope at the end of the move shrinks from the
  // trapezoid's (measured 1.039 mm) to below 5% of it (measured 0.0083 mm, 0.8%: the mode
  // moves between start and goal, so the design at the goal is not exact all the way)
  auto s = load_scenario(source_dir() + "/scenarios/regression/compliant/scara_strainwave_servo_p2p.yaml").value();
  s.hold = 1.0;
  auto plain = run_scenario(s, "trapezoidal", temp_dir("shaper_plain"));
  ASSERT_TRUE(plain) << plain.error().message;
  auto shaped = run_scenario(s, "trapezoidal+zvd", temp_dir("shaper_zvd"));
  ASSERT_TRUE(shaped) << shaped.error().message;
  ASSERT_TRUE(shaped->summary.model && shaped->summary.model->closed_loop);
  const auto& cl = *shaped->summary.model->closed_loop;
  ASSERT_TRUE(cl.dominant_frequency);
  ASSERT_TRUE(shaped->summary.shaper);
  EXPECT_NEAR(shaped->summary.shaper->duration, 1 / *cl.dominant_frequency, 1e-9);
  EXPECT_EQ(shaped->summary.shaper->amplitude.size(), 3u);
  EXPECT_NEAR(shaped->summary.duration, plain->summary.duration + shaped->summary.shaper->duration, 1e-12);
  EXPECT_FALSE(plain->summary.shaper);
  ASSERT_TRUE(plain->summary.vibration && shaped->summary.vibration);
  RecordProperty("ring_plain_mm", std::to_string(plain->summary.vibration->amplitude * 1e3));
  RecordProperty("ring_zvd_mm", std::to_string(shaped->summary.vibration->amplitude * 1e3));
  EXPECT_GT(plain->summary.vibration->amplitude, 5e-4);
  EXPECT_LT(shaped->summary.vibration->amplitude, 0.05 * plain->summary.vibration->amplitude);
  EXPECT_EQ(shaped->summary.profile, "trapezoidal+zvd");
}

TEST(RunScenarioTest, ShaperErrorsNameTheKey) {
  // a mode needs a compliant model; a mode number the model has; a known shaper after the +
  Scenario s = ur5_short();
  auto r = run_scenario(s, "trapezoidal+zv", temp_dir("shaper_rigid"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find(
                "profile.shaper: the dominant mode: the model has no closed-loop modes (a rigid robot): give "
                "frequency_hz"),
            std::string::npos)
      << r.error().message;
  s.profile.shaper = {ShaperSpec{planners::ShaperType::zv, 3.0, 0.0, std::nullopt}};
  r = run_scenario(s, "trapezoidal", temp_dir("shaper_rigid_freq"));  // a frequency is fine
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_TRUE(r->summary.shaper);
  EXPECT_NEAR(r->summary.shaper->duration, 1 / 6.0, 1e-15);
  auto c = load_scenario(source_dir() + "/scenarios/regression/compliant/scara_strainwave_servo_p2p.yaml").value();
  c.profile.shaper = {ShaperSpec{planners::ShaperType::zv, std::nullopt, 0.0, 99}};
  r = run_scenario(c, "trapezoidal", temp_dir("shaper_mode"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("profile.shaper.mode: 99: the model has"), std::string::npos) << r.error().message;
  const std::string out = temp_dir("shaper_name");
  r = run_scenario(c, "trapezoidal+zz", out);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("'zz' after the + is not a shaper"), std::string::npos) << r.error().message;
  EXPECT_FALSE(fs::exists(out));  // nothing written
}

}  // namespace
}  // namespace trajsim::sim
