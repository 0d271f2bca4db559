// Cartesian path -> joint via points: the IK round trip of every via point, the branch
// chosen from start_near, and errors that name the point's key and line.
#include "trajsim/scenario/cartesian_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "trajsim/planners/kinematics.hpp"
#include "trajsim/planners/ur5_ik.hpp"

namespace trajsim::sim {
namespace {

// the closed-form IK is exact to rounding (the planners' IK tests hold it to 1e-9 as well)
constexpr double kIkTol = 1e-9;

PathSpec omega_spec() {
  // the numbers of scenarios/omega_ur5.yaml
  PathSpec p;
  p.present = true;
  p.line = 14;
  OmegaSpec o;
  o.centre = {-0.45, -0.11, 0.30};
  o.plane = "xy";
  o.size = 0.20;
  o.arc_spacing = 0.02;
  o.line_spacing = 0.05;
  p.omega = o;
  p.omega_line = 15;
  p.orientation = Eigen::Vector3d(1, 1, 0).normalized() * std::numbers::pi;
  p.start_near = {0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0};
  return p;
}

TEST(CartesianPathTest, IkRoundTripOfEveryViaPoint) {
  const PathSpec spec = omega_spec();
  const CartesianPath path = resolve_path(spec, "omega.yaml").value();
  ASSERT_EQ(path.joints.size(), 33u);
  ASSERT_EQ(path.poses.size(), 33u);
  // the fixed orientation: pi about (1, 1, 0)/sqrt 2 maps x to y, y to x, z to -z (flange down)
  const Eigen::Matrix3d expected_r = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  for (size_t k = 0; k < path.joints.size(); ++k) {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(path.joints[k].data(), 6);
    const Eigen::Isometry3d fk = planners::forward_kinematics(planners::kUr5Dh, q);
    EXPECT_LT((fk.translation() - path.glyph.via[k]).norm(), kIkTol) << "via point " << k;
    EXPECT_LT((fk.linear() - expected_r).norm(), kIkTol) << "via point " << k;
  }
  // branch continuity: neighbouring via points 2 cm apart move no joint by more than a few degrees
  for (size_t k = 1; k < path.joints.size(); ++k) {
    for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(path.joints[k][i] - path.joints[k - 1][i]), 0.2) << k << " " << i;
  }
}

TEST(CartesianPathTest, FirstPointTakesTheSolutionNearestStartNear) {
  const PathSpec spec = omega_spec();
  const CartesianPath path = resolve_path(spec, "omega.yaml").value();
  auto all = planners::ur5_ik(path.poses.front()).value();
  ASSERT_EQ(all.solutions.size(), 8u);  // a generic pose
  // the chosen one: the smallest largest-joint difference (each joint to the nearest turn)
  auto distance = [&](const std::vector<double>& q) {
    double d = 0;
    for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(planners::wrap_angle(q[i] - spec.start_near[i])));
    return d;
  };
  const double chosen = distance(path.joints.front());
  for (const auto& s : all.solutions) EXPECT_LE(chosen, distance({s.q.data(), s.q.data() + 6}) + 1e-12);
  // the branch of start_near: elbow (sign of sin q3) and wrist (sign of sin q5) as there
  EXPECT_GT(std::sin(path.joints.front()[2]), 0);
  EXPECT_LT(std::sin(path.joints.front()[4]), 0);
  EXPECT_LT(chosen, 1.0);  // the first via point's tool is 0.24 m from start_near's: 0.56 rad measured
  // start_near set to another solution picks exactly that one
  for (const auto& sol : all.solutions) {
    PathSpec other = spec;
    for (int i = 0; i < 6; ++i) other.start_near[i] = sol.q[i];
    auto r = resolve_path(other, "omega.yaml");
    if (!r) continue;  // that branch may meet a singularity or a switch later along the path
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(r->joints.front()[i], sol.q[i], kIkTol);
  }
}

TEST(CartesianPathTest, UnreachablePointNamesItsKeyAndLine) {
  PathSpec p = omega_spec();
  p.omega.reset();
  p.points = {{-0.45, -0.11, 0.30}, {-0.40, -0.11, 0.30}, {2.0, 0.0, 0.3}};
  p.point_lines = {20, 21, 22};
  auto r = resolve_path(p, "bad.yaml");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("bad.yaml:22: path.points[2]: (2.0000, 0.0000, 0.3000) m: pose: the wrist", 0), 0u)
      << r.error().message;
  EXPECT_NE(r.error().message.find("beyond the reach"), std::string::npos) << r.error().message;
}

TEST(CartesianPathTest, OmegaOutOfReachNamesTheViaPoint) {
  PathSpec p = omega_spec();
  p.omega->size = 1.2;  // 1.2 m tall: its top is far beyond the UR5's 0.85 m reach (2 m would need more via points
                        // than a path may have)
  auto r = resolve_path(p, "big.yaml");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("big.yaml:15: path.omega: via point ", 0), 0u) << r.error().message;
  EXPECT_NE(r.error().message.find(" m: pose: "), std::string::npos) << r.error().message;
}

TEST(CartesianPathTest, BranchSwitchNamesTheViaPoint) {
  PathSpec p = omega_spec();
  p.max_joint_step = 1e-3;  // 1 mrad: the 33 mm foot step needs more
  auto r = resolve_path(p, "tight.yaml");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("tight.yaml:15: path.omega: via point 1 at (", 0), 0u) << r.error().message;
  EXPECT_NE(r.error().message.find("branch switch: joint "), std::string::npos) << r.error().message;
}

TEST(CartesianPathTest, BadGlyphNamesTheKey) {
  PathSpec p = omega_spec();
  p.omega->line_spacing = -0.1;
  EXPECT_EQ(resolve_path(p, "g.yaml").error().message,
            "g.yaml:15: path.omega.line_spacing = -0.1: must be a positive finite number");
}

}  // namespace
}  // namespace trajsim::sim
