#include "trajsim/campaign/run_scenario.hpp"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <tuple>
#include <nlohmann/json.hpp>

#include "trajsim/planners/kinematics.hpp"
#include "trajsim/planners/planner.hpp"
#include "trajsim/planners/via_points.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/directory_lock.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/records/sha256.hpp"
#include "trajsim/model/compliance.hpp"
#include "trajsim/physics/controller.hpp"
#include "trajsim/records/h5_recorder.hpp"
#include "trajsim/metrics/metrics.hpp"
#include "trajsim/metrics/measured_jerk.hpp"
#include "trajsim/physics/modal.hpp"
#include "trajsim/metrics/vibration.hpp"
#include "trajsim/metrics/path_deviation.hpp"
#include "trajsim/physics/path_dynamics.hpp"
#include "trajsim/physics/runner.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// the scenario's file, for messages with no one key; where(s, key) (scenario.hpp) adds the key's line
std::string where(const Scenario& s) { return s.path.empty() ? s.name : s.path; }

// a limit list as given (one value for all joints, or one per joint), or unset
std::optional<double> limit_at(const std::vector<double>& v, size_t i) {
  if (v.empty()) return std::nullopt;
  return v.size() == 1 ? v[0] : v[i];
}

std::string gains_text(const ControllerSpec& c) {
  nlohmann::ordered_json j;
  switch (c.type) {
    case ControllerType::pd:
    case ControllerType::computed_torque:
      j["kp"] = c.kp;
      j["kd"] = c.kd;
      break;
    case ControllerType::servo:
      j["position_bandwidth"] = c.position_bandwidth;
      j["velocity_bandwidth"] = c.velocity_bandwidth;
      j["integral_bandwidth"] = c.integral_bandwidth;
      break;
  }
  j["payload_mass"] = c.payload_mass;
  return json_text(j, -1);
}

// the plant's compliance for summary.json: its passive joints, the sag at the goal, the
// natural frequencies (motors locked at the goal and the start, free at the goal)
Result<ModelSummary> describe_model(const Robot& plant, const Scenario& s, std::vector<double> goal_deflection) {
  ModelSummary out;
  for (const auto& p : plant.passive_joints()) {
    out.passive_joints.push_back(p.name);
    out.stiffness.push_back(p.stiffness);
    out.damping.push_back(p.damping);
  }
  if (out.passive_joints.empty()) return out;
  out.static_deflection = std::move(goal_deflection);
  const std::tuple<const std::vector<double>*, Motors, std::vector<double>*, const char*> cases[] = {
      {&s.goal, Motors::locked, &out.natural_frequencies, "goal"},
      {&s.start, Motors::locked, &out.natural_frequencies_start, "start"},
      {&s.goal, Motors::free, &out.natural_frequencies_free, "goal"}};
  for (const auto& [q, motors, dst, name] : cases) {
    auto modes = vibration_modes(plant, *q, motors);
    if (!modes) return Error{std::string(name) + ": " + modes.error().message};
    *dst = modes->frequencies;
  }
  return out;
}

// the closed-loop modes of plant + the scenario's controller (a fresh instance: the run's
// own keeps no state from it) at rest at the goal and the start (modal.hpp)
Result<ClosedLoopSummary> describe_closed_loop(const Robot& plant, const Robot& controller_model, const Scenario& s) {
  ClosedLoopSummary out;
  ModalConfig mc;
  mc.timestep = s.timestep;
  mc.control_every = static_cast<int>(std::lround(s.control_period / s.timestep));
  const std::pair<const std::vector<double>*, ModeTable*> cases[] = {{&s.goal, &out.goal}, {&s.start, &out.start}};
  for (const auto& [q, table] : cases) {
    auto controller = make_controller(s.controller, controller_model);
    if (!controller) return controller.error();
    auto modes = closed_loop_modes(plant, **controller, *q, mc);
    if (!modes) return modes.error();
    for (const auto& m : *modes) {
      table->frequency.push_back(m.frequency);
      table->natural_frequency.push_back(m.natural_frequency);
      table->damping_ratio.push_back(m.damping_ratio);
      table->tool_gain.push_back(m.tool_gain);
    }
    if (q == &s.goal) {
      if (const ClosedLoopMode* d = dominant_tool_mode(*modes)) {
        out.dominant_frequency = d->frequency;
        out.dominant_natural_frequency = d->natural_frequency;
        out.dominant_damping_ratio = d->damping_ratio;
      }
    }
  }
  return out;
}

// RK4 is stable on an undamped mode for w h < 2.83 and loses accuracy well before: a
// compliant model's fastest mode (free motors: the highest) must have w h <= 2
constexpr double kMaxOmegaStep = 2.0;

std::optional<Error> check_timestep(const Scenario& s, const ModelSummary& model) {
  double f_max = 0;
  for (double f : model.natural_frequencies_free) f_max = std::max(f_max, f);
  for (double f : model.natural_frequencies) f_max = std::max(f_max, f);
  const double w_h = 2 * std::numbers::pi * f_max * s.timestep;
  if (w_h <= kMaxOmegaStep) return std::nullopt;
  return Error{where(s, "timestep") + ": timestep: " + format_number(s.timestep) +
               " s is too coarse for the model's fastest mode (" + format_number(std::round(f_max * 10) / 10) +
               " Hz, w h = " + format_number(std::round(w_h * 100) / 100) + " > " + format_number(kMaxOmegaStep) +
               "): use timestep <= " +
               format_number(std::floor(kMaxOmegaStep / (2 * std::numbers::pi * f_max) * 1e7) / 1e7) + " s"};
}

// the model's tool must be the IK's (DH frame 6 of the UR5) to this [m]
constexpr double kToolAgreement = 1e-6;

// a path's joint via points within the robot's limits, and the robot the UR5 its IK assumes
std::optional<Error> check_path_against_robot(const Scenario& s, const Robot& robot, const std::vector<double>& lower,
                                              const std::vector<double>& upper) {
  if (robot.dof() != 6) {
    return Error{where(s, "path") + ": path: the path's IK is the UR5's, but the robot has " +
                 std::to_string(robot.dof()) + " joints"};
  }
  const auto& joints = s.cartesian->joints;
  for (size_t k = 0; k < joints.size(); ++k) {
    for (int i = 0; i < 6; ++i) {
      if (joints[k][i] < lower[i] || joints[k][i] > upper[i]) {
        return Error{where(s, "path") + ": path: via point " + std::to_string(k) + ": joint " + std::to_string(i + 1) +
                     " = " + format_number(joints[k][i]) + " rad is outside its limits [" + format_number(lower[i]) +
                     ", " + format_number(upper[i]) + "] (try another path.start_near)"};
      }
    }
  }
  // the model's tool at the first via point is the IK's (kinematics only: a compliant robot undeflected)
  auto scratch = robot.make_data();
  const double gap = (tool_position(robot, scratch.get(), joints.front()) - s.cartesian->glyph.via.front()).norm();
  if (gap > kToolAgreement) {
    return Error{where(s) + ": path: the robot's tool site is " + format_number(gap) +
                 " m from the via point its IK reached: the path's IK is the UR5's (tool at DH frame 6)"};
  }
  return std::nullopt;
}

// the scenario's disturbances for the runner: joints by index, per joint noise, the plant
// with the changed payload (its compliance the plant's; kept alive in `changed`)
std::optional<Error> prepare_disturbances(const Scenario& s, const Robot& compliant, RunDisturbances& out,
                                          std::optional<Robot>& changed) {
  const DisturbanceSpec& d = s.disturbances;
  const size_t n = compliant.joints().size();
  const std::string at = where(s) + ":";
  if (d.sensor_noise) {
    auto per_joint = [&](const std::vector<double>& v) { return v.size() == 1 ? std::vector<double>(n, v[0]) : v; };
    const auto pos = per_joint(d.sensor_noise->position), vel = per_joint(d.sensor_noise->velocity);
    // all zero: no noise at all (the run bit for bit as without the block)
    auto any = [](const std::vector<double>& v) {
      return std::any_of(v.begin(), v.end(), [](double x) { return x > 0; });
    };
    if (any(pos) || any(vel)) {
      out.position_noise = pos;
      out.velocity_noise = vel;
      out.seed = d.sensor_noise->seed;
    }
  }
  const auto names = compliant.joint_names();
  for (size_t i = 0; i < d.torque_impulses.size(); ++i) {
    const TorqueImpulseSpec& p = d.torque_impulses[i];
    const std::string key = "disturbances.torque_impulses[" + std::to_string(i) + "]";
    int joint = p.joint;
    if (!p.joint_name.empty()) {
      const auto it = std::find(names.begin(), names.end(), p.joint_name);
      if (it == names.end()) {
        std::string list;
        for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
        return Error{at + std::to_string(p.line) + ": " + key + ".joint: '" + p.joint_name +
                     "' is not a controlled joint (" + list + ")"};
      }
      joint = static_cast<int>(it - names.begin());
    }
    // a pulse shorter than a step and between two step starts would never act
    if (first_step_at(p.time + p.duration, s.timestep) <= first_step_at(p.time, s.timestep)) {
      return Error{at + std::to_string(p.line) + ": " + key + ".duration: " + format_number(p.duration) + " s from " +
                   format_number(p.time) + " s contains no step start (timestep " + format_number(s.timestep) +
                   " s): the pulse would never act"};
    }
    out.impulses.push_back(TorqueImpulse{joint, p.time, p.duration, p.torque});
  }
  if (d.payload_change) {
    auto plant = compliant.with_payload(d.payload_change->mass);
    if (!plant) {
      return Error{at + std::to_string(d.payload_change->line) +
                   ": disturbances.payload_change: " + plant.error().message};
    }
    changed = std::move(plant).value();
    out.changed_plant = &*changed;
    out.payload_time = d.payload_change->time;
  }
  return std::nullopt;
}

// the brake a stop uses by default: second order for the families whose references already
// step in acceleration (trapezoidal, lspb, and the cubic at its ends), jerk-limited otherwise
planners::Brake default_brake(const std::string& family) {
  return family == "trapezoidal" || family == "lspb" || family == "cubic" ? planners::Brake::acceleration_limited
                                                                          : planners::Brake::jerk_limited;
}

// the reference stopped as disturbances.stop says, and what summary.json records of it
struct StoppedReference {
  planners::JointTrajectory trajectory;
  DisturbanceSummary::Stop summary;
  std::vector<double> rest;  //!< the joints where the stop came to rest
};
Result<StoppedReference> stop_reference(const Scenario& s, const Robot& robot, const std::string& profile,
                                        const planners::JointTrajectory& traj) {
  const StopSpec& spec = *s.disturbances.stop;
  const std::string key = where(s) + ":" + std::to_string(spec.line) + ": disturbances.stop";
  const auto name = parse_profile_name(profile);
  const planners::Brake brake = spec.brake ? *spec.brake : default_brake(name ? name->family : profile);
  auto stopped = planners::stop_at(traj, spec.time, scenario_limits(s, robot), brake);
  if (!stopped) return Error{key + ": " + stopped.error().message + " (" + profile + ")"};
  DisturbanceSummary::Stop out;
  out.time = spec.time;
  out.brake = planners::name(brake);
  out.planned_duration = traj.duration();
  out.stop_time = stopped->stop_time;
  out.joint_distance = stopped->axis_distance;
  std::vector<double> at(robot.dof()), rest(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    at[i] = traj.axis(i).at(spec.time).q;
    rest[i] = stopped->trajectory.axis(i).end_state().q;
    const auto& joint = robot.joints()[i];
    if (rest[i] < joint.lower || rest[i] > joint.upper) {
      return Error{key + ": " + profile + " stopped at " + format_number(spec.time) + " s comes to rest with joint " +
                   std::to_string(i + 1) + " at " + format_number(rest[i]) + ", outside its limits [" +
                   format_number(joint.lower) + ", " + format_number(joint.upper) + "]"};
    }
  }
  auto scratch = robot.make_data();
  out.tool_distance = (tool_position(robot, scratch.get(), rest) - tool_position(robot, scratch.get(), at)).norm();
  return StoppedReference{std::move(stopped->trajectory), std::move(out), std::move(rest)};
}

// what summary.json records of the disturbances, as the run applied them
DisturbanceSummary describe_disturbances(const Scenario& s, const Robot& robot, const RunDisturbances& applied,
                                         const RunOutcome& outcome) {
  DisturbanceSummary out;
  const DisturbanceSpec& d = s.disturbances;
  if (d.sensor_noise) {
    const size_t n = robot.joints().size();
    auto per_joint = [&](const std::vector<double>& v) { return v.size() == 1 ? std::vector<double>(n, v[0]) : v; };
    out.sensor_noise = DisturbanceSummary::Noise{per_joint(d.sensor_noise->position),
                                                 per_joint(d.sensor_noise->velocity), d.sensor_noise->seed};
  }
  for (size_t i = 0; i < applied.impulses.size(); ++i) {
    const TorqueImpulse& p = applied.impulses[i];
    const long steps = i < outcome.impulse_steps.size() ? outcome.impulse_steps[i] : 0;
    out.torque_impulses.push_back({p.joint, robot.joints()[p.joint].name, p.time, p.duration, p.torque, steps,
                                   p.torque * static_cast<double>(steps) * s.timestep});
  }
  if (d.payload_change) {
    out.payload_change = DisturbanceSummary::PayloadChange{d.payload_change->time, d.payload_change->mass,
                                                           outcome.payload_changed_at};
  }
  return out;
}

}  // namespace

std::vector<planners::Limits> scenario_limits(const Scenario& s, const Robot& robot) {
  std::vector<planners::Limits> out(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    auto& l = out[i];
    const auto file = s.profile.file_limits.find(robot.joints()[i].name);
    const FileJointLimits* f = file != s.profile.file_limits.end() ? &file->second : nullptr;
    l.vmax = limit_at(s.profile.vmax, i);
    if (!l.vmax && f != nullptr) l.vmax = f->vmax;
    if (!l.vmax && std::isfinite(robot.joints()[i].velocity_limit)) l.vmax = robot.joints()[i].velocity_limit;
    l.amax = limit_at(s.profile.amax, i);
    if (!l.amax && f != nullptr) l.amax = f->amax;
    l.jmax = limit_at(s.profile.jmax, i);
    if (!l.jmax && f != nullptr) l.jmax = f->jmax;
  }
  return out;
}

std::optional<Error> check_limits_file(const Scenario& s, const Robot& robot) {
  const auto names = robot.joint_names();
  for (const auto& [name, limits] : s.profile.file_limits) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return Error{where(s, "profile.limits_file") + ": profile.limits_file: " + s.profile.limits_file + ":" +
                 std::to_string(limits.line) + ": joint '" + name + "' is not one of the robot's (" + list + ")"};
  }
  return std::nullopt;
}

std::vector<std::string> path_profiles() {
  std::vector<std::string> out;
  for (auto f : planners::kPathFamilies) out.push_back(planners::name(f));
  return out;
}

std::vector<double> jerk_squared_integral(const planners::JointTrajectory& traj) {
  // 5-point Gauss–Legendre nodes and weights on [-1, 1]
  static constexpr double x[5] = {0.0, 0.5384693101056831, -0.5384693101056831, 0.9061798459386640,
                                  -0.9061798459386640};
  static constexpr double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                                  0.2369268850561891};
  std::vector<double> out;
  for (const auto& axis : traj.axes()) {
    double sum = 0;
    for (const auto& seg : axis.segments()) {
      const double half = seg.duration / 2;
      for (int k = 0; k < 5; ++k) {
        const double j = seg.eval(half * (1 + x[k])).j;
        sum += half * w[k] * j * j;
      }
    }
    out.push_back(sum);
  }
  return out;
}

Result<std::optional<planners::Shaper>> scenario_shaper(const Scenario& s, const ProfileName& profile,
                                                        const ClosedLoopSummary* modes) {
  std::vector<ShaperSpec> specs = s.profile.shaper;
  if (profile.shaper) {
    if (specs.empty()) specs.push_back(ShaperSpec{std::nullopt, std::nullopt, 0.0, 0});  // the dominant mode
    for (auto& spec : specs) spec.type = profile.shaper;
  } else if (specs.empty() || !specs.front().type) {
    return std::optional<planners::Shaper>{};
  }
  std::optional<planners::Shaper> out;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ShaperSpec& spec = specs[i];
    std::string key = where(s, "profile.shaper") + ": profile.shaper";
    if (s.profile.shaper.size() > 1) {
      key += '[';
      key += std::to_string(i);
      key += ']';
    }
    double f = 0, zeta = 0;
    std::string target;
    if (spec.frequency_hz) {
      f = *spec.frequency_hz;
      zeta = spec.damping_ratio;
    } else {
      const int k = *spec.mode;
      const std::string name = k == 0 ? "the dominant mode" : "mode " + std::to_string(k);
      if (modes == nullptr || modes->goal.frequency.empty()) {
        return Error{key + ": " + name + ": the model has no closed-loop modes (a rigid robot): give frequency_hz"};
      }
      if (k == 0) {
        if (!modes->dominant_natural_frequency) return Error{key + ": no closed-loop mode moves the tool"};
        f = *modes->dominant_natural_frequency;
        zeta = *modes->dominant_damping_ratio;
      } else {
        if (static_cast<std::size_t>(k) > modes->goal.frequency.size()) {
          return Error{key + ".mode: " + std::to_string(k) + ": the model has " +
                       std::to_string(modes->goal.frequency.size()) + " closed-loop modes at the goal"};
        }
        f = modes->goal.natural_frequency[k - 1];
        zeta = modes->goal.damping_ratio[k - 1];
      }
      target = " (" + name + ": " + format_number(f) + " Hz, zeta " + format_number(zeta) + ")";
    }
    auto d = planners::design_shaper(*spec.type, f, zeta);
    if (!d) return Error{key + target + ": " + d.error().message};
    out = out ? planners::convolve(*out, *d) : std::move(d).value();
  }
  return out;
}

namespace {

// the plan of `profile` shaped as scenario_shaper says
Result<planners::JointTrajectory> shaped(const Scenario& s, planners::JointTrajectory traj, const ProfileName& name,
                                         const ClosedLoopSummary* modes) {
  auto shaper = scenario_shaper(s, name, modes);
  if (!shaper) return shaper.error();
  if (!*shaper) return traj;
  auto out = planners::shape(traj, **shaper);
  if (!out) return Error{where(s, "profile.shaper") + ": profile.shaper: " + out.error().message};
  return out;
}

}  // namespace

Result<planners::JointTrajectory> plan_topp_path(const Scenario& s, const Robot& robot, const planners::ViaPoints& via,
                                                 const std::vector<planners::Limits>& limits,
                                                 std::vector<double>* times) {
  auto path = planners::plan_cubic_spline(via);
  if (!path) return Error{where(s, "profile") + ": profile (topp: the cubic spline's path): " + path.error().message};
  auto loaded = robot.with_payload(s.payload.mass);
  if (!loaded) return Error{where(s, "payload") + ": payload: " + loaded.error().message};
  RobotPathDynamics dynamics(*loaded);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  planners::ToppLimits lim;
  const auto effort = loaded->effort_limits();
  for (std::size_t j = 0; j < limits.size(); ++j) {
    lim.vmax.push_back(limits[j].vmax.value_or(kInf));
    lim.amax.push_back(limits[j].amax.value_or(kInf));
    lim.torque.push_back(effort[static_cast<Eigen::Index>(j)] * s.profile.torque_fraction);
  }
  auto plan = planners::plan_topp(*path, lim,
                                  {planners::kDefaultToppGrid, planners::ToppDiscretization::interpolation, &dynamics});
  if (!plan) return Error{where(s, "profile") + ": profile (topp): " + plan.error().message};
  if (times != nullptr) {
    times->clear();
    for (double t : via.times) times->push_back(plan->time_at(t));
  }
  return std::move(plan->trajectory);
}

Result<PathPlan> plan_path(const Scenario& s, const Robot& robot, const std::string& profile,
                           const ClosedLoopSummary* modes) {
  auto name = parse_profile_name(profile);
  if (!name) return Error{where(s) + ": " + name.error().message};
  const auto family = planners::path_family_from_name(name->family);
  if (!family) {
    return Error{where(s, "profile.type") + ": profile.type: '" + profile +
                 "' is not a via-point profile (a path scenario takes " + planners::path_family_names(", ") + ")"};
  }
  const auto& joints = s.cartesian->joints;

  // the times: the bspline5 optimum under the limits
  const planners::TimeJerkWeights weights{s.profile.weight_time, s.profile.weight_jerk};
  const auto limits = scenario_limits(s, robot);
  auto optimum = planners::optimize_bspline5(joints, limits, weights);
  if (!optimum) return Error{where(s, "profile") + ": profile (bspline5 optimizer): " + optimum.error().message};
  if (s.profile.jerk_objective == "max") {
    // the paper's comparison: at the integral optimum's execution time, the least maximum jerk
    auto least = planners::optimize_bspline5_max_jerk(joints, limits, optimum->execution_time, {}, optimum->intervals);
    if (!least) return Error{where(s, "profile") + ": profile (bspline5 max-jerk optimizer): " + least.error().message};
    optimum = std::move(least);
  }
  const planners::ViaPoints via{optimum->times, joints};

  // the profile through the via points at those times (scurve: at its own)
  std::optional<planners::JointTrajectory> traj;
  std::vector<double> via_times = optimum->times;
  switch (*family) {
    case planners::PathFamily::bspline5: traj = optimum->trajectory; break;
    case planners::PathFamily::cubic_spline: {
      auto t = planners::plan_cubic_spline(via);
      if (!t) return Error{where(s, "profile") + ": profile (cubic_spline): " + t.error().message};
      traj = std::move(t).value();
      break;
    }
    case planners::PathFamily::scurve: {
      // the via states (q, v, a) of the bspline5 optimum, the time-optimal S-curve between them
      auto t = planners::plan_scurve_via(planners::via_states(optimum->trajectory, optimum->times), limits, &via_times);
      if (!t) return Error{where(s, "profile") + ": profile (scurve through the via points): " + t.error().message};
      traj = std::move(t).value();
      break;
    }
    case planners::PathFamily::topp: {
      auto t = plan_topp_path(s, robot, via, limits, &via_times);
      if (!t) return t.error();
      traj = std::move(t).value();
      break;
    }
    case planners::PathFamily::lspb: {
      const auto& h = optimum->intervals;
      std::vector<double> blends(joints.size());
      for (size_t k = 0; k < blends.size(); ++k) {
        const double before = k > 0 ? h[k - 1] : h[k], after = k < h.size() ? h[k] : h[k - 1];
        blends[k] = kLspbBlendFraction * std::min(before, after);
      }
      auto t = planners::plan_lspb(via, blends);
      if (!t) return Error{where(s, "profile") + ": profile (lspb): " + t.error().message};
      traj = std::move(t).value();
      break;
    }
  }

  auto shaped_traj = shaped(s, std::move(*traj), *name, modes);
  if (!shaped_traj) return shaped_traj.error();
  traj = std::move(shaped_traj).value();

  // the report: this profile's own peaks and jerk, the optimizer's figures
  PlannerSummary r;
  r.times = via_times;
  r.execution_time = traj->duration();
  r.jerk_integral = jerk_squared_integral(*traj);
  for (const auto& axis : traj->axes()) {
    const auto p = axis.peaks();
    r.peak_velocity.push_back(p.velocity);
    r.peak_acceleration.push_back(p.acceleration);
    r.peak_jerk.push_back(p.jerk);
  }
  const auto scan = planners::scan_singularities(planners::kUr5Dh, *traj, kManipulabilitySamples);
  r.min_manipulability = scan.min_manipulability;
  r.min_manipulability_time = scan.time;
  r.optimizer = {weights.time,        weights.jerk,           s.profile.jerk_objective, optimum->objective,
                 optimum->iterations, optimum->spline_solves, optimum->solve_time,      optimum->status};
  return PathPlan{std::move(*traj), std::move(optimum).value(), std::move(r)};
}

Result<planners::JointTrajectory> plan_samples_of(const Scenario& s, const Robot& robot) {
  if (!s.profile.samples) {
    return Error{where(s, "profile") +
                 ": profile.file: the samples profile needs a trajectory file (profile: {type: "
                 "samples, file: traj.csv})"};
  }
  const auto& file = *s.profile.samples;
  const auto names = robot.joint_names();
  if (file.joints != names) {
    std::string want, got;
    for (const auto& n : names) want += (want.empty() ? "" : ", ") + n;
    for (const auto& n : file.joints) got += (got.empty() ? "" : ", ") + n;
    return Error{where(s, "profile.file") + ": profile.file: " + s.profile.file + ": the columns name the joints " +
                 got + "; the robot's are " + want + " (q:NAME columns in the robot's order)"};
  }
  auto traj = planners::plan_samples(file.samples);
  if (!traj) return Error{where(s, "profile.file") + ": profile.file: " + s.profile.file + ": " + traj.error().message};
  return traj;
}

Result<planners::JointTrajectory> plan_scenario(const Scenario& s, const Robot& robot, const std::string& profile,
                                                const ClosedLoopSummary* modes) {
  if (s.cartesian) {
    auto plan = plan_path(s, robot, profile, modes);
    if (!plan) return plan.error();
    return std::move(plan->trajectory);
  }
  auto name = parse_profile_name(profile);
  if (!name) return Error{where(s) + ": " + name.error().message};
  if (name->family == kSamplesProfile) {
    auto traj = plan_samples_of(s, robot);
    if (!traj) return traj.error();
    return shaped(s, std::move(traj).value(), *name, modes);
  }
  const auto family = planners::family_from_name(name->family);
  if (!family) {
    const bool is_via = planners::path_family_from_name(name->family).has_value();
    return Error{where(s, "profile.type") + ": profile.type: '" + profile + "' is not a point-to-point profile (" +
                 planners::family_names() + ")" + (is_via ? "; via-point profiles need a `path:` block" : "")};
  }
  const auto limits = scenario_limits(s, robot);
  std::vector<planners::AxisRequest> axes(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    axes[i].q0 = s.start[i];
    axes[i].qf = s.goal[i];
    axes[i].limits = limits[i];
  }
  auto traj = planners::plan_synchronized(*family, axes, s.profile.duration);
  if (!traj) return Error{where(s, "profile") + ": profile (" + profile + "): " + traj.error().message};
  return shaped(s, std::move(traj).value(), *name, modes);
}

std::vector<planners::Peaks> reference_peaks(const planners::JointTrajectory& traj, const Scenario& s,
                                             const std::string& family) {
  std::vector<planners::Peaks> out;
  for (const auto& axis : traj.axes()) out.push_back(axis.peaks());
  if (family == kSamplesProfile && s.profile.samples) {
    // the file's own numbers where it gives them (the interpolant between samples adds its own
    // overshoot); no jerk: the file has none
    const auto& st = s.profile.samples->samples.states;
    for (std::size_t j = 0; j < out.size(); ++j) {
      out[j].jerk = 0;
      if (!st.v.empty()) {
        out[j].velocity = 0;
        for (const auto& row : st.v) out[j].velocity = std::max(out[j].velocity, std::abs(row[j]));
      }
      if (!st.a.empty()) {
        out[j].acceleration = 0;
        for (const auto& row : st.a) out[j].acceleration = std::max(out[j].acceleration, std::abs(row[j]));
      }
    }
  } else if (family == "trapezoidal" || family == "lspb" || family == "topp") {
    for (auto& p : out) p.jerk = 0;  // a family that takes no jerk limit is not held to one
  }
  return out;
}

std::string reference_over_limits(const std::vector<planners::Peaks>& peaks,
                                  const std::vector<planners::Limits>& limits, const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t j = 0; j < peaks.size() && j < limits.size(); ++j) {
    const auto& p = peaks[j];
    const std::tuple<const char*, double, std::optional<double>, const char*> checks[] = {
        {"velocity", p.velocity, limits[j].vmax, "vmax"},
        {"acceleration", p.acceleration, limits[j].amax, "amax"},
        {"jerk", p.jerk, limits[j].jmax, "jmax"}};
    for (const auto& [what, peak, limit, key] : checks) {
      if (!limit || !(peak > *limit * (1 + Verdict::kLimitTolerance))) continue;
      out += out.empty() ? "" : "; ";
      out += "joint " + std::to_string(j) + (j < names.size() ? " (" + names[j] + ")" : "") + " " + what + " " +
             format_value("%.4g", peak) + " > " + key + " " + format_value("%.4g", *limit);
    }
  }
  return out;
}

Verdict judge_run(const Summary& summary, const Scenario& s, const std::string& over_limits) {
  Verdict v;
  v.over_limits = over_limits;
  v.reference_over_limits = !over_limits.empty();
  v.saturated_time = summary.torque.saturated_time;
  v.saturated_fraction = summary.duration + s.hold > 0 ? v.saturated_time / (summary.duration + s.hold) : 0;
  v.torque_saturated = v.saturated_time > 0;
  v.not_settled = !summary.settling.settled;
  v.tool_error_bound = s.tool_error_bound;
  v.tracking_error = summary.tracking.tool_max > s.tool_error_bound;
  if (std::abs(s.controller.payload_mass - s.payload.mass) > 1e-12) {
    v.mismatch = "payload " + format_number(s.controller.payload_mass) + " kg believed, " +
                 format_number(s.payload.mass) + " kg carried";
  }
  if (const auto& pc = s.disturbances.payload_change) {
    if (std::abs(pc->mass - s.controller.payload_mass) > 1e-12) {
      v.mismatch += (v.mismatch.empty() ? "" : "; ");
      v.mismatch += "payload " + format_number(pc->mass) + " kg from " + format_number(pc->time) + " s, " +
                    format_number(s.controller.payload_mass) + " kg believed";
    }
  }
  v.model_mismatch = !v.mismatch.empty();
  const std::pair<bool, const char*> flags[] = {{v.torque_saturated, "torque_saturated"},
                                                {v.not_settled, "not_settled"},
                                                {v.tracking_error, "tracking_error"},
                                                {v.model_mismatch, "model_mismatch"},
                                                {v.reference_over_limits, "reference_over_limits"}};
  for (const auto& [raised, name] : flags) {
    if (raised) v.flags.emplace_back(name);
  }
  return v;
}

std::string robot_model_sha256(const Robot& robot) {
  // the compiled model's binary image (mj_saveModel into a buffer): every number the physics
  // and the metadata use, whatever files (URDF, MJCF, meshes, includes) it was built from
  mjModel* m = const_cast<mjModel*>(robot.model());  // mj_saveModel only reads it
  std::vector<char> buf(static_cast<std::size_t>(mj_sizeModel(m)));
  mj_saveModel(m, nullptr, buf.data(), static_cast<int>(buf.size()));
  return sha256_hex(std::string_view(buf.data(), buf.size()));
}

std::string run_inputs_sha256(const Scenario& s, const std::string& profile, const std::string& robot_sha256) {
  Sha256 h;
  h.field("trajsim run inputs 1");
  h.field(s.text);
  h.field(profile);
  h.field(robot_sha256);
  return h.hex();
}

Result<RunReport> run_scenario(const Scenario& s, const std::string& profile_override, const std::string& out_dir,
                               const RunOptions& options) {
  const std::string profile = profile_override.empty() ? s.profile.type : profile_override;

  // everything that can be wrong with the input, before anything is written
  auto robot = options.robot != nullptr ? Result<Robot>(*options.robot) : Robot::load(s.robot, s.tool);
  if (!robot) return Error{where(s, "robot") + ": robot: " + robot.error().message};
  std::vector<double> lower(robot->dof()), upper(robot->dof());
  for (int i = 0; i < robot->dof(); ++i) {
    lower[i] = robot->joints()[i].lower;
    upper[i] = robot->joints()[i].upper;
  }
  // a path scenario's robot first: its start and goal are the UR5 IK's
  if (s.cartesian) {
    if (auto e = check_path_against_robot(s, *robot, lower, upper)) return *e;
  }
  if (auto e = check_against_robot(s, robot->dof(), lower, upper)) return *e;
  if (auto e = check_limits_file(s, *robot)) return *e;
  // contacts (once the start and goal are checked): off where nothing can touch (the same
  // run, without mj_collision's work); with `self`, the links collide with each other,
  // adjacent ones excluded, and none may touch at the start or at the goal (the move would
  // begin or end in a collision)
  if (s.contacts == ContactMode::self) {
    auto set = robot->with_self_collision();
    if (!set) return Error{where(s, "contacts") + ": " + set.error().message};
    robot = std::move(set).value();
    for (const auto& [key, q] : {std::pair{"start", &s.start}, {"goal", &s.goal}}) {
      if (std::string t = robot->touching_at(*q); !t.empty()) {
        return Error{where(s, key) + ": " + key + ": with contacts: self, " + t + " there"};
      }
    }
  } else {
    const bool on = s.contacts == ContactMode::on ||
                    (s.contacts == ContactMode::automatic && robot->geoms_can_collide());
    auto set = robot->with_contacts(on);
    if (!set) return Error{where(s, "contacts") + ": contacts: " + set.error().message};
    robot = std::move(set).value();
  }
  // the compliance is the plant's and the controller's; the payload only the plant's
  auto compliant = apply_compliance(*robot, s.compliance, s.start, where(s));
  if (!compliant) return compliant.error();
  auto plant = compliant->with_payload(s.payload.mass);
  if (!plant) return Error{where(s, "payload") + ": payload: " + plant.error().message};
  RunDisturbances disturbances;
  std::optional<Robot> changed_plant;
  if (auto e = prepare_disturbances(s, *compliant, disturbances, changed_plant)) return *e;
  auto controller = make_controller(s.controller, *compliant);
  if (!controller) return Error{where(s) + ": " + controller.error().message};
  // the plant at rest at the goal (the settling target) and its vibration modes
  RestPose goal_rest(*plant);
  if (auto e = goal_rest.set(s.goal)) return Error{where(s, "goal") + ": goal: " + e->message};
  auto model = describe_model(*plant, s, goal_rest.deflection());
  if (!model) return Error{where(s) + ": " + model.error().message};
  if (auto e = check_timestep(s, *model)) return *e;
  if (!model->passive_joints.empty()) {
    auto closed = describe_closed_loop(*plant, *compliant, s);
    if (!closed) return Error{where(s) + ": closed-loop modes: " + closed.error().message};
    model->closed_loop = std::move(closed).value();
  }
  // the plan (after the modes: a shaper may be designed on one)
  const ClosedLoopSummary* modes = model->closed_loop ? &*model->closed_loop : nullptr;
  std::optional<PathPlan> path_plan;
  if (s.cartesian) {
    auto plan = plan_path(s, *robot, profile, modes);
    if (!plan) return plan.error();
    path_plan = std::move(plan).value();
  }
  auto traj = path_plan ? Result<planners::JointTrajectory>(path_plan->trajectory)
                        : plan_scenario(s, *robot, profile, modes);
  if (!traj) return traj.error();
  // a stop part-way: from disturbances.stop.time the reference brakes to rest where it is
  std::optional<DisturbanceSummary::Stop> stop;
  if (s.disturbances.stop) {
    auto stopped = stop_reference(s, *robot, profile, *traj);
    if (!stopped) return stopped.error();
    stop = stopped->summary;
    traj = std::move(stopped->trajectory);
    // the robot comes to rest where the stop leaves it: the settling target, and the modes
    // summary.json gives "at the goal", are there
    Scenario at_rest = s;
    at_rest.goal = stopped->rest;
    if (auto e = goal_rest.set(at_rest.goal)) return Error{where(s) + ": disturbances.stop: at rest: " + e->message};
    auto stopped_model = describe_model(*plant, at_rest, goal_rest.deflection());
    if (!stopped_model) return Error{where(s) + ": disturbances.stop: at rest: " + stopped_model.error().message};
    if (!stopped_model->passive_joints.empty()) {
      auto closed = describe_closed_loop(*plant, *compliant, at_rest);
      if (!closed) return Error{where(s) + ": disturbances.stop: closed-loop modes at rest: " + closed.error().message};
      stopped_model->closed_loop = std::move(closed).value();
    }
    model = std::move(stopped_model);
  }
  // the tracking metrics are sampled at the control period: a period near the move's length
  // leaves them a sample or two (a zero tracking error that measured nothing)
  const std::string move = format_value("%.4g", traj->duration());  // for the messages below
  if (s.control_period * kMinMoveSamples > traj->duration()) {
    return Error{where(s, "control_period") + ": control_period: " + format_number(s.control_period) +
                 " s gives fewer than " + std::to_string(kMinMoveSamples) + " control samples over the " + move +
                 " s move (" + profile + "); the tracking error would go unmeasured"};
  }
  // the shaper the plan used, for summary.json (the plan succeeded: so does this)
  std::optional<planners::Shaper> shaper;
  if (auto name = parse_profile_name(profile)) {
    if (auto sh = scenario_shaper(s, *name, modes)) shaper = std::move(sh).value();
  }
  if (changed_plant) {
    // a lighter payload raises the compliant plant's modes: the timestep must suit both
    RestPose changed_rest(*changed_plant);
    if (auto e = changed_rest.set(s.goal))
      return Error{where(s) + ": disturbances.payload_change: goal: " + e->message};
    auto changed_model = describe_model(*changed_plant, s, changed_rest.deflection());
    if (!changed_model) return Error{where(s) + ": disturbances.payload_change: " + changed_model.error().message};
    if (auto e = check_timestep(s, *changed_model)) return *e;
  }

  // the recording's size, before anything is written: against the cap and the free space
  {
    const double rows = std::floor((traj->duration() + s.hold) / s.control_period) + 2;
    const double bytes = rows * static_cast<double>(H5Recorder::row_bytes(
                                    robot->dof(), robot->dof(), static_cast<int>(robot->passive_joints().size())));
    const auto size_text = [](double b) {
      return b >= 1e9 ? format_value("%.3g GB", b / 1e9) : format_value("%.3g MB", b / 1e6);
    };
    const std::string what = where(s, "hold") + ": hold / control_period: " + format_number(s.hold) + " s after the " +
                             move + " s move, sampled every " + format_number(s.control_period) + " s, records " +
                             format_value("%.3g", rows) + " rows, about " + size_text(bytes) + " of run.h5";
    if (bytes > kMaxRunH5Bytes) return Error{what + "; a run writes at most " + size_text(kMaxRunH5Bytes)};
    // the nearest directory that exists: where the file system's free space is read
    std::error_code ec;
    fs::path at = fs::absolute(out_dir, ec);
    while (!at.empty() && !fs::is_directory(at, ec) && at.has_parent_path() && at.parent_path() != at) {
      at = at.parent_path();
    }
    const auto space = fs::space(at, ec);
    if (!ec && bytes > static_cast<double>(space.available)) {
      return Error{what + ", and only " + size_text(static_cast<double>(space.available)) + " are free on " +
                   at.string()};
    }
  }

  // the simulation's length in physics steps: a tiny timestep must not run for hours
  {
    const double steps = (traj->duration() + s.hold) / s.timestep;
    if (steps > kMaxPhysicsSteps) {
      return Error{where(s, "timestep") + ": timestep: " + format_number(s.timestep) + " s gives " +
                   format_value("%.3g", steps) + " physics steps (" + format_value("%.4g", traj->duration() + s.hold) +
                   " s simulated)" + "; a run takes at most " + format_number(kMaxPhysicsSteps) +
                   " (raise the timestep or shorten the hold)"};
    }
  }
  MetricsConfig mc;
  mc.joints = robot->dof();
  mc.effort_limits.resize(robot->dof());
  for (int i = 0; i < robot->dof(); ++i) mc.effort_limits[i] = robot->joints()[i].effort_limit;
  mc.duration = traj->duration();
  mc.hold = s.hold;
  mc.band = s.band;
  mc.tool_target = goal_rest.tool();
  mc.sample_period = s.control_period;
  auto metrics = MetricsAccumulator::create(mc);
  if (!metrics) return Error{where(s) + ": " + metrics.error().message};
  if (options.validate_only) return RunReport{};

  // outputs: one writer per directory
  std::error_code ec;
  const bool existed = fs::exists(out_dir, ec);
  fs::create_directories(out_dir, ec);
  if (ec) return Error{out_dir + ": cannot create the output directory (" + ec.message() + ")"};
  auto lock = DirectoryLock::acquire(out_dir);
  if (!lock) return lock.error();
  RunAttributes attrs;
  attrs.scenario = s.text;
  attrs.profile = profile;
  attrs.controller = (*controller)->name();
  attrs.gains = gains_text(s.controller);
  attrs.timestep = s.timestep;
  attrs.mujoco_version = mj_versionString();
  attrs.trajsim_version = kTrajsimVersion;
  attrs.joint_names = robot->joint_names();
  for (const auto& j : robot->joints()) attrs.joint_units.emplace_back(j.type == JointType::prismatic ? "m" : "rad");
  for (const auto& p : robot->passive_joints()) {
    attrs.passive_joint_names.push_back(p.name);
    attrs.passive_joint_units.emplace_back(p.type == JointType::prismatic ? "m" : "rad");
  }
  attrs.move_duration = traj->duration();
  H5RecorderOptions h5_options;
  h5_options.deflate_level = options.h5_deflate_level;
  auto recorder = H5Recorder::create((fs::path(out_dir) / "run.h5").string(), attrs, robot->dof(), robot->dof(),
                                     h5_options);
  if (!recorder) return recorder.error();

  // the run
  RunConfig rc;
  rc.timestep = s.timestep;
  rc.control_every = static_cast<int>(std::lround(s.control_period / s.timestep));
  rc.hold = s.hold;
  rc.cancel = options.cancel;
  rc.disturbances = disturbances;
  std::vector<SampleSink*> sinks = {&*metrics, recorder->get()};
  std::optional<PathDeviationAccumulator> deviation;
  std::optional<MeasuredJerkAccumulator> jerk;
  if (s.cartesian) {
    deviation.emplace(s.cartesian->glyph.curve, traj->duration(), s.control_period,
                      static_cast<int>(s.cartesian->glyph.via.size()));
    jerk.emplace(robot->dof(), traj->duration(), s.control_period);
    sinks.push_back(&*deviation);
    sinks.push_back(&*jerk);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const RunOutcome outcome = run_trajectory(*plant, *traj, **controller, rc, sinks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  RunReport report;
  if (outcome.cancelled) {
    // the recorder removes its temporary file; a directory made for this run goes too if empty
    recorder->reset();
    if (!existed) fs::remove(out_dir, ec);
    report.out_dir = out_dir;
    report.cancelled = true;
    return report;
  }
  report.out_dir = out_dir;
  report.simulated_s = outcome.end_time;
  report.wall_s = wall;
  SummaryHeader header{s.name, robot->name(), profile, (*controller)->name(), traj->duration()};
  report.summary = make_summary(header, metrics->finish(),
                                outcome.ok ? std::nullopt : std::optional<std::string>(outcome.error));
  report.summary.model = std::move(model).value();
  report.summary.joints = JointsSummary{attrs.joint_names, attrs.joint_units};
  if (!report.summary.model->passive_joints.empty()) {
    // the ringing of the hold window, named; the FFT's frequency, when it found none
    // (a slow approach carrying more power), is the ring-down's once the tool leaves the band
    if (auto ring = ring_down(metrics->hold_deviations(), s.control_period)) {
      report.summary.vibration = VibrationSummary{ring->frequency, ring->damping_ratio, ring->amplitude,
                                                  ring->amplitude_end, ring->decay_rate};
      SettlingMetrics& st = report.summary.settling;
      if (!st.frequency && st.peak_deviation > st.band) st.frequency = ring->frequency;
    }
  }
  if (deviation) report.summary.path = deviation->finish();
  if (path_plan) report.summary.planner = path_plan->report;
  if (shaper) {
    ShaperSummary& x = report.summary.shaper.emplace();
    for (const auto& i : shaper->impulses) {
      x.amplitude.push_back(i.amplitude);
      x.time.push_back(i.time);
    }
    x.duration = shaper->duration();
  }
  if (jerk) report.summary.measured_jerk = jerk->finish();
  if (s.disturbances.present) {
    report.summary.disturbances = describe_disturbances(s, *robot, disturbances, outcome);
    report.summary.disturbances->stop = stop;
  }
  {
    // the reference, and it against the limits
    const auto fam = parse_profile_name(profile);
    const std::string family = fam ? fam->family : profile;
    const auto peaks = reference_peaks(*traj, s, family);
    ReferenceSummary& rf = report.summary.reference.emplace();
    for (const auto& p : peaks) {
      rf.peak_velocity.push_back(p.velocity);
      rf.peak_acceleration.push_back(p.acceleration);
      rf.peak_jerk.push_back(p.jerk);
    }
    if (family == kSamplesProfile && s.profile.samples) {
      const auto& st = s.profile.samples->samples.states;
      rf.samples_file = fs::path(s.profile.file).filename().string();  // where the run is made does not show
      rf.samples = static_cast<int>(st.q.size());
      rf.interpolation = !st.a.empty()   ? "quintic Hermite (q, qd, qdd)"
                         : !st.v.empty() ? "cubic Hermite (q, qd)"
                                         : "clamped cubic spline (q)";
    }
    report.summary.verdict = judge_run(report.summary, s,
                                       reference_over_limits(peaks, scenario_limits(s, *robot), robot->joint_names()));
  }
  // the pair: run.h5 complete, then summary.json naming its bytes and digest, renamed as one unit
  auto h5 = (*recorder)->close();
  if (!h5) return h5.error();
  auto digest = file_sha256(h5->temp_path());
  if (!digest) return digest.error();
  report.summary.record = RunRecord{digest->bytes, digest->sha256,
                                    options.inputs_sha256.empty()
                                        ? run_inputs_sha256(s, profile, robot_model_sha256(*robot))
                                        : options.inputs_sha256};
  const std::string text = summary_text(report.summary) + "\n";
  AtomicPath summary_file((fs::path(out_dir) / "summary.json").string());
  if (auto e = write_temporary(summary_file, text)) return *e;
  if (auto e = commit_with_record(*h5, summary_file)) return *e;
  report.lock = std::make_shared<const DirectoryLock>(std::move(lock).value());
  return report;
}

}  // namespace trajsim::sim
