// Robot: loading, metadata, and the two shipped models checked against
// closed-form kinematics and hand-derived statics.
#include "trajsim/model/robot.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "support/test_env.hpp"

namespace trajsim::sim {
namespace {

using std::numbers::pi;

// closed-form products of a few rotations vs MuJoCo's, both in double: ~1e-15
// in practice; 1e-9 m leaves room for the quaternions MuJoCo normalizes
constexpr double kFkTol = 1e-9;
// rotation matrix entries, same reasoning
constexpr double kRotTol = 1e-9;
// gravity torques [N·m]: sums of a few products of published numbers
constexpr double kTorqueTol = 1e-9;
// sums of six masses [kg]
constexpr double kMassTol = 1e-12;

std::string source_dir() {
  const char* env = std::getenv("TRAJSIM_SOURCE_DIR");
  return env != nullptr && *env != '\0' ? env : TRAJSIM_DEFAULT_SOURCE_DIR;
}

std::string model_path(const std::string& rel) { return source_dir() + "/models/" + rel; }

// a loaded robot or a test failure naming the error
Robot load_or_fail(const std::string& path) {
  auto r = Robot::load(path);
  if (!r) ADD_FAILURE() << r.error().message;
  return std::move(r).value();
}

Eigen::Vector3d site_position(const mjData* d, int site) {
  return Eigen::Vector3d(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
}

Eigen::Matrix3d site_rotation(const mjData* d, int site) {
  // site_xmat is row-major
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
}

// ---------------------------------------------------------------- UR5

// UR's DH table for the UR5 (CB3), the same numbers as models/ur5/ur5.urdf
struct Dh {
  double d, a, alpha;
};
constexpr double kD1 = 0.089159, kA2 = -0.425, kA3 = -0.39225, kD4 = 0.10915, kD5 = 0.09465, kD6 = 0.0823;
constexpr std::array<Dh, 6> kUr5Dh = {{
    {kD1, 0.0, pi / 2},
    {0.0, kA2, 0.0},
    {0.0, kA3, 0.0},
    {kD4, 0.0, pi / 2},
    {kD5, 0.0, -pi / 2},
    {kD6, 0.0, 0.0},
}};
// link masses [kg], links 1..6
constexpr std::array<double, 6> kUr5Mass = {3.7, 8.393, 2.275, 1.219, 1.219, 0.1879};

// standard DH: T = prod_i Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), the flange frame in the base frame
Eigen::Isometry3d ur5_dh_fk(const Eigen::VectorXd& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    const Dh& p = kUr5Dh[i];
    t = t * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(p.a, 0.0, p.d) *
        Eigen::AngleAxisd(p.alpha, Eigen::Vector3d::UnitX());
  }
  return t;
}

class Ur5Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto r = Robot::load(model_path("ur5/ur5.urdf"));
    ASSERT_TRUE(r.ok()) << r.error().message;
    robot_ = new Robot(std::move(r).value());
  }
  static void TearDownTestSuite() {
    delete robot_;
    robot_ = nullptr;
  }
  static Robot* robot_;
};
Robot* Ur5Test::robot_ = nullptr;

TEST_F(Ur5Test, MetadataComesFromTheUrdf) {
  const Robot& r = *robot_;
  EXPECT_EQ(r.name(), "ur5");
  ASSERT_EQ(r.dof(), 6);
  EXPECT_EQ(r.joint_names(), (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                                       "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  // published limits: +-2 pi (elbow +-pi), pi rad/s, 150/150/150/28/28/28 N·m
  const std::array<double, 6> effort = {150, 150, 150, 28, 28, 28};
  for (int i = 0; i < 6; ++i) {
    const JointInfo& j = r.joints()[i];
    const double range = i == 2 ? pi : 2 * pi;
    EXPECT_EQ(j.type, JointType::revolute);
    EXPECT_DOUBLE_EQ(j.lower, -range) << j.name;
    EXPECT_DOUBLE_EQ(j.upper, range) << j.name;
    EXPECT_DOUBLE_EQ(j.velocity_limit, pi) << j.name;
    EXPECT_EQ(j.effort_limit, effort[i]) << j.name;
    EXPECT_EQ(j.actuator_id, i);
    EXPECT_EQ(j.qpos_adr, i);
    EXPECT_EQ(j.dof_adr, i);
  }
  EXPECT_EQ(r.effort_limits(), Eigen::Map<const Eigen::VectorXd>(effort.data(), 6));
  EXPECT_EQ(r.tool_site_name(), "tool");
  EXPECT_GE(r.tool_site_id(), 0);

  // the overlay's armature and damping: 0.306 / 1.0 (size 3), 0.102 / 0.2 (size 1)
  const mjModel* m = r.model();
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(m->dof_armature[i], i < 3 ? 0.306 : 0.102);
    EXPECT_DOUBLE_EQ(m->dof_damping[i], i < 3 ? 1.0 : 0.2);
  }
}

TEST_F(Ur5Test, ZeroPoseIsTheDhZeroPose) {
  // worked case: at q = 0 the DH product gives the flange at
  // (a2 + a3, -(d4 + d6), d1 - d5) = (-0.81725, -0.19145, -0.005491) m,
  // with x6 = x0, y6 = z0, z6 = -y0 (R = Rx(pi/2) Rx(pi/2) Rx(-pi/2) = Rx(pi/2))
  DataPtr d = robot_->make_data();
  const int s = robot_->tool_site_id();
  const Eigen::Vector3d expected(kA2 + kA3, -(kD4 + kD6), kD1 - kD5);
  EXPECT_LT((site_position(d.get(), s) - expected).norm(), kFkTol) << site_position(d.get(), s).transpose();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((site_rotation(d.get(), s) - r).cwiseAbs().maxCoeff(), kRotTol);
}

// the property test of the fixture, in a suite of its own (tools/properties.sh runs *Property.*)
class Ur5Property : public Ur5Test {};

TEST_F(Ur5Property, ToolSiteMatchesDhForwardKinematics) {
  // seeded random joint vectors within the limits; MuJoCo's site frame against the DH product
  const Robot& r = *robot_;
  DataPtr d = r.make_data();
  const mjModel* m = r.model();
  const int s = r.tool_site_id();
  std::mt19937_64 rng(testing::test_seed());
  const int cases = std::max(1000, testing::test_cases());
  double max_pos = 0.0, max_rot = 0.0;
  for (int c = 0; c < cases; ++c) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) {
      q[i] = std::uniform_real_distribution<double>(r.joints()[i].lower, r.joints()[i].upper)(rng);
      d->qpos[r.joints()[i].qpos_adr] = q[i];
    }
    mj_kinematics(m, d.get());
    const Eigen::Isometry3d t = ur5_dh_fk(q);
    const double e_pos = (site_position(d.get(), s) - t.translation()).norm();
    const double e_rot = (site_rotation(d.get(), s) - t.linear()).cwiseAbs().maxCoeff();
    max_pos = std::max(max_pos, e_pos);
    max_rot = std::max(max_rot, e_rot);
    ASSERT_LT(e_pos, kFkTol) << "case " << c << " q = " << q.transpose();
    ASSERT_LT(e_rot, kRotTol) << "case " << c << " q = " << q.transpose();
  }
  RecordProperty("max_position_error_m", std::to_string(max_pos));
  RecordProperty("max_rotation_error", std::to_string(max_rot));
  std::printf("UR5 DH vs MuJoCo over %d cases: max position error %.3g m, max rotation entry error %.3g\n", cases,
              max_pos, max_rot);
}

TEST_F(Ur5Test, GravityTorquesWithTheArmStretchedHorizontally) {
  // At q = 0 every link frame of ur5.urdf has its x axis along world x (only
  // Rx rotations), and the frames sit at (URDF joint origins):
  //   link 2 at the shoulder (0, 0, d1); link 3 at the elbow (a2, 0, d1);
  //   links 4, 5, 6 on the wrist, all at world x = a2 + a3.
  // World x of each centre of mass = frame x + the URDF inertial x:
  //   x2 = -0.2125, x3 = a2 - 0.24225 = -0.66725, x4 = x5 = x6 = a2 + a3 = -0.81725.
  // Joints 2 and 3 turn about world -y through x = 0 and x = a2. For an axis
  // u = (0, -1, 0) through p, gravity (0, 0, -m g) at c gives the generalized
  // force u · ((c - p) × F) = -m g (c_x - p_x); MuJoCo's qfrc_bias (qvel = 0)
  // is the torque that holds the arm, its negative: +g Σ m_i (x_i - p_x).
  // Joints 1 and 5 are vertical (no gravity torque); joints 4 and 6 are
  // horizontal through x = a2 + a3, where every centre beyond them lies: 0.
  constexpr double g = 9.81;
  constexpr double x2 = -0.2125, x3 = kA2 - 0.24225, x_wrist = kA2 + kA3;
  constexpr double m_wrist = kUr5Mass[3] + kUr5Mass[4] + kUr5Mass[5];
  const double tau2 = g * (kUr5Mass[1] * x2 + kUr5Mass[2] * x3 + m_wrist * x_wrist);
  const double tau3 = g * (kUr5Mass[2] * (x3 - kA2) + m_wrist * (x_wrist - kA2));

  DataPtr d = robot_->make_data();
  mju_zero(d->qpos, robot_->model()->nq);
  mju_zero(d->qvel, robot_->model()->nv);
  mj_forward(robot_->model(), d.get());
  const std::array<double, 6> expected = {0.0, tau2, tau3, 0.0, 0.0, 0.0};
  double max_error = 0.0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(d->qfrc_bias[i], expected[i], kTorqueTol) << robot_->joints()[i].name;
    max_error = std::max(max_error, std::abs(d->qfrc_bias[i] - expected[i]));
  }
  std::printf("UR5 gravity torques at q = 0: shoulder %.6f N·m, elbow %.6f N·m, max error %.3g N·m\n", tau2, tau3,
              max_error);
  // about -53.4 N·m at the shoulder, -15.5 N·m at the elbow
  EXPECT_NEAR(tau2, -53.44, 0.01);
  EXPECT_NEAR(tau3, -15.51, 0.01);
}

TEST_F(Ur5Test, TotalMassIsTheSumOfLinkMasses) {
  // the base is static and massless; links 1..6 carry the published masses
  double sum = 0.0;
  for (double mass : kUr5Mass) sum += mass;
  EXPECT_NEAR(mj_getTotalmass(robot_->model()), sum, kMassTol);
}

TEST_F(Ur5Test, RunsOwnTheirDataAndShareTheModel) {
  const Robot copy = *robot_;
  EXPECT_EQ(copy.model(), robot_->model());
  DataPtr a = robot_->make_data();
  DataPtr b = copy.make_data();
  ASSERT_NE(a.get(), b.get());
  a->qpos[1] = 0.5;
  mj_kinematics(robot_->model(), a.get());
  EXPECT_EQ(b->qpos[1], 0.0);
  const int s = robot_->tool_site_id();
  EXPECT_GT((site_position(a.get(), s) - site_position(b.get(), s)).norm(), 0.1);
}

// ---------------------------------------------------------------- SCARA

// models/scara/scara.xml: arm plane height, link lengths [m]
constexpr double kScaraD1 = 0.387, kScaraA1 = 0.325, kScaraA2 = 0.275;

TEST(ScaraTest, MetadataComesFromTheMjcf) {
  const Robot r = load_or_fail(model_path("scara/scara.xml"));
  EXPECT_EQ(r.name(), "scara");
  ASSERT_EQ(r.dof(), 4);
  EXPECT_EQ(r.joint_names(), (std::vector<std::string>{"shoulder", "elbow", "quill", "roll"}));
  EXPECT_EQ(r.joints()[2].type, JointType::prismatic);
  EXPECT_DOUBLE_EQ(r.joints()[0].upper, 105.0 * pi / 180.0);
  EXPECT_DOUBLE_EQ(r.joints()[1].lower, -157.5 * pi / 180.0);
  EXPECT_DOUBLE_EQ(r.joints()[2].lower, 0.0);
  EXPECT_DOUBLE_EQ(r.joints()[2].upper, 0.21);
  EXPECT_DOUBLE_EQ(r.joints()[0].velocity_limit, 386.0 * pi / 180.0);
  EXPECT_DOUBLE_EQ(r.joints()[2].velocity_limit, 1.1);
  EXPECT_EQ(r.effort_limits(), Eigen::Vector4d(80, 30, 150, 5));
}

TEST(ScaraProperty, ToolSiteMatchesClosedFormKinematics) {
  // x = a1 cos q1 + a2 cos(q1 + q2), y = a1 sin q1 + a2 sin(q1 + q2),
  // z = d1 - q3, R = Rz(q1 + q2 + q4) Rx(pi)
  const Robot r = load_or_fail(model_path("scara/scara.xml"));
  DataPtr d = r.make_data();
  const int s = r.tool_site_id();
  std::mt19937_64 rng(testing::test_seed() + 1);
  const int cases = std::max(1000, testing::test_cases());
  double max_pos = 0.0, max_rot = 0.0;
  for (int c = 0; c < cases; ++c) {
    Eigen::Vector4d q;
    for (int i = 0; i < 4; ++i) {
      q[i] = std::uniform_real_distribution<double>(r.joints()[i].lower, r.joints()[i].upper)(rng);
      d->qpos[r.joints()[i].qpos_adr] = q[i];
    }
    mj_kinematics(r.model(), d.get());
    const Eigen::Vector3d p(kScaraA1 * std::cos(q[0]) + kScaraA2 * std::cos(q[0] + q[1]),
                            kScaraA1 * std::sin(q[0]) + kScaraA2 * std::sin(q[0] + q[1]), kScaraD1 - q[2]);
    const Eigen::Matrix3d rot = (Eigen::AngleAxisd(q[0] + q[1] + q[3], Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pi, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    const double e_pos = (site_position(d.get(), s) - p).norm();
    const double e_rot = (site_rotation(d.get(), s) - rot).cwiseAbs().maxCoeff();
    max_pos = std::max(max_pos, e_pos);
    max_rot = std::max(max_rot, e_rot);
    ASSERT_LT(e_pos, kFkTol) << "case " << c << " q = " << q.transpose();
    ASSERT_LT(e_rot, kRotTol) << "case " << c << " q = " << q.transpose();
  }
  RecordProperty("max_position_error_m", std::to_string(max_pos));
  std::printf("SCARA closed form vs MuJoCo over %d cases: max position error %.3g m, max rotation entry error %.3g\n",
              cases, max_pos, max_rot);
}

TEST(ScaraTest, QuillCarriesTheWeightOfQuillAndFlange) {
  // the quill slides along -z: gravity pushes it along +q3 with (m_quill + m_flange) g
  // = (1.2 + 0.3) 9.81 = 14.715 N, so the holding force qfrc_bias is -14.715 N;
  // the three other axes are vertical and feel no gravity
  const Robot r = load_or_fail(model_path("scara/scara.xml"));
  DataPtr d = r.make_data();
  d->qpos[0] = 0.3;
  d->qpos[1] = -1.1;
  d->qpos[2] = 0.1;
  mj_forward(r.model(), d.get());
  EXPECT_NEAR(d->qfrc_bias[0], 0.0, kTorqueTol);
  EXPECT_NEAR(d->qfrc_bias[1], 0.0, kTorqueTol);
  EXPECT_NEAR(d->qfrc_bias[2], -(1.2 + 0.3) * 9.81, kTorqueTol);
  EXPECT_NEAR(d->qfrc_bias[3], 0.0, kTorqueTol);
}

// ---------------------------------------------------------------- loading errors

// a one-joint MJCF; the pieces the conventions check can be swapped out
std::string one_joint_mjcf(const std::string& actuator, const std::string& site = "<site name=\"tool\"/>",
                           const std::string& custom = "") {
  return "<mujoco model=\"one\"><worldbody><body name=\"b\"><joint name=\"j\" type=\"hinge\" axis=\"0 0 1\"/>"
         "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1 1 1\"/>" +
         site + "</body></worldbody><actuator>" + actuator + "</actuator>" + custom + "</mujoco>";
}

constexpr const char* kGoodMotor = "<motor name=\"j\" joint=\"j\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"-2 2\"/>";

TEST(ContactsTest, WhatCanTouchAndTheSwitch) {
  // the shipped robots: nothing can touch (URDF import: contype 1, conaffinity 0 on
  // collision geoms, 0/0 on visuals; the SCARA's geoms are contype 0)
  for (const char* m : {"ur5/ur5.urdf", "ur5/ur5_flex.urdf", "scara/scara.xml", "scara/scara_flex.xml",
                        "scara/scara_flexarm.xml", "validation/oscillator.xml"}) {
    const Robot r = load_or_fail(model_path(m));
    EXPECT_FALSE(r.geoms_can_collide()) << m;
    EXPECT_TRUE(r.contacts_enabled()) << m;  // MuJoCo's default until a run sets it
  }
  // a geom on the link that a floor can meet (floor conaffinity 1, link contype 1): a pair
  const std::string floor = "<geom name=\"floor\" type=\"plane\" size=\"1 1 0.1\" contype=\"0\" conaffinity=\"1\"/>";
  auto with_floor = [&](const std::string& link_geom) {
    std::string xml = one_joint_mjcf(kGoodMotor, "<site name=\"tool\"/>" + link_geom);
    xml.insert(xml.find("<worldbody>") + 11, floor);
    return Robot::from_mjcf_string(xml, "floor.xml");
  };
  auto touching = with_floor("<geom type=\"sphere\" size=\"0.1\" contype=\"1\" conaffinity=\"0\"/>");
  ASSERT_TRUE(touching) << touching.error().message;
  EXPECT_TRUE(touching->geoms_can_collide());
  // masks that never meet: no pair
  auto apart = with_floor("<geom type=\"sphere\" size=\"0.1\" contype=\"2\" conaffinity=\"2\"/>");
  ASSERT_TRUE(apart) << apart.error().message;
  EXPECT_FALSE(apart->geoms_can_collide());
  // the switch: a copy with mjDSBL_CONTACT set, the original untouched; back on again
  auto off = touching->with_contacts(false);
  ASSERT_TRUE(off);
  EXPECT_FALSE(off->contacts_enabled());
  EXPECT_NE(off->model()->opt.disableflags & mjDSBL_CONTACT, 0);
  EXPECT_TRUE(touching->contacts_enabled());
  EXPECT_NE(off->model(), touching->model());
  auto on = off->with_contacts(true);
  ASSERT_TRUE(on);
  EXPECT_TRUE(on->contacts_enabled());
  EXPECT_EQ(touching->with_contacts(true)->model(), touching->model());  // no copy when already so
}

TEST(ContactsTest, SelfCollisionMeetsEveryPairOfLinksButAdjacentOnes) {
  // contacts: self on the UR5 (rigid and flexible): two collision geoms meet exactly when
  // their bodies are not parent and child (MuJoCo's own filter passes the children of a body
  // welded to the world: the base and the shoulder would touch at any pose); the flexible
  // model's links are joined through rotor bodies without geoms
  for (const char* name : {"ur5/ur5.urdf", "ur5/ur5_flex.urdf"}) {
    const Robot r = load_or_fail(model_path(name));
    auto self = r.with_self_collision();
    ASSERT_TRUE(self) << self.error().message;
    const mjModel* m = self->model();
    EXPECT_EQ(m->opt.disableflags & mjDSBL_CONTACT, 0);
    EXPECT_NE(m, r.model());  // a copy; the original untouched
    EXPECT_FALSE(r.geoms_can_collide());
    int pairs = 0, meeting = 0;
    for (int a = 0; a < m->ngeom; ++a) {
      for (int b = a + 1; b < m->ngeom; ++b) {
        const int ba = m->geom_bodyid[a], bb = m->geom_bodyid[b];
        if (ba == bb || (m->geom_contype[a] == 0 && m->geom_conaffinity[a] == 0) ||
            (m->geom_contype[b] == 0 && m->geom_conaffinity[b] == 0)) {
          continue;
        }
        ++pairs;
        // adjacent: one is the other's nearest ancestor with collision geoms (the flexible
        // model's rotor bodies between links have none)
        auto has_geoms = [&](int body) {
          for (int g = 0; g < m->ngeom; ++g) {
            if (m->geom_bodyid[g] == body && (m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0)) return true;
          }
          return false;
        };
        auto link_parent = [&](int body) {
          int p = m->body_parentid[body];
          while (p > 0 && !has_geoms(p)) p = m->body_parentid[p];
          return p;
        };
        const bool adjacent = link_parent(ba) == bb || link_parent(bb) == ba;
        const bool meet = (m->geom_contype[a] & m->geom_conaffinity[b]) ||
                          (m->geom_contype[b] & m->geom_conaffinity[a]);
        meeting += meet;
        EXPECT_EQ(meet, !adjacent) << name << ": " << mj_id2name(m, mjOBJ_BODY, ba) << " / "
                                   << mj_id2name(m, mjOBJ_BODY, bb);
      }
    }
    EXPECT_GT(meeting, 0) << name;
    EXPECT_LT(meeting, pairs) << name;
    // stretched out nothing touches; the elbow folded at 3 rad lays the wrist on the upper arm
    EXPECT_EQ(self->touching_at(std::vector<double>(6, 0.0)), "") << name;
    const std::string folded = self->touching_at({0, -1.5708, 3.0, 0, 0, 0});
    EXPECT_NE(folded.find("upper_arm_link and wrist_"), std::string::npos) << name << ": " << folded;
  }
}

TEST(PassiveJointsTest, FlexibleModelsListTheirSpringsAndRigidOnesNone) {
  EXPECT_TRUE(load_or_fail(model_path("scara/scara.xml")).passive_joints().empty());
  const Robot flex = load_or_fail(model_path("scara/scara_flex.xml"));
  ASSERT_EQ(flex.passive_joints().size(), 2u);
  const auto& s = flex.passive_joints()[0];
  EXPECT_EQ(s.name, "shoulder_spring");
  EXPECT_EQ(s.type, JointType::revolute);
  EXPECT_EQ(s.stiffness, 25000.0);
  EXPECT_EQ(s.damping, 15.0);
  EXPECT_EQ(flex.model()->jnt_qposadr[s.joint_id], s.qpos_adr);
  EXPECT_EQ(flex.passive_joints()[1].name, "elbow_spring");
  // the motors are the controlled joints, in actuator order, as in scara.xml
  EXPECT_EQ(flex.joint_names(), (std::vector<std::string>{"shoulder", "elbow", "quill", "roll"}));
  const Robot osc = load_or_fail(model_path("validation/oscillator.xml"));
  ASSERT_EQ(osc.passive_joints().size(), 1u);
  EXPECT_EQ(osc.passive_joints()[0].type, JointType::prismatic);
}

TEST(PassiveJointsTest, WithPassiveParametersEditsACopy) {
  const Robot flex = load_or_fail(model_path("scara/scara_flex.xml"));
  auto soft = flex.with_passive_parameters({1000, 2000}, {1, 2});
  ASSERT_TRUE(soft) << soft.error().message;
  EXPECT_EQ(soft->passive_joints()[1].stiffness, 2000.0);
  EXPECT_EQ(soft->model()->jnt_stiffness[soft->passive_joints()[1].joint_id], 2000.0);
  EXPECT_EQ(soft->model()->dof_damping[soft->passive_joints()[0].dof_adr], 1.0);
  EXPECT_EQ(flex.model()->jnt_stiffness[flex.passive_joints()[1].joint_id], 8000.0) << "the original is untouched";
  EXPECT_EQ(flex.with_passive_parameters({1}, {1, 2}).error().message,
            "scara_flex: 1 stiffness and 2 damping values for 2 passive joints");
  EXPECT_EQ(flex.with_passive_parameters({1, -1}, {1, 2}).error().message,
            "passive joint 'elbow_spring' stiffness = -1: must be a finite number >= 0");
}

TEST(RobotLoadTest, AcceptsAConventionalMjcfString) {
  auto r = Robot::from_mjcf_string(one_joint_mjcf(kGoodMotor, "<site name=\"tool\"/>",
                                                  "<custom><numeric name=\"velocity_limit:j\" data=\"4\"/></custom>"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->name(), "one");
  EXPECT_EQ(r->joints()[0].effort_limit, 2.0);
  EXPECT_EQ(r->joints()[0].velocity_limit, 4.0);
  // hinge without limits: unbounded
  EXPECT_EQ(r->joints()[0].lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(r->joints()[0].upper, std::numeric_limits<double>::infinity());
}

TEST(RobotLoadTest, ActuatorsAreFoundByTheirJointWhateverTheirNameOrOrder) {
  // two joints, their motors named otherwise and listed in the other order
  const std::string xml =
      "<mujoco model=\"two\"><worldbody><body name=\"a\"><joint name=\"ja\" axis=\"0 0 1\"/>"
      "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1 1 1\"/><body name=\"b\" pos=\"1 0 0\">"
      "<joint name=\"jb\" axis=\"0 0 1\"/><inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1 1 1\"/>"
      "<site name=\"flange\"/></body></body></worldbody><actuator>"
      "<motor name=\"motor_b\" joint=\"jb\" ctrllimited=\"true\" ctrlrange=\"-3 3\"/>"
      "<motor name=\"motor_a\" joint=\"ja\" ctrllimited=\"true\" ctrlrange=\"-7 7\"/></actuator></mujoco>";
  auto r = Robot::from_mjcf_string(xml, "two.xml", "flange");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->dof(), 2);
  // model order, each with its own actuator and limit
  EXPECT_EQ(r->joints()[0].name, "ja");
  EXPECT_EQ(r->joints()[0].actuator_id, 1);
  EXPECT_EQ(r->joints()[0].effort_limit, 7.0);
  EXPECT_EQ(r->joints()[1].name, "jb");
  EXPECT_EQ(r->joints()[1].actuator_id, 0);
  EXPECT_EQ(r->joints()[1].effort_limit, 3.0);
  EXPECT_EQ(r->tool_site_name(), "flange");
  EXPECT_EQ(r->tool_site_id(), 0);
  // the default tool site is not there: the error names the sites there are
  auto t = Robot::from_mjcf_string(xml, "two.xml");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("no site named 'tool' for the tool. Fix: name the tool site with the scenario's "
                                   "`tool:` key (this model's sites: 'flange')"),
            std::string::npos)
      << t.error().message;
}

TEST(RobotLoadTest, NonexistentFileIsAnError) {
  auto r = Robot::load("/nonexistent/robot.urdf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/robot.urdf: no such file");
}

TEST(RobotLoadTest, DirectoryOrUnknownExtensionIsAnError) {
  // a directory, then a file of a kind we do not read
  auto r = Robot::load(model_path("ur5"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("not a regular file"), std::string::npos) << r.error().message;
  auto t = Robot::load(source_dir() + "/tests/sim/CMakeLists.txt");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("unknown file extension '.txt'"), std::string::npos) << t.error().message;
}

TEST(RobotLoadTest, MalformedMjcfIsAnErrorOnOneLine) {
  auto r = Robot::from_mjcf_string("<mujoco><worldbody><body></worldbody></mujoco>", "broken.xml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("broken.xml: ", 0), 0u) << r.error().message;
  EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << r.error().message;
}

TEST(RobotLoadTest, ConventionViolationsAreErrors) {
  struct Case {
    std::string xml, expected;
  };
  const std::vector<Case> cases = {
      {one_joint_mjcf(kGoodMotor, ""), "no site named 'tool'"},
      {one_joint_mjcf(""), "no actuators"},
      {one_joint_mjcf("<motor name=\"j\" joint=\"j\" gear=\"10\"/>"), "gear 10 and gain 1 scale the command"},
      {one_joint_mjcf("<position name=\"j\" joint=\"j\" kp=\"10\"/>"), "a position servo"},
      {one_joint_mjcf("<motor name=\"j\" joint=\"j\" ctrllimited=\"true\" ctrlrange=\"-1 2\"/>"),
       "ctrlrange [-1, 2] is not symmetric"},
      {one_joint_mjcf(kGoodMotor, "<site name=\"tool\"/>",
                      "<custom><numeric name=\"velocity_limit:k\" data=\"1\"/></custom>"),
       "'k' is not a controlled joint"},
      {one_joint_mjcf(kGoodMotor, "<site name=\"tool\"/>",
                      "<custom><numeric name=\"velocity_limit:j\" data=\"-1\"/></custom>"),
       "must be one number > 0"},
  };
  for (const Case& c : cases) {
    auto r = Robot::from_mjcf_string(c.xml, "case.xml");
    ASSERT_FALSE(r.ok()) << c.expected;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
    EXPECT_EQ(r.error().message.rfind("case.xml: ", 0), 0u) << r.error().message;
  }
}

}  // namespace
}  // namespace trajsim::sim
