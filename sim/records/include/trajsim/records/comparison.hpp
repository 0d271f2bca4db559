// Comparison: the results of one scenario run with several profiles, as plain
// data. campaign/compare.hpp makes it (compare_scenario); the tables
// (records/results_table.hpp) and the pictures (render/) read it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trajsim/records/summary.hpp"

namespace trajsim::sim {

/// One profile's row of a comparison.
struct ComparisonRow {
  Summary summary;
  double move_time = 0;                 //!< the move duration T [s]
  std::optional<double> settling_time;  //!< from T [s]; unset when not settled
  std::optional<double> cycle_time;     //!< move_time + settling_time [s]; unset when not settled
  std::string out_dir;                  //!< where this run's run.h5 and summary.json are
};

/// A comparison of one scenario.
struct Comparison {
  std::string scenario;
  std::vector<ComparisonRow> rows;  //!< in the order the profiles were given
};

/// The outcome of one `checks:` entry on a comparison (campaign's evaluate_checks; shown by
/// `check`, its JUnit file and report.html).
struct CheckResult {
  std::string name;  //!< e.g. "settling.time[scurve] <= 0.25"
  bool passed = false;
  std::string message;  //!< measured values and the rule, or why it could not be evaluated
};

}  // namespace trajsim::sim
