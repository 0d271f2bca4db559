// Runner + controllers on the real models: exact-model computed torque tracks to
// integration accuracy, PD lags measurably, saturation engages, bad physics is reported.
#include "trajsim/physics/runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <regex>
#include <sstream>

#include "trajsim/metrics/metrics.hpp"
#include "support/cart.hpp"
#include "support/collecting_sink.hpp"

namespace trajsim::sim {
namespace {

std::string source_dir() {
  const char* s = std::getenv("TRAJSIM_SOURCE_DIR");
  return s ? s : TRAJSIM_DEFAULT_SOURCE_DIR;
}

Robot load(const std::string& rel) {
  auto r = Robot::load(source_dir() + "/" + rel);
  if (!r) throw std::runtime_error(r.error().message);
  return std::move(r).value();
}

planners::JointTrajectory quintic(const std::vector<double>& q0, const std::vector<double>& qf, double T) {
  std::vector<planners::AxisRequest> axes(q0.size());
  for (size_t i = 0; i < q0.size(); ++i) {
    axes[i].q0 = q0[i];
    axes[i].qf = qf[i];
  }
  return planners::plan_synchronized(planners::Family::quintic, axes, T).value();
}

double max_tracking_error(const testing::CollectingSink& sink) {
  double e = 0;
  for (const auto& s : sink.samples) {
    for (size_t i = 0; i < s.q.size(); ++i) e = std::max(e, std::abs(s.q_ref[i] - s.q[i]));
  }
  return e;
}

RunOutcome run(const Robot& plant, const planners::JointTrajectory& traj, Controller& c, testing::CollectingSink& sink,
               RunConfig cfg = {}) {
  SampleSink* sinks[] = {&sink};
  return run_trajectory(plant, traj, c, cfg, sinks);
}

const std::vector<double> kUr5Start{0.0, -1.2, 1.0, -1.4, -1.57, 0.0};
const std::vector<double> kUr5Goal{1.0, -0.6, 0.4, -1.2, -1.0, 0.8};

TEST(RunnerTest, ComputedTorqueWithAnExactModelTracksAQuinticBelowAMicroradian) {
  // exact model: the closed loop is e'' + Kd e' + Kp e = 0 up to the time discretization
  // (torque held over each 1 ms step, RK4), which the issue bounds at 1e-6 rad
  const Robot ur5 = load("models/ur5/ur5.urdf");
  ComputedTorqueController ct(ur5, std::vector<double>(6, 400), std::vector<double>(6, 40));
  testing::CollectingSink sink;
  const auto out = run(ur5, quintic(kUr5Start, kUr5Goal, 1.5), ct, sink);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_EQ(out.samples, 2501);  // 1.5 s move + 1 s hold at 1 kHz, both ends
  const double err = max_tracking_error(sink);
  RecordProperty("ct_max_error_rad", std::to_string(err));
  EXPECT_LT(err, 1e-6);
  // and it ends on the goal
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(sink.samples.back().q[i], kUr5Goal[i], 1e-6);
}

TEST(RunnerTest, TheToolAccelerometerIsTheSecondDifferenceOfTheToolPlusGravityInTheToolFrame) {
  // independently of mj_objectAcceleration: the proper acceleration is the tool's world
  // acceleration minus gravity, a - g = a + 9.81 z, turned into the tool site's frame R^T (a - g),
  // with a from the central second difference of the recorded tool positions and R from
  // mj_kinematics at each sample's q. The torque is held over each step, so the acceleration
  // jumps at the samples by ~ tool jerk x h; the central difference straddles one jump:
  // |error| <= (tool jerk) h / 2 + O(h^2). Quintic, 1.5 s, ~1 rad per joint: tool jerk below
  // ~40 m/s^3, at h = 0.2 ms a bound of 4e-3 m/s^2 (measured: 1.6e-3; accelerations reach ~3 m/s^2).
  const Robot ur5 = load("models/ur5/ur5.urdf");
  ComputedTorqueController ct(ur5, std::vector<double>(6, 400), std::vector<double>(6, 40));
  testing::CollectingSink sink;
  RunConfig cfg;
  cfg.timestep = 0.0002;
  cfg.hold = 0.2;
  const auto out = run(ur5, quintic(kUr5Start, kUr5Goal, 1.5), ct, sink, cfg);
  ASSERT_TRUE(out.ok) << out.error;
  const mjModel* m = ur5.model();
  DataPtr d = ur5.make_data();
  const double h = cfg.timestep;
  double worst = 0, peak = 0;
  for (size_t k = 1; k + 1 < sink.samples.size(); ++k) {
    const auto& s = sink.samples[k];
    for (size_t i = 0; i < 6; ++i) d->qpos[ur5.joints()[i].qpos_adr] = s.q[i];
    mj_kinematics(m, d.get());
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d->site_xmat + 9 * ur5.tool_site_id());
    const Eigen::Vector3d a = (sink.samples[k + 1].tool - 2 * s.tool + sink.samples[k - 1].tool) / (h * h);
    const Eigen::Vector3d expected = r.transpose() * (a + Eigen::Vector3d(0, 0, 9.81));
    worst = std::max(worst, (s.tool_acc - expected).norm());
    peak = std::max(peak, a.norm());
  }
  RecordProperty("accelerometer_worst_error", std::to_string(worst));
  EXPECT_LT(worst, 4e-3);
  EXPECT_GT(peak, 1.0);  // the move does accelerate the tool
  // at rest at the end: gravity alone, 9.81 m/s^2 along the world's up axis
  const auto& last = sink.samples.back();
  for (size_t i = 0; i < 6; ++i) d->qpos[ur5.joints()[i].qpos_adr] = last.q[i];
  mj_kinematics(m, d.get());
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r(d->site_xmat + 9 * ur5.tool_site_id());
  EXPECT_LT((last.tool_acc - r.transpose() * Eigen::Vector3d(0, 0, 9.81)).norm(), 1e-6);
}

TEST(RunnerTest, ComputedTorqueErrorConvergesAtSecondOrderInTheTimestep) {
  // RK4 with the torque held per step and the dynamics evaluated mid-step: what remains
  // is O(h^2), so halving the step quarters the error (measured: 1.5e-7 -> 3.8e-8 rad)
  const Robot ur5 = load("models/ur5/ur5.urdf");
  double err[2];
  for (int k = 0; k < 2; ++k) {
    ComputedTorqueController ct(ur5, std::vector<double>(6, 400), std::vector<double>(6, 40));
    testing::CollectingSink sink;
    RunConfig cfg;
    cfg.timestep = k == 0 ? 1e-3 : 5e-4;
    cfg.hold = 0.1;
    ASSERT_TRUE(run(ur5, quintic(kUr5Start, kUr5Goal, 1.5), ct, sink, cfg).ok);
    err[k] = max_tracking_error(sink);
  }
  EXPECT_GT(err[0] / err[1], 3.0);
  EXPECT_LT(err[0] / err[1], 5.0);
}

// torque.energy of a run at timestep h (the controller every step), unlimited actuators
double run_energy(const Robot& plant, const planners::JointTrajectory& traj, Controller& c, double h, double hold) {
  MetricsConfig mc;
  mc.joints = plant.dof();
  mc.effort_limits.assign(plant.dof(), std::numeric_limits<double>::infinity());
  mc.duration = traj.duration();
  mc.hold = hold;
  mc.sample_period = h;
  auto metrics = MetricsAccumulator::create(mc).value();
  RunConfig cfg;
  cfg.timestep = h;
  cfg.hold = hold;
  SampleSink* sinks[] = {&metrics};
  const RunOutcome out = run_trajectory(plant, traj, c, cfg, sinks);
  EXPECT_TRUE(out.ok) << out.error;
  return metrics.finish().torque.energy;
}

TEST(RunnerTest, TorqueEnergyIsTheCartsKineticEnergyInAndOut) {
  // torque.energy = int |tau . qd| dt. On the 2 kg cart (no gravity, no friction) tracking a
  // quintic 0 -> d in T exactly, the power m a v is positive while it speeds up and negative
  // while it slows down, so the integral is the peak kinetic energy put in and taken out:
  // 2 (m v_pk^2 / 2) = m v_pk^2, with v_pk = 15 d / (8 T) (the quintic's peak speed at T/2).
  // d = 0.3 m, T = 1 s: 2 kg x 0.5625^2 (m/s)^2 = 0.6328125 J. Measured 0.632814 J at 1 kHz
  // (2.4e-6 relative: the sampled power's kink at T/2, and tracking); bound 1e-5.
  const Robot cart = testing::robot_from_xml(testing::kCartXml, "cart");
  const double d = 0.3, T = 1.0, expected = 2.0 * std::pow(15.0 * d / (8.0 * T), 2);
  for (double h : {1e-3, 1.25e-4}) {
    ComputedTorqueController ct(cart, {400.0}, {40.0});
    const double energy = run_energy(cart, quintic({0.0}, {d}, T), ct, h, 0.5);
    RecordProperty("energy_J_at_" + std::to_string(static_cast<int>(std::lround(1.0 / h))) + "_Hz",
                   std::to_string(energy));
    EXPECT_NEAR(energy, expected, 1e-5 * expected) << "timestep " << h;
  }
}

TEST(RunnerTest, Ur5TorqueEnergyIsTheSameAtOneAndEightKilohertz) {
  // the energy is a property of the motion, not of the step: a 1.5 s UR5 quintic under exact
  // computed torque at 1 kHz and at 8 kHz. Measured 12.341668 J and 12.341648 J (1.6e-6
  // apart); bound 1e-4. The rectangle rule tau(t_k) qd(t_k) of earlier builds, first order in
  // the step, gave 12.354533 J against 12.343257 J (9e-4 apart) and fails it.
  const Robot ur5 = load("models/ur5/ur5.urdf");
  double energy[2];
  for (int k = 0; k < 2; ++k) {
    const double h = k == 0 ? 1e-3 : 1.25e-4;
    ComputedTorqueController ct(ur5, std::vector<double>(6, 400), std::vector<double>(6, 40));
    energy[k] = run_energy(ur5, quintic(kUr5Start, kUr5Goal, 1.5), ct, h, 0.2);
  }
  RecordProperty("energy_J_1kHz", std::to_string(energy[0]));
  RecordProperty("energy_J_8kHz", std::to_string(energy[1]));
  EXPECT_GT(energy[0], 1.0);  // the arm really moved
  EXPECT_NEAR(energy[0], energy[1], 1e-4 * energy[1]);
}

TEST(RunnerTest, PdWithGravityCompensationLagsMeasurably) {
  const Robot ur5 = load("models/ur5/ur5.urdf");
  PdGravityController pd(ur5, std::vector<double>(6, 400), std::vector<double>(6, 40));
  testing::CollectingSink sink;
  const auto out = run(ur5, quintic(kUr5Start, kUr5Goal, 1.5), pd, sink);
  ASSERT_TRUE(out.ok) << out.error;
  const double err = max_tracking_error(sink);
  RecordProperty("pd_max_error_rad", std::to_string(err));
  // without the inertia feedforward the error is of order M qdd / Kp: well above CT's
  EXPECT_GT(err, 1e-3);
  EXPECT_LT(err, 0.5);
  // gravity compensation holds the goal: the static error after the hold is small
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(sink.samples.back().q[i], kUr5Goal[i], 1e-3);
}

TEST(RunnerTest, SaturationEngagesWhenLimitsAreLow) {
  // the SCARA with its shoulder motor cut from 80 to 2 N·m
  std::ifstream in(source_dir() + "/models/scara/scara.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = std::regex_replace(ss.str(), std::regex("ctrlrange=\"-80 80\""), "ctrlrange=\"-2 2\"");
  auto weak = Robot::from_mjcf_string(xml, "scara-weak");
  ASSERT_TRUE(weak) << weak.error().message;
  ComputedTorqueController ct(*weak, std::vector<double>(4, 400), std::vector<double>(4, 40));
  testing::CollectingSink sink;
  const auto out = run(*weak, quintic({0, 0, 0, 0}, {1.5, -1.0, 0.1, 1.0}, 0.8), ct, sink);
  ASSERT_TRUE(out.ok) << out.error;
  int saturated = 0;
  double peak = 0;
  for (const auto& s : sink.samples) {
    saturated += s.saturated[0];
    peak = std::max(peak, std::abs(s.torque[0]));
  }
  EXPECT_GT(saturated, 10);
  EXPECT_LE(peak, 2.0);                       // applied torque never beyond the limit
  EXPECT_GT(max_tracking_error(sink), 1e-2);  // and tracking suffers
}

TEST(RunnerTest, InstabilityEndsTheRunWithTimeAndReason) {
  // absurd gains at a coarse step on unlimited motors: the discrete loop diverges
  // (Kp h^2 = 2.5e4 >> 1) and MuJoCo flags a bad number
  std::ifstream in(source_dir() + "/models/scara/scara.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  auto unlimited = Robot::from_mjcf_string(
      std::regex_replace(ss.str(), std::regex("ctrllimited=\"true\""), "ctrllimited=\"false\""), "scara-unlimited");
  ASSERT_TRUE(unlimited) << unlimited.error().message;
  const Robot& robot = *unlimited;
  ComputedTorqueController ct(robot, std::vector<double>(4, 1e9), std::vector<double>(4, 1e6));
  testing::CollectingSink sink;
  RunConfig cfg;
  cfg.timestep = 0.005;
  const auto out = run(robot, quintic({0, 0, 0, 0}, {0.5, 0.5, 0.05, 0.5}, 0.5), ct, sink, cfg);
  EXPECT_FALSE(out.ok);
  EXPECT_NE(out.error.find("t = "), std::string::npos) << out.error;
  EXPECT_NE(out.error.find("MuJoCo warning"), std::string::npos) << out.error;
}

TEST(RunnerTest, SameInputSameBits) {
  const Robot ur5 = load("models/ur5/ur5.urdf");
  testing::CollectingSink a, b;
  for (auto* sink : {&a, &b}) {
    PdGravityController pd(ur5, std::vector<double>(6, 300), std::vector<double>(6, 30));
    ASSERT_TRUE(run(ur5, quintic(kUr5Start, kUr5Goal, 0.6), pd, *sink).ok);
  }
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].q, b.samples[k].q);
    ASSERT_EQ(a.samples[k].torque, b.samples[k].torque);
  }
}

// ---------------------------------------------------------------- disturbances

// a 1 kg block on a vertical slide under gravity 9.81 m/s^2
constexpr const char* kLiftXml = R"(<mujoco model="lift">
  <option gravity="0 0 -9.81"/>
  <worldbody>
    <body name="block">
      <joint name="z" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <site name="tool"/>
    </body>
  </worldbody>
  <actuator><motor name="z" joint="z"/></actuator>
</mujoco>)";

// two independent 1 kg carts, no gravity
constexpr const char* kTwoCartsXml = R"(<mujoco model="two_carts">
  <option gravity="0 0 0"/>
  <worldbody>
    <body name="a">
      <joint name="x" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
      <site name="tool"/>
    </body>
    <body name="b">
      <joint name="y" type="slide" axis="0 1 0"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
    </body>
  </worldbody>
  <actuator><motor name="x" joint="x"/><motor name="y" joint="y"/></actuator>
</mujoco>)";

// a figure for RecordProperty, to 4 significant digits
std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// a reference that holds q0 for T (then the hold window)
planners::JointTrajectory holding(const std::vector<double>& q0, double T) { return quintic(q0, q0, T); }

// the step response of x'' + 2 zeta w x' + w^2 x = w^2 (unit static gain), zero for t < 0
double step_response(double t, double w, double zeta) {
  if (t < 0) return 0;
  const double wd = w * std::sqrt(1 - zeta * zeta);
  return 1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
}

TEST(RunnerDisturbanceTest, TorqueImpulseMatchesTheSecondOrderPulseResponse) {
  // the cart (m = 2 kg) under PD (kp = 800 N/m, kd = 40 N s/m) holding x = 0, hit by
  // F = 20 N from 0.2 s for 50 ms. Continuous closed loop: m x'' + kd x' + kp x = F(t),
  // w = sqrt(kp/m) = 20 rad/s, zeta = kd / (2 sqrt(kp m)) = 0.5; the pulse response is
  // (F/kp) [S(t - t0) - S(t - t1)], S the unit step response.
  constexpr double m = 2, kp = 800, kd = 40, F = 20, t0 = 0.2, width = 0.05;
  const double w = std::sqrt(kp / m), zeta = kd / (2 * std::sqrt(kp * m));
  const Robot cart = testing::robot_from_xml(testing::kCartXml, "cart");
  auto simulate = [&](double h) {
    PdGravityController pd(cart, {kp}, {kd});
    testing::CollectingSink sink;
    RunConfig cfg;
    cfg.timestep = h;
    cfg.hold = 1.9;
    cfg.disturbances.impulses = {TorqueImpulse{0, t0, width, F}};
    SampleSink* sinks[] = {&sink};
    const auto out = run_trajectory(cart, holding({0}, 0.1), pd, cfg, sinks);
    EXPECT_TRUE(out.ok) << out.error;
    EXPECT_EQ(out.impulse_steps, std::vector<long>{std::lround(width / h)});
    return sink;
  };
  const auto sink = simulate(1e-3);

  // 1. the sampled-data recursion, exact: the torque is held over each 1 ms step and the
  // cart is a double integrator, which RK4 integrates exactly under a constant force
  // (x + v h + a h^2/2); the pulse acts on steps 200..249. Only round-off remains.
  const double h = 1e-3;
  double x = 0, v = 0, worst_discrete = 0, peak_sim = 0;
  for (size_t k = 0; k < sink.samples.size(); ++k) {
    worst_discrete = std::max(worst_discrete, std::abs(sink.samples[k].q[0] - x));
    peak_sim = std::max(peak_sim, sink.samples[k].q[0]);
    const double a = (-kp * x - kd * v + (k >= 200 && k < 250 ? F : 0)) / m;
    x += v * h + a * h * h / 2;
    v += a * h;
  }
  const double scale = F / kp;  // 25 mm, the static deflection under F
  RecordProperty("impulse_discrete_rel_error", sci(worst_discrete / scale));
  EXPECT_LT(worst_discrete / scale, 1e-12);  // measured 3.5e-17

  // 2. the continuous closed form: the zero-order hold (torque from the state at the
  // step's start) acts like a delay of h/2, an O(w h) error that halves with the step
  auto continuous_error = [&](const testing::CollectingSink& run, double* peak_closed) {
    double worst = 0, peak = 0;
    for (const auto& smp : run.samples) {
      const double xc = scale * (step_response(smp.t - t0, w, zeta) - step_response(smp.t - t0 - width, w, zeta));
      worst = std::max(worst, std::abs(smp.q[0] - xc));
      peak = std::max(peak, xc);
    }
    if (peak_closed != nullptr) *peak_closed = peak;
    return worst;
  };
  double peak_closed = 0;
  const double err_1ms = continuous_error(sink, &peak_closed);
  const double err_half = continuous_error(simulate(5e-4), nullptr);
  RecordProperty("impulse_peak_sim_m", sci(peak_sim));
  RecordProperty("impulse_peak_closed_form_m", sci(peak_closed));
  RecordProperty("impulse_continuous_rel_error_1ms", sci(err_1ms / peak_closed));
  RecordProperty("impulse_continuous_error_ratio_1ms_to_half", sci(err_1ms / err_half));
  // measured at 1 ms: peak 13.19 mm simulated vs 13.10 mm closed form (+0.70%), largest
  // error over the run 0.78% of the peak, and 2.006 times the error at 0.5 ms
  EXPECT_NEAR(peak_sim, peak_closed, 1.5e-2 * peak_closed);
  EXPECT_LT(err_1ms / peak_closed, 1.5e-2);
  EXPECT_GT(err_1ms / err_half, 1.8);  // first order in h
  EXPECT_LT(err_1ms / err_half, 2.2);
}

TEST(RunnerDisturbanceTest, ImpulseStepRuleOnAndOffTheGrid) {
  // steps whose start k h is in [time, time + duration): 0.0105 s for 2.5 ms covers
  // starts 11, 12 ms (two steps); exactly on the grid 0.5 s + 10 ms is ten
  const Robot cart = testing::robot_from_xml(testing::kCartXml, "cart");
  PdGravityController pd(cart, {800}, {40});
  testing::CollectingSink sink;
  RunConfig cfg;
  cfg.hold = 0.5;
  cfg.disturbances.impulses = {TorqueImpulse{0, 0.0105, 0.0025, 1}, TorqueImpulse{0, 0.5, 0.01, 1},
                               TorqueImpulse{0, 5.0, 1, 1}};
  SampleSink* sinks[] = {&sink};
  const auto out = run_trajectory(cart, holding({0}, 0.1), pd, cfg, sinks);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_EQ(out.impulse_steps, (std::vector<long>{2, 10, 0}));  // the last one starts after the run
}

TEST(RunnerDisturbanceTest, PayloadChangeGivesTheStaticOffsetMgOverKp) {
  // the 1 kg block held at z = 0 by PD + gravity compensation that believes in no
  // payload (kp = 400 N/m, kd = 40 N s/m); at 0.5 s the plant's payload becomes
  // M = 2 kg. Exact consequences:
  //   - before: the compensation m g cancels gravity bit for bit: z = 0;
  //   - the first step after: the torque held from z = 0 leaves a net -M g on m + M,
  //     constant over the step: z = -M g h^2 / (2 (m + M));
  //   - at rest: kp e = M g, z = -M g / kp = -49.05 mm; the transient decays as
  //     exp(-kd t / (2 (m + M))) = exp(-6.67 t): after 4.5 s below 1e-13 of it.
  constexpr double m = 1, M = 2, g = 9.81, kp = 400, kd = 40, h = 1e-3;
  const Robot lift = testing::robot_from_xml(kLiftXml, "lift");
  auto heavy = lift.with_payload(M);
  ASSERT_TRUE(heavy) << heavy.error().message;
  PdGravityController pd(lift, {kp}, {kd});
  testing::CollectingSink sink;
  RunConfig cfg;
  cfg.hold = 4.9;
  cfg.disturbances.changed_plant = &*heavy;
  cfg.disturbances.payload_time = 0.5;
  SampleSink* sinks[] = {&sink};
  const auto out = run_trajectory(lift, holding({0}, 0.1), pd, cfg, sinks);
  ASSERT_TRUE(out.ok) << out.error;
  ASSERT_TRUE(out.payload_changed_at);
  EXPECT_NEAR(*out.payload_changed_at, 0.5, 1e-12);
  ASSERT_EQ(sink.samples.size(), 5001u);
  for (size_t k = 0; k <= 500; ++k) ASSERT_EQ(sink.samples[k].q[0], 0.0) << k;
  const double first = -M * g * h * h / (2 * (m + M));
  EXPECT_NEAR(sink.samples[501].q[0], first, 1e-12 * std::abs(first));
  const double offset = -M * g / kp;
  RecordProperty("payload_offset_expected_m", sci(offset));
  RecordProperty("payload_offset_rel_error", sci(sink.samples.back().q[0] / offset - 1));
  RecordProperty("payload_first_step_rel_error", sci(sink.samples[501].q[0] / first - 1));
  EXPECT_NEAR(sink.samples.back().q[0], offset, 1e-9 * std::abs(offset));  // measured 4.4e-14
  // the reference knows nothing of it: the tool it implies stays at the origin
  EXPECT_EQ(sink.samples.back().tool_ref, sink.samples.front().tool_ref);
}

// zero torque, and it keeps what it was given to read
class RecordingController final : public Controller {
 public:
  void compute(const Reference&, std::span<const double> q, std::span<const double> qd,
               std::span<double> tau) override {
    q_read.emplace_back(q.begin(), q.end());
    qd_read.emplace_back(qd.begin(), qd.end());
    std::fill(tau.begin(), tau.end(), 0.0);
  }
  const char* name() const override { return "recording"; }
  std::vector<std::vector<double>> q_read, qd_read;
};

TEST(RunnerDisturbanceTest, SensorNoiseIsWhiteGaussianWithTheGivenStd) {
  // two carts at rest under zero torque stay exactly at 0: what the controller reads is
  // the noise alone. N = 20001 readings; bounds at 4 standard errors: the mean within
  // 4 sigma / sqrt(N), the sample std within 4 / sqrt(2 N) = 2.0% of sigma, the
  // correlation of position with velocity noise and the lag-1 autocorrelation within
  // 4 / sqrt(N) = 0.028 of zero. Joint 1 has zero std: it reads the truth exactly.
  const Robot carts = testing::robot_from_xml(kTwoCartsXml, "two_carts");
  RecordingController rec;
  testing::CollectingSink sink;
  RunConfig cfg;
  cfg.hold = 19.9;
  cfg.disturbances.position_noise = {1e-4, 0};
  cfg.disturbances.velocity_noise = {1e-3, 0};
  cfg.disturbances.seed = 7;
  SampleSink* sinks[] = {&sink};
  ASSERT_TRUE(run_trajectory(carts, holding({0, 0}, 0.1), rec, cfg, sinks).ok);
  const size_t N = rec.q_read.size();
  ASSERT_EQ(N, 20001u);
  std::vector<double> zq(N), zv(N);
  for (size_t k = 0; k < N; ++k) {
    ASSERT_EQ(sink.samples[k].q[0], 0.0);  // the recorded state is the true one
    ASSERT_EQ(rec.q_read[k][1], 0.0);
    ASSERT_EQ(rec.qd_read[k][1], 0.0);
    zq[k] = rec.q_read[k][0] / 1e-4;  // standardized
    zv[k] = rec.qd_read[k][0] / 1e-3;
  }
  auto mean = [&](const std::vector<double>& z) { return std::accumulate(z.begin(), z.end(), 0.0) / N; };
  auto cov = [&](const std::vector<double>& a, const std::vector<double>& b, size_t lag) {
    const double ma = mean(a), mb = mean(b);
    double c = 0;
    for (size_t k = 0; k + lag < N; ++k) c += (a[k] - ma) * (b[k + lag] - mb);
    return c / (N - lag);
  };
  const double se = 1 / std::sqrt(static_cast<double>(N));
  for (const auto* z : {&zq, &zv}) {
    EXPECT_LT(std::abs(mean(*z)), 4 * se);
    EXPECT_NEAR(std::sqrt(cov(*z, *z, 0)), 1.0, 4 * se / std::sqrt(2.0));
    EXPECT_LT(std::abs(cov(*z, *z, 1) / cov(*z, *z, 0)), 4 * se);
  }
  EXPECT_LT(std::abs(cov(zq, zv, 0) / std::sqrt(cov(zq, zq, 0) * cov(zv, zv, 0))), 4 * se);
  RecordProperty("noise_position_std_ratio", sci(std::sqrt(cov(zq, zq, 0))));
  RecordProperty("noise_velocity_std_ratio", sci(std::sqrt(cov(zv, zv, 0))));
}

TEST(RunnerDisturbanceTest, SensorNoiseIsDeterministicFromItsSeed) {
  const Robot ur5 = load("models/ur5/ur5.urdf");
  auto run_with = [&](std::vector<double> pos, std::vector<double> vel, std::uint64_t seed) {
    PdGravityController pd(ur5, std::vector<double>(6, 300), std::vector<double>(6, 30));
    testing::CollectingSink sink;
    RunConfig cfg;
    cfg.hold = 0.1;
    cfg.disturbances.position_noise = std::move(pos);
    cfg.disturbances.velocity_noise = std::move(vel);
    cfg.disturbances.seed = seed;
    EXPECT_TRUE(run(ur5, quintic(kUr5Start, kUr5Goal, 0.4), pd, sink, cfg).ok);
    return sink;
  };
  const std::vector<double> p(6, 1e-4), v(6, 1e-3), zero(6, 0.0);
  const auto a = run_with(p, v, 1), b = run_with(p, v, 1), c = run_with(p, v, 2);
  const auto none = run_with({}, {}, 0), zero_std = run_with(zero, zero, 3);
  ASSERT_EQ(a.samples.size(), c.samples.size());
  bool differs = false;
  for (size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].q, b.samples[k].q);  // same seed: same bits
    ASSERT_EQ(a.samples[k].torque, b.samples[k].torque);
    differs = differs || a.samples[k].torque != c.samples[k].torque;
    ASSERT_EQ(none.samples[k].q, zero_std.samples[k].q);  // zero std: as without noise
    ASSERT_EQ(none.samples[k].torque, zero_std.samples[k].torque);
  }
  EXPECT_TRUE(differs) << "another seed, the same noise";
  // and noise moves the torque measurably: kp 1e-4 rad + kd 1e-3 rad/s ~ 0.06 N m
  double d = 0;
  for (size_t k = 0; k < a.samples.size(); ++k)
    d = std::max(d, std::abs(a.samples[k].torque[1] - none.samples[k].torque[1]));
  EXPECT_GT(d, 0.01);
}

}  // namespace
}  // namespace trajsim::sim
