// `trajsim plan`: the calculator. Phase times, coefficients and peaks of any profile.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/planners/topp.hpp"

namespace trajsim::cli {

/// What `plan --profile topp --robot FILE` takes of a robot: its torques along a path and its
/// limits, one entry per controlled joint.
struct PlanRobot {
  std::unique_ptr<planners::PathDynamics> dynamics;
  std::vector<double> effort;    //!< effort limits [N·m] or [N] (+inf: none)
  std::vector<double> velocity;  //!< velocity limits of the model (+inf: none)
};

/// Loads a robot file (URDF or MJCF) with a payload [kg] at its tool. The simulation's
/// executable supplies one (main.cpp: RobotPathDynamics of the loaded robot); the planner-only
/// build has none, and `plan --robot` is then an error.
using PlanRobotLoader = std::function<Result<PlanRobot>(const std::string& file, double payload)>;

/// Adds the `plan` subcommand to app; returns the function that runs it (its exit status).
std::function<int()> add_plan_command(CLI::App& app, PlanRobotLoader robot_loader = {});

}  // namespace trajsim::cli
