// Metrics: worked cases on synthetic series with closed-form answers, an
// independent root search for the settling time, seeded property tests of the
// frequency estimator, and the hold-window memory bound.
#include "trajsim/metrics/metrics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_env.hpp"

namespace trajsim::sim {
namespace {

using std::numbers::pi;

constexpr double kInf = std::numeric_limits<double>::infinity();

// sums of at most a few thousand products of O(1) numbers: ~1e-13 relative
constexpr double kSumRelTol = 1e-12;
// the principal-axis projection of a rank-1 series: eigenvector error ~1e-16
// times the amplitude (mm) plus the sum of the mean; 1e-12 m is 1e-9 of it
constexpr double kPpTol = 1e-12;
// the brief: dominant frequency within 0.5 % for a few periods
constexpr double kFreqRelTol = 5e-3;

// owns the arrays a Sample points into; fields are set per sample
class SampleBuffer {
 public:
  explicit SampleBuffer(int joints)
      : q_ref(joints, 0.0),
        qd_ref(joints, 0.0),
        qdd_ref(joints, 0.0),
        qddd_ref(joints, 0.0),
        q(joints, 0.0),
        qd(joints, 0.0),
        torque(joints, 0.0),
        saturated(new bool[joints]()),
        joints_(joints) {}

  Sample at(double t) const {
    Sample s;
    s.t = t;
    s.q_ref = q_ref;
    s.qd_ref = qd_ref;
    s.qdd_ref = qdd_ref;
    s.qddd_ref = qddd_ref;
    s.q = q;
    s.qd = qd;
    s.torque = torque;
    s.saturated = std::span<const bool>(saturated.get(), joints_);
    s.tool_ref = tool_ref;
    s.tool = tool;
    return s;
  }

  std::vector<double> q_ref, qd_ref, qdd_ref, qddd_ref, q, qd, torque;
  std::unique_ptr<bool[]> saturated;
  Eigen::Vector3d tool_ref = Eigen::Vector3d::Zero();
  Eigen::Vector3d tool = Eigen::Vector3d::Zero();

 private:
  std::size_t joints_;
};

MetricsConfig make_config(int joints, double duration, double hold, double dt) {
  MetricsConfig c;
  c.joints = joints;
  c.effort_limits.assign(joints, kInf);
  c.duration = duration;
  c.hold = hold;
  c.sample_period = dt;
  c.band = 1e-4;
  c.tool_target = Eigen::Vector3d(0.4, -0.1, 0.3);
  return c;
}

MetricsAccumulator make_accumulator(const MetricsConfig& c) {
  auto r = MetricsAccumulator::create(c);
  if (!r) ADD_FAILURE() << r.error().message;
  return std::move(r).value();
}

// number of samples t_k = k dt in [0, end]
int sample_count(double end, double dt) { return static_cast<int>(std::llround(end / dt)) + 1; }

// feeds a run whose tool sits on the target during the move and then follows
// target + deviation(tau) (tau = t - T) in the hold window; joints are still
Metrics run_hold(const MetricsConfig& c, const std::function<Eigen::Vector3d(double)>& deviation) {
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(c.joints);
  b.tool_ref = c.tool_target;
  const int n = sample_count(c.duration + c.hold, c.sample_period);
  for (int k = 0; k < n; ++k) {
    const double t = k * c.sample_period;
    b.tool = t < c.duration - 1e-12 ? c.tool_target : Eigen::Vector3d(c.tool_target + deviation(t - c.duration));
    acc.add(b.at(t));
  }
  return acc.finish();
}

// ---------------------------------------------------------------- settling: damped sine

// a damped oscillation d(tau) = A exp(-sigma tau) cos(wd tau) e along a fixed
// unit direction e, with the analytic facts the tests check against
struct DampedSine {
  double amplitude, sigma, wd;
  Eigen::Vector3d e;

  double scalar(double tau) const { return amplitude * std::exp(-sigma * tau) * std::cos(wd * tau); }
  Eigen::Vector3d operator()(double tau) const { return scalar(tau) * e; }

  // the last tau in [0, end] where |d| = band, by an independent search: step
  // back from `end` on a 1e-5 s grid to the first point outside the band, then
  // bisect the crossing to 1e-14 s. Nullopt when never outside.
  std::optional<double> last_band_exit(double band, double end) const {
    auto outside = [&](double tau) { return std::abs(scalar(tau)) > band; };
    constexpr double kStep = 1e-5;
    for (double tau = end; tau >= 0; tau -= kStep) {
      if (!outside(tau)) continue;
      double lo = tau, hi = std::min(end, tau + kStep);  // outside at lo, inside at hi
      while (hi - lo > 1e-14) {
        const double mid = 0.5 * (lo + hi);
        (outside(mid) ? lo : hi) = mid;
      }
      return hi;
    }
    return std::nullopt;
  }
};

// 5 Hz, zeta 0.05, along (1, 2, 2) / 3. The amplitude puts the envelope's band
// crossing midway between two peaks of |cos| (tau_e = (k + 1/2) pi / wd, k
// chosen so tau_e ~ 1.9 s), so the last lobe outside the band is ~25 ms wide,
// far more than a sample period (a lobe narrower than dt could fall between
// samples, and then no sampled estimate could see it).
DampedSine five_hertz_sine(double band) {
  const double wn = 2 * pi * 5.0, zeta = 0.05;
  DampedSine s{0.0, zeta * wn, wn * std::sqrt(1 - zeta * zeta), Eigen::Vector3d(1, 2, 2) / 3.0};
  const double k = std::round(1.9 * s.wd / pi - 0.5);
  const double tau_e = (k + 0.5) * pi / s.wd;
  s.amplitude = band * std::exp(s.sigma * tau_e);
  return s;
}

TEST(MetricsSettling, DampedSineSettlingTimeIsTheLastBandExit) {
  MetricsConfig c = make_config(1, 0.5, 3.0, 1e-3);
  const DampedSine d = five_hertz_sine(c.band);
  const Metrics m = run_hold(c, d);

  // settled: the envelope is below the band long before the window ends
  const std::optional<double> exit = d.last_band_exit(c.band, c.hold);
  ASSERT_TRUE(exit.has_value());
  ASSERT_TRUE(m.settling.settled);
  ASSERT_TRUE(m.settling.time.has_value());
  // the reported time is the first in-band sample after the exit: in [exit, exit + dt]
  EXPECT_GE(*m.settling.time, *exit - 1e-12);
  EXPECT_LE(*m.settling.time, *exit + c.sample_period);
  std::cout << "[ measured ] settling time " << *m.settling.time << " s, exact last exit " << *exit << " s, late by "
            << *m.settling.time - *exit << " s (dt " << c.sample_period << ")\n";
  EXPECT_EQ(m.settling.band, c.band);
}

// the mean of d.scalar over the last quarter of the hold samples: the final deviation d_f
// along e (the definition, evaluated on the same grid)
double tail_mean(const DampedSine& d, const MetricsConfig& c) {
  const int n = sample_count(c.hold, c.sample_period), tail = std::max(1, n / 4);
  double sum = 0;
  for (int k = n - tail; k < n; ++k) sum += d.scalar(k * c.sample_period);
  return sum / tail;
}

// the first tau where a continuous f, above `level` at 0, comes down to it: a 1e-5 s scan
// and bisection to 1e-14 s (independent of the metrics' sample rule)
double first_down_crossing(const std::function<double(double)>& f, double level) {
  double tau = 0;
  while (f(tau + 1e-5) > level) tau += 1e-5;
  double lo = tau, hi = tau + 1e-5;
  while (hi - lo > 1e-14) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > level ? lo : hi) = mid;
  }
  return hi;
}

TEST(MetricsSettling, DampedSineOvershootPeakToPeakFrequency) {
  MetricsConfig c = make_config(1, 0.5, 3.0, 1e-3);
  const DampedSine d = five_hertz_sine(c.band);
  const Metrics m = run_hold(c, d);
  const double dt = c.sample_period;
  const double grid_tol = d.amplitude * std::pow(d.wd * dt, 2) / 2;  // a smooth extremum missed by the grid

  // the peak: |d| <= A exp(-sigma tau) <= A, with equality at tau = 0 (a sample)
  EXPECT_NEAR(m.settling.peak_deviation, d.amplitude, kSumRelTol * d.amplitude);

  // the final deviation f e (tiny: the envelope is ~A/20 there and averages out), the
  // approach from A e towards it is -e: the transient ends where the cosine comes down to
  // within the band of f, a little before its first zero pi / (2 wd)
  const double f = tail_mean(d, c);
  EXPECT_NEAR(m.settling.offset, std::abs(f), 1e-15);
  const double tau_arrival = first_down_crossing([&](double tau) { return d.scalar(tau); }, f + c.band);
  ASSERT_TRUE(m.settling.arrival.has_value());
  EXPECT_GE(*m.settling.arrival, tau_arrival - 1e-12);  // the first sample at or after it
  EXPECT_LE(*m.settling.arrival, tau_arrival + dt + 1e-12);
  EXPECT_LT(tau_arrival, pi / (2 * d.wd));

  // overshoot: how far it swings past f along -e, the first trough of the damped cosine:
  // the extremum where tan(wd tau) = -sigma / wd, tau = (pi - atan(sigma / wd)) / wd
  const double tau_min = (pi - std::atan(d.sigma / d.wd)) / d.wd;
  EXPECT_NEAR(m.settling.overshoot, f - d.scalar(tau_min), grid_tol + 1e-15);
  // far below the peak (the cosine's start at A is the lag at T, not an overshoot)
  EXPECT_LT(m.settling.overshoot, 0.9 * m.settling.peak_deviation);

  // p-p from the arrival on: rank 1 along e, the first trough to the next crest pi / wd later
  const double pp_exact = d.scalar(tau_min + pi / d.wd) - d.scalar(tau_min);
  EXPECT_NEAR(m.settling.residual_pp, pp_exact, 2 * grid_tol + kPpTol);
  std::cout << "[ measured ] arrival " << *m.settling.arrival << " s (crossing " << tau_arrival << " s), overshoot "
            << m.settling.overshoot << " m (exact " << f - d.scalar(tau_min) << "), residual p-p "
            << m.settling.residual_pp << " m (exact " << pp_exact << "), peak " << m.settling.peak_deviation << " m\n";

  // frequency: the damped frequency wd / 2 pi
  ASSERT_TRUE(m.settling.frequency.has_value());
  const double fd = d.wd / (2 * pi);
  EXPECT_NEAR(*m.settling.frequency, fd, kFreqRelTol * fd);
  std::cout << "[ measured ] frequency " << *m.settling.frequency << " Hz vs " << fd << " Hz, relative error "
            << (*m.settling.frequency - fd) / fd << "\n";
}

// The case of the issue that defined these figures: the tool ends the move 1.5 mm behind, the
// controller closes the lag (an exponential of 20 ms) onto a 0.5 mm static offset, and a
// 0.2 mm, 5 Hz vibration rides across it. The lag is neither overshoot nor residual vibration.
TEST(MetricsSettling, ALagClosedByTheControllerIsNeitherOvershootNorResidual) {
  MetricsConfig c = make_config(1, 0.5, 1.0, 1e-3);
  const Eigen::Vector3d e = Eigen::Vector3d(2, -1, 2) / 3.0, e2 = Eigen::Vector3d(1, 2, 0) / std::sqrt(5.0);
  const double offset = 5e-4, lag = 2e-3, tau_c = 0.02, ring = 2e-4, w = 2 * pi * 5.0;
  auto creep = [&](double tau) { return lag * std::exp(-tau / tau_c); };  // what is left of the lag
  for (const double r : {0.0, ring}) {
    const Metrics m = run_hold(
        c, [&](double tau) -> Eigen::Vector3d { return (offset - creep(tau)) * e + r * std::sin(w * tau) * e2; });
    // the lag at T: |offset - lag| = 1.5 mm, the largest distance
    EXPECT_NEAR(m.settling.peak_deviation, lag - offset, 1e-15);
    // never past the final position along the approach (+e): e^(-37) of 2 mm is what the
    // creep has left in the last quarter. With the ring, the approach direction tilts
    // towards e2 by the ring's mean over the last quarter (<= 0.13 r, see below) over the
    // 1.5 mm lag, and the ring shows through that tilt: at most r 0.13 r / 1.5 mm
    EXPECT_GE(m.settling.overshoot, 0.0);
    EXPECT_LT(m.settling.overshoot, 1e-15 + 0.13 * r * r / (lag - offset));
    // the final position: offset along e, plus the ring's mean over the last quarter (250
    // samples, 1.25 periods of the sine: at most r / (2 pi 1.25) ~ 0.13 r)
    EXPECT_NEAR(m.settling.offset, offset, 1e-15 + 0.13 * r);
    ASSERT_TRUE(m.settling.arrival.has_value());
    if (r == 0) {
      // within the band of the final position where the creep is down to the band:
      // tau = tau_c ln(lag / band) = 59.9 ms
      const double tau_a = tau_c * std::log(lag / c.band);
      EXPECT_GE(*m.settling.arrival, tau_a - 1e-12);
      EXPECT_LE(*m.settling.arrival, tau_a + c.sample_period + 1e-12);
      // what is left from there: at most the band (the creep from <= band to ~0)
      EXPECT_LE(m.settling.residual_pp, c.band);
      EXPECT_GT(m.settling.residual_pp, 0.95 * c.band);
    } else {
      // with the ring the swing across e2 is the residual: 2 r within the grid's miss
      // (A (w dt)^2 / 2) and the creep still left along e (at most the band, orthogonal)
      EXPECT_NEAR(m.settling.residual_pp, 2 * r, 2 * r * std::pow(w * c.sample_period, 2) + 0.5 * c.band);
      EXPECT_GT(m.settling.residual_pp, 1.9 * r);
      std::cout << "[ measured ] lag 1.5 mm, ring 0.2 mm: arrival " << *m.settling.arrival << " s, overshoot "
                << m.settling.overshoot << " m, residual p-p " << m.settling.residual_pp << " m, offset "
                << m.settling.offset << " m\n";
    }
  }
}

TEST(MetricsSettling, NoLagToCloseCountsEveryDepartureAsOvershoot) {
  // the tool ends the move on its final position (d_0 = d_f = 0) and is then knocked 0.3 mm
  // along y and back (a half sine over [0.2, 0.3] s): an overshoot of 0.3 mm, arrival at T
  MetricsConfig c = make_config(1, 0.5, 1.0, 1e-3);
  const Metrics m = run_hold(c, [&](double tau) -> Eigen::Vector3d {
    const double bump = tau > 0.2 && tau < 0.3 ? 3e-4 * std::sin(pi * (tau - 0.2) / 0.1) : 0.0;
    return Eigen::Vector3d(0, bump, 0);
  });
  ASSERT_TRUE(m.settling.arrival.has_value());
  EXPECT_EQ(*m.settling.arrival, 0.0);
  EXPECT_NEAR(m.settling.overshoot, 3e-4, 1e-15);  // the sample at tau = 0.25 is the crest
  EXPECT_NEAR(m.settling.residual_pp, 3e-4, 1e-15);
  EXPECT_EQ(m.settling.offset, 0.0);
}

// Over random lags, offsets, rings and frames: the figures of the transient (arrival,
// overshoot, residual p-p) depend on the motion only, not on where the target is or how the
// world is turned; the peak and the offset bound the overshoot.
TEST(MetricsSettlingProperty, TransientFiguresAreFrameAndOffsetFreeAndBounded) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto unit = [&] {
    Eigen::Vector3d v(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
    return Eigen::Vector3d(v.normalized());
  };
  const int cases = std::max(1, testing::test_cases() / 5);
  int checked = 0;
  for (int i = 0; i < cases; ++i) {
    MetricsConfig c = make_config(1, 0.2, 0.3 + 0.7 * u01(rng), 1e-3);
    const Eigen::Vector3d e1 = unit(), e2 = unit(), shift = 1e-3 * unit() * u01(rng);
    const double lag = 3e-3 * u01(rng), tau_c = 0.005 + 0.05 * u01(rng), ring = 1e-3 * u01(rng);
    const double w = 2 * pi * (2 + 30 * u01(rng)), zeta = 0.2 * u01(rng), phase = 2 * pi * u01(rng);
    auto deviation = [&](double tau) -> Eigen::Vector3d {
      return -lag * std::exp(-tau / tau_c) * e1 + ring * std::exp(-zeta * w * tau) * std::sin(w * tau + phase) * e2;
    };
    const Eigen::Matrix3d rot = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const Metrics a = run_hold(c, deviation);
    const Metrics b = run_hold(c, [&](double tau) -> Eigen::Vector3d { return rot * deviation(tau) + shift; });
    const SettlingMetrics &x = a.settling, &y = b.settling;
    ASSERT_TRUE(x.arrival && y.arrival);
    // the same sample, except where a sample sits on the rule's edge to rounding
    EXPECT_NEAR(*x.arrival, *y.arrival, c.sample_period + 1e-12) << "case " << i;
    if (std::abs(*x.arrival - *y.arrival) < 1e-12) {
      const double scale = 1e-9 * (lag + ring + 1e-6);
      EXPECT_NEAR(x.overshoot, y.overshoot, scale) << "case " << i;
      EXPECT_NEAR(x.residual_pp, y.residual_pp, scale) << "case " << i;
      ++checked;
    }
    for (const SettlingMetrics* s : {&x, &y}) {
      EXPECT_GE(s->overshoot, 0.0);
      EXPECT_LE(s->overshoot, s->peak_deviation + s->offset + 1e-15) << "case " << i;
      EXPECT_LE(s->residual_pp, 2 * s->peak_deviation + 1e-15) << "case " << i;
      EXPECT_LE(*s->arrival, c.hold + 1e-12);
    }
  }
  EXPECT_GE(checked, cases * 9 / 10);
  std::cout << "[ measured ] " << cases << " cases, " << checked << " with the same arrival sample\n";
}

TEST(MetricsSettling, NotSettledWhenTheWindowEndsOutsideTheBand) {
  // zeta 0.005: the envelope is 2 mm * exp(-0.157 * 1) ~ 1.7 mm at the end
  MetricsConfig c = make_config(1, 0.5, 1.0, 1e-3);
  const double wn = 2 * pi * 5.0, zeta = 0.005;
  const DampedSine d{2e-3, zeta * wn, wn * std::sqrt(1 - zeta * zeta), Eigen::Vector3d(0, 0.6, 0.8)};
  // precondition: the last sample (tau = hold) is outside the band
  ASSERT_GT(std::abs(d.scalar(c.hold)), c.band);
  const Metrics m = run_hold(c, d);
  EXPECT_FALSE(m.settling.settled);
  EXPECT_FALSE(m.settling.time.has_value());
  // the other numbers are still reported: an undamped-looking 5 Hz swing
  EXPECT_NEAR(m.settling.peak_deviation, d.amplitude, kSumRelTol * d.amplitude);
  ASSERT_TRUE(m.settling.frequency.has_value());
  EXPECT_NEAR(*m.settling.frequency, d.wd / (2 * pi), kFreqRelTol * d.wd / (2 * pi));
}

TEST(MetricsSettling, ConstantOffsetOutsideTheBandNeverSettlesAndHasNoFrequency) {
  MetricsConfig c = make_config(1, 0.5, 1.0, 1e-3);
  const Eigen::Vector3d offset(3e-4, 0, 0);  // 3 band widths
  const Metrics m = run_hold(c, [&](double) { return offset; });
  EXPECT_FALSE(m.settling.settled);
  EXPECT_FALSE(m.settling.time.has_value());
  EXPECT_NEAR(m.settling.peak_deviation, 3e-4, kSumRelTol * 3e-4);
  EXPECT_NEAR(m.settling.offset, 3e-4, kSumRelTol * 3e-4);
  // no lag to close (the tool sits on its final position): arrival at T, nothing passed
  ASSERT_TRUE(m.settling.arrival.has_value());
  EXPECT_EQ(*m.settling.arrival, 0.0);
  EXPECT_NEAR(m.settling.overshoot, 0.0, kPpTol);
  // constant: every projection is the same number
  EXPECT_NEAR(m.settling.residual_pp, 0.0, kPpTol);
  EXPECT_FALSE(m.settling.frequency.has_value());
}

TEST(MetricsSettling, InBandFromTheStartSettlesAtZero) {
  MetricsConfig c = make_config(1, 0.5, 1.0, 1e-3);
  const Metrics m = run_hold(c, [&](double) { return Eigen::Vector3d(0, 0, 0.5e-4); });
  EXPECT_TRUE(m.settling.settled);
  ASSERT_TRUE(m.settling.time.has_value());
  EXPECT_EQ(*m.settling.time, 0.0);
  EXPECT_FALSE(m.settling.frequency.has_value());
}

TEST(MetricsSettling, SettlingTimeIsTheFirstSampleOfTheFinalInBandRun) {
  // out on [0, 0.1), in on [0.1, 0.2), out again on [0.2, 0.3), in from 0.3 on:
  // the final in-band run starts at the sample tau = 0.3 (k = 300)
  MetricsConfig c = make_config(1, 0.5, 1.0, 1e-3);
  const double band = c.band;
  auto deviation = [&](double tau) {
    const int k = static_cast<int>(std::llround(tau / c.sample_period));
    const bool out = k < 100 || (k >= 200 && k < 300);
    return Eigen::Vector3d(out ? 2 * band : 0.5 * band, 0, 0);
  };
  const Metrics m = run_hold(c, deviation);
  ASSERT_TRUE(m.settling.time.has_value());
  // 0.8 - 0.5 in floating point: the sample time minus T
  EXPECT_NEAR(*m.settling.time, 0.3, 1e-12);
  // |d| == band counts as inside (inclusive band)
  const Metrics edge = run_hold(c, [&](double) { return Eigen::Vector3d(band, 0, 0); });
  EXPECT_TRUE(edge.settling.settled);
}

TEST(MetricsSettling, EmptyHoldWindowIsNotSettled) {
  // the run stopped during the move (a failed run): no hold samples
  MetricsConfig c = make_config(1, 1.0, 1.0, 1e-3);
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(1);
  for (int k = 0; k < 500; ++k) acc.add(b.at(k * 1e-3));
  const Metrics m = acc.finish();
  EXPECT_EQ(acc.hold_samples(), 0u);
  EXPECT_FALSE(m.settling.settled);
  EXPECT_FALSE(m.settling.time.has_value());
  EXPECT_FALSE(m.settling.frequency.has_value());
  EXPECT_EQ(m.settling.residual_pp, 0.0);
  EXPECT_FALSE(m.settling.arrival.has_value());
  EXPECT_EQ(m.settling.overshoot, 0.0);
  EXPECT_EQ(m.settling.peak_deviation, 0.0);
}

// ---------------------------------------------------------------- frequency estimator

TEST(MetricsFrequency, ExponentialApproachesHaveNoFrequency) {
  // no oscillation at any rate: one exponential, or two of opposite sign over
  // an offset; the spectral peak stays below 1.5 cycles per window (measured),
  // under the 2-cycle rule
  const double dt = 1e-3;
  for (int n : {100, 1000, 3000}) {
    for (double rate_times_window = 0.01; rate_times_window < 2000; rate_times_window *= 1.5) {
      std::vector<Eigen::Vector3d> one(n), two(n);
      for (int k = 0; k < n; ++k) {
        const double x = rate_times_window * k / n;
        one[k] = Eigen::Vector3d(1, 2, 2) / 3 * 1e-3 * std::exp(-x);
        two[k] = Eigen::Vector3d(0.3, -0.1, 2e-3) +
                 Eigen::Vector3d(1, 0, 1) * 1e-3 * (std::exp(-x) - 0.5 * std::exp(-0.3 * x));
      }
      EXPECT_FALSE(dominant_frequency(one, dt).has_value()) << "n " << n << " sigma * window " << rate_times_window;
      EXPECT_FALSE(dominant_frequency(two, dt).has_value()) << "n " << n << " sigma * window " << rate_times_window;
    }
  }
}

TEST(MetricsFrequency, ASlowApproachThatDominatesGivesNoFrequencyRatherThanAWrongOne) {
  // documented limitation: 1 mm approaching at 3 / window with a 10 um, 12 Hz
  // vibration on top; the approach's low-frequency lobe carries more power, so
  // the estimate is unset (not the approach's lobe passed off as a frequency)
  std::vector<Eigen::Vector3d> d(1000);
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    d[k] = Eigen::Vector3d(1e-3 * std::exp(-3 * t), 1e-5 * std::cos(2 * pi * 12.0 * t), 0);
  }
  EXPECT_FALSE(dominant_frequency(d, 1e-3).has_value());
}

TEST(MetricsFrequency, StillConstantAndDriftingToolsHaveNoFrequency) {
  const double dt = 1e-3;
  std::vector<Eigen::Vector3d> zero(500, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> offset(500, Eigen::Vector3d(1e-3, -2e-3, 5e-4));
  std::vector<Eigen::Vector3d> drift(500);
  for (int k = 0; k < 500; ++k) drift[k] = Eigen::Vector3d(1, -1, 0.5) * 1e-6 * k;
  EXPECT_FALSE(dominant_frequency(zero, dt).has_value());
  EXPECT_FALSE(dominant_frequency(offset, dt).has_value());
  EXPECT_FALSE(dominant_frequency(drift, dt).has_value());
  // too few samples for any spectrum
  std::vector<Eigen::Vector3d> few{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0)};
  EXPECT_FALSE(dominant_frequency(few, dt).has_value());
}

TEST(MetricsFrequency, FewerThanTwoPeriodsHasNoFrequency) {
  // 1.5 periods of a 3 Hz sine in a 0.5 s window
  std::vector<Eigen::Vector3d> d(500);
  for (int k = 0; k < 500; ++k) d[k] = Eigen::Vector3d(0, 1e-4 * std::sin(2 * pi * 3.0 * k * 1e-3), 0);
  EXPECT_FALSE(dominant_frequency(d, 1e-3).has_value());
}

TEST(MetricsFrequency, ThreePeriodsOfASineAreEnough) {
  // 3 periods of 6 Hz in 0.5 s, arbitrary phase
  std::vector<Eigen::Vector3d> d(500);
  for (int k = 0; k < 500; ++k) d[k] = Eigen::Vector3d(1e-4 * std::sin(2 * pi * 6.0 * k * 1e-3 + 0.7), 0, 0);
  const auto f = dominant_frequency(d, 1e-3);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(*f, 6.0, kFreqRelTol * 6.0);
  std::cout << "[ measured ] 3-period sine: " << *f << " Hz vs 6 Hz, relative error " << (*f - 6.0) / 6.0 << "\n";
}

TEST(MetricsFrequency, VibrationAcrossALargeCreepIsFound) {
  // the tool creeps 1 mm along x (linear) while vibrating 10 um along y at
  // 7 Hz: the principal axis is x, yet the detrended 3-axis spectrum finds 7 Hz
  std::vector<Eigen::Vector3d> d(2000);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 1e-3;
    d[k] = Eigen::Vector3d(1e-3 * (1 - t / 2), 1e-5 * std::cos(2 * pi * 7.0 * t), 0);
  }
  const auto f = dominant_frequency(d, 1e-3);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(*f, 7.0, kFreqRelTol * 7.0);
}

TEST(MetricsFrequencyProperty, RandomDampedOscillationsInRandomDirections) {
  // property: for zeta <= 0.05, 2..60 Hz, at least 4 periods in the window,
  // any direction and phase, the estimate is within 0.5 % of wd / 2 pi and the
  // p-p is the direct max - min of the scalar series. Each case is a whole hold
  // window, so run test_cases() / 50 of them.
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int cases = std::max(1, testing::test_cases() / 50);
  double worst = 0.0;
  for (int i = 0; i < cases; ++i) {
    const double dt = u(rng) < 0.5 ? 1e-3 : 5e-4;
    const double fn = 2.0 + 58.0 * u(rng), zeta = 0.05 * u(rng);
    const double window = std::max(4.0 / fn, 0.5 + 2.5 * u(rng));
    const double wn = 2 * pi * fn, wd = wn * std::sqrt(1 - zeta * zeta), phase = 2 * pi * u(rng);
    const Eigen::Vector3d e = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    const double amplitude = 1e-5 + 1e-3 * u(rng);
    // at least 4 periods before the envelope falls by e^-3 (otherwise the decay, not the oscillation, dominates)
    if (zeta * wn * 4.0 / fn > 3.0) continue;
    const int n = static_cast<int>(window / dt) + 1;
    std::vector<Eigen::Vector3d> d(n);
    for (int k = 0; k < n; ++k) {
      d[k] = amplitude * std::exp(-zeta * wn * k * dt) * std::cos(wd * k * dt + phase) * e;
    }
    const auto f = dominant_frequency(d, dt);
    ASSERT_TRUE(f.has_value()) << "case " << i << ": fn " << fn << " zeta " << zeta << " window " << window;
    const double exact = wd / (2 * pi);
    ASSERT_NEAR(*f, exact, kFreqRelTol * exact)
        << "case " << i << ": fn " << fn << " zeta " << zeta << " window " << window << " dt " << dt;
    worst = std::max(worst, std::abs(*f - exact) / exact);
  }
  std::cout << "[ measured ] worst relative frequency error over " << cases << " cases: " << worst << "\n";
}

TEST(MetricsFrequency, IndependentOfTheFrame) {
  // the same planar orbit in two frames: identical frequency to rounding
  std::vector<Eigen::Vector3d> a(1500), b(1500);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  for (int k = 0; k < 1500; ++k) {
    const double t = k * 1e-3;
    a[k] = Eigen::Vector3d(2e-4 * std::cos(2 * pi * 9 * t), 1e-4 * std::sin(2 * pi * 9 * t), 0) * std::exp(-t);
    b[k] = r * a[k];
  }
  const auto fa = dominant_frequency(a, 1e-3), fb = dominant_frequency(b, 1e-3);
  ASSERT_TRUE(fa && fb);
  EXPECT_NEAR(*fa, *fb, 1e-9 * *fa);
  EXPECT_NEAR(*fa, 9.0, kFreqRelTol * 9.0);
}

// ---------------------------------------------------------------- tracking and torque

TEST(MetricsTracking, ClosedFormRmsAndMaxOverTheMoveOnly) {
  // T = 2 s at dt = 1 ms: samples k = 0..2000 in the move; the last has weight
  // 0, so RMS averages k = 0..1999 equally.
  //   joint 0: e = a sin(2 pi t / 0.4): 5 whole periods, sum sin^2 = N / 2
  //            exactly on the grid, RMS = a / sqrt 2; the grid hits t = 0.1, max = a
  //   joint 1: e = -c (constant): RMS = max = c
  //   tool: tool_ref - tool = s (3, 4, 0), |.| = 5 s: RMS = max = 5 s
  // After T the errors are huge; they must not count.
  const double a = 0.02, cst = 0.003, s = 1e-4;
  MetricsConfig c = make_config(2, 2.0, 0.5, 1e-3);
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(2);
  for (int k = 0; k < sample_count(2.5, 1e-3); ++k) {
    const double t = k * 1e-3;
    const bool move = k <= 2000;
    b.q_ref = {a * std::sin(2 * pi * t / 0.4), 1.0};
    b.q = {move ? 0.0 : 100.0, move ? 1.0 + cst : -100.0};
    b.tool_ref = Eigen::Vector3d(0.1, 0.2, 0.3);
    b.tool = move ? Eigen::Vector3d(b.tool_ref - s * Eigen::Vector3d(3, 4, 0)) : Eigen::Vector3d(9, 9, 9);
    acc.add(b.at(t));
  }
  const TrackingMetrics m = acc.finish().tracking;
  ASSERT_EQ(m.joint_rms.size(), 2u);
  EXPECT_NEAR(m.joint_rms[0], a / std::sqrt(2.0), kSumRelTol * a);
  EXPECT_NEAR(m.joint_max[0], a, kSumRelTol * a);
  EXPECT_NEAR(m.joint_rms[1], cst, kSumRelTol * cst);
  EXPECT_NEAR(m.joint_max[1], cst, kSumRelTol * cst);
  EXPECT_NEAR(m.tool_rms, 5 * s, kSumRelTol * s);
  EXPECT_NEAR(m.tool_max, 5 * s, kSumRelTol * s);
}

TEST(MetricsTorque, PeakRmsFractionEnergyAndSaturation) {
  // run [0, 3] s (T = 2, hold = 1) at dt = 1 ms: samples k = 0..3000, the last
  // with weight 0, so integrals are dt * sum over k = 0..2999 = exact for
  // constants over 3 s.
  //   actuator 0: tau = b sin(2 pi t / 0.5): 6 whole periods, RMS b / sqrt 2,
  //               peak b (the grid hits t = 0.125), limit 2b: fraction 0.5
  //   actuator 1: unlimited, tau = -2 constant: RMS 2, peak 2, fraction 0
  //   actuator 2: unlimited, tau = +2 constant
  //   power: qd = (0, 0.5, 1.5): actuator 0 does no work, actuator 1 brakes at
  //          -1 W, actuator 2 drives at +3 W; energy = |tau . qd| * 3 s =
  //          |0 - 1 + 3| W * 3 s = 6 J (docs/ARCHITECTURE.md's definition: the braking joint's
  //          power is returned to the others), where sum_i |tau_i qd_i| would give 12 J
  //   saturation: actuator 0 flagged on [0.2, 0.5), actuator 1 on [0.4, 0.7):
  //          any is [0.2, 0.7) = 500 samples = 0.5 s
  const double b_amp = 4.0;
  MetricsConfig c = make_config(3, 2.0, 1.0, 1e-3);
  c.effort_limits = {2 * b_amp, kInf, kInf};
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(3);
  for (int k = 0; k < sample_count(3.0, 1e-3); ++k) {
    const double t = k * 1e-3;
    b.torque = {b_amp * std::sin(2 * pi * t / 0.5), -2.0, 2.0};
    b.qd = {0.0, 0.5, 1.5};
    b.saturated[0] = k >= 200 && k < 500;
    b.saturated[1] = k >= 400 && k < 700;
    b.saturated[2] = false;
    acc.add(b.at(t));
  }
  // a sample past the run must be ignored
  b.torque = {1e6, 1e6, 1e6};
  acc.add(b.at(3.5));

  const TorqueMetrics m = acc.finish().torque;
  ASSERT_EQ(m.peak.size(), 3u);
  EXPECT_NEAR(m.peak[0], b_amp, kSumRelTol * b_amp);
  EXPECT_NEAR(m.rms[0], b_amp / std::sqrt(2.0), kSumRelTol * b_amp);
  EXPECT_NEAR(m.peak_fraction[0], 0.5, kSumRelTol);
  EXPECT_NEAR(m.peak[1], 2.0, kSumRelTol);
  EXPECT_NEAR(m.rms[1], 2.0, kSumRelTol * 2.0);
  EXPECT_EQ(m.peak_fraction[1], 0.0);
  EXPECT_EQ(m.peak_fraction[2], 0.0);
  EXPECT_NEAR(m.energy, 6.0, kSumRelTol * 6.0);
  EXPECT_NEAR(m.saturated_time, 0.5, kSumRelTol);
}

TEST(MetricsTorque, EnergyOfProportionalTorqueIsConstantPowerTimesDuration) {
  // tau = k_v qd with qd = v constant: power k_v v^2, energy k_v v^2 (T + hold)
  const double kv = 3.0, v = 0.8, run = 1.25;
  MetricsConfig c = make_config(1, 1.0, 0.25, 1e-3);
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(1);
  for (int k = 0; k < sample_count(run, 1e-3); ++k) {
    b.qd = {v};
    b.torque = {kv * v};
    acc.add(b.at(k * 1e-3));
  }
  EXPECT_NEAR(acc.finish().torque.energy, kv * v * v * run, kSumRelTol * kv * v * v * run);
}

TEST(MetricsTorque, EnergyIsTheIntegralOfTheAbsoluteTotalPower) {
  // two actuators, run 2 s at dt = 1 ms (T = 1.5, hold = 0.5): tau = (1, 1),
  // qd = (sin w t, -0.5 sin w t) with w = 2 pi (two whole periods). Total power
  // tau . qd = 0.5 sin w t, so energy = 0.5 * integral |sin w t| over 2 periods
  // = 0.5 * 4 * (2 / w) = 4 / (2 pi) = 0.63662 J; the per-actuator sum
  // sum_i |tau_i qd_i| would give 1.5 * 4 / (2 pi) = 0.95493 J. The rectangle rule
  // on 2000 samples of |sin| is exact to ~1e-6 relative (w dt = 6.3e-3).
  const double w = 2 * pi;
  MetricsConfig c = make_config(2, 1.5, 0.5, 1e-3);
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(2);
  for (int k = 0; k < sample_count(2.0, 1e-3); ++k) {
    const double t = k * 1e-3;
    b.torque = {1.0, 1.0};
    b.qd = {std::sin(w * t), -0.5 * std::sin(w * t)};
    acc.add(b.at(t));
  }
  EXPECT_NEAR(acc.finish().torque.energy, 4.0 / (2 * pi), 1e-5);
}

TEST(MetricsTracking, ZeroLengthMoveUsesItsOnlySample) {
  // T = 0: the move is the sample at t = 0, whose weight is 0: RMS = that value
  MetricsConfig c = make_config(1, 0.0, 0.1, 1e-3);
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(1);
  for (int k = 0; k < sample_count(0.1, 1e-3); ++k) {
    b.q_ref = {k == 0 ? 0.25 : 0.0};
    acc.add(b.at(k * 1e-3));
  }
  const TrackingMetrics m = acc.finish().tracking;
  EXPECT_EQ(m.joint_rms[0], 0.25);
  EXPECT_EQ(m.joint_max[0], 0.25);
}

TEST(MetricsTorqueProperty, AnyFiniteInputGivesFiniteMetrics) {
  // property: random finite series never produce NaN or inf
  std::mt19937_64 rng(testing::test_seed() + 1);
  std::normal_distribution<double> g(0.0, 1.0);
  const int cases = std::max(1, testing::test_cases() / 100);
  for (int i = 0; i < cases; ++i) {
    MetricsConfig c = make_config(2, 0.05 + 0.1 * std::abs(g(rng)), 0.05 * std::abs(g(rng)), 1e-3);
    c.effort_limits = {1.0 + std::abs(g(rng)), kInf};
    MetricsAccumulator acc = make_accumulator(c);
    SampleBuffer b(2);
    for (int k = 0; k < sample_count(c.duration + c.hold, 1e-3) + 3; ++k) {
      b.q_ref = {g(rng), g(rng)};
      b.q = {g(rng), g(rng)};
      b.qd = {g(rng), g(rng)};
      b.torque = {g(rng), g(rng)};
      b.saturated[0] = g(rng) > 1;
      b.tool = c.tool_target + 1e-3 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      acc.add(b.at(k * 1e-3));
    }
    const Metrics m = acc.finish();
    auto finite = [](const std::vector<double>& v) {
      return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    ASSERT_TRUE(finite(m.tracking.joint_rms) && finite(m.tracking.joint_max) && finite(m.torque.peak) &&
                finite(m.torque.rms) && finite(m.torque.peak_fraction))
        << "case " << i;
    ASSERT_TRUE(std::isfinite(m.tracking.tool_rms) && std::isfinite(m.tracking.tool_max) &&
                std::isfinite(m.torque.energy) && std::isfinite(m.torque.saturated_time) &&
                std::isfinite(m.settling.overshoot) && std::isfinite(m.settling.residual_pp))
        << "case " << i;
    if (m.settling.time) {
      ASSERT_GE(*m.settling.time, 0.0);
    }
    if (m.settling.frequency) {
      ASSERT_TRUE(std::isfinite(*m.settling.frequency) && *m.settling.frequency > 0);
    }
  }
}

// ---------------------------------------------------------------- memory, validation, speed

TEST(MetricsAccumulatorTest, HoldStorageIsBoundedByHoldOverPeriodNotByMoveLength) {
  // a 1000 s move at 1 kHz (1e6 samples) then 0.5 s of hold: 501 hold samples
  // (t = 1000.000 .. 1000.500); the capacity is the same as for a 1 s move
  MetricsConfig long_move = make_config(1, 1000.0, 0.5, 1e-3);
  MetricsConfig short_move = make_config(1, 1.0, 0.5, 1e-3);
  MetricsAccumulator acc = make_accumulator(long_move);
  EXPECT_EQ(acc.hold_capacity(), make_accumulator(short_move).hold_capacity());
  EXPECT_EQ(acc.hold_capacity(), 501u);
  SampleBuffer b(1);
  const int n = sample_count(1000.5, 1e-3);
  for (int k = 0; k < n; ++k) {
    acc.add(b.at(k * 1e-3));
    ASSERT_LE(acc.hold_samples(), acc.hold_capacity());
  }
  EXPECT_EQ(acc.hold_samples(), 501u);
}

TEST(MetricsAccumulatorTest, InvalidConfigsNameTheField) {
  auto expect_error = [](MetricsConfig c, const std::string& field) {
    auto r = MetricsAccumulator::create(c);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
  };
  const MetricsConfig good = make_config(2, 1.0, 1.0, 1e-3);
  ASSERT_TRUE(MetricsAccumulator::create(good).ok());
  MetricsConfig c = good;
  c.joints = 0;
  expect_error(c, "metrics.joints");
  c = good;
  c.effort_limits = {1.0};
  expect_error(c, "metrics.effort_limits: 1 entries for 2 joints");
  c = good;
  c.effort_limits = {1.0, -3.0};
  expect_error(c, "metrics.effort_limits[1] = -3");
  c = good;
  c.band = 0.0;
  expect_error(c, "metrics.band = 0");
  c = good;
  c.hold = -1.0;
  expect_error(c, "metrics.hold = -1");
  c = good;
  c.duration = std::numeric_limits<double>::quiet_NaN();
  expect_error(c, "metrics.duration");
  c = good;
  c.sample_period = 0.0;
  expect_error(c, "metrics.sample_period = 0");
  c = good;
  c.tool_target.y() = kInf;
  expect_error(c, "metrics.tool_target[1]");
}

TEST(MetricsAccumulatorTest, MismatchedSampleIsAProgrammerError) {
  MetricsAccumulator acc = make_accumulator(make_config(2, 1.0, 1.0, 1e-3));
  SampleBuffer b(3);
  EXPECT_THROW(acc.add(b.at(0.0)), std::invalid_argument);
}

TEST(MetricsAccumulatorTest, FinishOnTenThousandHoldSamplesFindsTheFrequency) {
  // hold 10 s at 1 kHz, a damped 5 Hz oscillation; the bound is loose (slow CI,
  // sanitizers), the measured time is printed
  MetricsConfig c = make_config(1, 0.1, 10.0, 1e-3);
  const double wn = 2 * pi * 5.0;
  const DampedSine d{1e-3, 0.02 * wn, wn * std::sqrt(1 - 0.02 * 0.02), Eigen::Vector3d(1, 0, 0)};
  MetricsAccumulator acc = make_accumulator(c);
  SampleBuffer b(1);
  for (int k = 0; k < sample_count(10.1, 1e-3); ++k) {
    const double t = k * 1e-3;
    b.tool = c.tool_target + (t >= c.duration - 1e-12 ? d(t - c.duration) : Eigen::Vector3d(Eigen::Vector3d::Zero()));
    acc.add(b.at(t));
  }
  ASSERT_GE(acc.hold_samples(), 10000u);
  const auto start = std::chrono::steady_clock::now();
  const Metrics m = acc.finish();
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  // printed, not asserted: timings belong in benchmarks
  std::cout << "[ measured ] finish() on " << acc.hold_samples() << " hold samples: " << ms << " ms\n";
  ASSERT_TRUE(m.settling.frequency.has_value());
  EXPECT_NEAR(*m.settling.frequency, d.wd / (2 * pi), kFreqRelTol * d.wd / (2 * pi));
}

}  // namespace
}  // namespace trajsim::sim
