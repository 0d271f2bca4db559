#include "trajsim/sim/runner.hpp"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <mutex>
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

}  // namespace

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
  mjModel* stepping = mj_copyModel(nullptr, m);
  stepping->opt.timestep = config.timestep;
  stepping->opt.integrator = config.integrator;
  struct ModelGuard {
    mjModel* p;
    ~ModelGuard() { mj_deleteModel(p); }
  } guard{stepping};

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
  std::vector<planners::State> next;
  const double control_period = config.control_every * config.timestep;
  bool saturated[64];
  if (n > 64) throw std::logic_error("run_trajectory: more than 64 joints");
  const Reference reference{q_ref, qd_ref, qdd_ref, qdd_ff, control_period};
  const double t_end = traj.duration() + config.hold;
  const long total_steps = static_cast<long>(std::ceil(t_end / config.timestep - 1e-9));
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
      controller.compute(reference, q, qd, tau);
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
    if (last || !unrolled || state_is_bad()) {
      // the tool from the kinematics alone, then the library's own step
      if (control) {
        // kinematics on d itself: the step's forward pass recomputes them from the same qpos
        mj_kinematics(stepping, d);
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
