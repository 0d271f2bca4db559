// Writes the topp_ref input for a path scenario's topp plan (the cubic spline through the
// via points at the bspline5 optimum's times, the plant with its payload), and prints trajsim's
// own durations for the same grids.
#include <cstdio>
#include <limits>
#include <string>
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/physics/path_dynamics.hpp"
#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/planners/topp.hpp"
#include "trajsim/planners/via_points.hpp"
using namespace trajsim;
int main(int argc, char** argv) {
  const std::string scen = argv[1], out = argv[2];
  const double vmax_override = argc > 3 ? std::stod(argv[3]) : 0;  // 0: the scenario's
  const double amax_override = argc > 4 ? std::stod(argv[4]) : 0;
  auto s = sim::load_scenario(scen).value();
  auto robot = sim::Robot::load(s.robot).value();
  auto limits = sim::scenario_limits(s, robot);
  // SLSQP's optimum, as when the data was made (README.md, step 1)
  planners::BSpline5OptimizerOptions slsqp;
  slsqp.method = planners::BSpline5Method::slsqp;
  auto opt = planners::optimize_bspline5(s.cartesian->joints, limits, {s.profile.weight_time, s.profile.weight_jerk},
                                         slsqp)
                 .value();
  planners::ViaPoints via{opt.times, s.cartesian->joints};
  auto path = planners::plan_cubic_spline(via).value();
  auto loaded = robot.with_payload(s.payload.mass).value();
  mj_saveModel(loaded.model(), (out + ".mjb").c_str(), nullptr, 0);
  const double inf = std::numeric_limits<double>::infinity();
  planners::ToppLimits lim;
  auto eff = loaded.effort_limits();
  for (size_t j = 0; j < limits.size(); ++j) {
    lim.vmax.push_back(vmax_override > 0 ? vmax_override : limits[j].vmax.value_or(inf));
    lim.amax.push_back(amax_override > 0 ? amax_override : limits[j].amax.value_or(inf));
    lim.torque.push_back(eff[j] * s.profile.torque_fraction);
  }
  const size_t n = path.size();
  sim::RobotPathDynamics dyn(loaded);
  for (const char* scheme : {"collocation", "interpolation"}) {
    for (size_t N : {250, 1000, 4000}) {
      std::string f = out + "_" + scheme + "_" + std::to_string(N) + ".txt";
      FILE* o = std::fopen(f.c_str(), "w");
      std::fprintf(o, "model %s.mjb\njoints %zu\ndof", out.c_str(), n);
      for (auto& J : loaded.joints()) std::fprintf(o, " %d", J.dof_adr);
      std::fprintf(o, "\nqpos");
      for (auto& J : loaded.joints()) std::fprintf(o, " %d", J.qpos_adr);
      std::fprintf(o, "\nvmax");
      for (double v : lim.vmax) std::fprintf(o, " %.17g", v > 1e300 ? 1e9 : v);
      std::fprintf(o, "\namax");
      for (double v : lim.amax) std::fprintf(o, " %.17g", v > 1e300 ? 1e9 : v);
      std::fprintf(o, "\ntorque");
      for (double v : lim.torque) std::fprintf(o, " %.17g", v);
      std::fprintf(o, "\ngrid %zu\ndiscretization %s\nsegments %zu\n", N, scheme, path.axis(0).segments().size());
      const auto& segs0 = path.axis(0).segments();
      for (size_t k = 0; k < segs0.size(); ++k) {
        const double end = k + 1 < segs0.size() ? segs0[k + 1].start : path.duration();
        std::fprintf(o, "%.17g %.17g", segs0[k].start, end);
        for (size_t j = 0; j < n; ++j) {
          const auto& c = path.axis(j).segments()[k].c;
          std::fprintf(o, "  %.17g %.17g %.17g %.17g", c[0], c[1], c[2], c[3]);
        }
        std::fprintf(o, "\n");
      }
      std::fclose(o);
      auto disc = std::string(scheme) == "collocation" ? planners::ToppDiscretization::collocation
                                                       : planners::ToppDiscretization::interpolation;
      auto plan = planners::plan_topp(path, lim, {N, disc, &dyn});
      std::printf("%s %s %zu trajsim %.12f\n", f.c_str(), scheme, N, plan ? plan->trajectory.duration() : -1.0);
    }
  }
}
