// The cycle-time tuner (`trajsim tune SCENARIO`): which profile family, which limits and
// which input shaper move the scenario's arm from start to goal and settle it within the
// band soonest, found by simulation.
//
// The search space. Each candidate is a profile name (`scurve`, `trapezoidal+zvd`): a
// point-to-point family, optionally shaped. Its free parameters are scale factors of the
// scenario's own limits, searched on a log scale inside a box:
//   k_a  every joint's amax times k_a (every family)
//   k_j  every joint's jmax times k_j (the S-curve only: the other families ignore jmax)
// vmax stays the scenario's (a drive's velocity limit is a hard one). A range LO:HI with
// LO == HI fixes the factor. Shapers are designed once, on the dominant closed-loop mode of
// the scenario as given (its natural frequency and damping ratio, read off a probe run),
// and that design is kept for every run, the robust cases included: the controller knows
// the nominal plant only.
//
// The objective. Every point is run in physics (run_scenario, through run_sweep) once per
// robust case (one case: the scenario as given). A point's cases are judged together:
//   feasible  every case ran (ok) without an actuator at its effort limit (saturated_time 0)
//   settled   every case ended its hold window within the band
//   cycle     max over the cases of move time + settling time [s]
// Points are ordered by class, then value: settled and feasible by cycle time; feasible
// but unsettled by the largest residual (settling.peak_deviation / band: the search walks
// towards the zeros of the residual, where settled points are, even on an undamped plant
// that never settles elsewhere); infeasible last, by saturated time. Ties go to the
// earlier point, so the order is total.
//
// The search (deterministic: nothing depends on timing or --jobs). Round 0 runs a grid per
// candidate (kGrid1 points in one dimension, kGrid2 x kGrid2 in two; one point when no
// factor is free) and its seeds: on a compliant robot, the factors at which a joint's
// acceleration time vmax / amax (k_a) or jerk time amax / jmax (k_j, the S-curve) is 1 ..
// kSeedPeriods damped periods of the design mode, the zeros of an undamped mode's residual,
// which a grid coarser than the residual's oscillation would step over; and the scenario's
// own limits (k_a = k_j = 1) when the box holds them. Each candidate's
// best grid local minima and seeds (at most kStarts, best first) start a compass search: each round runs the 2d points at
// +-h along each axis around every active centre; a better point becomes the centre, else h
// halves; a search ends when h < kMinStep (log units) or after kMaxRounds rounds. Every round
// is one sweep (its runs on the workers together); a point already run is not run again.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "trajsim/campaign/parallel_sweep.hpp"
#include "trajsim/records/comparison.hpp"
#include "trajsim/scenario/scenario.hpp"

namespace trajsim::sim {

inline constexpr int kTuneGrid1 = 7;          //!< grid points of a one-factor candidate
inline constexpr int kTuneGrid2 = 5;          //!< per axis, of a two-factor candidate
inline constexpr int kTuneStarts = 2;         //!< compass searches per candidate, at most
inline constexpr double kTuneMinStep = 1e-3;  //!< smallest compass step [log units: 0.1 %]
inline constexpr int kTuneMaxRounds = 16;     //!< compass rounds per search, at most
inline constexpr int kTuneSeedPeriods = 3;    //!< seeds at 1 .. 3 periods of the design mode

/// A factor's box: LO <= k <= HI (LO == HI: fixed).
struct TuneRange {
  double lo = 1, hi = 1;
  bool fixed() const { return lo == hi; }
  bool operator==(const TuneRange&) const = default;
};

/// `--robust KEY=LO:HI[:N]`: each point is judged on its worst case over N evenly spaced
/// values of one scenario key (e.g. payload.mass), LO and HI included.
struct TuneRobust {
  std::string key;
  std::vector<double> values;
};

/// Parses "LO:HI" or a single value V (V:V) into a range; `what` names the option in errors.
Result<TuneRange> parse_tune_range(const std::string& text, const std::string& what);
/// Parses "KEY=LO:HI" or "KEY=LO:HI:N" (N >= 2, default 3).
Result<TuneRobust> parse_tune_robust(const std::string& text);

/// The default candidates: every point-to-point family unshaped, and the trapezoid with
/// each of the ZV, ZVD, MZV and EI shapers (the shaped ones only on a compliant robot).
std::vector<std::string> default_tune_profiles();

struct TuneOptions {
  std::string out_dir;                //!< see tune_outputs below
  std::vector<std::string> profiles;  //!< candidates (empty: default_tune_profiles())
  TuneRange amax{0.25, 2.0};          //!< k_a
  TuneRange jmax{0.25, 4.0};          //!< k_j (S-curve)
  std::optional<TuneRobust> robust;
  int jobs = 1;
  /// Keep every run's run.h5; else only each candidate's best point's (summary.json always).
  bool keep_runs = false;
  const std::atomic<bool>* cancel = nullptr;
  /// Called after each run: the round, its progress, and the runs of earlier rounds.
  std::function<void(int round, const SweepProgress&, std::size_t runs_before)> progress;
};

/// The shaper design the shaped candidates use.
struct TuneDesign {
  double natural_frequency = 0;  //!< [Hz]
  double damping_ratio = 0;
};

/// One point of the search, judged on all its cases.
struct TunePoint {
  std::size_t index = 0;     //!< evaluation order (round, then candidate, then point)
  int round = 0;             //!< 0: the grid
  std::string profile;       //!< the candidate
  double amax_scale = 1;     //!< k_a
  double jmax_scale = 1;     //!< k_j (1 for families without jerk)
  std::vector<double> amax;  //!< per joint, the scaled limits run
  std::vector<double> jmax;  //!< per joint (the S-curve's; else the scenario's)
  bool feasible = false;
  bool settled = false;
  double move_time = 0;                 //!< max over the cases [s]
  std::optional<double> settling_time;  //!< max over the cases [s]; unset: a case never settled
  std::optional<double> cycle_time;     //!< max over the cases of move + settling [s]
  double residual = 0;                  //!< max over the cases of settling.peak_deviation / band
  double peak_torque_fraction = 0;      //!< max over cases and actuators of peak / limit
  double saturated_time = 0;            //!< max over the cases [s]
  std::vector<std::string> runs;        //!< the case runs' directories, relative to out_dir
};

/// Whether the candidate's jmax is one of its factors (k_j): the S-curve, shaped or not.
bool tune_uses_jerk(const std::string& profile);

/// a before b in the tuner's order (see above).
bool tune_better(const TunePoint& a, const TunePoint& b);

struct TuneOutcome {
  std::string scenario;               //!< its name
  std::optional<TuneDesign> design;   //!< unset: a rigid robot (no shaped candidates)
  std::vector<std::string> profiles;  //!< the candidates searched
  TuneRange amax_box, jmax_box;       //!< the boxes searched (options.amax, options.jmax)
  std::string probe_profile;          //!< the scenario as given (probe/): its profile
  std::optional<double> probe_cycle;  //!< and its cycle time [s]; unset: it never settled
  std::optional<TuneRobust> robust;   //!< options.robust
  std::vector<TunePoint> history;     //!< every point, by index
  std::vector<std::size_t> best;      //!< per candidate (profiles order), its best point's index
  std::size_t overall = 0;            //!< the best point of all
  std::vector<std::size_t> pareto;    //!< the settled, feasible points no other beats in both
                                      //!< move and settling time, by move time
  std::size_t runs = 0;               //!< simulations (points x cases + the probe)
  int rounds = 0;                     //!< rounds run (the grid included)
  double wall_s = 0;                  //!< wall time [s] (reported, never in the tables)
  bool interrupted = false;           //!< options.cancel stopped it: no tables written
  /// comparison.{json,csv,md}: the scenario as given ("<profile> (as given)"), then each
  /// candidate's best ("<profile> k_a=... [k_j=...]"), each row its worst case's run
  Comparison comparison;
};

/// Runs the search on a point-to-point scenario and writes, in out_dir:
///   probe/                  the scenario as given (run.h5, summary.json): the shaper design
///   rounds/NN/              each round's sweep (plan.json, runs/, sweep.{csv,json,md}); each run
///                           keeps summary.json, and run.h5 only for its candidate's best point
///                           (every run's with keep_runs)
///   history.csv             one row per point, by index
///   pareto.csv              the Pareto set of (move time, settling time)
///   tune.md, tune.json      per candidate its best; the best of all against the best unshaped
///   comparison.{json,csv,md}  the scenario as given and each candidate's best, side by side (the
///                           comparison files of `trajsim compare`; rows: TuneOutcome::comparison)
///   best.yaml               the scenario with the best point's profile: ready to run
/// Every table is written after the last round, atomically. Bad input (a path scenario, a
/// limit the scenario lacks, a shaped candidate on a rigid robot, a bad range) is an Error
/// before anything runs.
Result<TuneOutcome> run_tune(const Scenario& s, const TuneOptions& options);

/// The tables (exposed for tests; run_tune writes them).
std::string tune_history_csv(const TuneOutcome& t);
std::string tune_pareto_csv(const TuneOutcome& t);
std::string tune_markdown(const TuneOutcome& t);
std::string tune_json(const TuneOutcome& t);

}  // namespace trajsim::sim
