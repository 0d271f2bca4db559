// Pareto: the time/jerk trade-off of a path scenario's bspline5 optimum over a
// list of jerk weights (`trajsim compare` writes pareto.{csv,md} beside the comparison).
//
// The optimum depends on the weights only through W_J / W_T (scaling the objective
// does not move its minimum), so the sweep keeps the scenario's W_T and varies W_J.
// W_J = 0 is the bound-limited minimum time.
#pragma once

#include <atomic>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "trajsim/scenario/scenario.hpp"

namespace trajsim::sim {

/// Jerk weights swept when none are given [s^5/rad^2].
std::vector<double> default_pareto_weights();

/// One optimum as the robot ran it (pareto_physics): the run's summary.json figures.
struct ParetoMeasured {
  double path_max_deviation = 0;        //!< path.max_deviation: simulated tool to the curve, over the move [m]
  double path_rms_deviation = 0;        //!< path.rms_deviation [m]
  double tool_max_error = 0;            //!< tracking.tool_max: simulated vs reference tool [m]
  double residual_amplitude = 0;        //!< vibration.amplitude: the ring-down's envelope at T [m]; 0: no ringing
  std::optional<double> settling_time;  //!< settling.time [s]; unset: never settled
};

/// One optimum of the sweep.
struct ParetoRow {
  double weight_time = 0;                  //!< W_T [1/s]
  double weight_jerk = 0;                  //!< W_J [s^5/rad^2]
  double execution_time = 0;               //!< sum h_i [s]
  double jerk_integral = 0;                //!< sum_j int (d^3 q_j / dt^3)^2 dt [rad^2/s^5]
  double max_jerk = 0;                     //!< max over joints of max |q_j'''| [rad/s^3]
  double max_velocity = 0;                 //!< max over joints of max |q_j'| [rad/s]
  int iterations = 0;                      //!< SLSQP objective evaluations
  double solve_time = 0;                   //!< [s]
  std::string status;                      //!< how SLSQP stopped
  std::optional<ParetoMeasured> measured;  //!< set by pareto_physics
};

/// The optimum for each W_J (in the order given) of a path scenario; errors name the
/// scenario (not a path scenario, an infeasible problem).
Result<std::vector<ParetoRow>> pareto_scenario(const Scenario& s, const std::vector<double>& weights_jerk);

/// Runs each row's optimum in physics: the scenario with its W_J, profile bspline5, into
/// out_dir/W_J=<w>/{run.h5,summary.json} (run_scenario, which plans the same optimum again:
/// the optimizer is deterministic), and sets the row's `measured`. `progress(i, n)` before
/// each run. Errors name the scenario and the weight; `cancel` (may be null) stops the run in
/// flight (it writes nothing) with the error kInterrupted.
std::optional<Error> pareto_physics(const Scenario& s, std::vector<ParetoRow>& rows, const std::string& out_dir,
                                    const std::function<void(std::size_t, std::size_t)>& progress = {},
                                    const std::atomic<bool>* cancel = nullptr);

/// pareto.csv: a header line and one row per weight; rows run in physics add the columns
/// path_max_deviation, path_rms_deviation, tool_max_error, residual_amplitude [m] and
/// settling_time [s] (empty: never settled).
std::string pareto_csv(const std::vector<ParetoRow>& rows);
/// pareto.md: the same as a table a person reads.
std::string pareto_markdown(const std::string& scenario, const std::vector<ParetoRow>& rows);

}  // namespace trajsim::sim
