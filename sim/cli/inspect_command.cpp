#include "inspect_command.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/model/compliance.hpp"
#include "trajsim/model/robot.hpp"

namespace trajsim::cli {
namespace {

struct InspectOptions {
  std::string robot;
  std::string tool = sim::kDefaultToolSite;
};

int run_inspect(const InspectOptions& o) {
  auto report = sim::Robot::inspect(o.robot, o.tool);
  if (!report) return fail("inspect", report.error());
  std::fputs(sim::report_text(*report).c_str(), stdout);
  if (!report->problems.empty()) {
    std::printf("\n%zu problem%s: trajsim cannot drive this model as it is\n", report->problems.size(),
                report->problems.size() == 1 ? "" : "s");
    return 1;
  }
  // the springs' modes, motors locked, at the model's reference pose
  auto robot = sim::Robot::load(o.robot, o.tool);
  if (!robot) return fail("inspect", robot.error());
  std::printf("\nmodes\n");
  if (robot->passive_joints().empty()) {
    std::printf("  rigid: no passive joint (spring), so no structural mode\n");
    return 0;
  }
  std::vector<double> q0;
  for (const auto& j : robot->joints()) q0.push_back(robot->model()->qpos0[j.qpos_adr]);
  auto modes = sim::vibration_modes(*robot, q0, sim::Motors::locked);
  if (!modes) return fail("inspect", modes.error());
  std::printf("  natural frequencies [Hz], motors locked, at qpos0: %s\n",
              sim::format_list(modes->frequencies, "%.4g").c_str());
  return 0;
}

}  // namespace

std::function<int()> add_inspect_command(CLI::App& app) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* cmd = app.add_subcommand("inspect", "List what a robot model offers trajsim and every property it lacks");
  cmd->footer(
      "Reads a URDF (with its <trajsim> overlay) or an MJCF file and lists its joints (type, range,\n"
      "armature, damping, stiffness, velocity limit, actuator), actuators (joint, kind, gear, limits),\n"
      "sites, body masses and, for a model trajsim can drive, the natural frequencies of its springs\n"
      "(passive joints, motors locked, at qpos0). Then what trajsim needs: each actuator a torque motor\n"
      "(gear 1, gain 1, no bias, no dynamics) on its own hinge or slide, found by its joint whatever\n"
      "its name; a symmetric ctrlrange as the effort limit; the tool site (--tool, the scenario's\n"
      "`tool:` key). Every unmet one is named with the property that breaks it and the fix.\n"
      "Exit status: 0 ready, 1 problems found, 2 the file cannot be read or compiled.");
  cmd->add_option("robot", o->robot, "robot file: .urdf or MJCF .xml")->required();
  cmd->add_option("--tool", o->tool, "the tool site's name (default: tool)");
  return [o] { return run_inspect(*o); };
}

}  // namespace trajsim::cli
