#include "trajsim/physics/runner.hpp"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <limits>
#include <mutex>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace trajsim::sim {
namespace {

// MuJoCo's warnings that end a run, with the reason they give
constexpr std::pair<int, const char*> kFatalWarnings[] = {
    {mjWARN_INERTIA, "singular inertia matrix"},
    {mjWARN_BADQPOS, "bad number in qpos (the simulation diverged)"},
    {mjWARN_BADQVEL, "bad number in qvel (the simulation diverged)"},
    {mjWARN_BADQACC, "bad number in qacc (instability: timestep too large or gains too high?)"},
    {mjWARN_BADCTRL, "bad number in ctrl (the controller produced NaN or inf)"},
    {mjWARN_CNSTRFULL, "too many constraints for the model's <size njmax> (constraints were dropped)"},
    {mjWARN_CONTACTFULL, "too many contacts for the model's <size nconmax> (contacts were dropped)"},
};

// MuJoCo prints warnings itself unless told otherwise; trajsim reports them as run errors
void quiet_warning(const char*) {}

std::string at_time(double t, const std::string& why) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "t = %.6g s: ", t);
  return buf + why;
}

// standard normal variates in pairs: Box–Muller on two 53-bit uniforms of a mt19937_64
// (the same on every standard library, unlike std::normal_distribution)
class GaussianPairs {
 public:
  explicit GaussianPairs(std::uint64_t seed) : gen_(seed) {}
  std::pair<double, double> next() {
    const double u1 = 1.0 - uniform();  // in (0, 1]: the log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    return {r * std::cos(a), r * std::sin(a)};
  }

 private:
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 gen_;
};

// first_step_at, capped past the run's end
long step_at(double t, double h, long total_steps) {
  return static_cast<long>(std::min(first_step_at(t, h), static_cast<double>(total_steps + 1)));
}

// a copy of the model carrying the run's timestep and integrator, deleted with the guard
struct ModelGuard {
  mjModel* p = nullptr;
  ~ModelGuard() { mj_deleteModel(p); }
};

mjModel* stepping_copy(const mjModel* m, const RunConfig& config, ModelGuard& guard) {
  guard.p = mj_copyModel(nullptr, m);
  guard.p->opt.timestep = config.timestep;
  guard.p->opt.integrator = config.integrator;
  return guard.p;
}

// the tool site's proper acceleration in its own frame, as MuJoCo's accelerometer sensor
// reads it (gravity included: at rest it points up, +9.81 m/s^2 along the world's z), from
// the forward pass's state and accelerations in d
Eigen::Vector3d tool_acceleration(const mjModel* m, mjData* d, int site) {
  mj_rnePostConstraint(m, d);
  mjtNum acc[6];  // rotational, linear
  mj_objectAcceleration(m, d, mjOBJ_SITE, site, acc, 1);
  return Eigen::Vector3d(acc[3], acc[4], acc[5]);
}

}  // namespace

double first_step_at(double t, double timestep) { return std::ceil(t / timestep - 1e-9); }

Eigen::Vector3d tool_of_state(const Robot& robot, mjData* scratch, const mjData* d) {
  const int nq = robot.model()->nq;
  std::copy(d->qpos, d->qpos + nq, scratch->qpos);
  mj_kinematics(robot.model(), scratch);
  return Eigen::Vector3d(scratch->site_xpos + 3 * robot.tool_site_id());
}

Eigen::Vector3d tool_position(const Robot& robot, mjData* scratch, std::span<const double> q) {
  const auto& joints = robot.joints();
  for (size_t i = 0; i < joints.size(); ++i) scratch->qpos[joints[i].qpos_adr] = q[i];
  mj_kinematics(robot.model(), scratch);
  return Eigen::Vector3d(scratch->site_xpos + 3 * robot.tool_site_id());
}

RunOutcome run_trajectory(const Robot& plant, const planners::JointTrajectory& traj, Controller& controller,
                          const RunConfig& config, std::span<SampleSink* const> sinks) {
  static std::once_flag quiet_once;
  std::call_once(quiet_once, [] { mju_user_warning = quiet_warning; });
  RunOutcome out;
  const mjModel* m = plant.model();
  const auto& joints = plant.joints();
  const size_t n = joints.size();
  if (traj.size() != n) throw std::logic_error("run_trajectory: trajectory and robot joint counts differ");

  // the run's own state, and a copy of the model carrying the run's timestep
  DataPtr data = plant.make_data();
  mjData* d = data.get();
  ModelGuard guard, changed_guard;
  mjModel* stepping = stepping_copy(m, config, guard);

  // start at rest on the trajectory's start: passive joints at their static deflection,
  // so a compliant robot starts in equilibrium instead of with a spurious transient
  std::vector<planners::State> ref;
  traj.at(0, ref);
  for (size_t i = 0; i < n; ++i) d->qpos[joints[i].qpos_adr] = ref[i].q;
  StaticEquilibrium plant_rest(plant);
  if (auto e = plant_rest.solve(d)) {
    out.ok = false;
    out.error = at_time(0, "at the start: " + e->message);
    return out;
  }
  // the tool position the reference implies: the tool at rest at q_ref (static sag included)
  RestPose reference_rest(plant);
  // a rigid robot's rest pose is a pure function of q_ref (no iteration to warm-start), so
  // an unchanged reference (the hold window) keeps the last one: same bits, no kinematics
  const bool rigid = plant.passive_joints().empty();
  bool have_rest = false;

  std::vector<double> q_ref(n), qd_ref(n), qdd_ref(n), qddd_ref(n), qdd_ff(n), q(n), qd(n), tau(n), last_q_ref(n);
  const auto& passive = plant.passive_joints();
  std::vector<double> deflection(passive.size());
  std::vector<planners::State> next;
  const double control_period = config.control_every * config.timestep;
  bool saturated[64];
  if (n > 64) throw std::logic_error("run_trajectory: more than 64 joints");
  const Reference reference{q_ref, qd_ref, qdd_ref, qdd_ff, control_period};
  const double t_end = traj.duration() + config.hold;
  const long total_steps = static_cast<long>(std::ceil(t_end / config.timestep - 1e-9));

  // disturbances: encoder noise, force pulses (steps [begin, end)), the step the payload changes
  const RunDisturbances& dist = config.disturbances;
  const bool noisy = !dist.position_noise.empty() || !dist.velocity_noise.empty();
  const std::vector<double> pos_std = dist.position_noise.empty() ? std::vector<double>(n) : dist.position_noise;
  const std::vector<double> vel_std = dist.velocity_noise.empty() ? std::vector<double>(n) : dist.velocity_noise;
  if (pos_std.size() != n || vel_std.size() != n) throw std::logic_error("run_trajectory: noise per joint expected");
  GaussianPairs noise(dist.seed);
  std::vector<double> q_read(n), qd_read(n);
  const std::span<const double> q_in = noisy ? q_read : q, qd_in = noisy ? qd_read : qd;
  const bool pulsed = !dist.impulses.empty();
  std::vector<std::pair<long, long>> pulse_steps;
  for (const auto& p : dist.impulses) {
    if (p.joint < 0 || p.joint >= static_cast<int>(n)) throw std::logic_error("run_trajectory: impulse joint");
    pulse_steps.emplace_back(step_at(p.time, config.timestep, total_steps),
                             step_at(p.time + p.duration, config.timestep, total_steps));
  }
  out.impulse_steps.assign(dist.impulses.size(), 0);
  long change_step = -1;
  mjModel* changed = nullptr;
  if (dist.changed_plant != nullptr) {
    const mjModel* c = dist.changed_plant->model();
    if (c->nq != m->nq || c->nv != m->nv || c->nu != m->nu || c->nbody != m->nbody) {
      throw std::logic_error("run_trajectory: the changed plant's structure differs");
    }
    changed = stepping_copy(c, config, changed_guard);
    change_step = step_at(dist.payload_time, config.timestep, total_steps);
  }
  // one fatal warning or non-finite position ends the run at time t
  auto trouble = [&](double t) {
    for (const auto& [w, why] : kFatalWarnings) {
      if (d->warning[w].number > 0) return at_time(t, std::string("MuJoCo warning: ") + why);
    }
    for (int i = 0; i < m->nq; ++i) {
      if (!std::isfinite(d->qpos[i])) return at_time(t, "non-finite joint position");
    }
    return std::string();
  };
  // mj_step, unrolled as MuJoCo 2.2.2 runs it (checks, forward, integrator; its timers
  // aside): the forward pass at the start of a step computes the kinematics of the
  // state the sample describes, so the sample's tool position is read from it instead of
  // recomputed. The same functions run on the same data in the same order, so the
  // trajectory is bit for bit that of mj_step. The last sample, other integrators and a
  // state the checks would reset take mj_kinematics on d (which the next forward pass
  // recomputes from the same qpos anyway) and mj_step itself.
  const bool unrolled = config.integrator == mjINT_EULER || config.integrator == mjINT_RK4;
  auto state_is_bad = [&] {
    for (int i = 0; i < m->nq; ++i) {
      if (mju_isBad(d->qpos[i])) return true;
    }
    for (int i = 0; i < m->nv; ++i) {
      if (mju_isBad(d->qvel[i])) return true;
    }
    return false;
  };
  Sample s;
  s.q_ref = q_ref;
  s.qd_ref = qd_ref;
  s.qdd_ref = qdd_ref;
  s.qddd_ref = qddd_ref;
  s.q = q;
  s.qd = qd;
  s.torque = tau;
  s.saturated = std::span<const bool>(saturated, n);
  s.deflection = deflection;
  auto emit = [&] {
    for (SampleSink* sink : sinks) sink->add(s);
    ++out.samples;
  };

  for (long k = 0; k <= total_steps; ++k) {
    const double t = k * config.timestep;
    // a control update: read the encoders, compute, clip, hold until the next one
    const bool control = k % config.control_every == 0;
    if (control) {
      if (config.cancel != nullptr && config.cancel->load(std::memory_order_relaxed)) {
        out.ok = false;
        out.cancelled = true;
        out.error = at_time(t, "interrupted");
        return out;
      }
      // the reference now and one control period ahead; the next update's "now" is this
      // one's "ahead", evaluated at the same time ((k + control_every) timestep) to the bit
      if (k == 0) {
        traj.at(t, ref);
      } else {
        std::swap(ref, next);
      }
      traj.at(static_cast<double>(k + config.control_every) * config.timestep, next);
      for (size_t i = 0; i < n; ++i) {
        qdd_ff[i] = (next[i].v - ref[i].v) / control_period;
        q_ref[i] = ref[i].q;
        qd_ref[i] = ref[i].v;
        qdd_ref[i] = ref[i].a;
        qddd_ref[i] = ref[i].j;
        q[i] = d->qpos[joints[i].qpos_adr];
        qd[i] = d->qvel[joints[i].dof_adr];
      }
      for (size_t p = 0; p < passive.size(); ++p) deflection[p] = d->qpos[passive[p].qpos_adr];
      if (noisy) {
        // what the encoders read: the true state plus white noise
        for (size_t i = 0; i < n; ++i) {
          const auto [zq, zqd] = noise.next();
          q_read[i] = pos_std[i] > 0 ? q[i] + pos_std[i] * zq : q[i];
          qd_read[i] = vel_std[i] > 0 ? qd[i] + vel_std[i] * zqd : qd[i];
        }
      }
      controller.compute(reference, q_in, qd_in, tau);
      for (size_t i = 0; i < n; ++i) {
        const double limit = joints[i].effort_limit;
        saturated[i] = std::abs(tau[i]) > limit;
        if (saturated[i]) tau[i] = std::copysign(limit, tau[i]);
        d->ctrl[joints[i].actuator_id] = tau[i];
      }
      // the sample of this instant: state before the step, torque applied from now on
      s.t = t;
      if (!(rigid && have_rest && q_ref == last_q_ref)) {
        if (auto e = reference_rest.set(q_ref)) {
          out.ok = false;
          out.error = at_time(t, "the reference pose: " + e->message);
          return out;
        }
        s.tool_ref = reference_rest.tool();
        last_q_ref = q_ref;
        have_rest = true;
      }
    }
    const bool last = k == total_steps;
    if (pulsed && !last) {
      // the force pulses acting on this step
      for (const auto& p : dist.impulses) d->qfrc_applied[joints[p.joint].dof_adr] = 0;
      for (size_t i = 0; i < dist.impulses.size(); ++i) {
        if (k < pulse_steps[i].first || k >= pulse_steps[i].second) continue;
        d->qfrc_applied[joints[dist.impulses[i].joint].dof_adr] += dist.impulses[i].torque;
        ++out.impulse_steps[i];
      }
    }
    if (k == change_step && !last) {
      // the payload changes: the same data steps on the changed model from here
      stepping = changed;
      out.payload_changed_at = t;
    }
    if (last || !unrolled || state_is_bad()) {
      // the tool from the kinematics alone, then the library's own step
      if (control) {
        // on d itself: the step's forward pass recomputes all of it from the same state. A
        // state the checks will reset has no acceleration to report
        if (state_is_bad()) {
          mj_kinematics(stepping, d);
          s.tool_acc.setConstant(std::numeric_limits<double>::quiet_NaN());
        } else {
          mj_forward(stepping, d);
          s.tool_acc = tool_acceleration(stepping, d, plant.tool_site_id());
        }
        s.tool = Eigen::Vector3d(d->site_xpos + 3 * plant.tool_site_id());
        emit();
      }
      if (last) break;
      mj_step(stepping, d);
    } else {
      // common to all integrators
      mj_checkPos(stepping, d);
      mj_checkVel(stepping, d);
      mj_forward(stepping, d);
      if (control) {
        s.tool = Eigen::Vector3d(d->site_xpos + 3 * plant.tool_site_id());
        s.tool_acc = tool_acceleration(stepping, d, plant.tool_site_id());
        emit();
      }
      mj_checkAcc(stepping, d);
      if (stepping->opt.enableflags & mjENBL_FWDINV) mj_compareFwdInv(stepping, d);
      // the selected integrator
      if (config.integrator == mjINT_RK4) {
        mj_RungeKutta(stepping, d, 4);
      } else {
        mj_Euler(stepping, d);
      }
    }
    ++out.steps;
    out.end_time = d->time;
    // numerical trouble is data: MuJoCo counts it in d->warning
    if (std::string why = trouble(d->time); !why.empty()) {
      out.ok = false;
      out.error = why;
      return out;
    }
  }
  return out;
}

}  // namespace trajsim::sim
