#include "trajsim/campaign/pareto.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/io/text.hpp"

namespace trajsim::sim {

namespace {

// some row was run in physics (pareto_physics): the tables add its columns
bool any_measured(const std::vector<ParetoRow>& rows) {
  return std::any_of(rows.begin(), rows.end(), [](const ParetoRow& r) { return r.measured.has_value(); });
}

}  // namespace

std::vector<double> default_pareto_weights() { return {0, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1}; }

Result<std::vector<ParetoRow>> pareto_scenario(const Scenario& s, const std::vector<double>& weights_jerk) {
  const std::string src = s.path.empty() ? s.name : s.path;
  if (!s.cartesian) return Error{src + ": the Pareto sweep needs a path scenario (a `path:` block)"};
  auto robot = Robot::load(s.robot, s.tool);
  if (!robot) return Error{src + ": robot: " + robot.error().message};
  const auto limits = scenario_limits(s, *robot);
  std::vector<ParetoRow> rows;
  for (double wj : weights_jerk) {
    const planners::TimeJerkWeights w{s.profile.weight_time, wj};
    auto opt = planners::optimize_bspline5(s.cartesian->joints, limits, w);
    if (!opt) return Error{src + ": Pareto sweep, W_J = " + format_number(wj) + ": " + opt.error().message};
    ParetoRow r;
    r.weight_time = w.time;
    r.weight_jerk = w.jerk;
    r.execution_time = opt->execution_time;
    for (double x : opt->jerk_integral) r.jerk_integral += x;
    for (const auto& p : opt->peaks) {
      r.max_jerk = std::max(r.max_jerk, p.jerk);
      r.max_velocity = std::max(r.max_velocity, p.velocity);
    }
    r.iterations = opt->iterations;
    r.solve_time = opt->solve_time;
    r.status = opt->status;
    rows.push_back(r);
  }
  return rows;
}

std::optional<Error> pareto_physics(const Scenario& s, std::vector<ParetoRow>& rows, const std::string& out_dir,
                                    const std::function<void(std::size_t, std::size_t)>& progress,
                                    const std::atomic<bool>* cancel) {
  const std::string src = s.path.empty() ? s.name : s.path;
  auto robot = Robot::load(s.robot, s.tool);
  if (!robot) return Error{src + ": robot: " + robot.error().message};
  RunOptions options;
  options.robot = &*robot;
  options.cancel = cancel;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (progress) progress(i, rows.size());
    Scenario sw = s;
    sw.profile.weight_jerk = rows[i].weight_jerk;
    const std::string dir = out_dir + "/W_J=" + format_value("%g", rows[i].weight_jerk);
    auto run = run_scenario(sw, "bspline5", dir, options);
    if (!run)
      return Error{src + ": Pareto run, W_J = " + format_number(rows[i].weight_jerk) + ": " + run.error().message};
    if (run->cancelled) return Error{kInterrupted};
    const Summary& sum = run->summary;
    ParetoMeasured m;
    if (sum.path) {
      m.path_max_deviation = sum.path->max_deviation;
      m.path_rms_deviation = sum.path->rms_deviation;
    }
    m.tool_max_error = sum.tracking.tool_max;
    m.residual_amplitude = sum.vibration ? sum.vibration->amplitude : 0.0;
    m.settling_time = sum.settling.time;
    rows[i].measured = m;
  }
  return std::nullopt;
}

std::string pareto_csv(const std::vector<ParetoRow>& rows) {
  const bool measured = any_measured(rows);
  std::ostringstream os;
  os << "weight_time [1/s],weight_jerk [s^5/rad^2],execution_time [s],jerk_integral [rad^2/s^5],max_jerk [rad/s^3],"
        "max_velocity [rad/s],iterations,solve_time [s],status";
  if (measured) {
    os << ",path_max_deviation [m],path_rms_deviation [m],tool_max_error [m],residual_amplitude [m],settling_time [s]";
  }
  os << '\n';
  for (const auto& r : rows) {
    os << format_value("%.9g", r.weight_time) << ',' << format_value("%.9g", r.weight_jerk) << ','
       << format_value("%.9g", r.execution_time) << ',' << format_value("%.9g", r.jerk_integral) << ','
       << format_value("%.9g", r.max_jerk) << ',' << format_value("%.9g", r.max_velocity) << ',' << r.iterations << ','
       << format_value("%.6f", r.solve_time) << ',' << r.status;
    if (measured) {
      if (const auto& m = r.measured) {
        os << ',' << format_value("%.9g", m->path_max_deviation) << ',' << format_value("%.9g", m->path_rms_deviation)
           << ',' << format_value("%.9g", m->tool_max_error) << ',' << format_value("%.9g", m->residual_amplitude)
           << ',' << (m->settling_time ? format_value("%.9g", *m->settling_time) : std::string());
      } else {
        os << ",,,,,";
      }
    }
    os << '\n';
  }
  return os.str();
}

std::string pareto_markdown(const std::string& scenario, const std::vector<ParetoRow>& rows) {
  std::ostringstream os;
  os << "# " << scenario << ": time/jerk trade-off of the bspline5 optimum\n\n"
     << "| W_T [1/s] | W_J [s⁵/rad²] | execution time [s] | Σ∫jerk² [rad²/s⁵] | max \\|jerk\\| [rad/s³] | "
        "max \\|v\\| [rad/s] | iterations | solve time [s] |\n"
     << "|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : rows) {
    os << "| " << format_value("%.3g", r.weight_time) << " | " << format_value("%.3g", r.weight_jerk) << " | "
       << format_value("%.4f", r.execution_time) << " | " << format_value("%.5g", r.jerk_integral) << " | "
       << format_value("%.4g", r.max_jerk) << " | " << format_value("%.4g", r.max_velocity) << " | " << r.iterations
       << " | " << format_value("%.3f", r.solve_time) << " |\n";
  }
  os << "\nThe optimum depends on W_J / W_T only; W_J = 0 is the minimum time under the velocity, acceleration and\n"
        "jerk limits (imposed on the B-spline control points).\n";
  if (any_measured(rows)) {
    os << "\n## In physics\n\nEach optimum run on the robot (`W_J=<w>/`): the tool against the intended curve over "
          "the move, against its reference, and the ringing left at the end of the move.\n\n"
       << "| W_J [s⁵/rad²] | execution time [s] | path max dev [mm] | path RMS dev [mm] | tool max err [mm] | "
          "ring at T [mm] | settling [s] |\n"
       << "|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& r : rows) {
      if (!r.measured) continue;
      const auto& m = *r.measured;
      os << "| " << format_value("%.3g", r.weight_jerk) << " | " << format_value("%.4f", r.execution_time) << " | "
         << format_value("%.4g", 1e3 * m.path_max_deviation) << " | "
         << format_value("%.4g", 1e3 * m.path_rms_deviation) << " | " << format_value("%.4g", 1e3 * m.tool_max_error)
         << " | " << format_value("%.4g", 1e3 * m.residual_amplitude) << " | "
         << (m.settling_time ? format_value("%.4f", *m.settling_time) : std::string("not settled")) << " |\n";
    }
  }
  return os.str();
}

}  // namespace trajsim::sim
