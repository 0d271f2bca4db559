#include "trajsim/metrics/metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace trajsim::sim {
namespace {

using std::numbers::pi;

// sample times may carry rounding: a thousandth of a period never moves a
// sample of a constant-period stream across an interval boundary
constexpr double kTimeTolFraction = 1e-3;
// more hold samples than this is surely a configuration mistake (32 bytes each: 3.2 GB)
constexpr double kMaxHoldSamples = 1e8;

// frequency estimator (see dominant_frequency in metrics.hpp)
constexpr std::size_t kMinFrequencySamples = 8;
constexpr double kStillAmplitude = 1e-12;  // [m]
constexpr double kNoLag = 1e-12;           // [m]: |d_f - d_0| below it, no end-of-move lag to close
constexpr double kMinCycles = 2.0;         // periods that must fit in the window
constexpr std::size_t kPadFactor = 1;      // FFT size: the next power of two >= kPadFactor n
constexpr int kGoldenIterations = 30;      // shrinks the 2-bin bracket by 0.618^30 ~ 5e-7

// the weight of the sample at t in [lo, hi]: its zero-order-hold interval
// [t, t + dt) clipped to [lo, hi]
double weight(double t, double dt, double lo, double hi) {
  return std::clamp(std::min(t + dt, hi) - std::max(t, lo), 0.0, dt);
}

// time-weighted RMS; with zero total weight the interval held a single sample
// at its end (a zero-length move), whose value is the max
double rms(double sum_sq, double total_weight, double max_abs) {
  return total_weight > 0 ? std::sqrt(sum_sq / total_weight) : max_abs;
}

// ---------------------------------------------------------------- spectrum

// a complex number as two doubles: std::complex's operator* checks for NaN
// (__muldc3) and is several times slower in an FFT loop
struct Cplx {
  double re = 0.0, im = 0.0;
};

// twiddles exp(-2 pi i k / n), k < n / 2, each from its own sin/cos
std::vector<Cplx> twiddles(std::size_t n) {
  std::vector<Cplx> w(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const double phi = -2.0 * pi * static_cast<double>(k) / static_cast<double>(n);
    w[k] = {std::cos(phi), std::sin(phi)};
  }
  return w;
}

// in-place iterative radix-2 forward FFT (e^{-i...}); a.size() is a power of 2
// and w = twiddles(a.size())
void fft(std::vector<Cplx>& a, const std::vector<Cplx>& w) {
  const std::size_t n = a.size();
  // bit-reversal permutation
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  // butterflies
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len / 2, step = n / len;
    for (std::size_t i = 0; i < n; i += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const Cplx& tw = w[k * step];
        Cplx& u = a[i + k];
        Cplx& v = a[i + k + half];
        const Cplx x{v.re * tw.re - v.im * tw.im, v.re * tw.im + v.im * tw.re};
        v = {u.re - x.re, u.im - x.im};
        u = {u.re + x.re, u.im + x.im};
      }
    }
  }
}

// the three windowed components, one array each, zero-padded to a multiple of 4
struct Windowed {
  std::vector<double> x[3];
};

// summed power of the three windowed components at frequency f [Hz]: the
// exact DTFT. Four phasors, for samples 4j + l, advance by e^{-i 4 theta}
// (independent chains the CPU runs in parallel); each block of 1024 samples
// restarts them from sin/cos so rounding cannot accumulate.
double dtft_power(const Windowed& xw, double dt, double f) {
  constexpr std::size_t kLanes = 4, kBlock = 1024;
  const double theta = -2.0 * pi * f * dt;
  const double c4 = std::cos(kLanes * theta), s4 = std::sin(kLanes * theta);
  const std::size_t n = xw.x[0].size();  // a multiple of kLanes
  const double* x0 = xw.x[0].data();
  const double* x1 = xw.x[1].data();
  const double* x2 = xw.x[2].data();
  double re0[kLanes] = {}, re1[kLanes] = {}, re2[kLanes] = {};
  double im0[kLanes] = {}, im1[kLanes] = {}, im2[kLanes] = {};
  for (std::size_t start = 0; start < n; start += kBlock) {
    double zr[kLanes], zi[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      zr[l] = std::cos(theta * static_cast<double>(start + l));
      zi[l] = std::sin(theta * static_cast<double>(start + l));
    }
    const std::size_t end = std::min(n, start + kBlock);
    for (std::size_t k = start; k < end; k += kLanes) {
      for (std::size_t l = 0; l < kLanes; ++l) {
        re0[l] += zr[l] * x0[k + l];
        re1[l] += zr[l] * x1[k + l];
        re2[l] += zr[l] * x2[k + l];
        im0[l] += zi[l] * x0[k + l];
        im1[l] += zi[l] * x1[k + l];
        im2[l] += zi[l] * x2[k + l];
        const double nr = zr[l] * c4 - zi[l] * s4;
        zi[l] = zr[l] * s4 + zi[l] * c4;
        zr[l] = nr;
      }
    }
  }
  double r0 = 0, r1 = 0, r2 = 0, i0 = 0, i1 = 0, i2 = 0;
  for (std::size_t l = 0; l < kLanes; ++l) {
    r0 += re0[l];
    r1 += re1[l];
    r2 += re2[l];
    i0 += im0[l];
    i1 += im1[l];
    i2 += im2[l];
  }
  return r0 * r0 + r1 * r1 + r2 * r2 + i0 * i0 + i1 * i1 + i2 * i2;
}

}  // namespace

// ---------------------------------------------------------------- config

Result<MetricsConfig> validate(const MetricsConfig& c) {
  if (c.joints < 1) return invalid("metrics.joints", c.joints, "must be >= 1");
  if (c.effort_limits.size() != static_cast<std::size_t>(c.joints)) {
    return Error{"metrics.effort_limits: " + std::to_string(c.effort_limits.size()) + " entries for " +
                 std::to_string(c.joints) + " joints"};
  }
  for (std::size_t i = 0; i < c.effort_limits.size(); ++i) {
    // +inf (unlimited) passes; NaN fails the comparison
    if (!(c.effort_limits[i] > 0)) {
      return invalid("metrics.effort_limits[" + std::to_string(i) + "]", c.effort_limits[i],
                     "must be > 0 (+inf for unlimited)");
    }
  }
  if (!std::isfinite(c.duration) || c.duration < 0) {
    return invalid("metrics.duration", c.duration, "must be finite and >= 0");
  }
  if (!std::isfinite(c.hold) || c.hold < 0) return invalid("metrics.hold", c.hold, "must be finite and >= 0");
  if (!std::isfinite(c.band) || c.band <= 0) return invalid("metrics.band", c.band, "must be finite and > 0");
  if (!std::isfinite(c.sample_period) || c.sample_period <= 0) {
    return invalid("metrics.sample_period", c.sample_period, "must be finite and > 0");
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c.tool_target[i])) {
      return invalid("metrics.tool_target[" + std::to_string(i) + "]", c.tool_target[i], "must be finite");
    }
  }
  if (c.hold / c.sample_period > kMaxHoldSamples) {
    return invalid("metrics.hold", c.hold,
                   "hold / sample_period exceeds " + format_number(kMaxHoldSamples) + " samples");
  }
  return c;
}

// ---------------------------------------------------------------- accumulator

Result<MetricsAccumulator> MetricsAccumulator::create(const MetricsConfig& config) {
  auto valid = validate(config);
  if (!valid) return valid.error();
  return MetricsAccumulator(*valid);
}

MetricsAccumulator::MetricsAccumulator(const MetricsConfig& config)
    : config_(config),
      tol_(kTimeTolFraction * config.sample_period),
      joint_sq_(config.joints, 0.0),
      joint_max_(config.joints, 0.0),
      torque_sq_(config.joints, 0.0),
      torque_peak_(config.joints, 0.0),
      pending_torque_(config.joints, 0.0),
      pending_qd_(config.joints, 0.0) {
  hold_t_.reserve(hold_capacity());
  hold_d_.reserve(hold_capacity());
}

std::size_t MetricsAccumulator::hold_capacity() const {
  return static_cast<std::size_t>(std::floor((config_.hold + 2 * tol_) / config_.sample_period)) + 1;
}

void MetricsAccumulator::add(const Sample& s) {
  const std::size_t n = joint_sq_.size();
  if (s.q_ref.size() != n || s.q.size() != n || s.qd.size() != n || s.torque.size() != n || s.saturated.size() != n) {
    throw std::invalid_argument("MetricsAccumulator::add: every joint span of a sample must have " + std::to_string(n) +
                                " entries");
  }
  const double t = s.t, dt = config_.sample_period;
  const double move_end = config_.duration, run_end = config_.duration + config_.hold;
  if (t < -tol_ || t > run_end + tol_) return;

  // move [0, T]: joint and tool tracking errors
  if (t <= move_end + tol_) {
    const double w = weight(t, dt, 0.0, move_end);
    for (std::size_t i = 0; i < n; ++i) {
      const double e = std::abs(s.q_ref[i] - s.q[i]);
      joint_sq_[i] += w * e * e;
      joint_max_[i] = std::max(joint_max_[i], e);
    }
    const double e = (s.tool_ref - s.tool).norm();
    tool_sq_ += w * e * e;
    tool_max_ = std::max(tool_max_, e);
    move_weight_ += w;
  }

  // run [0, T + hold]: torque, power, saturation
  const double w = weight(t, dt, 0.0, run_end);
  // the previous sample's torque was held over [t_prev, t): its power there, with the
  // velocity's trapezoid (second order in dt; the rectangle's q̇(t_prev) is first order)
  if (pending_weight_ > 0) {
    double held_power = 0.0;
    for (std::size_t i = 0; i < n; ++i) held_power += pending_torque_[i] * 0.5 * (pending_qd_[i] + s.qd[i]);
    energy_ += pending_weight_ * std::abs(held_power);
  }
  bool any_saturated = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = s.torque[i];
    torque_sq_[i] += w * tau * tau;
    torque_peak_[i] = std::max(torque_peak_[i], std::abs(tau));
    pending_torque_[i] = tau;
    pending_qd_[i] = s.qd[i];
    any_saturated = any_saturated || s.saturated[i];
  }
  pending_weight_ = w;
  if (any_saturated) saturated_time_ += w;
  run_weight_ += w;

  // hold window [T, T + hold]: keep the deviation
  if (t >= move_end - tol_) {
    hold_t_.push_back(t);
    hold_d_.push_back(s.tool - config_.tool_target);
  }
}

Metrics MetricsAccumulator::finish() const {
  const std::size_t n = joint_sq_.size();
  Metrics m;

  // tracking
  TrackingMetrics& tr = m.tracking;
  tr.joint_rms.resize(n);
  tr.joint_max = joint_max_;
  for (std::size_t i = 0; i < n; ++i) tr.joint_rms[i] = rms(joint_sq_[i], move_weight_, joint_max_[i]);
  tr.tool_rms = rms(tool_sq_, move_weight_, tool_max_);
  tr.tool_max = tool_max_;

  // torque
  TorqueMetrics& tq = m.torque;
  tq.peak = torque_peak_;
  tq.rms.resize(n);
  tq.peak_fraction.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    tq.rms[i] = rms(torque_sq_[i], run_weight_, torque_peak_[i]);
    const double limit = config_.effort_limits[i];
    tq.peak_fraction[i] = std::isinf(limit) ? 0.0 : torque_peak_[i] / limit;
  }
  tq.saturated_time = saturated_time_;
  // a last sample of non-zero weight has no successor: its own power, held
  double last_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) last_power += pending_torque_[i] * pending_qd_[i];
  tq.energy = energy_ + pending_weight_ * std::abs(last_power);

  // settling: the last hold sample outside the band decides
  SettlingMetrics& st = m.settling;
  st.band = config_.band;
  const std::size_t h = hold_d_.size();
  std::size_t last_out = h;  // h: none outside
  for (std::size_t j = h; j-- > 0;) {
    // written so that a NaN deviation counts as outside
    if (!(hold_d_[j].norm() <= config_.band)) {
      last_out = j;
      break;
    }
  }
  if (h > 0 && last_out != h - 1) {
    st.settled = true;
    st.time = last_out == h ? 0.0 : std::max(0.0, hold_t_[last_out + 1] - config_.duration);
  }

  // the peak: the largest distance from the target, the lag at T included
  for (const Eigen::Vector3d& d : hold_d_) st.peak_deviation = std::max(st.peak_deviation, d.norm());
  if (h == 0) return m;  // no hold sample: no transient, no frequency

  // the final deviation: the mean over the last quarter of the hold samples
  const std::size_t tail = std::max<std::size_t>(1, h / 4);
  Eigen::Vector3d final_d = Eigen::Vector3d::Zero();
  for (std::size_t j = h - tail; j < h; ++j) final_d += hold_d_[j];
  final_d /= static_cast<double>(tail);
  st.offset = final_d.norm();

  // the end-of-move transient closes the lag d_f - d_0; it ends at the first sample
  // within the band of the final position or past it along the approach direction
  const Eigen::Vector3d approach = final_d - hold_d_[0];
  const bool lag = approach.norm() > kNoLag;
  const Eigen::Vector3d u = lag ? Eigen::Vector3d(approach.normalized()) : Eigen::Vector3d::Zero();
  std::size_t arrival = h;  // h: none (NaN deviations)
  for (std::size_t j = 0; j < h && lag; ++j) {
    const Eigen::Vector3d r = hold_d_[j] - final_d;
    if (r.norm() <= config_.band || r.dot(u) >= 0) {
      arrival = j;
      break;
    }
  }
  if (!lag) arrival = 0;
  if (arrival < h) {
    const double after = hold_t_[arrival] - config_.duration;
    st.arrival = after < tol_ ? 0.0 : after;  // the sample at T, to rounding, is at 0
  }

  // overshoot: past the final position along the approach (every departure without a lag)
  for (std::size_t j = arrival; j < h; ++j) {
    const Eigen::Vector3d r = hold_d_[j] - final_d;
    st.overshoot = std::max(st.overshoot, lag ? r.dot(u) : r.norm());
  }

  // residual vibration after the transient: range of the projection on the principal axis
  const std::span<const Eigen::Vector3d> residual = arrival < h
                                                        ? std::span<const Eigen::Vector3d>(hold_d_).subspan(arrival)
                                                        : std::span<const Eigen::Vector3d>();
  if (residual.size() >= 2) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& d : residual) mean += d;
    mean /= static_cast<double>(residual.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& d : residual) cov += (d - mean) * (d - mean).transpose();
    // eigenvalues ascending: the last column is the principal axis
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d axis = eig.eigenvectors().col(2);
    double lo = axis.dot(residual[0]), hi = lo;
    for (const Eigen::Vector3d& d : residual) {
      const double p = axis.dot(d);
      lo = std::min(lo, p);
      hi = std::max(hi, p);
    }
    st.residual_pp = hi - lo;
  }
  st.frequency = dominant_frequency(hold_d_, config_.sample_period);
  return m;
}

// ---------------------------------------------------------------- frequency

std::optional<double> dominant_frequency(std::span<const Eigen::Vector3d> d, double dt) {
  const std::size_t n = d.size();
  if (n < kMinFrequencySamples || !(dt > 0)) return std::nullopt;

  // symmetric Hann window
  std::vector<double> w(n);
  for (std::size_t k = 0; k < n; ++k) {
    w[k] = 0.5 - 0.5 * std::cos(2.0 * pi * static_cast<double>(k) / static_cast<double>(n - 1));
  }

  // detrend: the window-weighted least-squares line a + b u, u = k - kc, so the
  // windowed residual has no DC and no first moment (an unweighted mean would
  // leave -mean * window, a DC lobe that can swamp a transient Hann attenuates)
  const double kc = 0.5 * static_cast<double>(n - 1);
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  Eigen::Vector3d m0 = Eigen::Vector3d::Zero(), m1 = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double u = static_cast<double>(k) - kc;
    s0 += w[k];
    s1 += w[k] * u;
    s2 += w[k] * u * u;
    m0 += w[k] * d[k];
    m1 += w[k] * u * d[k];
  }
  const double det = s0 * s2 - s1 * s1;
  const Eigen::Vector3d a = (s2 * m0 - s1 * m1) / det, b = (s0 * m1 - s1 * m0) / det;
  Windowed xw;
  for (auto& x : xw.x) x.assign((n + 3) / 4 * 4, 0.0);
  double amplitude = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d r = d[k] - a - (static_cast<double>(k) - kc) * b;
    amplitude = std::max(amplitude, r.norm());
    for (int j = 0; j < 3; ++j) xw.x[j][k] = w[k] * r[j];
  }
  if (!(amplitude >= kStillAmplitude)) return std::nullopt;

  // coarse: zero-padded FFTs, components 0 + i 1 packed in one and 2 in the
  // other; with z = x + i y, |Z_k|^2 + |Z_{m-k}|^2 = 2 (|X_k|^2 + |Y_k|^2)
  std::size_t m = 1;
  while (m < kPadFactor * n) m <<= 1;
  std::vector<Cplx> za(m), zb(m);
  for (std::size_t k = 0; k < n; ++k) {
    za[k] = {xw.x[0][k], xw.x[1][k]};
    zb[k] = {xw.x[2][k], 0.0};
  }
  const std::vector<Cplx> w_fft = twiddles(m);
  fft(za, w_fft);
  fft(zb, w_fft);
  const std::size_t half = m / 2;
  std::vector<double> power(half + 1);
  for (std::size_t k = 0; k <= half; ++k) {
    const Cplx& p = za[k];
    const Cplx& q = za[(m - k) % m];
    power[k] = 0.5 * (p.re * p.re + p.im * p.im + q.re * q.re + q.im * q.im) + zb[k].re * zb[k].re +
               zb[k].im * zb[k].im;
  }
  // padded bin k is k n / m cycles per window: the lowest admissible bin
  const double min_bin = kMinCycles * static_cast<double>(m) / static_cast<double>(n);

  // the highest bin; in the lowest two cycles per window it is the main lobe of
  // a non-oscillating component (an exponential approach peaks below one)
  const std::size_t best = static_cast<std::size_t>(std::max_element(power.begin(), power.end()) - power.begin());
  if (static_cast<double>(best) < min_bin) return std::nullopt;

  // refine: golden-section search for the DTFT power maximum between the neighbours
  const double df = 1.0 / (static_cast<double>(m) * dt), nyquist = 0.5 / dt;
  double lo = std::max(0.0, (static_cast<double>(best) - 1.0) * df);
  double hi = std::min(nyquist, (static_cast<double>(best) + 1.0) * df);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double p1 = dtft_power(xw, dt, x1), p2 = dtft_power(xw, dt, x2);
  for (int it = 0; it < kGoldenIterations; ++it) {
    if (p1 < p2) {
      lo = x1;
      x1 = x2;
      p1 = p2;
      x2 = lo + g * (hi - lo);
      p2 = dtft_power(xw, dt, x2);
    } else {
      hi = x2;
      x2 = x1;
      p2 = p1;
      x1 = hi - g * (hi - lo);
      p1 = dtft_power(xw, dt, x1);
    }
  }
  const double f = 0.5 * (lo + hi);

  // fewer than two periods in the window
  const double window = static_cast<double>(n) * dt;
  if (f * window < kMinCycles) return std::nullopt;
  return f;
}

}  // namespace trajsim::sim
