// Validation: the oscillator of scenarios/validation/oscillator.yaml (a mass on a
// spring riding on a base that follows the planned profile) simulated by trajsim
// against the analytic response of a second-order system, over a sweep of accel
// time x natural frequency that includes the zeros of residual vibration.
//
// The mass's position x relative to the base obeys
//     x'' + 2 zeta w x' + w^2 x = -a(t),      a(t) the planned base acceleration,
// from rest. Analytic (no MuJoCo, no numerical integration): a(t) is piecewise
// linear on the planned phases (trapezoid: constant, S-curve: linear), so each
// phase is solved exactly as a particular solution p0 + p1 t plus the free
// response carried in from the phase before (exact Duhamel integration of each
// polynomial phase). After the move T the motion is free:
//     x(T + s) = e^(-zeta w s) (A cos(w_d s) + B sin(w_d s)),
//     A = x(T), B = (x'(T) + zeta w x(T)) / w_d,   residual amplitude R = sqrt(A^2 + B^2).
// Simulated: trajsim's run of the scenario (run_scenario's steps without its
// files: computed torque on the shaker-table base, RK4 at 1 kHz), the tool's x
// over the hold window fitted by least squares with the same free response (w
// and zeta are inputs), R_sim = sqrt(A_sim^2 + B_sim^2). The shipped scenario
// itself runs end to end through run_scenario in a second test.
//
// Sweep (undamped, closed forms): with cruise and constant-acceleration times
// chosen so the other factors are at their maxima (|sin| = 1),
//     trapezoid   R = 4 amax |sin(pi f t_a)| / w^2        zero when t_a f is whole
//     S-curve     R = 8 jmax |sin(pi f t_j)| / w^3        zero when t_j f is whole
// t_a f (trapezoid accel time) and t_j f (S-curve jerk time) in {0.5, 0.75, 1,
// 1.5, 2, 2.5, 3}, f in {2, 5, 10} Hz, zeta = 0, and zeta = 0.05 at 5 Hz.
//
// Criterion: error = |R_sim - R_ana| / max(R_ana, R_worst / 10) <= 2 %, where
// R_worst is the undamped amplitude with the swept factor at 1 (|sin| = 1). So
// away from the zeros the error is relative (2 % of R_ana), and near a zero,
// where R_ana -> 0, it is absolute: R_sim within 0.2 % of the worst case.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "trajsim/model/compliance.hpp"
#include "trajsim/physics/controller.hpp"
#include "trajsim/metrics/metrics.hpp"
#include "trajsim/campaign/residual.hpp"
#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/physics/runner.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using std::numbers::pi;

// the tolerance on the residual amplitude
constexpr double kResidualTol = 0.02;
// near a zero the error is measured against this fraction of the worst case
constexpr double kZeroFloor = 0.1;
// the closed forms and the phase-by-phase solution are the same algebra in double: ~1e-12
constexpr double kClosedFormTol = 1e-9;
// the linearised frequency of one slide with k = m w^2 is w itself, to rounding
constexpr double kFrequencyTol = 1e-9;
// the sweep
constexpr double kRatios[] = {0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0};
constexpr double kFrequencies[] = {2.0, 5.0, 10.0};
constexpr double kAmax = 1.0;  // [m/s^2]

std::string source_dir() {
  const char* s = std::getenv("TRAJSIM_SOURCE_DIR");
  return s ? s : TRAJSIM_DEFAULT_SOURCE_DIR;
}

// ---------------------------------------------------------------- analytic

// x and x' of x'' + 2 zeta w x' + w^2 x = -a(t) after the whole profile, from rest
struct Free {
  double x = 0, v = 0;
};

Free respond(const planners::Profile& base, double w, double zeta) {
  const double sigma = zeta * w, wd = w * std::sqrt(1 - zeta * zeta);
  Free s;
  for (const auto& seg : base.segments()) {
    // a(tau) = a0 + a1 tau: q = sum c_k tau^k, so a = 2 c2 + 6 c3 tau (the families here are cubic at most)
    for (int k = 4; k <= planners::kMaxDegree; ++k) EXPECT_EQ(seg.c[k], 0.0) << "a phase above cubic";
    const double a0 = 2 * seg.c[2], a1 = 6 * seg.c[3], L = seg.duration;
    // particular solution x_p = p0 + p1 tau of the forcing -a0 - a1 tau
    const double p1 = -a1 / (w * w);
    const double p0 = (-a0 - 2 * sigma * p1) / (w * w);
    // the free response y = x - x_p carried across the phase exactly
    const double y0 = s.x - p0, yd0 = s.v - p1;
    const double e = std::exp(-sigma * L), c = std::cos(wd * L), sn = std::sin(wd * L);
    const double y = e * (y0 * c + (yd0 + sigma * y0) / wd * sn);
    const double yd = e * (yd0 * c - (sigma * yd0 + w * w * y0) / wd * sn);
    s.x = y + p0 + p1 * L;
    s.v = yd + p1;
  }
  return s;
}

// the residual amplitude of the free response that starts from s
double amplitude(const Free& s, double w, double zeta) {
  const double wd = w * std::sqrt(1 - zeta * zeta);
  return std::hypot(s.x, (s.v + zeta * w * s.x) / wd);
}

// total length of the profile's phases with the given names [s]
double phase_time(const planners::Profile& p, std::initializer_list<const char*> names) {
  double t = 0;
  for (const auto& seg : p.segments()) {
    for (const char* n : names) t += std::string(seg.name) == n ? seg.duration : 0.0;
  }
  return t;
}

// ---------------------------------------------------------------- the sweep

struct Case {
  std::string profile;
  double ratio = 0, f = 0, zeta = 0;
};

struct Outcome {
  double analytic = 0, simulated = 0, worst = 0, error = 0, closed_form = 0;
};

// the scenario of one case: the oscillator at f, zeta, with limits that make the swept
// time ratio / f and put the other factors of the residual at their maxima
Scenario scenario_for(const Case& c) {
  Scenario s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml").value();
  s.compliance.frequency_hz = c.f;
  s.compliance.damping_ratio = c.zeta;
  const double period = 1 / c.f;
  // the smallest whole k >= 0 with (k + 1/2) period - busy >= min_gap periods
  auto half_odd = [&](double busy, double min_gap) {
    return (std::ceil(busy / period + min_gap - 0.5) + 0.5) * period;
  };
  if (c.profile == "trapezoidal") {
    const double ta = c.ratio * period;  // accel time
    const double vmax = kAmax * ta;
    const double ta_tv = half_odd(ta, 0.2);  // (t_a + t_v) f = k + 1/2
    s.profile.vmax = {vmax};
    s.profile.amax = {kAmax};
    s.profile.jmax = {};
    s.goal = {vmax * ta_tv};
  } else {
    const double tj = c.ratio * period;  // jerk time
    const double jmax = kAmax / tj;
    const double tj_tc = half_odd(tj, 0.25);  // (t_j + t_c) f = m + 1/2
    const double vmax = kAmax * tj_tc;
    const double accel = tj + tj_tc;               // 2 t_j + t_c
    const double accel_tv = half_odd(accel, 0.2);  // (2 t_j + t_c + t_v) f = k + 1/2
    s.profile.vmax = {vmax};
    s.profile.amax = {kAmax};
    s.profile.jmax = {jmax};
    s.goal = {vmax * accel_tv};
  }
  s.hold = 4 * period;
  return s;
}

// the tool's x over a run
class ToolSink final : public SampleSink {
 public:
  void add(const Sample& s) override {
    t.push_back(s.t);
    x.push_back(s.tool.x());
  }
  std::vector<double> t, x;
};

// one run as run_scenario does it (compliance, plan, controller, rest target, metrics, runner)
// without writing files (their fsyncs would dominate the sweep's time)
struct Simulation {
  planners::JointTrajectory traj;
  std::vector<double> t, x;  // tool x [m] at the samples
  Metrics metrics;
  double frequency = 0;  // linearised natural frequency [Hz]
};

// the scenario's oscillator tracking `traj` (the scenario's own profile block is not used)
Simulation simulate(const Scenario& s, planners::JointTrajectory traj) {
  const Robot robot = Robot::load(s.robot).value();
  const Robot plant = apply_compliance(robot, s.compliance, s.start, s.name).value();
  auto controller = make_controller(s.controller, plant).value();
  RestPose goal(plant);
  EXPECT_FALSE(goal.set(s.goal));
  MetricsConfig mc;
  mc.joints = 1;
  mc.effort_limits = {plant.joints()[0].effort_limit};
  mc.duration = traj.duration();
  mc.hold = s.hold;
  mc.band = s.band;
  mc.tool_target = goal.tool();
  mc.sample_period = s.control_period;
  auto metrics = MetricsAccumulator::create(mc).value();
  ToolSink tool;
  SampleSink* sinks[] = {&metrics, &tool};
  RunConfig rc;
  rc.timestep = s.timestep;
  rc.control_every = static_cast<int>(std::lround(s.control_period / s.timestep));
  rc.hold = s.hold;
  const RunOutcome out = run_trajectory(plant, traj, *controller, rc, sinks);
  EXPECT_TRUE(out.ok) << out.error;
  return {traj, std::move(tool.t), std::move(tool.x), metrics.finish(),
          vibration_modes(plant, s.goal, Motors::locked).value().frequencies.at(0)};
}

Simulation simulate(const Scenario& s, const std::string& profile) {
  return simulate(s, plan_scenario(s, Robot::load(s.robot).value(), profile).value());
}

// least squares on the hold window: d(s) = e^(-sigma s) (A cos(w_d s) + B sin(w_d s)), s = t - T;
// returns sqrt(A^2 + B^2)
double fitted_amplitude(const Simulation& sim, double target, double w, double zeta) {
  const double sigma = zeta * w, wd = w * std::sqrt(1 - zeta * zeta), T = sim.traj.duration();
  double saa = 0, sab = 0, sbb = 0, sad = 0, sbd = 0;
  for (size_t k = 0; k < sim.t.size(); ++k) {
    const double tau = sim.t[k] - T;
    if (tau < -1e-9) continue;
    const double e = std::exp(-sigma * tau), pa = e * std::cos(wd * tau), pb = e * std::sin(wd * tau);
    const double d = sim.x[k] - target;
    saa += pa * pa;
    sab += pa * pb;
    sbb += pb * pb;
    sad += pa * d;
    sbd += pb * d;
  }
  const double det = saa * sbb - sab * sab;
  return std::hypot((sad * sbb - sbd * sab) / det, (sbd * saa - sad * sab) / det);
}

Outcome run_case(const Case& c) {
  const Scenario s = scenario_for(c);
  const double w = 2 * pi * c.f;
  Outcome o;

  // the simulation, and the analytic residual of the planned acceleration
  const Simulation sim = simulate(s, c.profile);
  const planners::Profile& base = sim.traj.axis(0);
  EXPECT_NEAR(sim.frequency, c.f, kFrequencyTol * c.f);
  o.analytic = amplitude(respond(base, w, c.zeta), w, c.zeta);

  // the undamped closed form from the planned phase lengths: a check of the analytic,
  // and the worst case (the swept factor at 1) that scales the criterion near zeros
  if (c.profile == "trapezoidal") {
    const double ta = phase_time(base, {"accel"}), tv = phase_time(base, {"cruise"});
    const double other = 4 * kAmax * std::abs(std::sin(pi * c.f * (ta + tv))) / (w * w);
    o.worst = other;
    o.closed_form = other * std::abs(std::sin(pi * c.f * ta));
  } else {
    const double tj = phase_time(base, {"acc-jerk-in"}), tc = phase_time(base, {"acc-const"});
    const double tv = phase_time(base, {"cruise"});
    const double jmax = s.profile.jmax[0];
    const double other = 8 * jmax * std::abs(std::sin(pi * c.f * (tj + tc))) *
                         std::abs(std::sin(pi * c.f * (2 * tj + tc + tv))) / (w * w * w);
    o.worst = other;
    o.closed_form = other * std::abs(std::sin(pi * c.f * tj));
  }

  // the tool at rest at the goal: the base there, the spring relaxed (no gravity along x)
  o.simulated = fitted_amplitude(sim, s.goal[0], w, c.zeta);
  o.error = std::abs(o.simulated - o.analytic) / std::max(o.analytic, kZeroFloor * o.worst);

  // the metrics see it: undamped, the residual p-p over the hold window is the full swing 2 R
  if (c.zeta == 0) {
    EXPECT_LE(std::abs(sim.metrics.settling.residual_pp - 2 * o.analytic),
              kResidualTol * 2 * std::max(o.analytic, kZeroFloor * o.worst))
        << c.profile << " t f = " << c.ratio << " f = " << c.f;
  }
  return o;
}

TEST(OscillatorTest, ResidualVibrationMatchesTheAnalyticResponseAcrossTheSweep) {
  std::vector<Case> cases;
  for (const char* profile : {"trapezoidal", "scurve"}) {
    for (double f : kFrequencies) {
      for (double r : kRatios) cases.push_back({profile, r, f, 0.0});
    }
    for (double r : kRatios) cases.push_back({profile, r, 5.0, 0.05});
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::printf("%-12s %6s %5s %5s %13s %13s %13s %8s\n", "profile", "t*f", "f[Hz]", "zeta", "R_ana[mm]", "R_sim[mm]",
              "R_worst[mm]", "err[%]");
  double worst_error = 0;
  for (const Case& c : cases) {
    const Outcome o = run_case(c);
    std::printf("%-12s %6.2f %5.1f %5.2f %13.6e %13.6e %13.6e %8.4f\n", c.profile.c_str(), c.ratio, c.f, c.zeta,
                o.analytic * 1e3, o.simulated * 1e3, o.worst * 1e3, o.error * 100);
    EXPECT_LE(o.error, kResidualTol) << c.profile << " t f = " << c.ratio << " f = " << c.f << " zeta = " << c.zeta
                                     << ": analytic " << o.analytic << " m, simulated " << o.simulated << " m";
    // the phase-by-phase solution reproduces the closed form (undamped), zeros included
    if (c.zeta == 0) {
      EXPECT_NEAR(o.analytic, o.closed_form, kClosedFormTol * o.worst) << c.profile << " " << c.ratio;
    }
    // at whole periods the residual vanishes (undamped): the known zeros
    if (c.zeta == 0 && c.ratio == std::round(c.ratio)) {
      EXPECT_LT(o.analytic, kClosedFormTol * o.worst) << c.profile << " " << c.ratio;
    }
    worst_error = std::max(worst_error, o.error);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%zu cases, worst error %.4f %%, %.2f s\n", cases.size(), worst_error * 100, wall);
  RecordProperty("worst_error_percent", std::to_string(worst_error * 100));
}

TEST(OscillatorTest, ResidualCurveFromTheAccelerationTransformMatchesSimulation) {
  // The classic curve: one fixed move per profile, the oscillator's frequency swept so that
  // f t_a (trapezoid) or f t_j (S-curve) runs 0.25, 0.5, ..., 4; R from the Laplace transform
  // of the planned acceleration (residual.hpp) against (a) the phase-by-phase Duhamel solution
  // above (the same quantity by other algebra: to 1e-9 of the envelope) and (b) trajsim's
  // simulation fitted on the hold window (the 2 %, with the floor of the sweep above:
  // near a zero the error is taken against a tenth of the envelope 4 amax / w^2).
  //   trapezoid: amax 1, vmax 0.5 -> t_a = 0.5 s; 1.13 m -> t_v = 1.76 s (f (t_a + t_v) never whole)
  //   S-curve:   amax 1, jmax 2 -> t_j = 0.5 s; vmax 1 -> t_c = 0.5 s; 3.3 m -> cruise 1.8 s
  struct Move {
    const char* profile;
    double vmax, jmax, goal, t_swept;
  };
  const Move moves[] = {{"trapezoidal", 0.5, 0.0, 1.13, 0.5}, {"scurve", 1.0, 2.0, 3.3, 0.5}};
  std::printf("%-12s %6s %6s %13s %13s %8s\n", "profile", "f*t", "f[Hz]", "R_transform[mm]", "R_sim[mm]", "err[%]");
  double worst = 0;
  for (const Move& mv : moves) {
    for (int k = 1; k <= 16; ++k) {
      const double ratio = 0.25 * k, f = ratio / mv.t_swept, w = 2 * pi * f;
      Scenario s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml").value();
      s.compliance.frequency_hz = f;
      s.compliance.damping_ratio = 0.0;
      s.profile.vmax = {mv.vmax};
      s.profile.amax = {kAmax};
      s.profile.jmax = mv.jmax > 0 ? std::vector<double>{mv.jmax} : std::vector<double>{};
      s.goal = {mv.goal};
      s.hold = 4 / f;
      const Simulation sim = simulate(s, mv.profile);
      const planners::Profile& base = sim.traj.axis(0);
      const double r_transform = residual_amplitude(base, f, 0.0);
      const double r_duhamel = amplitude(respond(base, w, 0.0), w, 0.0);
      const double envelope = 4 * kAmax / (w * w);
      EXPECT_NEAR(r_transform, r_duhamel, kClosedFormTol * envelope) << mv.profile << " f t = " << ratio;
      const double r_sim = fitted_amplitude(sim, s.goal[0], w, 0.0);
      const double err = std::abs(r_sim - r_transform) / std::max(r_transform, kZeroFloor * envelope);
      EXPECT_LE(err, kResidualTol) << mv.profile << " f t = " << ratio << ": transform " << r_transform
                                   << " m, simulated " << r_sim << " m";
      std::printf("%-12s %6.2f %6.2f %13.6e %13.6e %8.4f\n", mv.profile, ratio, f, r_transform * 1e3, r_sim * 1e3,
                  err * 100);
      worst = std::max(worst, err);
    }
  }
  // damped: the transform on the damped pole against Duhamel (zeta 0.05 and 0.3 at 3 Hz)
  for (const Move& mv : moves) {
    Scenario s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml").value();
    s.profile.vmax = {mv.vmax};
    s.profile.amax = {kAmax};
    s.profile.jmax = mv.jmax > 0 ? std::vector<double>{mv.jmax} : std::vector<double>{};
    s.goal = {mv.goal};
    const Robot robot = Robot::load(s.robot).value();
    const auto traj = plan_scenario(s, robot, mv.profile).value();
    for (double zeta : {0.05, 0.3}) {
      const double w = 2 * pi * 3.0;
      EXPECT_NEAR(residual_amplitude(traj.axis(0), 3.0, zeta), amplitude(respond(traj.axis(0), w, zeta), w, zeta),
                  kClosedFormTol * 4 * kAmax / (w * w))
          << mv.profile << " zeta " << zeta;
    }
  }
  std::printf("worst error %.4f %%\n", worst * 100);
  RecordProperty("curve_worst_error_percent", std::to_string(worst * 100));
}

TEST(OscillatorTest, ShaperSensitivityCurvesMatchSimulation) {
  // The sensitivity curve of each shaper: the residual of the shaped trapezoid as a fraction
  // of the unshaped one's, against r = f / f_design, the shaper designed at 2 Hz (zeta as the
  // oscillator's). Three ways:
  //   phasors    V(r) = shaper_residual (the impulses' transform on the mode's pole);
  //   transform  residual_amplitude(shaped) / residual_amplitude(unshaped): the Laplace
  //              transform of the convolved piecewise-polynomial acceleration, other algebra
  //              for the same quantity (to 1e-9);
  //   simulated  trajsim's runs of both, fitted on the hold window (the 2%: of V where
  //              V >= 0.1, else 0.2% of the unshaped residual, as above).
  // The trapezoid: amax 1, vmax 0.13 (t_a = 0.13 s), 0.0377 m (t_a + t_v = 0.29 s), so that its
  // own residual 4 amax |sin(pi f t_a) sin(pi f (t_a + t_v))| / w^2 has no zero for f in
  // [1, 3] Hz. r = 0.5 .. 1.5 in steps of 0.1, zeta 0 and 0.05.
  const double f_design = 2.0;
  std::printf("%-9s %5s %5s %10s %10s %8s\n", "shaper", "zeta", "r", "V_phasor", "V_sim", "err[%]");
  double worst = 0;
  for (double zeta : {0.0, 0.05}) {
    for (int k = 0; k <= 10; ++k) {
      const double r = 0.5 + 0.1 * k, f = r * f_design, w = 2 * pi * f;
      Scenario s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml").value();
      s.compliance.frequency_hz = f;
      s.compliance.damping_ratio = zeta;
      s.profile.vmax = {0.13};
      s.profile.amax = {kAmax};
      s.goal = {0.13 * 0.29};
      s.hold = 4 / f;
      const Simulation plain = simulate(s, "trapezoidal");
      const double r_plain = residual_amplitude(plain.traj.axis(0), f, zeta);
      const double r_plain_sim = fitted_amplitude(plain, s.goal[0], w, zeta);
      for (planners::ShaperType type : planners::kShaperTypes) {
        s.profile.shaper = {ShaperSpec{type, f_design, zeta, std::nullopt}};
        const Simulation shaped = simulate(s, "trapezoidal");
        const planners::Shaper shaper = planners::design_shaper(type, f_design, zeta).value();
        const double v_phasor = planners::shaper_residual(shaper, f, zeta);
        const double v_transform = residual_amplitude(shaped.traj.axis(0), f, zeta) / r_plain;
        EXPECT_NEAR(v_transform, v_phasor, kClosedFormTol) << planners::shaper_name(type) << " r " << r;
        const double v_sim = fitted_amplitude(shaped, s.goal[0], w, zeta) / r_plain_sim;
        const double err = std::abs(v_sim - v_phasor) / std::max(v_phasor, kZeroFloor);
        EXPECT_LE(err, kResidualTol) << planners::shaper_name(type) << " zeta " << zeta << " r " << r << ": phasors "
                                     << v_phasor << ", simulated " << v_sim;
        worst = std::max(worst, err);
        if (k % 5 == 0) {
          std::printf("%-9s %5.2f %5.2f %10.6f %10.6f %8.4f\n", planners::shaper_name(type), zeta, r, v_phasor, v_sim,
                      err * 100);
        }
      }
    }
  }
  std::printf("worst error %.4f %%\n", worst * 100);
  RecordProperty("shaper_curve_worst_error_percent", std::to_string(worst * 100));
}

TEST(OscillatorTest, TheTunedSCurveIsATrapezoidShapedByABoxOfItsJerkTime) {
  // An S-curve reaching vmax and amax is the trapezoid of the same vmax and amax with its
  // acceleration averaged over a sliding window of the jerk time t_j = amax / jmax: the
  // trapezoid convolved with a box of length t_j, a continuous shaper. Its residual is the
  // trapezoid's times the box's
  //     B(f, zeta) = e^{-sigma t_j} |e^{(sigma + i w_d) t_j} - 1| / (t_j |sigma + i w_d|),
  // undamped |sin(pi f t_j)| / (pi f t_j): tuned (f t_j = 1) it vanishes, and its 5% band is
  // |r - 1| in [-0.0478, +0.0529], width 0.1007 of the design frequency (by bisection on B):
  // between ZV's 0.0637 and ZVD's 0.2871, for a whole period of length (ZV: half, ZVD: one).
  // Checked: the two transforms' ratio against B (1e-9) at f t_j = 0.25 .. 3, zeta 0 and 0.05,
  // and the simulated ratio against B (the 2% of the tests above) at five points near the tuning.
  //   trapezoid vmax 1.13, amax 1 (t_a = 1.13 s), 3.3 m (t_a + t_v = 2.920 s); the S-curve the
  //   same with jmax 2 (t_j = 0.5 s, t_c = 0.63 s). With f = r / t_j, the trapezoid's own
  //   factors sin(pi f t_a) and sin(pi f (t_a + t_v)) stay >= 0.14 on the grid and >= 0.5 at
  //   the simulated points (whose ratio is of two simulations)
  auto box = [](double f, double zeta, double tj) {
    const double w = 2 * pi * f, sigma = zeta * w, wd = w * std::sqrt(1 - zeta * zeta);
    const std::complex<double> s(sigma, wd);
    return std::exp(-sigma * tj) * std::abs(std::exp(s * tj) - 1.0) / (tj * std::abs(s));
  };
  const double tj = 0.5;
  Scenario s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml").value();
  s.profile.vmax = {1.13};
  s.profile.amax = {kAmax};
  s.profile.jmax = {kAmax / tj};
  s.goal = {3.3};
  const Robot robot = Robot::load(s.robot).value();
  const auto trap = plan_scenario(s, robot, "trapezoidal").value(), scurve = plan_scenario(s, robot, "scurve").value();
  ASSERT_NEAR(scurve.duration(), trap.duration() + tj, 1e-12);
  for (double zeta : {0.0, 0.05}) {
    for (int k = 1; k <= 12; ++k) {
      const double r = 0.25 * k, f = r / tj;
      const double ratio = residual_amplitude(scurve.axis(0), f, zeta) / residual_amplitude(trap.axis(0), f, zeta);
      EXPECT_NEAR(ratio, box(f, zeta, tj), kClosedFormTol) << "f t_j " << r << " zeta " << zeta;
    }
  }
  // the band where B <= 5% around the tuning (undamped, r = f t_j)
  auto edge = [&](double outside) {
    double in = 1, out = outside;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (in + out);
      (box(mid / tj, 0, tj) <= 0.05 ? in : out) = mid;
    }
    return in;
  };
  const double lo = edge(0.9), hi = edge(1.1);
  EXPECT_NEAR(lo, 0.95221, 1e-5);
  EXPECT_NEAR(hi, 1.05289, 1e-5);
  RecordProperty("tuned_scurve_width", std::to_string(hi - lo));
  // simulated: the S-curve's residual over the trapezoid's
  double worst = 0;
  for (double r : {0.6, 0.8, 1.0, 1.25, 1.5}) {
    const double f = r / tj, w = 2 * pi * f;
    s.compliance.frequency_hz = f;
    s.compliance.damping_ratio = 0.0;
    s.hold = 4 / f;
    const Simulation a = simulate(s, "scurve"), b = simulate(s, "trapezoidal");
    const double v_sim = fitted_amplitude(a, s.goal[0], w, 0) / fitted_amplitude(b, s.goal[0], w, 0);
    const double err = std::abs(v_sim - box(f, 0, tj)) / std::max(box(f, 0, tj), kZeroFloor);
    EXPECT_LE(err, kResidualTol) << "f t_j " << r << ": box " << box(f, 0, tj) << ", simulated " << v_sim;
    worst = std::max(worst, err);
  }
  RecordProperty("tuned_scurve_worst_error_percent", std::to_string(worst * 100));
}

TEST(OscillatorTest, TheBSpline5ResidualCurveMatchesSimulation) {
  // The bspline5 (the paper's jerk-continuous quintic B-spline, planners/bspline5_optimizer.hpp)
  // on the move of the S-curve curve above: 0 -> 3.3 m through its midpoint, vmax 1.13, amax 1,
  // jmax 2, the default weights (W_T 1, W_J 1e-3). Its acceleration is a cubic per span, so the
  // phase-by-phase Duhamel solution (linear phases) does not apply; the transform (exact for any
  // piecewise polynomial) is checked against the simulated oscillator, the 2% of the tests above
  // with their floor (a tenth of the trapezoid envelope 4 amax / w^2), at f = 0.25 .. 4 Hz. The
  // curve is printed as a percent of the trapezoid envelope 4 amax / w^2 (the bound of any
  // move with an acceleration step of amax; the trapezoid at the same limits reaches it where
  // its sines are 1): the B-spline's smoothness is a low-pass, under 0.5% of it from 1.25 Hz
  // (T = 7.30 s: f T >= 9), 0.04% at 4 Hz.
  planners::Limits lim;
  lim.vmax = 1.13;
  lim.amax = kAmax;
  lim.jmax = 2.0;
  auto opt = planners::optimize_bspline5({{0.0}, {1.65}, {3.3}}, {lim}, planners::TimeJerkWeights{});
  ASSERT_TRUE(opt) << opt.error().message;
  const planners::JointTrajectory spline = opt->trajectory;
  Scenario s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml").value();
  s.profile.vmax = {1.13};
  s.profile.amax = {kAmax};
  s.goal = {3.3};
  const auto trap = plan_scenario(s, Robot::load(s.robot).value(), "trapezoidal").value();
  std::printf("bspline5: T = %.4f s (trapezoid %.4f s)\n%6s %15s %13s %8s %16s\n", spline.duration(), trap.duration(),
              "f[Hz]", "R_transform[mm]", "R_sim[mm]", "err[%]", "of envelope [%]");
  double worst = 0;
  for (int k = 1; k <= 16; ++k) {
    const double f = 0.25 * k, w = 2 * pi * f;
    s.compliance.frequency_hz = f;
    s.compliance.damping_ratio = 0.0;
    s.hold = 4 / f;
    const Simulation sim = simulate(s, spline);
    const double r_transform = residual_amplitude(spline.axis(0), f, 0.0);
    const double r_sim = fitted_amplitude(sim, s.goal[0], w, 0.0);
    const double envelope = 4 * kAmax / (w * w);
    const double err = std::abs(r_sim - r_transform) / std::max(r_transform, kZeroFloor * envelope);
    EXPECT_LE(err, kResidualTol) << "f " << f << ": transform " << r_transform << " m, simulated " << r_sim << " m";
    worst = std::max(worst, err);
    std::printf("%6.2f %15.6e %13.6e %8.4f %16.4f\n", f, r_transform * 1e3, r_sim * 1e3, err * 100,
                100 * r_transform / envelope);
  }
  std::printf("worst error %.4f %%\n", worst * 100);
  RecordProperty("bspline5_curve_worst_error_percent", std::to_string(worst * 100));
}

TEST(OscillatorTest, TheShippedScenarioRunsEndToEndWithItsStatedResiduals) {
  // scenarios/validation/oscillator.yaml as `trajsim run` runs it: f = 2 Hz, undamped;
  // trapezoid t_a = 0.75 s (1.5 periods), t_a + t_v = 1.25 s (2.5 periods):
  //   R = 4 amax / w^2 = 4 / (4 pi)^2 = 25.330 mm, residual p-p 2 R = 50.66 mm, never settles;
  // S-curve t_j = amax / jmax = 0.5 s = one period: R = 0, settled from the end of the move
  const Scenario s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml").value();
  const double w = 2 * pi * 2.0, r = 4 * 1.0 / (w * w);
  const fs::path out = fs::path(::testing::TempDir()) / "trajsim_oscillator";
  auto trap = run_scenario(s, "trapezoidal", (out / "trapezoidal").string());
  ASSERT_TRUE(trap) << trap.error().message;
  ASSERT_TRUE(trap->summary.ok) << trap->summary.error.value_or("");
  EXPECT_NEAR(trap->summary.settling.residual_pp, 2 * r, kResidualTol * 2 * r);
  EXPECT_FALSE(trap->summary.settling.settled);
  ASSERT_TRUE(trap->summary.model);
  EXPECT_EQ(trap->summary.model->passive_joints, std::vector<std::string>{"base_spring"});
  EXPECT_NEAR(trap->summary.model->natural_frequencies.at(0), 2.0, kFrequencyTol);
  EXPECT_NEAR(trap->summary.model->stiffness.at(0), w * w, kFrequencyTol * w * w);  // k = m w^2, m = 1 kg
  auto scurve = run_scenario(s, "scurve", (out / "scurve").string());
  ASSERT_TRUE(scurve) << scurve.error().message;
  EXPECT_LT(scurve->summary.settling.residual_pp, kZeroFloor * kResidualTol * 2 * r);
  EXPECT_TRUE(scurve->summary.settling.settled);
  EXPECT_EQ(scurve->summary.settling.time.value_or(-1), 0.0);
}

}  // namespace
}  // namespace trajsim::sim
