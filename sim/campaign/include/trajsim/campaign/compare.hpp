// compare: the same move with several profiles, side by side, and the checks
// that scenarios carry (`trajsim compare`, `trajsim check`).
#pragma once

#include <atomic>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/records/comparison.hpp"

namespace trajsim::sim {

/// Profiles compared when none are named: every point-to-point family.
std::vector<std::string> default_profiles();

/// The same for a scenario: its path profiles (cubic_spline, lspb, bspline5) for a
/// path scenario, default_profiles() otherwise.
std::vector<std::string> default_profiles(const Scenario& s);

/// Runs the scenario once per profile into <out_dir>/<profile>/ and writes
/// <out_dir>/comparison.{json,csv,md}. Every profile runs at its own minimum
/// time under the scenario's limits, or, when the scenario sets
/// profile.duration, all at that common duration. `progress` (may be null) is
/// called after each run with (done, total, profile). out_dir is locked while it is
/// written (DirectoryLock). `cancel` (may be null) stops the run in flight, which writes
/// nothing, and returns the error kInterrupted; finished runs stay, no table is written.
/// `jobs` runs that many profiles at once (threads sharing the robot's model read-only, as a
/// sweep's workers do); the rows, the tables and the error reported (the first failing
/// profile's, in the order given) are the same whatever it is, and `progress` is called from
/// one thread at a time.
Result<Comparison> compare_scenario(const Scenario& s, const std::vector<std::string>& profiles,
                                    const std::string& out_dir,
                                    const std::function<void(size_t, size_t, const std::string&)>& progress = {},
                                    const std::atomic<bool>* cancel = nullptr, unsigned jobs = 1);

/// A comparison's row: the run's summary, its move, settling and cycle times (cycle =
/// move + settling, unset when not settled), and out_dir, where the run's files are.
ComparisonRow comparison_row(const Summary& summary, const std::string& out_dir);

/// Writes <out_dir>/comparison.{json,csv,md} (an existing directory), each atomically.
std::optional<Error> write_comparison(const Comparison& c, const std::string& out_dir);

/// comparison.json: {"scenario", "runs": [summary + move_time, cycle_time]}.
nlohmann::ordered_json comparison_json(const Comparison& c);
/// comparison.csv: one header line, one row per profile. When the runs are of a path
/// scenario, seven columns follow: max_jerk, jerk_integral (planned), measured_max_jerk,
/// measured_jerk_integral (simulated; jerk the max over joints, integrals summed over
/// joints), path_max_deviation, path_rms_deviation, reference_max_deviation.
std::string comparison_csv(const Comparison& c);
/// comparison.md (and the terminal table): a table a person reads; a path
/// scenario's adds a second table (execution time, jerk, tracking, torque, path deviation).
std::string comparison_markdown(const Comparison& c);

/// Evaluates the scenario's checks on a comparison that ran every profile they name.
std::vector<CheckResult> evaluate_checks(const Scenario& s, const Comparison& c);

/// The scenario's checks whose metric path cannot name a number in any summary.json, found
/// before anything runs (`check`, `compare`): each path is walked, its indices aside, through
/// a summary with every optional group present; a key missing there (the error lists the
/// keys that exist) or a text field is an error naming the file, the line and the path. A
/// path into a group that is null in every template (the faults' optional parts) is accepted.
std::optional<Error> check_metric_paths(const Scenario& s);

/// The scenario's checks whose `profile`, `lower` or `than` is not a profile of the scenario's
/// kind (point-to-point families for a start/goal scenario, via-point ones for a path scenario;
/// either may carry a `+shaper`): an error naming the file, the check's line, its key and the
/// profiles there are, before anything runs (it blamed profile.type after the earlier runs).
std::optional<Error> check_check_profiles(const Scenario& s);

/// The profiles a scenario's checks name, in first-mention order.
std::vector<std::string> profiles_in_checks(const Scenario& s);

}  // namespace trajsim::sim
