// Trajectory files (the samples profile): the CSV's columns and rows, every rule's error, and a
// scenario taking its move from the file.
#include "trajsim/scenario/samples_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "trajsim/scenario/scenario.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& csv) {
  auto s = parse_samples_csv(csv, "traj.csv");
  return s ? "(no error)" : s.error().message;
}

TEST(SamplesFileTest, PositionsVelocitiesAndAccelerationsByJoint) {
  const std::string csv =
      "# written by another planner\n"
      "t, q:a, q:b, qd:a, qd:b, qdd:a, qdd:b\n"
      "\n"
      "0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0\r\n"
      "1.0, 0.2, 1.1, 0.5, 0.1, 1e-1, -2\n"
      "1.5, 0.4, 1.2, 0.0, 0.0, 0.0, 0.0";
  auto f = parse_samples_csv(csv, "traj.csv");
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->joints, (std::vector<std::string>{"a", "b"}));
  // times from the first sample on
  EXPECT_EQ(f->samples.times, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(f->samples.states.q[1], (std::vector<double>{0.2, 1.1}));
  EXPECT_EQ(f->samples.states.v[1], (std::vector<double>{0.5, 0.1}));
  EXPECT_EQ(f->samples.states.a[1], (std::vector<double>{0.1, -2.0}));
  // positions only
  auto q = parse_samples_csv("t,q:a\n0,0\n1,1\n", "traj.csv");
  ASSERT_TRUE(q);
  EXPECT_TRUE(q->samples.states.v.empty());
  EXPECT_TRUE(q->samples.states.a.empty());
}

TEST(SamplesFileTest, ErrorsNameTheLineTheColumnAndTheRule) {
  EXPECT_EQ(error_of("time,q:a\n"), "traj.csv:1: column 1: 'time': the first column is t (time [s])");
  EXPECT_EQ(error_of("t,a\n"), "traj.csv:1: no position column (q:JOINT after t)");
  EXPECT_EQ(error_of("t,q:a,v\n"),
            "traj.csv:1: column 3: 'v': expected 'qd:a' (the velocity columns name the "
            "position columns' joints in their order)");
  EXPECT_EQ(error_of("t\n"), "traj.csv:1: no position column (q:JOINT after t)");
  EXPECT_EQ(error_of("t,q:a,q:b,qd:b,qd:a\n"),
            "traj.csv:1: column 4: 'qd:b': expected 'qd:a' (the velocity columns name the position columns' joints "
            "in their order)");
  EXPECT_EQ(error_of("t,q:a,q:b,qd:a\n"),
            "traj.csv:1: column 5: missing: expected 'qd:b' (the velocity columns name the position columns' joints "
            "in their order)");
  EXPECT_EQ(error_of("t,q:a,qdd:a\n"),
            "traj.csv:1: column 3: 'qdd:a': expected 'qd:a' (the velocity columns name the position columns' joints "
            "in their order)");
  EXPECT_EQ(error_of("t,q:a\n0,0\n1,x\n"), "traj.csv:3: column 2 (q:a): 'x' is not a finite number");
  EXPECT_EQ(error_of("t,q:a\n0,0\n1,nan\n"), "traj.csv:3: column 2 (q:a): 'nan' is not a finite number");
  EXPECT_EQ(error_of("t,q:a\n0,0\n1,\n"), "traj.csv:3: column 2 (q:a): '' is not a finite number");
  EXPECT_EQ(error_of("t,q:a\n0,0\n1,1,2\n"), "traj.csv:3: 3 fields, the header has 2");
  EXPECT_EQ(error_of("t,q:a\n0,0\n0,1\n"), "traj.csv:3: column 1 (t): 0 s: times must increase strictly");
  EXPECT_EQ(error_of("t,q:a\n0,0\n"), "traj.csv: 1 samples; a trajectory needs at least 2");
  EXPECT_EQ(error_of("# nothing\n"), "traj.csv: no header (t,q:JOINT,...)");
}

// a ROS JointTrajectory (ros2 topic echo's shape, header and all) holds the same samples as
// the CSV; ROS 1's secs/nsecs and plain seconds read alike
TEST(SamplesFileTest, ARosJointTrajectoryIsTheSameSamples) {
  const std::string ros2 =
      "header:\n  stamp: {sec: 0, nanosec: 0}\n  frame_id: ''\n"
      "joint_names: [a, b]\n"
      "points:\n"
      "- positions: [0.0, 1.0]\n  velocities: [0.0, 0.0]\n  accelerations: []\n  effort: []\n"
      "  time_from_start: {sec: 1, nanosec: 500000000}\n"
      "- positions: [0.2, 1.1]\n  velocities: [0.5, 0.1]\n  time_from_start: {sec: 2, nanosec: 0}\n"
      "- positions: [0.4, 1.2]\n  velocities: [0.0, 0.0]\n  time_from_start: {sec: 2, nanosec: 500000000}\n";
  auto y = parse_joint_trajectory_yaml(ros2, "traj.yaml");
  ASSERT_TRUE(y) << y.error().message;
  auto c = parse_samples_csv("t,q:a,q:b,qd:a,qd:b\n1.5,0,1,0,0\n2,0.2,1.1,0.5,0.1\n2.5,0.4,1.2,0,0\n", "traj.csv");
  ASSERT_TRUE(c);
  EXPECT_EQ(y->joints, c->joints);
  EXPECT_EQ(y->samples.times, c->samples.times);
  EXPECT_EQ(y->samples.states.q, c->samples.states.q);
  EXPECT_EQ(y->samples.states.v, c->samples.states.v);
  EXPECT_TRUE(y->samples.states.a.empty());
  auto ros1 = parse_joint_trajectory_yaml(
      "joint_names: [a]\npoints:\n- {positions: [0], time_from_start: {secs: 0, nsecs: 0}}\n"
      "- {positions: [1], time_from_start: {secs: 0, nsecs: 250000000}}\n",
      "t.yaml");
  ASSERT_TRUE(ros1) << ros1.error().message;
  EXPECT_EQ(ros1->samples.times, (std::vector<double>{0, 0.25}));
  auto seconds = parse_joint_trajectory_yaml(
      "joint_names: [a]\npoints:\n- {positions: [0], time_from_start: 0}\n- {positions: [1], time_from_start: 0.5}\n",
      "t.yaml");
  ASSERT_TRUE(seconds) << seconds.error().message;
  EXPECT_EQ(seconds->samples.times, (std::vector<double>{0, 0.5}));
  auto err = [](const std::string& yaml) {
    auto r = parse_joint_trajectory_yaml(yaml, "t.yaml");
    return r ? "(no error)" : r.error().message;
  };
  EXPECT_EQ(err("points: []\n"), "t.yaml:1: joint_names: missing (the joints, in the points' order)");
  EXPECT_EQ(err("joint_names: [a, b]\npoints:\n- {positions: [0], time_from_start: 0}\n"),
            "t.yaml:3: points[0].positions: 1 values for 2 joint_names");
  EXPECT_EQ(err("joint_names: [a]\npoints:\n- {positions: [0], velocities: [0], time_from_start: 0}\n"
                "- {positions: [1], time_from_start: 1}\n"),
            "t.yaml:4: points[1].velocities: missing here, given at earlier points (give them at every point or none)");
  EXPECT_EQ(err("joint_names: [a]\npoints:\n- {positions: [0], time_from_start: 1}\n"
                "- {positions: [1], time_from_start: 1}\n"),
            "t.yaml:4: points[1].time_from_start: 1 s: times must increase strictly");
  EXPECT_EQ(err("joint_names: [a]\npoints:\n- {positions: [0], time_from_start: {sec: 0, nsec: 1}}\n"),
            "t.yaml:3: points[0].time_from_start.nsec: unknown key (known here: sec, nanosec)");
  EXPECT_EQ(err("joint_names: [a]\npoints:\n- {positions: [0], time_from_start: 0}\n"),
            "t.yaml:3: points: 1 points; a trajectory needs at least 2");
  EXPECT_EQ(err("joint_names: [a]\npoints: [\n"), "t.yaml:3: malformed YAML: end of sequence flow not found");
}

// a scenario whose move is the file's: start and goal from its first and last samples, or
// checked against them; the file resolved against the scenario's directory
TEST(SamplesFileTest, AScenarioTakesItsMoveFromTheFile) {
  const fs::path dir = fs::path(::testing::TempDir()) / "trajsim_samples_scenario";
  fs::create_directories(dir);
  std::ofstream(dir / "traj.csv") << "t,q:a,q:b\n0,0.1,0.2\n0.5,0.3,0.4\n1,0.5,0.6\n";
  const std::string base = "robot: r.xml\nprofile: {type: samples, file: traj.csv}\ncontroller: {kp: 1, kd: 1}\n";
  auto s = parse_scenario(base, "s.yaml", dir.string());
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->start, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(s->goal, (std::vector<double>{0.5, 0.6}));
  EXPECT_EQ(s->profile.file, (dir / "traj.csv").string());
  ASSERT_TRUE(s->profile.samples);
  EXPECT_EQ(s->profile.samples->samples.times.size(), 3u);
  // the same move as a ROS JointTrajectory (.yaml)
  std::ofstream(dir / "traj.yaml") << "joint_names: [a, b]\npoints:\n- {positions: [0.1, 0.2], time_from_start: 0}\n"
                                      "- {positions: [0.5, 0.6], time_from_start: 1}\n";
  auto ros = parse_scenario("robot: r.xml\nprofile: {type: samples, file: traj.yaml}\ncontroller: {kp: 1, kd: 1}\n",
                            "s.yaml", dir.string());
  ASSERT_TRUE(ros) << ros.error().message;
  EXPECT_EQ(ros->goal, (std::vector<double>{0.5, 0.6}));
  auto with_start = parse_scenario("start: [0.1, 0.2]\n" + base, "s.yaml", dir.string());
  EXPECT_TRUE(with_start) << with_start.error().message;
  auto err = [&](const std::string& yaml) {
    auto r = parse_scenario(yaml, "s.yaml", dir.string());
    return r ? "(no error)" : r.error().message;
  };
  EXPECT_EQ(err("start: [0.1, 0.25]\n" + base),
            "s.yaml:1: start: joint 1 is 0.25, the trajectory file's first sample 0.2 (leave start out to take the "
            "file's)");
  EXPECT_EQ(err("robot: r.xml\nprofile: {type: samples}\ncontroller: {kp: 1, kd: 1}\nstart: [0]\ngoal: [1]\n"),
            "s.yaml:2: profile.file: missing (the samples profile's trajectory: a CSV of t,q:JOINT,...)");
  EXPECT_EQ(err("robot: r.xml\nprofile: {type: quintic, file: traj.csv}\ncontroller: {kp: 1, kd: 1}\n"),
            "s.yaml:2: profile.file: the samples profile's trajectory, but profile.type is 'quintic'");
  const std::string missing = (dir / "none.csv").string();
  EXPECT_NE(err("robot: r.xml\nprofile: {type: samples, file: none.csv}\ncontroller: {kp: 1, kd: 1}\n")
                .find("s.yaml:2: profile.file: " + missing),
            std::string::npos);
  std::ofstream(dir / "bad.csv") << "t,q:a\n0,0\n0,1\n";
  EXPECT_EQ(err("robot: r.xml\nprofile: {type: samples, file: bad.csv}\ncontroller: {kp: 1, kd: 1}\n"),
            "s.yaml:2: profile.file: " + (dir / "bad.csv").string() +
                ":3: column 1 (t): 0 s: times must increase "
                "strictly");
}

}  // namespace
}  // namespace trajsim::sim
