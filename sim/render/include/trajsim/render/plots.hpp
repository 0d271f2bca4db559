// Plots of recorded runs, drawn by the gnuplot program (pngcairo terminal; a
// script is piped to it, data inline as datablocks). Data come from run.h5;
// the plots show SI values except where a scale reads better (tool deviation
// in [mm], tracking error in [mrad] or [mm]), as their axis labels say.
//
// Per run (write_run_plots), in `dir`:
//   q.png qd.png qdd.png jerk.png   reference vs measured per joint; measured
//                                   qdd and jerk are finite differences of the
//                                   measured qd, clipped to 1.5x the range of the
//                                   reference (differencing amplifies the steps
//                                   of a sampled controller)
//                                   (a compliant robot's q.png: the motor side and the
//                                   link side, q + the spring in series, dashed)
//   error.png                       q_ref - q per joint
//   torque.png                      applied torque per actuator, limits dashed
//   deflection.png                  compliant robots: each spring's deflection [mrad, mm]
//   tool_deviation.png              |tool - tool reference| in the hold window:
//                                   linear up to 4x the band, and log scale
//   tool_acceleration.png           the tool's accelerometer (/tool/acceleration, tool
//                                   frame x y z) over the run, and the power spectral
//                                   density of the hold window (Welch, vibration.hpp;
//                                   each axis, log scale) with the closed-loop modes
//                                   at the goal marked, when the summary has them
//   tool_path.png                   path scenarios: the intended curve, the reference's and
//                                   the simulated tool path, in the XY plane and in 3-D [mm]
// Per comparison (write_comparison_plots), in `dir`:
//   settling.png                    the tool deviation of each profile after its
//                                   move ends, overlaid, linear and log
//   tool_error.png                  the same over the whole run, on one clock
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/records/h5_recorder.hpp"

namespace trajsim::sim {

/// What a run's plots need beyond run.h5.
struct PlotInfo {
  std::string title;                     //!< first line of every plot, e.g. "ur5_p2p / scurve / pd"
  std::vector<std::string> joint_names;  //!< per joint; empty: "joint 0", ...
  std::vector<bool> prismatic;           //!< per joint: [m] rather than [rad]; empty: all revolute
  std::vector<double> effort_limits;     //!< per actuator [N·m] or [N]; +inf or empty: none drawn
  double move_duration = 0;              //!< T [s]: where the hold window starts
  double band = 1e-4;                    //!< settling band [m]
  std::optional<double> settling_time;   //!< from T [s], when settled
  std::vector<double> mode_frequencies;  //!< closed-loop modes at the goal [Hz], marked on the spectrum
  /// A compliant robot's passive joints (the columns of RunData::deflection): names, and [m]
  /// rather than [rad]; with a deflection recorded, deflection.png shows them.
  std::vector<std::string> passive_names;
  std::vector<bool> passive_prismatic;
  /// Per controlled joint, the passive joint in series with it (a flexible joint's spring,
  /// on its axis) and the sign of its axis against the joint's, or -1: q.png then draws the
  /// link side, q + sign * deflection, beside the motor side.
  std::vector<std::pair<int, double>> series_spring;
  /// A path scenario's intended curve [m] (world frame); with it, tool_path.png.
  std::vector<std::array<double, 3>> curve;
};

/// Image sizes and density.
struct PlotOptions {
  int width = 1200;               //!< [px]
  int panel_height = 240;         //!< [px] per row of panels
  std::size_t max_points = 3000;  //!< rows plotted per series (evenly decimated beyond)
};

/// Writes the run's plots into `dir` (created if needed); returns their
/// paths. Errors: gnuplot missing or failing, an empty run.
Result<std::vector<std::string>> write_run_plots(const RunData& run, const PlotInfo& info, const std::string& dir,
                                                 const PlotOptions& options = {});

/// One profile in a comparison plot.
struct SettlingSeries {
  std::string label;                    //!< the profile
  const RunData* run = nullptr;         //!< its recording
  double move_duration = 0;             //!< its T [s]
  std::optional<double> settling_time;  //!< from T [s], when settled
};

/// Writes settling.png and tool_error.png into `dir` (created if needed);
/// returns their paths.
Result<std::vector<std::string>> write_comparison_plots(std::span<const SettlingSeries> series, double band,
                                                        const std::string& title, const std::string& dir,
                                                        const PlotOptions& options = {});

/// Writes pareto.png into `dir` (created if needed) from a comparison's pareto.csv: the
/// execution time against the jerk integral of each jerk weight W_J (log scale), each point
/// labelled with its W_J; with --pareto-runs' columns also the path deviation measured.
/// Returns its path. Errors: the file unreadable, without the columns, gnuplot failing.
Result<std::string> write_pareto_plot(const std::string& pareto_csv, const std::string& title, const std::string& dir,
                                      const PlotOptions& options = {});

}  // namespace trajsim::sim
