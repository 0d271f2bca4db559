// Input shapers: the designs against their closed forms, and the shaped profile against the
// definition q_s(t) = sum_i A_i q(t - t_i) on random moves.
#include "trajsim/planners/shaper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "support/profile_checks.hpp"
#include "support/test_env.hpp"
#include "trajsim/planners/planner.hpp"

namespace trajsim::planners {
namespace {

constexpr double pi = std::numbers::pi;

Shaper design(ShaperType t, double f, double zeta) {
  auto s = design_shaper(t, f, zeta);
  if (!s) throw std::runtime_error(s.error().message);
  return std::move(s).value();
}

// the band of frequency ratios r = f / f_design around 1 where V(r) <= level, found by
// bisection on each side from the design (V <= level at r = 1 for every design here)
std::pair<double, double> band(const Shaper& s, double f_design, double zeta, double level) {
  auto edge = [&](double step) {
    double inside = 1, outside = 1;
    while (shaper_residual(s, f_design * outside, zeta) <= level) outside += step;  // step out
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (inside + outside);
      (shaper_residual(s, f_design * mid, zeta) <= level ? inside : outside) = mid;
    }
    return inside;
  };
  return {edge(-1e-3), edge(1e-3)};
}

TEST(ShaperTest, AmplitudesArePositiveSumToOneAndStartAtZero) {
  for (ShaperType t : kShaperTypes) {
    for (double zeta : {0.0, 0.03, 0.2}) {
      const Shaper s = design(t, 7.0, zeta);
      double sum = 0;
      for (const auto& i : s.impulses) {
        EXPECT_GT(i.amplitude, 0) << shaper_name(t);
        sum += i.amplitude;
      }
      EXPECT_NEAR(sum, 1.0, 1e-15) << shaper_name(t);
      EXPECT_EQ(s.impulses.front().time, 0.0);
      EXPECT_EQ(shaper_from_name(shaper_name(t)), t);
    }
  }
}

TEST(ShaperTest, ZeroVibrationDesignsVanishAtTheDampedDesignFrequency) {
  // V(design) = 0 exactly for zv, zvd, zvdd, mzv at any damping (the K powers undo the decay);
  // zvd's derivative vanishes too. Undamped, V(f (1 + h)) is sin(pi h / 2) for zv (first
  // order) and sin^2(pi h / 2) for zvd (second)
  for (ShaperType t : {ShaperType::zv, ShaperType::zvd, ShaperType::zvdd, ShaperType::mzv}) {
    for (double zeta : {0.0, 0.02, 0.1, 0.5}) {
      const Shaper s = design(t, 9.8, zeta);
      EXPECT_LT(shaper_residual(s, 9.8, zeta), 1e-14) << shaper_name(t) << " zeta " << zeta;
    }
  }
  const double h = 1e-3;
  EXPECT_NEAR(shaper_residual(design(ShaperType::zv, 9.8, 0), 9.8 * (1 + h), 0), std::sin(pi * h / 2), 1e-15);
  EXPECT_NEAR(shaper_residual(design(ShaperType::zvd, 9.8, 0), 9.8 * (1 + h), 0), std::pow(std::sin(pi * h / 2), 2),
              1e-15);
  const Shaper zvd = design(ShaperType::zvd, 9.8, 0.04), zv = design(ShaperType::zv, 9.8, 0.04);
  // lengths: half a damped period for zv, one for zvd and ei, 3/4 for mzv, 3/2 for zvdd
  const double td = 1 / (9.8 * std::sqrt(1 - 0.04 * 0.04));
  EXPECT_NEAR(zv.duration(), td / 2, 1e-15);
  EXPECT_NEAR(zvd.duration(), td, 1e-15);
  EXPECT_NEAR(design(ShaperType::mzv, 9.8, 0.04).duration(), 0.75 * td, 1e-15);
  EXPECT_NEAR(design(ShaperType::zvdd, 9.8, 0.04).duration(), 1.5 * td, 1e-15);
}

TEST(ShaperTest, UndampedInsensitivityBandsMatchTheirClosedForms) {
  // Undamped, r = f / f_design: ZV's V = |cos(pi r / 2)|, ZVD's cos^2(pi r / 2), ZVDD's
  // |cos^3(pi r / 2)|. V <= 5% where |cos(pi r / 2)| <= 0.05^(1/n), i.e. |r - 1| <=
  // (2 / pi) asin(0.05^(1/n)): widths 0.063686 (ZV), 0.287141 (ZVD), 0.480382 (ZVDD); the
  // bisection's edges to 1e-9
  const double level = 0.05;
  for (int n = 1; n <= 3; ++n) {
    const ShaperType t = n == 1 ? ShaperType::zv : n == 2 ? ShaperType::zvd : ShaperType::zvdd;
    const auto [lo, hi] = band(design(t, 5.0, 0.0), 5.0, 0.0, level);
    const double half = 2 / pi * std::asin(std::pow(level, 1.0 / n));
    EXPECT_NEAR(lo, 1 - half, 1e-9) << shaper_name(t);
    EXPECT_NEAR(hi, 1 + half, 1e-9) << shaper_name(t);
    RecordProperty(std::string(shaper_name(t)) + "_width", std::to_string(hi - lo));
  }
  EXPECT_NEAR(2 * 2 / pi * std::asin(0.05), 0.0637, 1e-4);             // the 0.064
  EXPECT_NEAR(2 * 2 / pi * std::asin(std::sqrt(0.05)), 0.2871, 1e-4);  // and 0.287
}

TEST(ShaperTest, ExtraInsensitiveDesignsHoldTheToleranceOverTheWidestBands) {
  // EI, undamped: V(design) = Vtol exactly (|(1 + V)/4 (1 + e^{i 2 pi}) - (1 - V)/2| = V), and
  // zeros either side; 2-hump EI: V <= Vtol over its band with two humps of height Vtol. The
  // bands at 5%, measured here by stepping out (1e-5): EI 0.3994, 2-hump EI 0.7245, against
  // ZVD's 0.2871 (Singhose et al. give about 0.4 and 0.73):
  const Shaper ei = design(ShaperType::ei, 5.0, 0.0), ei2 = design(ShaperType::two_hump_ei, 5.0, 0.0);
  EXPECT_NEAR(shaper_residual(ei, 5.0, 0.0), kEiTolerance, 1e-15);
  // the band's edges where V rises through Vtol for the last time: step out past the zeros
  auto outer_band = [](const Shaper& s) {
    double lo = 1, hi = 1;
    for (double r = 1; r > 0.2; r -= 1e-5) {
      if (shaper_residual(s, 5.0 * r, 0.0) > kEiTolerance + 1e-9) break;
      lo = r;
    }
    for (double r = 1; r < 1.8; r += 1e-5) {
      if (shaper_residual(s, 5.0 * r, 0.0) > kEiTolerance + 1e-9) break;
      hi = r;
    }
    return hi - lo;
  };
  const double w_ei = outer_band(ei), w_ei2 = outer_band(ei2);
  RecordProperty("ei_width", std::to_string(w_ei));
  RecordProperty("2hump_ei_width", std::to_string(w_ei2));
  EXPECT_GT(w_ei, 0.287 * 1.3);  // wider than ZVD's
  EXPECT_GT(w_ei2, w_ei * 1.3);  // and the two-hump wider still
  // 2-hump EI vanishes at the design; its humps (V's maximum inside the band) are Vtol
  EXPECT_LT(shaper_residual(ei2, 5.0, 0.0), 1e-15);
  double top = 0;
  for (double r = 0.7; r <= 1.3; r += 1e-5) top = std::max(top, shaper_residual(ei2, 5.0 * r, 0.0));
  EXPECT_NEAR(top, kEiTolerance, 1e-6);
}

TEST(ShaperTest, ConvolutionMultipliesTheResiduals) {
  // the transform of a convolution is the product: V_{a*b} = V_a V_b at every frequency
  const Shaper a = design(ShaperType::zv, 4.0, 0.05), b = design(ShaperType::zvd, 11.0, 0.02);
  const Shaper ab = convolve(a, b);
  EXPECT_EQ(ab.impulses.size(), 6u);
  EXPECT_NEAR(ab.duration(), a.duration() + b.duration(), 1e-15);
  for (double f = 1; f < 30; f += 0.37) {
    for (double zeta : {0.0, 0.03}) {
      EXPECT_NEAR(shaper_residual(ab, f, zeta), shaper_residual(a, f, zeta) * shaper_residual(b, f, zeta), 1e-14);
    }
  }
  // ZV * ZV is ZVD (undamped): the two middle impulses merge
  const Shaper zv = design(ShaperType::zv, 5.0, 0.0), zvd = design(ShaperType::zvd, 5.0, 0.0);
  const Shaper zz = convolve(zv, zv);
  ASSERT_EQ(zz.impulses.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(zz.impulses[i].amplitude, zvd.impulses[i].amplitude, 1e-15);
    EXPECT_NEAR(zz.impulses[i].time, zvd.impulses[i].time, 1e-15);
  }
}

TEST(ShaperTest, ErrorsNameTheFieldAndTheRule) {
  auto s = design_shaper(ShaperType::zv, 0.0, 0.0);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "frequency_hz = 0: must be a finite frequency > 0 [Hz]");
  s = design_shaper(ShaperType::zv, 5.0, 1.0);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "damping_ratio = 1: must be in [0, 1) (a vibrating mode)");
  EXPECT_EQ(shaper_names(), "zv zvd zvdd mzv ei 2hump_ei");
  AxisRequest r;
  r.qf = 1;
  r.v0 = 0.2;
  r.limits.vmax = 1;
  r.limits.amax = 2;
  auto moving = plan(Family::trapezoidal, r);
  ASSERT_TRUE(moving) << moving.error().message;
  auto shaped = shape(*moving, design(ShaperType::zv, 5, 0));
  ASSERT_FALSE(shaped);
  EXPECT_EQ(shaped.error().message,
            "shaping needs a move that starts and ends at rest (start velocity 0.2, end velocity 0)");
}

TEST(ShaperProperty, TheShapedProfileIsTheSumOfShiftedCopiesOnRandomMoves) {
  // random rest-to-rest trapezoids, S-curves and quintics, each shaped by a random design
  // (sometimes two convolved): at random times the shaped state equals sum_i A_i p(t - t_i)
  // (p before 0 = at rest at q0, after T at rest at qf) to 1e-12 of the move's scale; the
  // duration is T + t_last; the exact peaks keep |v| <= vmax and |a| <= amax (a convex
  // combination); q is continuous across every phase; it ends at qf.
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> u(0, 1);
  const int cases = testing::test_cases() / 10;
  double worst = 0;
  for (int c = 0; c < cases; ++c) {
    AxisRequest r;
    r.q0 = -2 + 4 * u(rng);
    r.qf = r.q0 + (u(rng) < 0.5 ? -1 : 1) * (0.01 + 3 * u(rng));
    r.limits.vmax = 0.2 + 3 * u(rng);
    r.limits.amax = 0.5 + 10 * u(rng);
    r.limits.jmax = 2 + 100 * u(rng);
    const Family fam = c % 3 == 0 ? Family::trapezoidal : c % 3 == 1 ? Family::scurve : Family::quintic;
    auto p = plan(fam, r);
    ASSERT_TRUE(p) << p.error().message;
    Shaper s = design(kShaperTypes[c % 6], 0.5 + 20 * u(rng), 0.2 * u(rng));
    if (c % 4 == 0) s = convolve(s, design(kShaperTypes[(c / 4) % 6], 0.5 + 20 * u(rng), 0.1 * u(rng)));
    auto q = shape(*p, s);
    ASSERT_TRUE(q) << q.error().message;
    const double T = p->duration();
    ASSERT_NEAR(q->duration(), T + s.duration(), 1e-12 * (T + s.duration()));
    const double scale = std::abs(r.qf - r.q0);
    auto copy = [&](double t) {
      if (t <= 0) return State{r.q0, 0, 0, 0};
      if (t >= T) return State{r.qf, 0, 0, 0};
      return p->at(t);
    };
    for (int k = 0; k < 20; ++k) {
      const double t = q->duration() * u(rng);
      State want;
      for (const auto& i : s.impulses) {
        const State x = copy(t - i.time);
        want.q += i.amplitude * x.q;
        want.v += i.amplitude * x.v;
        want.a += i.amplitude * x.a;
      }
      const State got = q->at(t);
      const double vs = *r.limits.vmax, as = *r.limits.amax;
      const double e = std::max(
          {std::abs(got.q - want.q) / scale, std::abs(got.v - want.v) / vs, std::abs(got.a - want.a) / as});
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-11) << "case " << c << " t " << t << ": q " << got.q << " vs " << want.q << ", v " << got.v
                          << " vs " << want.v << ", a " << got.a << " vs " << want.a;
    }
    const Peaks pk = q->peaks(), pp = p->peaks();
    EXPECT_LE(pk.velocity, pp.velocity * (1 + 1e-12)) << "case " << c;
    EXPECT_LE(pk.acceleration, pp.acceleration * (1 + 1e-12)) << "case " << c;
    EXPECT_NEAR(q->at(q->duration()).q, r.qf, 1e-12 * scale);
    EXPECT_EQ(testing::continuity_violation(*q, 1e-10, scale, *r.limits.vmax, 1e300), "") << "case " << c;
  }
  std::ostringstream os;
  os << worst;
  RecordProperty("worst_relative_error", os.str());
}

TEST(ShaperTest, AShapedTrapezoidIsTheKnownZvTrapezoid) {
  // by hand: a trapezoid (amax 2, vmax 1: accelerate on [0, 0.5), cruise [0.5, 2.0), brake
  // [2.0, 2.5)) shaped by an undamped ZV at 1 Hz (impulses 1/2 at 0 and 0.5 s). The shifted copy
  // accelerates on [0.5, 1.0) while the first cruises, so a_s = 2/2 = 1 on [0, 1.0), 0 on
  // [1.0, 2.0), -1 on [2.0, 3.0): the trapezoid with half the acceleration over twice the time,
  // the same vmax, 0.5 s longer
  AxisRequest r;
  r.qf = 2.0;
  r.limits.vmax = 1.0;
  r.limits.amax = 2.0;  // t_a = 0.5 s, cruise (2 - 0.5) / 1 = 1.5 s, T = 2.5 s
  auto p = plan(Family::trapezoidal, r);
  ASSERT_TRUE(p);
  ASSERT_NEAR(p->duration(), 2.5, 1e-15);
  auto q = shape(*p, design(ShaperType::zv, 1.0, 0.0));
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->duration(), 3.0, 1e-15);
  for (double t : {0.1, 0.4, 0.6, 0.9}) EXPECT_NEAR(q->at(t).a, 1.0, 1e-14) << t;
  EXPECT_NEAR(q->at(1.5).v, 1.0, 1e-14);
  EXPECT_NEAR(q->at(1.5).a, 0.0, 1e-14);
  for (double t : {2.1, 2.4, 2.6, 2.9}) EXPECT_NEAR(q->at(t).a, -1.0, 1e-14) << t;
  const Peaks pk = q->peaks();
  EXPECT_NEAR(pk.velocity, 1.0, 1e-14);
  EXPECT_NEAR(pk.acceleration, 1.0, 1e-14);
  EXPECT_NEAR(q->at(3.0).q, 2.0, 1e-14);
}

}  // namespace
}  // namespace trajsim::planners
