// What a compiled MuJoCo model offers trajsim, and everything that keeps trajsim from
// driving it: its joints, actuators, sites and bodies, and each unmet convention of
// robot.hpp, named with the element, the property that breaks it, and the fix.
// Robot::from_model refuses a model with problems and lists them all at once (not the first
// alone); `trajsim inspect ROBOT` prints the whole report.
//
// What trajsim needs of a model (robot.hpp):
//   - every actuator drives one hinge or slide joint through a joint transmission, at most
//     one per joint, whatever its name; those joints are the controlled ones, the other
//     hinges and slides passive (springs);
//   - each is a torque motor: gear 1, gaintype fixed with gain 1, biastype none, dyntype
//     none (trajsim's controller computes the torque; a position or velocity servo would
//     add MuJoCo's own loop to it);
//   - a ctrlrange, when limited, is symmetric: [-effort, effort], the effort limit;
//   - velocity limits, when given, are custom numerics velocity_limit:JOINT = V > 0;
//   - the tool is a site, named "tool" unless the scenario's `tool:` key names another.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <string>
#include <vector>

namespace trajsim::sim {

/// The report on one model.
struct ModelReport {
  struct Joint {
    std::string name;
    std::string type;                      //!< "hinge", "slide", "ball" or "free"
    bool limited = false;                  //!< jnt_limited
    double lower = 0;                      //!< [rad] or [m] when limited
    double upper = 0;                      //!< [rad] or [m] when limited
    double armature = 0;                   //!< dof_armature [kg·m²] or [kg]
    double damping = 0;                    //!< dof_damping [N·m·s/rad] or [N·s/m]
    double stiffness = 0;                  //!< jnt_stiffness [N·m/rad] or [N/m]
    std::string actuator;                  //!< the actuator driving it; "" when passive (or not a hinge or slide)
    std::optional<double> velocity_limit;  //!< from velocity_limit:NAME [rad/s] or [m/s]
  };
  struct Actuator {
    std::string name;                    //!< "" when unnamed
    std::string joint;                   //!< the joint it drives; "" when not a joint transmission
    std::string kind;                    //!< "torque motor", "position servo", "velocity servo", ...
    double gear = 0;                     //!< gear[0]
    std::optional<double> effort_limit;  //!< ctrlrange's upper end when ctrllimited (a torque motor's)
    std::optional<double> force_limit;   //!< forcerange's upper end when forcelimited
  };
  struct Site {
    std::string name, body;
  };
  struct Body {
    std::string name;
    double mass = 0;  //!< [kg]
  };
  std::string name;  //!< <mujoco model>, <robot name>
  std::vector<Joint> joints;
  std::vector<Actuator> actuators;
  std::vector<Site> sites;
  std::vector<Body> bodies;  //!< the world body aside
  double total_mass = 0;     //!< [kg], the bodies' sum
  std::string tool_site;     //!< the site asked for
  bool tool_found = false;
  /// Each unmet convention: "<element>: <what is wrong> (<the property and its value>).
  /// Fix: <what to write>". Empty: trajsim can drive the model.
  std::vector<std::string> problems;
};

/// The report on `m` with the tool at the site named `tool_site`.
ModelReport inspect_model(const mjModel* m, const std::string& tool_site);

/// The report as text for a terminal: the joints, actuators, sites and masses as tables,
/// then what trajsim needs: "ready" or each problem on its own line.
std::string report_text(const ModelReport& r);

}  // namespace trajsim::sim
