// Scenario parsing: the shipped scenarios load; every error names the file, line and key path.
#include "trajsim/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <string>

namespace trajsim::sim {
namespace {

std::string source_dir() {
  const char* s = std::getenv("TRAJSIM_SOURCE_DIR");
  return s ? s : TRAJSIM_DEFAULT_SOURCE_DIR;
}

const char* kMinimal = R"(robot: arm.xml
start: [0, 0]
goal: [1, 2]
profile: {type: quintic, duration: 2}
controller: {type: pd, kp: 100, kd: [10, 12]}
)";

std::string error_of(const std::string& yaml) {
  auto s = parse_scenario(yaml, "s.yaml", "/base");
  return s ? "(no error)" : s.error().message;
}

TEST(ScenarioTest, ShippedScenariosLoad) {
  for (const char* name : {"ur5_p2p", "scara_p2p"}) {
    auto s = load_scenario(source_dir() + "/scenarios/" + name + ".yaml");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->name, name);
    EXPECT_FALSE(s->text.empty());
  }
  auto ur5 = load_scenario(source_dir() + "/scenarios/ur5_p2p.yaml").value();
  EXPECT_EQ(ur5.profile.type, "scurve");
  EXPECT_EQ(ur5.start.size(), 6u);
  EXPECT_EQ(ur5.controller.payload_mass, 0.5);
  EXPECT_NE(ur5.robot.find("models/ur5/ur5.urdf"), std::string::npos);
}

TEST(ScenarioTest, OmegaScenarioResolvesItsPath) {
  auto s = load_scenario(source_dir() + "/scenarios/omega_ur5.yaml");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_TRUE(s->cartesian);
  EXPECT_TRUE(s->path_spec.present);
  ASSERT_TRUE(s->path_spec.omega);
  EXPECT_EQ(s->path_spec.omega->size, 0.20);
  EXPECT_EQ(s->path_spec.omega->plane, "xy");
  EXPECT_EQ(s->profile.type, "bspline5");
  EXPECT_EQ(s->profile.weight_time, 1.0);
  EXPECT_EQ(s->profile.weight_jerk, 0.001);
  // 33 via points (glyph_test derives the count); start and goal are the first and last
  EXPECT_EQ(s->cartesian->joints.size(), 33u);
  EXPECT_EQ(s->start, s->cartesian->joints.front());
  EXPECT_EQ(s->goal, s->cartesian->joints.back());
  EXPECT_EQ(s->controller.type, ControllerType::computed_torque);
}

// a path scenario in YAML, with `extra` appended to its path block
std::string path_yaml(const std::string& extra) {
  return "robot: arm.xml\n"
         "path:\n"
         "  start_near: [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]\n"
         "  orientation: [2.221441469, 2.221441469, 0.0]\n" +
         extra +
         "profile: {type: bspline5}\n"
         "controller: {type: computed_torque, kp: 400, kd: 40}\n";
}

TEST(ScenarioTest, PathMistakesNameTheKey) {
  const std::string two = "  points:\n    - [-0.45, -0.11, 0.30]\n    - [-0.40, -0.11, 0.30]\n";
  ASSERT_EQ(error_of(path_yaml(two)), "(no error)");
  // an unreachable point: its index, line and position
  EXPECT_EQ(error_of(path_yaml("  points:\n    - [-0.45, -0.11, 0.30]\n    - [1.2, 0.0, 0.3]\n"))
                .rfind("s.yaml:7: path.points[1]: (1.2000, 0.0000, 0.3000) m: pose: the wrist (frame 4 origin) is ", 0),
            0u);
  // both or neither source of points
  EXPECT_EQ(error_of(path_yaml("")),
            "s.yaml:3: path: give either `omega` (the glyph generator) or `points` (a list of [x, y, z])");
  EXPECT_EQ(error_of(path_yaml(two + "  omega: {centre: [0, 0, 0]}\n")),
            "s.yaml:3: path: give either `omega` (the glyph generator) or `points` (a list of [x, y, z])");
  // the glyph's keys
  EXPECT_EQ(error_of(path_yaml("  omega: {centre: [-0.45, -0.11, 0.3], plane: xx}\n")),
            "s.yaml:5: path.omega.plane: 'xx' is not a plane (xy, xz, yz)");
  EXPECT_EQ(error_of(path_yaml("  omega: {centre: [-0.45, -0.11]}\n")),
            "s.yaml:5: path.omega.centre: 2 numbers, expected three");
  EXPECT_EQ(error_of(path_yaml("  omega: {centre: [-0.45, -0.11, 0.3], size: -2}\n")),
            "s.yaml:5: path.omega.size: -2 must be positive");
  EXPECT_EQ(error_of(path_yaml("  omega: {centre: [-0.45, -0.11, 0.3], sise: 2}\n")),
            "s.yaml:5: path.omega.sise: unknown key (known here: centre, plane, size, arc_spacing, line_spacing)");
  // start/goal and a fixed duration belong to point-to-point scenarios
  EXPECT_EQ(error_of("start: [0, 0, 0, 0, 0, 0]\n" + path_yaml(two)).rfind("s.yaml:1: start: not used with `path:`", 0),
            0u);
  std::string timed = path_yaml(two);
  timed.replace(timed.find("{type: bspline5}"), 16, "{type: bspline5, duration: 3}");
  EXPECT_EQ(error_of(timed),
            "s.yaml:8: profile.duration: not used with `path:` (the bspline5 optimizer sets the via "
            "point times)");
}

TEST(ScenarioTest, DefaultsAndResolution) {
  auto s = parse_scenario(kMinimal, "dir/x.yaml", "/base");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->name, "x");
  EXPECT_EQ(s->robot, "/base/arm.xml");
  EXPECT_EQ(s->timestep, 0.001);
  EXPECT_EQ(s->hold, 1.0);
  EXPECT_EQ(s->band, 1e-4);
  EXPECT_EQ(*s->profile.duration, 2.0);
  EXPECT_EQ(s->controller.kd, (std::vector<double>{10, 12}));
  EXPECT_EQ(s->tool, "tool");  // the robot's site named "tool"
  const std::string base = kMinimal;
  auto named = parse_scenario(base + "tool: attachment_site\n", "dir/x.yaml", "/base");
  ASSERT_TRUE(named) << named.error().message;
  EXPECT_EQ(named->tool, "attachment_site");
  EXPECT_EQ(error_of(base + "tool: ''\n"), "s.yaml:6: tool: empty (the name of the robot's tool site)");
}

TEST(ScenarioTest, ControllerNamesRoundTripForEveryController) {
  // kControllers lists every enumerator once, in value order, and each name reads back
  std::set<std::string> names;
  int i = 0;
  for (ControllerType c : kControllers) {
    EXPECT_EQ(static_cast<int>(c), i++) << controller_name(c);
    const std::string name = controller_name(c);
    EXPECT_NE(name, "?");
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
    EXPECT_EQ(controller_from_name(name), c) << name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"computed_torque", "pd", "servo"}));
  EXPECT_EQ(controller_names(), "computed_torque, pd, servo");
  EXPECT_EQ(controller_names(" "), "computed_torque pd servo");
  EXPECT_EQ(controller_from_name("PD"), std::nullopt);
  EXPECT_EQ(controller_from_name(""), std::nullopt);
  EXPECT_STREQ(controller_name(static_cast<ControllerType>(7)), "?");
}

TEST(ScenarioTest, ControllerTypeIsReadFromTheRegistry) {
  // every name of the registry is accepted, and is what the scenario holds
  const std::string head = "robot: arm.xml\nstart: [0]\ngoal: [1]\nprofile: {type: quintic}\n";
  for (ControllerType c : kControllers) {
    // the servo takes bandwidths, the others gains
    const std::string settings = c == ControllerType::servo
                                     ? "position_bandwidth: 5, velocity_bandwidth: 50, integral_bandwidth: 5"
                                     : "kp: 1, kd: 1";
    const std::string yaml = head + "controller: {type: " + controller_name(c) + ", " + settings + "}\n";
    auto s = parse_scenario(yaml, "s.yaml", "/base");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->controller.type, c) << controller_name(c);
  }
  // the default
  auto d = parse_scenario(head + "controller: {kp: 1, kd: 1}\n", "s.yaml", "/base");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->controller.type, ControllerType::computed_torque);
  // an unknown name: the field, the value, why, and every name of the registry
  const std::string e = error_of(head + "controller: {type: lqr, kp: 1, kd: 1}\n");
  EXPECT_EQ(e.rfind("s.yaml:5: controller.type: 'lqr' is not a controller (", 0), 0u) << e;
  for (ControllerType c : kControllers) EXPECT_NE(e.find(controller_name(c)), std::string::npos) << e;
  EXPECT_EQ(e, "s.yaml:5: controller.type: 'lqr' is not a controller (" + controller_names() + ")");
}

TEST(ScenarioTest, ErrorsNameFileLineAndKeyPath) {
  const std::string base = kMinimal;
  EXPECT_EQ(error_of(base + "vmaxx: 3\n"),
            "s.yaml:6: vmaxx: unknown key (known here: name, robot, tool, start, goal, path, profile, controller, "
            "payload, compliance, disturbances, render, timestep, control_period, hold, band, contacts, "
            "tool_error_bound, checks)");
  EXPECT_EQ(
      error_of("robot: a.xml\nstart: [0]\ngoal: [1]\nprofile: {type: quintic, vmaxx: 1}\ncontroller: {kp: 1, kd: 1}\n"),
      "s.yaml:4: profile.vmaxx: unknown key (known here: type, duration, vmax, amax, jmax, weight_time, "
      "weight_jerk, jerk_objective, torque_fraction, file, limits_file, shaper)");
  EXPECT_EQ(error_of(base + "timestep: fast\n"), "s.yaml:6: timestep: expected a number, got 'fast'");
  EXPECT_EQ(error_of(base + "timestep: 0\n"), "s.yaml:6: timestep: 0 must be positive");
  EXPECT_EQ(error_of(base + "hold: -1\n"), "s.yaml:6: hold: -1 must not be negative");
  EXPECT_EQ(error_of(base + "control_period: 0.0015\n"),
            "s.yaml:6: control_period: 0.0015 s is not a whole multiple of timestep 0.001 s");
  EXPECT_EQ(error_of("start: [0]\ngoal: [1]\n"), "s.yaml:1: robot: missing (a .urdf or MJCF .xml file)");
  EXPECT_EQ(error_of("robot: a.xml\nstart: [0, x]\ngoal: [1, 2]\n"), "s.yaml:2: start[1]: expected a number, got 'x'");
  EXPECT_EQ(error_of("robot: a.xml\nstart: [0]\ngoal: [1, 2]\n"), "s.yaml:3: goal: 2 joints, but start has 1");
  EXPECT_EQ(error_of("robot: [a\n"), "s.yaml:2: malformed YAML: end of sequence flow not found");
  EXPECT_EQ(error_of(base.substr(0, base.find("controller")) + "controller: {type: lqr, kp: 1, kd: 1}\n"),
            "s.yaml:5: controller.type: 'lqr' is not a controller (computed_torque, pd, servo)");
  EXPECT_EQ(error_of(base + "profile: {vmax: -2}\n"), "s.yaml:6: profile: duplicate key");
  EXPECT_EQ(error_of("robot: a.xml\nstart: [0]\ngoal: [1]\nprofile: {vmax: [1, -2]}\ncontroller: {kp: 1, kd: 1}\n"),
            "s.yaml:4: profile.vmax: -2 must be positive");
}

TEST(ScenarioTest, ChecksInBothForms) {
  const std::string yaml = std::string(kMinimal) + R"(checks:
  - metric: settling.time
    profile: scurve
    max: 0.25
  - compare: settling.time
    lower: scurve
    than: trapezoidal
    by: 0.2
)";
  auto s = parse_scenario(yaml, "s.yaml");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->checks.size(), 2u);
  EXPECT_EQ(s->checks[0].metric, "settling.time");
  EXPECT_EQ(*s->checks[0].max, 0.25);
  EXPECT_FALSE(s->checks[0].min);
  EXPECT_EQ(s->checks[1].lower, "scurve");
  EXPECT_EQ(*s->checks[1].by, 0.2);
  EXPECT_EQ(s->checks[0].line, 7);
  EXPECT_EQ(error_of(std::string(kMinimal) + "checks:\n  - metric: settling.time\n    max: 1\n"),
            "s.yaml:7: checks[0]: a metric check needs `profile` and at least one of `min`, `max`");
  EXPECT_EQ(error_of(std::string(kMinimal) + "checks:\n  - compare: x\n    lower: a\n    than: b\n    by: 1.5\n"),
            "s.yaml:10: checks[0].by: 1.5 must be a fraction in [0, 1)");
}

TEST(ScenarioTest, ComplianceBlock) {
  const std::string yaml = std::string(kMinimal) + R"(compliance:
  stiffness: [2e4, 8000]
  damping: 3
  joints:
    elbow_spring: {stiffness: 9000, damping: 1.5}
)";
  auto s = parse_scenario(yaml, "s.yaml");
  ASSERT_TRUE(s) << s.error().message;
  const ComplianceSpec& c = s->compliance;
  EXPECT_TRUE(c.present);
  EXPECT_EQ(c.line, 7);
  EXPECT_EQ(c.stiffness, (std::vector<double>{2e4, 8000}));
  EXPECT_EQ(c.stiffness_line, 7);
  EXPECT_EQ(c.damping, std::vector<double>{3});
  EXPECT_FALSE(c.frequency_hz);
  ASSERT_EQ(c.joints.size(), 1u);
  EXPECT_EQ(c.joints[0].name, "elbow_spring");
  EXPECT_EQ(c.joints[0].line, 10);
  EXPECT_EQ(*c.joints[0].stiffness, 9000.0);
  EXPECT_EQ(*c.joints[0].damping, 1.5);
  // the oscillator's form, and none at all
  auto o = parse_scenario(std::string(kMinimal) + "compliance: {frequency_hz: 4, damping_ratio: 0.02}\n", "s.yaml");
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_EQ(*o->compliance.frequency_hz, 4.0);
  EXPECT_EQ(*o->compliance.damping_ratio, 0.02);
  EXPECT_FALSE(parse_scenario(kMinimal, "s.yaml")->compliance.present);
}

TEST(ScenarioTest, DisturbancesBlock) {
  const std::string yaml = std::string(kMinimal) + R"(disturbances:
  sensor_noise:
    position: [1.0e-4, 2.0e-4]
    velocity: 1.0e-3
    seed: 18446744073709551615
  torque_impulses:
    - {joint: 1, time: 0.5, duration: 0.01, torque: -20}
    - {joint: elbow, time: 0, duration: 1.5e-3, torque: 3}
  payload_change: {time: 0.8, mass: 2}
  stop: {time: 0.6, brake: acceleration_limited}
)";
  auto s = parse_scenario(yaml, "s.yaml");
  ASSERT_TRUE(s) << s.error().message;
  const DisturbanceSpec& d = s->disturbances;
  EXPECT_TRUE(d.present);
  ASSERT_TRUE(d.sensor_noise);
  EXPECT_EQ(d.sensor_noise->line, 8);
  EXPECT_EQ(d.sensor_noise->position, (std::vector<double>{1e-4, 2e-4}));
  EXPECT_EQ(d.sensor_noise->velocity, std::vector<double>{1e-3});
  EXPECT_EQ(d.sensor_noise->seed, 18446744073709551615ull);  // 2^64 - 1, every seed representable
  ASSERT_EQ(d.torque_impulses.size(), 2u);
  EXPECT_EQ(d.torque_impulses[0].joint, 1);
  EXPECT_TRUE(d.torque_impulses[0].joint_name.empty());
  EXPECT_EQ(d.torque_impulses[0].time, 0.5);
  EXPECT_EQ(d.torque_impulses[0].duration, 0.01);
  EXPECT_EQ(d.torque_impulses[0].torque, -20.0);
  EXPECT_EQ(d.torque_impulses[0].line, 12);
  EXPECT_EQ(d.torque_impulses[1].joint, -1);
  EXPECT_EQ(d.torque_impulses[1].joint_name, "elbow");
  ASSERT_TRUE(d.payload_change);
  EXPECT_EQ(d.payload_change->time, 0.8);
  EXPECT_EQ(d.payload_change->mass, 2.0);
  ASSERT_TRUE(d.stop);
  EXPECT_EQ(d.stop->time, 0.6);
  EXPECT_EQ(d.stop->brake, planners::Brake::acceleration_limited);
  EXPECT_EQ(d.stop->line, 15);
  // the brake is optional: unset, the run takes the family's
  auto stop = parse_scenario(std::string(kMinimal) + "disturbances:\n  stop: {time: 0.5}\n", "s.yaml");
  ASSERT_TRUE(stop) << stop.error().message;
  EXPECT_FALSE(stop->disturbances.stop->brake);
  // each part optional; none at all without the block; the noise's defaults
  auto only = parse_scenario(std::string(kMinimal) + "disturbances:\n  sensor_noise: {position: 1e-5}\n", "s.yaml");
  ASSERT_TRUE(only) << only.error().message;
  EXPECT_EQ(only->disturbances.sensor_noise->velocity, std::vector<double>{0.0});
  EXPECT_EQ(only->disturbances.sensor_noise->seed, 0u);
  EXPECT_TRUE(only->disturbances.torque_impulses.empty());
  EXPECT_FALSE(only->disturbances.payload_change);
  EXPECT_FALSE(only->disturbances.stop);
  EXPECT_FALSE(parse_scenario(kMinimal, "s.yaml")->disturbances.present);
}

TEST(ScenarioTest, ContactsKey) {
  EXPECT_EQ(parse_scenario(kMinimal, "s.yaml")->contacts, ContactMode::automatic);
  for (auto [text, mode] :
       {std::pair{"auto", ContactMode::automatic}, {"on", ContactMode::on}, {"off", ContactMode::off}}) {
    auto s = parse_scenario(std::string(kMinimal) + "contacts: " + text + "\n", "s.yaml");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->contacts, mode) << text;
  }
  EXPECT_EQ(error_of(std::string(kMinimal) + "contacts: true\n"),
            "s.yaml:6: contacts: 'true' is not auto, on, off or self");
  // the verdict's tracking bound: 10 mm unless given, positive
  EXPECT_EQ(parse_scenario(kMinimal, "s.yaml")->tool_error_bound, 0.01);
  EXPECT_EQ(parse_scenario(std::string(kMinimal) + "tool_error_bound: 0.002\n", "s.yaml")->tool_error_bound, 0.002);
  EXPECT_EQ(error_of(std::string(kMinimal) + "tool_error_bound: 0\n"),
            "s.yaml:6: tool_error_bound: 0 must be positive");
}

TEST(ScenarioTest, DisturbanceMistakesNameTheLine) {
  const std::string base = std::string(kMinimal) + "disturbances:\n";
  EXPECT_EQ(error_of(base + "  sensor_nosie: {position: 1}\n"),
            "s.yaml:7: disturbances.sensor_nosie: unknown key (known here: sensor_noise, torque_impulses, "
            "payload_change, stop)");
  EXPECT_EQ(error_of(base + "  sensor_noise: {position: 1, sigma: 2}\n"),
            "s.yaml:7: disturbances.sensor_noise.sigma: unknown key (known here: position, velocity, seed)");
  EXPECT_EQ(error_of(base + "  sensor_noise:\n    velocity: [1e-3, -1e-3]\n"),
            "s.yaml:8: disturbances.sensor_noise.velocity: -0.001 must not be negative (a standard deviation)");
  EXPECT_EQ(error_of(base + "  sensor_noise: {seed: -1}\n"),
            "s.yaml:7: disturbances.sensor_noise.seed: '-1' must be a whole number in [0, 2^64)");
  EXPECT_EQ(error_of(base + "  sensor_noise: {seed: 18446744073709551616}\n"),
            "s.yaml:7: disturbances.sensor_noise.seed: '18446744073709551616' must be a whole number in [0, 2^64)");
  EXPECT_EQ(error_of(base + "  sensor_noise: {seed: 1.5}\n"),
            "s.yaml:7: disturbances.sensor_noise.seed: '1.5' must be a whole number in [0, 2^64)");
  const std::string pulse = base + "  torque_impulses:\n    - ";
  EXPECT_EQ(error_of(pulse + "{joint: 0, time: 0.5, duration: -1, torque: 20}\n"),
            "s.yaml:8: disturbances.torque_impulses[0].duration: -1 must be positive");
  EXPECT_EQ(error_of(pulse + "{joint: 0, time: 0.5, duration: 0, torque: 20}\n"),
            "s.yaml:8: disturbances.torque_impulses[0].duration: 0 must be positive");
  EXPECT_EQ(error_of(pulse + "{joint: 0, time: -0.1, duration: 1, torque: 20}\n"),
            "s.yaml:8: disturbances.torque_impulses[0].time: -0.1 must not be negative");
  EXPECT_EQ(error_of(pulse + "{joint: 0, time: 0, duration: 1, torque: .nan}\n"),
            "s.yaml:8: disturbances.torque_impulses[0].torque: expected a finite number, got .nan");
  EXPECT_EQ(error_of(pulse + "{joint: -1, time: 0, duration: 1, torque: 2}\n"),
            "s.yaml:8: disturbances.torque_impulses[0].joint: -1 is not a joint index (a whole number >= 0) or name");
  EXPECT_EQ(error_of(pulse + "{joint: 0, time: 0, duration: 1}\n"),
            "s.yaml:8: disturbances.torque_impulses[0].torque: missing");
  EXPECT_EQ(error_of(pulse + "{joint: 0, time: 0, duration: 1, torque: 1, at: 2}\n"),
            "s.yaml:8: disturbances.torque_impulses[0].at: unknown key (known here: joint, time, duration, torque)");
  EXPECT_EQ(error_of(base + "  torque_impulses: {joint: 0}\n"),
            "s.yaml:7: disturbances.torque_impulses: expected a list of pulses");
  EXPECT_EQ(error_of(base + "  payload_change: {time: 0.8, mass: -2}\n"),
            "s.yaml:7: disturbances.payload_change.mass: -2 must not be negative");
  EXPECT_EQ(error_of(base + "  payload_change: {mass: 2}\n"), "s.yaml:7: disturbances.payload_change.time: missing");
  EXPECT_EQ(error_of(base + "  stop: {brake: jerk_limited}\n"), "s.yaml:7: disturbances.stop.time: missing");
  EXPECT_EQ(error_of(base + "  stop: {time: 0}\n"), "s.yaml:7: disturbances.stop.time: 0 must be positive");
  EXPECT_EQ(error_of(base + "  stop: {time: 0.5, brake: hard}\n"),
            "s.yaml:7: disturbances.stop.brake: 'hard' is not a brake (jerk_limited, acceleration_limited)");
  EXPECT_EQ(error_of(base + "  stop: {time: 0.5, at: 1}\n"),
            "s.yaml:7: disturbances.stop.at: unknown key (known here: time, brake)");
}

TEST(ScenarioTest, DisturbancesAgainstTheRobot) {
  // kMinimal has two joints: joint indices 0 and 1, lists of one or two values (a scenario
  // parsed from text is named by its source's stem in these messages, its file when loaded)
  const std::vector<double> lo{-10, -10}, hi{10, 10};
  auto check = [&](const std::string& extra) {
    auto s = parse_scenario(std::string(kMinimal) + "disturbances:\n" + extra, "s.yaml");
    if (!s) return "parse: " + s.error().message;
    auto e = check_against_robot(*s, 2, lo, hi);
    return e ? e->message : std::string("(no error)");
  };
  EXPECT_EQ(check("  torque_impulses: [{joint: 1, time: 0, duration: 1, torque: 1}]\n"), "(no error)");
  EXPECT_EQ(check("  torque_impulses:\n    - {joint: 0, time: 0, duration: 1, torque: 1}\n"
                  "    - {joint: 2, time: 0, duration: 1, torque: 1}\n"),
            "s:9: disturbances.torque_impulses[1].joint: 2 is out of range: the robot has 2 controlled joints "
            "(0 to 1)");
  EXPECT_EQ(check("  sensor_noise: {position: [1, 2, 3]}\n"),
            "s:7: disturbances.sensor_noise.position: 3 values for a robot with 2 joints");
  EXPECT_EQ(check("  sensor_noise: {position: [1, 2], velocity: 3}\n"), "(no error)");
}

TEST(ScenarioTest, ComplianceMistakesNameTheLine) {
  const std::string base = std::string(kMinimal) + "compliance:\n";
  EXPECT_EQ(error_of(base + "  stifness: 1\n"),
            "s.yaml:7: compliance.stifness: unknown key (known here: stiffness, damping, frequency_hz, "
            "damping_ratio, joints)");
  EXPECT_EQ(error_of(base + "  stiffness: [1, 0]\n"), "s.yaml:7: compliance.stiffness: 0 must be positive");
  EXPECT_EQ(error_of(base + "  damping: -1\n"), "s.yaml:7: compliance.damping: -1 must not be negative");
  EXPECT_EQ(error_of(base + "  stiffness: 1\n  frequency_hz: 5\n"),
            "s.yaml:8: compliance.frequency_hz: sets the stiffness: give either it or `stiffness`");
  EXPECT_EQ(error_of(base + "  damping: 1\n  damping_ratio: 0.1\n"),
            "s.yaml:8: compliance.damping_ratio: sets the damping: give either it or `damping`");
  EXPECT_EQ(error_of(base + "  damping_ratio: 1\n"), "s.yaml:7: compliance.damping_ratio: 1 must be in [0, 1)");
  EXPECT_EQ(error_of(base + "  joints: [a, b]\n"),
            "s.yaml:7: compliance.joints: expected a mapping of passive joint names");
  EXPECT_EQ(error_of(base + "  joints:\n    a: {stiffness: 1, damp: 2}\n"),
            "s.yaml:8: compliance.joints.a.damp: unknown key (known here: stiffness, damping)");
  EXPECT_EQ(error_of(base + "  joints:\n    a: {stiffness: -1}\n"),
            "s.yaml:8: compliance.joints.a.stiffness: -1 must be positive");
}

TEST(ScenarioTest, RenderBlock) {
  const std::string base = kMinimal;
  auto s = parse_scenario(base +
                              "render: {camera: fixed, lookat: [0.4, 0, 0.3], distance: 1.5, azimuth: 120, "
                              "elevation: -30, width: 640, height: 480, fps: 25}\n",
                          "s.yaml", "/base");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->render.camera, "fixed");
  EXPECT_EQ(s->render.lookat, (std::vector<double>{0.4, 0, 0.3}));
  EXPECT_EQ(s->render.distance, 1.5);
  EXPECT_EQ(*s->render.azimuth, 120);
  EXPECT_EQ(s->render.elevation, -30);
  EXPECT_EQ(s->render.width, 640);
  EXPECT_EQ(s->render.height, 480);
  EXPECT_EQ(s->render.fps, 25);
  // defaults: automatic camera, 1280x720 at 30 fps
  auto d = parse_scenario(base, "s.yaml", "/base").value();
  EXPECT_EQ(d.render.camera, "auto");
  EXPECT_FALSE(d.render.azimuth);
  EXPECT_EQ(d.render.width, 1280);
  EXPECT_EQ(d.render.height, 720);
  EXPECT_EQ(d.render.fps, 30);

  EXPECT_EQ(error_of(base + "render: {camera: drone}\n"),
            "s.yaml:6: render.camera: 'drone' is not a camera (auto, fixed, track_tool)");
  EXPECT_EQ(error_of(base + "render: {camera: track_tool, lookat: [0, 0, 0]}\n"),
            "s.yaml:6: render.lookat: only a fixed camera has a lookat point (camera: fixed)");
  EXPECT_EQ(error_of(base + "render: {camera: fixed, lookat: [0, 0]}\n"),
            "s.yaml:6: render.lookat: expected 3 coordinates [m]");
  EXPECT_EQ(error_of(base + "render: {width: 641}\n"),
            "s.yaml:6: render.width: 641 must be an even number of pixels in [16, 8192]");
  EXPECT_EQ(error_of(base + "render: {fps: 0}\n"), "s.yaml:6: render.fps: 0 must be positive");
  EXPECT_EQ(error_of(base + "render: {elevation: 90}\n"),
            "s.yaml:6: render.elevation: 90 must be in (-90, 90) degrees");
  EXPECT_EQ(error_of(base + "render: {zoom: 2}\n"),
            "s.yaml:6: render.zoom: unknown key (known here: camera, lookat, distance, azimuth, elevation, width, "
            "height, fps, robot_alpha)");
  EXPECT_EQ(error_of(base + "render: {robot_alpha: 1.5}\n"), "s.yaml:6: render.robot_alpha: 1.5 must be in (0, 1]");
}

TEST(ScenarioTest, ShippedCompliantScenariosLoad) {
  for (const char* name : {"regression/compliant/ur5_flex_p2p", "regression/compliant/scara_flex_p2p",
                           "regression/compliant/scara_flexarm_bond", "validation/oscillator"}) {
    auto s = load_scenario(source_dir() + "/scenarios/" + name + ".yaml");
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_TRUE(s->compliance.present) << name;
  }
}

TEST(ScenarioTest, AgainstTheRobot) {
  auto s = parse_scenario(kMinimal, "s.yaml").value();
  EXPECT_FALSE(check_against_robot(s, 2, {-3, -3}, {3, 3}));
  EXPECT_EQ(check_against_robot(s, 3, {-3, -3, -3}, {3, 3, 3})->message,
            "s:2: start: 2 values for a robot with 3 joints");  // the line of the key (where())
  EXPECT_EQ(check_against_robot(s, 2, {-3, -1}, {3, 1})->message,
            "s:3: goal[1] = 2: outside the joint's limits [-1, 1]");
}

TEST(ScenarioTest, ServoControllerTakesBandwidthsAndRefusesGains) {
  const std::string head = "robot: a.xml\nstart: [0]\ngoal: [1]\nprofile: {type: quintic, duration: 1}\n";
  auto s = parse_scenario(head +
                              "controller: {type: servo, position_bandwidth: 10, velocity_bandwidth: 40, "
                              "integral_bandwidth: 8, payload_mass: 0.5}\n",
                          "s.yaml", "/base");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->controller.type, ControllerType::servo);
  EXPECT_EQ(s->controller.position_bandwidth, 10);
  EXPECT_EQ(s->controller.velocity_bandwidth, 40);
  EXPECT_EQ(s->controller.integral_bandwidth, 8);
  EXPECT_EQ(s->controller.payload_mass, 0.5);
  EXPECT_TRUE(s->controller.kp.empty());
  EXPECT_EQ(error_of(head + "controller: {type: servo, kp: 1, position_bandwidth: 10, velocity_bandwidth: 40, "
                            "integral_bandwidth: 8}\n"),
            "s.yaml:5: controller.kp: not a servo setting (it takes position_bandwidth, velocity_bandwidth, "
            "integral_bandwidth [Hz])");
  EXPECT_EQ(error_of(head + "controller: {type: pd, kp: 1, kd: 1, velocity_bandwidth: 40}\n"),
            "s.yaml:5: controller.velocity_bandwidth: a servo setting; controller.type 'pd' takes kp and kd");
  EXPECT_EQ(error_of(head + "controller: {type: servo, position_bandwidth: 10, integral_bandwidth: 8}\n"),
            "s.yaml:5: controller.velocity_bandwidth: missing (a bandwidth [Hz])");
  EXPECT_EQ(error_of(head + "controller: {type: servo, position_bandwidth: 0, velocity_bandwidth: 40, "
                            "integral_bandwidth: 8}\n"),
            "s.yaml:5: controller.position_bandwidth: 0 must be positive");
  EXPECT_EQ(error_of(head + "controller: {type: servo, position_bandwidth: 50, velocity_bandwidth: 40, "
                            "integral_bandwidth: 8}\n"),
            "s.yaml:5: controller.velocity_bandwidth: 40 Hz must be above controller.position_bandwidth (50 Hz): "
            "the velocity loop is the cascade's inner, fastest loop");
  // 2 pi 100 Hz 1 ms = 0.628 > 0.5; at 0.5 ms (0.314) it is accepted
  const std::string fast =
      "controller: {type: servo, position_bandwidth: 20, velocity_bandwidth: 100, "
      "integral_bandwidth: 20}\n";
  EXPECT_EQ(error_of(head + fast),
            "s.yaml:5: controller.velocity_bandwidth: 100 Hz at control_period 0.001 s: 2 pi f h = 0.628 is "
            "above 0.5 (the sampled loop loses its phase margin); raise the drive rate or lower the bandwidth");
  EXPECT_EQ(error_of(head + fast + "timestep: 0.0005\ncontrol_period: 0.0005\n"), "(no error)");
}

}  // namespace
}  // namespace trajsim::sim

namespace trajsim::sim {
namespace {

std::string with_shaper(const std::string& shaper) {
  return "robot: arm.xml\nstart: [0]\ngoal: [1]\nprofile:\n  type: trapezoidal\n  vmax: 1\n  amax: 2\n  shaper: " +
         shaper + "\ncontroller: {type: pd, kp: 100, kd: 10}\n";
}

TEST(ScenarioTest, ShaperBlockInEveryForm) {
  auto s = parse_scenario(with_shaper("{type: zvd, frequency_hz: 9.8, damping_ratio: 0.04}"), "s.yaml", "/base");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->profile.shaper.size(), 1u);
  EXPECT_EQ(s->profile.shaper[0].type, planners::ShaperType::zvd);
  EXPECT_EQ(s->profile.shaper[0].frequency_hz, 9.8);
  EXPECT_EQ(s->profile.shaper[0].damping_ratio, 0.04);
  EXPECT_FALSE(s->profile.shaper[0].mode);
  s = parse_scenario(with_shaper("[{type: zv, mode: 1}, {type: ei, mode: dominant}]"), "s.yaml", "/base");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->profile.shaper.size(), 2u);
  EXPECT_EQ(s->profile.shaper[0].mode, 1);
  EXPECT_EQ(s->profile.shaper[1].mode, 0);
  EXPECT_EQ(s->profile.shaper[1].type, planners::ShaperType::ei);
  s = parse_scenario(with_shaper("{frequency_hz: 5}"), "s.yaml", "/base");  // a target only
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_FALSE(s->profile.shaper[0].type);
  EXPECT_EQ(s->profile.shaper[0].damping_ratio, 0.0);
}

TEST(ScenarioTest, ShaperMistakesNameTheKey) {
  EXPECT_EQ(error_of(with_shaper("{type: zzv, frequency_hz: 5}")),
            "s.yaml:8: profile.shaper.type: 'zzv' is not a shaper (zv, zvd, zvdd, mzv, ei, 2hump_ei)");
  EXPECT_EQ(error_of(with_shaper("{type: zv}")),
            "s.yaml:8: profile.shaper: missing the mode to shape for: frequency_hz (with damping_ratio) or mode (1, "
            "2, ... or dominant)");
  EXPECT_EQ(error_of(with_shaper("{type: zv, frequency_hz: 5, mode: 1}")),
            "s.yaml:8: profile.shaper: give either frequency_hz or mode, not both");
  EXPECT_EQ(error_of(with_shaper("{type: zv, frequency_hz: -5}")),
            "s.yaml:8: profile.shaper.frequency_hz: -5 must be positive");
  EXPECT_EQ(error_of(with_shaper("{type: zv, frequency_hz: 5, damping_ratio: 1}")),
            "s.yaml:8: profile.shaper.damping_ratio: 1 must be in [0, 1)");
  EXPECT_EQ(error_of(with_shaper("{type: zv, mode: 1, damping_ratio: 0.1}")),
            "s.yaml:8: profile.shaper.damping_ratio: comes from the model's mode: give it with frequency_hz only");
  EXPECT_EQ(error_of(with_shaper("{type: zv, mode: 0}")),
            "s.yaml:8: profile.shaper.mode: '0' is not a mode number (1, 2, ...) or dominant");
  EXPECT_EQ(error_of(with_shaper("[{type: zv, mode: 1}, {mode: 2}]")),
            "s.yaml:8: profile.shaper: either every entry names its type or none does");
  EXPECT_EQ(error_of(with_shaper("[{type: zv, mode: 1}, {type: zv, frequency: 2}]")),
            "s.yaml:8: profile.shaper[1].frequency: unknown key (known here: type, frequency_hz, damping_ratio, mode)");
  EXPECT_EQ(error_of(with_shaper("[]")),
            "s.yaml:8: profile.shaper: an empty list: give one shaper or leave the key out");
  EXPECT_EQ(error_of(with_shaper("zvd")),
            "s.yaml:8: profile.shaper: expected a mapping {type, frequency_hz, damping_ratio} or {type, mode}");
}

TEST(ScenarioTest, ProfileNamesTakeAShaperAfterAPlus) {
  auto n = parse_profile_name("trapezoidal+zvd");
  ASSERT_TRUE(n) << n.error().message;
  EXPECT_EQ(n->family, "trapezoidal");
  EXPECT_EQ(n->shaper, planners::ShaperType::zvd);
  n = parse_profile_name("scurve");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->family, "scurve");
  EXPECT_FALSE(n->shaper);
  n = parse_profile_name("scurve+zdd");
  ASSERT_FALSE(n);
  EXPECT_EQ(n.error().message,
            "profile 'scurve+zdd': 'zdd' after the + is not a shaper (zv, zvd, zvdd, mzv, ei, 2hump_ei)");
}

}  // namespace
}  // namespace trajsim::sim

namespace trajsim::sim {
namespace {

TEST(ScenarioTest, NamesAreOneSafePathComponent) {
  // a scenario's name is its output directory: output/<name>. Refused, with the reason:
  // (the YAML text as written; raw bytes where the YAML escapes would make valid UTF-8)
  const std::pair<std::string, std::string> bad[] = {
      {"../../x", "'../../x': holds a path separator"},
      {"/abs", "'/abs': holds a path separator"},
      {R"("a\\b")", R"('a\b': holds a path separator)"},
      {R"("")", "'': empty"},
      {R"(".")", "'.': not a directory name of its own"},
      {R"("..")", "'..': not a directory name of its own"},
      {R"("a\tb")", R"('a\x09b': holds a control byte)"},
      {std::string(101, 'n'), "'" + std::string(101, 'n') + "': longer than 100 bytes"},
      {"\"\xff\xfe\"", R"('\xff\xfe': is not valid UTF-8)"},
      {"\"caf\xc3\"", R"('caf\xc3': is not valid UTF-8)"},
  };
  for (const auto& [yaml, why] : bad) {
    EXPECT_EQ(error_of("name: " + yaml + "\n" + kMinimal),
              "s.yaml:1: name: " + why + " (the name is a directory under the output root)")
        << yaml;
  }
  // accepted: printable text, UTF-8, spaces, a profile-like plus
  const std::vector<std::string> good = {"pick place", "caf\u00e9", "ur5+zvd", std::string(100, 'n'), ".hidden"};
  for (const std::string& ok : good) {
    auto s = parse_scenario("name: \"" + ok + "\"\n" + kMinimal, "s.yaml", "/base");
    ASSERT_TRUE(s) << ok << ": " << s.error().message;
    EXPECT_EQ(s->name, ok);
  }
  // a name from the file's stem is checked as well
  const std::string dir = ::testing::TempDir();
  const std::string dots = dir + "/..yaml";
  std::ofstream(dots) << kMinimal;
  auto s = load_scenario(dots);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, dots +
                                   ": name = '.': not a directory name of its own (the name is a directory "
                                   "under the output root); give `name:`");
}

}  // namespace
}  // namespace trajsim::sim
