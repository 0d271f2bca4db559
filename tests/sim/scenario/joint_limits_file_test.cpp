// MoveIt joint_limits.yaml: the limits it states (and only those with has_*_limits: true), the
// keys it may carry that trajsim leaves alone, and every rule's error.
#include "trajsim/scenario/joint_limits_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "trajsim/scenario/scenario.hpp"

namespace trajsim::sim {
namespace {

std::string error_of(const std::string& yaml) {
  auto r = parse_moveit_joint_limits(yaml, "joint_limits.yaml");
  return r ? "(no error)" : r.error().message;
}

TEST(JointLimitsFileTest, TheMaximaMoveItPlansWithin) {
  // moveit_setup_assistant's file, as generated (scaling factors, position and effort keys)
  const std::string yaml =
      "default_velocity_scaling_factor: 0.1\n"
      "default_acceleration_scaling_factor: 0.1\n"
      "joint_limits:\n"
      "  shoulder_pan_joint:\n"
      "    has_velocity_limits: true\n"
      "    max_velocity: 3.15\n"
      "    has_acceleration_limits: false\n"
      "    max_acceleration: 0\n"
      "    has_effort_limits: true\n"
      "    max_effort: 150\n"
      "  elbow_joint:\n"
      "    has_velocity_limits: true\n"
      "    max_velocity: 3.15\n"
      "    has_acceleration_limits: true\n"
      "    max_acceleration: 5.0\n"
      "    has_jerk_limits: true\n"
      "    max_jerk: 50\n";
  auto l = parse_moveit_joint_limits(yaml, "joint_limits.yaml");
  ASSERT_TRUE(l) << l.error().message;
  ASSERT_EQ(l->size(), 2u);
  const auto& pan = l->at("shoulder_pan_joint");
  EXPECT_EQ(pan.vmax, 3.15);
  EXPECT_FALSE(pan.amax);  // has_acceleration_limits: false: its 0 is no limit
  EXPECT_FALSE(pan.jmax);
  EXPECT_EQ(pan.line, 4);
  const auto& elbow = l->at("elbow_joint");
  EXPECT_EQ(elbow.amax, 5.0);
  EXPECT_EQ(elbow.jmax, 50.0);
}

TEST(JointLimitsFileTest, ErrorsNameTheLineAndTheKey) {
  EXPECT_EQ(error_of("default_velocity_scaling_factor: 0.1\n"),
            "joint_limits.yaml:1: joint_limits: missing (one entry per joint)");
  EXPECT_EQ(error_of("joint_limits: [a]\n"), "joint_limits.yaml:1: joint_limits: expected a mapping of joint names");
  EXPECT_EQ(error_of("joint_limits:\n  a: 3\n"),
            "joint_limits.yaml:2: joint_limits.a: expected a mapping (has_velocity_limits, max_velocity, ...)");
  EXPECT_EQ(error_of("joint_limits:\n  a: {has_velocity_limits: yes please}\n"),
            "joint_limits.yaml:2: joint_limits.a.has_velocity_limits: expected true or false, got 'yes please'");
  EXPECT_EQ(error_of("joint_limits:\n  a: {has_velocity_limits: true}\n"),
            "joint_limits.yaml:2: joint_limits.a.max_velocity: missing (has_velocity_limits is true)");
  EXPECT_EQ(error_of("joint_limits:\n  a: {has_acceleration_limits: true, max_acceleration: 0}\n"),
            "joint_limits.yaml:2: joint_limits.a.max_acceleration: 0 must be positive");
  EXPECT_EQ(error_of("joint_limits:\n  a: {has_velocity_limits: true, max_velocity: 1}\n  a: {}\n"),
            "joint_limits.yaml:3: joint_limits.a: duplicate joint");
  EXPECT_EQ(error_of("joint_limits: {\n"), "joint_limits.yaml:2: malformed YAML: end of map flow not found");
}

// a scenario's profile.limits_file, resolved against its directory
TEST(JointLimitsFileTest, AScenarioReadsItsLimitsFile) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "trajsim_limits_file";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "joint_limits.yaml") << "joint_limits:\n  a: {has_velocity_limits: true, max_velocity: 2}\n";
  const std::string base = "robot: r.xml\nstart: [0]\ngoal: [1]\ncontroller: {kp: 1, kd: 1}\n";
  auto s = parse_scenario(base + "profile: {type: quintic, limits_file: joint_limits.yaml}\n", "s.yaml", dir.string());
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->profile.limits_file, (dir / "joint_limits.yaml").string());
  EXPECT_EQ(s->profile.file_limits.at("a").vmax, 2.0);
  auto bad = parse_scenario(base + "profile: {type: quintic, limits_file: none.yaml}\n", "s.yaml", dir.string());
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message.rfind("s.yaml:5: profile.limits_file: " + (dir / "none.yaml").string(), 0), 0u)
      << bad.error().message;
}

}  // namespace
}  // namespace trajsim::sim
