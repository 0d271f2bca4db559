// Metrics: the numbers a run is judged by (docs/ARCHITECTURE.md "Metrics"), computed from the
// recorded series only. MetricsAccumulator is a SampleSink: it streams tracking
// and torque statistics in O(joints) memory and keeps the tool deviations of
// the hold window only, so memory is bounded by hold / period, not run length.
//
// Time bookkeeping (the rules every metric below follows):
//   - samples arrive in time order at a constant period dt; a time tolerance
//     of dt / 1000 absorbs rounding in the sample times;
//   - the move is [0, T], the hold window [T, T + hold], the run [0, T + hold];
//     samples outside the run are ignored;
//   - maxima and peaks are taken over the samples inside the interval (the
//     sample at t = T belongs to both the move and the hold window);
//   - integrals and RMS use the rectangle rule of the zero-order hold: sample k
//     stands for the interval [t_k, t_k + dt) clipped to the interval being
//     measured. On a grid t_k = k dt, the sample at the interval's end thus has
//     weight 0, and a constant c integrates to exactly c times the length.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/metrics/sample.hpp"

namespace trajsim::sim {

/// Tracking error over the move [0, T].
struct TrackingMetrics {
  /// Per joint: RMS of q_ref - q over the move (time-weighted, see above), in [rad] or [m].
  std::vector<double> joint_rms;
  /// Per joint: max |q_ref - q| over the move samples, in [rad] or [m].
  std::vector<double> joint_max;
  /// RMS of |tool_ref - tool| (Euclidean distance) over the move [m].
  double tool_rms = 0.0;
  /// Max of |tool_ref - tool| over the move samples [m].
  double tool_max = 0.0;

  bool operator==(const TrackingMetrics&) const = default;
};

/// Actuator effort over the whole run [0, T + hold].
struct TorqueMetrics {
  /// Per actuator: peak |tau| in [N·m] or [N].
  std::vector<double> peak;
  /// Per actuator: RMS of tau (time-weighted) in [N·m] or [N].
  std::vector<double> rms;
  /// Per actuator: peak / effort limit, dimensionless; 0 for an unlimited
  /// actuator (the limit of peak / limit as the limit grows: it keeps the
  /// array numeric, so `check` can compare its max against a threshold).
  std::vector<double> peak_fraction;
  /// Total time during which at least one actuator was saturated [s]: the sum
  /// of the weights (dt, clipped to the run) of samples with any flag set.
  double saturated_time = 0.0;
  /// Energy [J] = ∫ |tau · qd| dt = ∫ |Σ_i tau_i qd_i| dt (docs/ARCHITECTURE.md "Metrics":
  /// sample k's torque held over its interval, times the trapezoid of qd_k and qd_k+1, so
  /// second order in dt), with the measured velocity qd (what the
  /// encoders read: the motor side of a flexible joint, so this is the
  /// actuators' own power). The absolute value is of the total power: the
  /// drives share one DC bus (as a UR's do), so a braking joint's power feeds
  /// the others and only the net is drawn from, or dumped into, the bus. It is
  /// <= ∫ Σ_i |tau_i qd_i| dt (no sharing between joints) and >= |∫ tau · qd dt|.
  double energy = 0.0;

  bool operator==(const TorqueMetrics&) const = default;
};

/// Tool motion in the hold window [T, T + hold], as deviations d(t) = tool(t) - target.
struct SettlingMetrics {
  /// True when the tool ends the hold window within the band (the last hold
  /// sample has |d| <= band). False also when the hold window has no samples.
  /// A run that stopped early is judged on the samples it produced (its
  /// summary says ok = false).
  bool settled = false;
  /// Settling time from T [s]: t_j - T for the first sample j of the final run
  /// of in-band samples (|d| <= band, inclusive), clamped at 0; exactly 0 when
  /// every hold sample is in band; unset when not settled. Resolution one sample
  /// period: the true last exit from the band lies in (t_{j-1}, t_j], so this
  /// is an upper bound that is at most dt late.
  std::optional<double> time;
  /// The settling band [m] (a copy of the configuration).
  double band = 0.0;
  /// Largest |d| over the hold samples [m], the lag at t = T included (so it is
  /// the end-of-move lag when that is the largest: not an overshoot).
  double peak_deviation = 0.0;
  /// The tool's final distance from the target [m]: |d_f|, where the final
  /// deviation d_f is the mean of d over the last quarter of the hold samples
  /// (at least one). A static offset (a wrong payload model, gravity the
  /// controller does not cancel) shows here; 0 with no hold sample.
  double offset = 0.0;
  /// The end of the end-of-move transient [s from T]: at T the tool lags its final
  /// position by d_f - d_0 (d_0 the deviation at the first hold sample); the
  /// transient is the approach that closes this lag, and it ends at the first hold
  /// sample j that is within the band of the final position (|d_j - d_f| <= band)
  /// or past it along the approach direction u = (d_f - d_0) / |d_f - d_0|
  /// ((d_j - d_f) . u >= 0). Such a sample always exists (the last quarter's
  /// projections average to 0). 0 when |d_f - d_0| <= 1e-12 m (no lag to close);
  /// unset with no hold sample, or when NaN deviations leave none.
  std::optional<double> arrival;
  /// How far the tool passes its final position along the approach direction
  /// [m]: max over the hold samples of (d_j - d_f) . u, at least 0 (the classical
  /// step-response overshoot, measured from the final value). With no lag to
  /// close (|d_f - d_0| <= 1e-12 m) it is max_j |d_j - d_f|: every departure counts.
  double overshoot = 0.0;
  /// Peak-to-peak residual vibration [m] after the transient, over the hold
  /// samples from the arrival on: d is projected onto the principal axis (the
  /// eigenvector of the largest eigenvalue of the covariance of those d) and this
  /// is max - min of the projection. For motion along a line it is the full swing
  /// (|d| would fold a swing about the target in two); it does not depend on the
  /// world frame; for an elliptic orbit it is the major axis. 0 with fewer than
  /// two samples from the arrival on.
  double residual_pp = 0.0;
  /// Dominant frequency of the deviation [Hz], or unset when there is no
  /// oscillation to speak of. See dominant_frequency() for the estimator.
  std::optional<double> frequency;

  bool operator==(const SettlingMetrics&) const = default;
};

/// Everything finish() reports, in the groups of summary.json.
struct Metrics {
  TrackingMetrics tracking;
  TorqueMetrics torque;
  SettlingMetrics settling;

  bool operator==(const Metrics&) const = default;
};

/// What the accumulator needs to know about the run.
struct MetricsConfig {
  /// Number of joints (== actuators); every span of every sample has this size.
  int joints = 0;
  /// Effort limit per actuator in [N·m] or [N]; +inf where unlimited.
  std::vector<double> effort_limits;
  /// Move duration T [s], >= 0.
  double duration = 0.0;
  /// Hold window after T [s], >= 0 (scenario `hold`, default 1 s).
  double hold = 1.0;
  /// Settling band [m], > 0 (scenario `band`, default 0.1 mm).
  double band = 1e-4;
  /// The tool position the reference implies at the end of the move [m].
  Eigen::Vector3d tool_target = Eigen::Vector3d::Zero();
  /// Sample period dt [s], > 0: the spacing of the samples the sink receives.
  double sample_period = 1e-3;
};

/// Checks a MetricsConfig; the error names the field, the value and the rule.
Result<MetricsConfig> validate(const MetricsConfig& config);

/// Streams samples into the metrics of one run.
class MetricsAccumulator : public SampleSink {
 public:
  /// An accumulator for a validated config (see validate()).
  static Result<MetricsAccumulator> create(const MetricsConfig& config);

  /// Adds one sample. Samples must come in time order; spans must have
  /// config.joints entries (a mismatch is a programmer error: std::invalid_argument).
  /// No allocation: the hold storage is reserved at construction.
  void add(const Sample& s) override;

  /// The metrics of the samples added so far. Can be called more than once.
  Metrics finish() const;

  /// The configuration this accumulator was created with.
  const MetricsConfig& config() const { return config_; }

  /// Number of hold-window deviations currently stored.
  std::size_t hold_samples() const { return hold_d_.size(); }

  /// The hold-window deviations tool - target [m] stored so far, in time order.
  std::span<const Eigen::Vector3d> hold_deviations() const { return hold_d_; }

  /// The most hold-window deviations a stream at the configured period can
  /// produce: floor((hold + 2 tol) / dt) + 1, tol = dt / 1000. Reserved up
  /// front; independent of the move duration.
  std::size_t hold_capacity() const;

 private:
  explicit MetricsAccumulator(const MetricsConfig& config);

  MetricsConfig config_;
  double tol_ = 0.0;  // time tolerance [s]

  // move [0, T]: per joint sum of w e^2 and max |e|, tool likewise
  std::vector<double> joint_sq_, joint_max_;
  double tool_sq_ = 0.0, tool_max_ = 0.0, move_weight_ = 0.0;
  // run [0, T + hold]: per actuator sum of w tau^2 and peak |tau|
  std::vector<double> torque_sq_, torque_peak_;
  double run_weight_ = 0.0, saturated_time_ = 0.0, energy_ = 0.0;
  // the last run sample's torque, velocity and weight: its energy waits for the next velocity
  std::vector<double> pending_torque_, pending_qd_;
  double pending_weight_ = 0.0;
  // hold window: sample times [s] and deviations tool - target [m]
  std::vector<double> hold_t_;
  std::vector<Eigen::Vector3d> hold_d_;
};

/// Dominant frequency [Hz] of a 3-D deviation series d[k] = d(k dt), dt in [s].
///
/// Estimator: a Hann window w over the n samples; each component detrended by
/// the w-weighted least-squares line (so the windowed residual has no DC and no
/// first moment: a slow creep and the offset do not leak into the spectrum,
/// and a transient at the window start, which the window attenuates, is not
/// swamped by the leakage of its own mean); the power spectra of the three
/// windowed components summed (independent of the frame; for motion along a
/// line it is the spectrum of the projected signal). A radix-2 FFT, zero-padded
/// to the next power of two >= n (grid spacing <= 1 / (n dt)), finds the
/// highest bin in [0, 1/(2 dt)]; a golden-section search (30 steps) on the
/// exact windowed DTFT power between its two neighbours refines it (the
/// bracket lies inside the main lobe, half-width 2 / (n dt), where the power
/// is unimodal). For a single damped mode the window does not bias the peak
/// (the spectrum of a positive envelope peaks at zero offset); the residual
/// bias, from the mirror peak at -f, is measured below 0.1 % for zeta <= 0.1
/// and 0.3 % for three periods of a sine. Cost O(n log n) + 30 O(n): ~3 ms
/// for n = 10,000.
///
/// Unset ("no oscillation") when: n < 8; or the detrended signal stays within
/// 1e-12 m of zero (a still tool, a constant offset, a pure linear drift); or
/// the highest bin (and so the estimate) lies below 2 / (n dt), fewer than two
/// periods per window. That is where the main lobe of a non-oscillating
/// component peaks (measured below 1.5 cycles per window for exponential
/// approaches of any rate). Limitation: when such a component carries more
/// spectral power than the vibration riding on it (a slow approach with a
/// small vibration), the result is unset rather than the vibration's frequency.
std::optional<double> dominant_frequency(std::span<const Eigen::Vector3d> d, double dt);

}  // namespace trajsim::sim
