// The robots' path dynamics: the TOPP coefficients against mj_inverse and mj_fullM, the SCARA's
// quill (a straight path with constant inertia) against the closed-form bang-bang, and the
// torque along a UR5 plan where the torque limit binds: at the grid points and between them.
#include "trajsim/physics/path_dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "trajsim/planners/via_points.hpp"

namespace trajsim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string source_dir() {
  const char* env = std::getenv("TRAJSIM_SOURCE_DIR");
  return env != nullptr && *env != '\0' ? env : TRAJSIM_DEFAULT_SOURCE_DIR;
}

Robot load(const std::string& file) {
  auto r = Robot::load(source_dir() + "/" + file);
  EXPECT_TRUE(r) << r.error().message;
  return std::move(r).value();
}

// tau(q, q' sd, q' sdd + q'' sd^2) = a sdd + b sd^2 + c at random points (the velocity terms are
// quadratic: one evaluation at sd = 1 holds for every sd), and a = M(q) q' with M from mj_fullM
// (the composite-rigid-body mass matrix, armature included: another computation than RNE's).
// Rounding of three RNE passes on torques of up to ~100 N·m: 1e-9 relative to the largest term.
TEST(RobotPathDynamicsTest, CoefficientsAreTheInverseDynamics) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const char* file : {"models/ur5/ur5.urdf", "models/ur5/ur5_flex.urdf", "models/scara/scara.xml"}) {
    const Robot robot = load(file);
    auto payload = robot.with_payload(1.5);
    ASSERT_TRUE(payload);
    RobotPathDynamics dyn(*payload);
    const std::size_t n = dyn.size();
    ASSERT_EQ(n, static_cast<std::size_t>(robot.dof()));
    const mjModel* m = payload->model();
    DataPtr d = payload->make_data();
    std::vector<double> q(n), dq(n), ddq(n), a(n), b(n), c(n), qd(n), qdd(n), tau(n), full(m->nv * m->nv);
    for (int k = 0; k < 300; ++k) {
      for (std::size_t j = 0; j < n; ++j) {
        const auto& J = robot.joints()[j];
        q[j] = J.type == JointType::prismatic ? 0.1 + 0.1 * U(rng) : 2 * U(rng);
        dq[j] = U(rng);
        ddq[j] = 3 * U(rng);
      }
      dyn.coefficients(q.data(), dq.data(), ddq.data(), a.data(), b.data(), c.data());
      const double sd = 2 * std::abs(U(rng)), sdd = 5 * U(rng);
      for (std::size_t j = 0; j < n; ++j) {
        qd[j] = dq[j] * sd;
        qdd[j] = dq[j] * sdd + ddq[j] * sd * sd;
      }
      dyn.torque(q.data(), qd.data(), qdd.data(), tau.data());
      // M(q) from mj_fullM at q (passive joints at qpos0, as the dynamics hold them)
      std::copy(m->qpos0, m->qpos0 + m->nq, d->qpos);
      for (std::size_t j = 0; j < n; ++j) d->qpos[robot.joints()[j].qpos_adr] = q[j];
      mj_fwdPosition(m, d.get());
      mj_fullM(m, full.data(), d->qM);
      for (std::size_t j = 0; j < n; ++j) {
        const double scale = std::abs(a[j] * sdd) + std::abs(b[j] * sd * sd) + std::abs(c[j]) + 1;
        EXPECT_NEAR(tau[j], a[j] * sdd + b[j] * sd * sd + c[j], 1e-9 * scale) << file << " joint " << j;
        double Mq = 0;
        for (std::size_t i = 0; i < n; ++i)
          Mq += full[robot.joints()[j].dof_adr * m->nv + robot.joints()[i].dof_adr] * dq[i];
        EXPECT_NEAR(a[j], Mq, 1e-9 * (std::abs(Mq) + 1)) << file << " joint " << j;
      }
      if (HasFailure()) return;
    }
  }
}

// The SCARA's quill alone (models/scara/scara.xml): a slide along -z carrying the quill
// (1.2 kg) and the flange (0.3 kg), armature 1.0 kg: constant inertia M = 2.5 kg and the
// constant gravity load c = -1.5 * 9.81 N (the motor holds the weight up, against the axis);
// no Coriolis term, and nothing couples it to the vertical hinges. Moving down within |tau| <=
// 150 N (ctrlrange) and 1.1 m/s (velocity_limit:quill): A = (150 + 14.715) / 2.5, D = (150 -
// 14.715) / 2.5 m/s^2, and the closed-form trapezoid T = L / V + V / 2A + V / 2D for L = 0.15 m.
// TOPP on the model, off the grid, is within the second-order bound derived in
// tests/planners/topp_test.cpp: 0 <= T_grid - T <= (A + D) Delta^2 / (8 (V^2 - 2 max(A, D) Delta)^1.5).
TEST(RobotPathDynamicsTest, QuillIsTheClosedFormBangBang) {
  const Robot scara = load("models/scara/scara.xml");
  RobotPathDynamics dyn(scara);
  const double L = 0.15, M = 2.5, g = 1.5 * 9.81, V = 1.1;
  const double A = (150 + g) / M, D = (150 - g) / M;
  const double T = L / V + V / (2 * A) + V / (2 * D);
  // the path: the hinges at 0.3, 0.8, 0; the quill from 0.03 to 0.18 m, straight
  const std::vector<double> q0 = {0.3, 0.8, 0.03, 0.0}, slope = {0, 0, L, 0};
  planners::ViaPoints via{{0.0, 1.0}, {q0, q0}};
  via.points[1][2] += L;
  auto path = planners::plan_cubic_spline(via, slope, slope);
  ASSERT_TRUE(path);
  const auto v = scara.velocity_limits(), e = scara.effort_limits();
  const planners::ToppLimits lim{{v.begin(), v.end()}, {kInf, kInf, kInf, kInf}, {e.begin(), e.end()}};
  for (std::size_t N : {997, 3001}) {
    auto plan = planners::plan_topp(*path, lim, {N, planners::ToppDiscretization::interpolation, &dyn});
    ASSERT_TRUE(plan) << plan.error().message;
    const double delta = L / static_cast<double>(N);
    const double bound = (A + D) * delta * delta / (8 * std::pow(V * V - 2 * A * delta, 1.5));
    const double err = plan->trajectory.duration() - T;
    EXPECT_GE(err, -1e-12) << N;
    EXPECT_LE(err, bound + 1e-12) << N << ": T " << T << " bound " << bound;
  }
}

// The largest |tau_j| / limit_j of a plan, over (a) the grid: interval i's (u_i, x_i) at s_i and
// (u_i, x_i+1) at s_i+1, both of which the interpolation scheme constrains, and (b) `per` points
// inside every interval of the result (q(t), qd(t), qdd(t) of the trajectory itself), where
// nothing is constrained.
struct TorqueUse {
  double grid = 0, between = 0;
};
TorqueUse torque_use(RobotPathDynamics& dyn, const planners::JointTrajectory& path, const planners::ToppPlan& p,
                     const std::vector<double>& limit, int per) {
  const std::size_t n = dyn.size(), N = p.u.size();
  std::vector<double> q(n), qd(n), qdd(n), tau(n);
  TorqueUse use;
  const auto ratio = [&] {
    double r = 0;
    for (std::size_t j = 0; j < n; ++j) r = std::max(r, std::abs(tau[j]) / limit[j]);
    return r;
  };
  for (std::size_t i = 0; i < N; ++i) {
    for (int end = 0; end < 2; ++end) {
      const double s = p.s[i + end], x = p.x[i + end];
      for (std::size_t j = 0; j < n; ++j) {
        const auto st = planners::path_state(path.axis(j), s);
        q[j] = st.q;
        qd[j] = st.v * std::sqrt(x);
        qdd[j] = st.v * p.u[i] + st.a * x;
      }
      dyn.torque(q.data(), qd.data(), qdd.data(), tau.data());
      use.grid = std::max(use.grid, ratio());
    }
    for (int k = 1; k < per; ++k) {
      const double t = p.t[i] + (p.t[i + 1] - p.t[i]) * k / per;
      const auto st = p.trajectory.at(t);
      for (std::size_t j = 0; j < n; ++j) {
        q[j] = st[j].q;
        qd[j] = st[j].v;
        qdd[j] = st[j].a;
      }
      dyn.torque(q.data(), qd.data(), qdd.data(), tau.data());
      use.between = std::max(use.between, ratio());
    }
  }
  return use;
}

// A UR5 move where the torque limit binds (payload 5 kg, the shoulder and elbow swinging the
// arm out and back against gravity; vmax pi rad/s, no acceleration limit), interpolation scheme:
// the torque at the grid points reaches the limit and does not pass it (1e-9, rounding);
// between grid points it passes it by the discretization's error, of second order. Measured:
// the largest excess between grid points 1.56e-4 of the limit at N = 250, 8.8e-6 at N = 1000,
// 5.4e-7 at N = 4000 (17.7x and 16.5x less for 4x the grid; the duration 1.541467, 1.520476,
// 1.514997 s: first order). Asserted: at least 8x less for 4x the grid, below 3e-5 at N = 1000.
// (Collocation, for the record: 1.0e-1, 4.2e-2, 1.4e-2 between, and 2.2x the limit at the end of
// the first intervals, where the clamped spline's tangent q'(0) = 0 leaves u unbounded at s_0:
// why interpolation is the default.)
TEST(RobotPathDynamicsTest, TorqueBindsAtTheGridAndPassesItOnlyBetweenByTheDiscretization) {
  const Robot ur5 = load("models/ur5/ur5.urdf");
  auto loaded = ur5.with_payload(5.0);
  ASSERT_TRUE(loaded);
  RobotPathDynamics dyn(*loaded);
  planners::ViaPoints via;
  via.times = {0.0, 1.0, 2.0, 3.0};
  via.points = {{0.0, -1.57, 0.2, -1.57, -1.57, 0.0},
                {0.6, -0.4, -0.3, -1.2, -1.57, 0.4},
                {1.2, -1.2, 0.9, -1.9, -1.2, 0.8},
                {1.6, -0.2, 0.1, -1.4, -1.57, 1.0}};
  auto path = planners::plan_cubic_spline(via);
  ASSERT_TRUE(path);
  const auto e = loaded->effort_limits();
  const std::vector<double> limit(e.begin(), e.end());
  const planners::ToppLimits lim{std::vector<double>(6, M_PI), std::vector<double>(6, kInf), limit};
  std::vector<double> between;
  for (std::size_t N : {250, 1000, 4000}) {
    auto plan = planners::plan_topp(*path, lim, {N, planners::ToppDiscretization::interpolation, &dyn});
    ASSERT_TRUE(plan) << plan.error().message;
    const TorqueUse use = torque_use(dyn, *path, *plan, limit, 8);
    EXPECT_LE(use.grid, 1 + 1e-9) << N;
    EXPECT_GE(use.grid, 1 - 1e-9) << N << ": the torque limit does not bind";
    between.push_back(use.between - 1);
    RecordProperty("excess_between_N" + std::to_string(N), std::to_string(use.between - 1));
  }
  EXPECT_GT(between[0], 0);  // the discretization shows
  EXPECT_LT(between[1], between[0] / 8);
  EXPECT_LT(between[2], between[1] / 8);
  EXPECT_LT(between[1], 3e-5);
}

}  // namespace
}  // namespace trajsim::sim
