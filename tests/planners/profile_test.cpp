// Profile: evaluation, holding outside [0, T], and exact peaks against dense sampling.
#include "trajsim/planners/profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "support/profile_checks.hpp"
#include "support/test_env.hpp"

namespace trajsim::planners {
namespace {

// rounding of a handful of floating-point operations
constexpr double kEvalTol = 1e-12;

TEST(ProfileTest, EvaluatesDerivativesOfTheSegmentPolynomial) {
  // q(t) = 1 + 2t + 3t^2 + 4t^3 on [0, 2]: by hand, at t = 0.5:
  // q = 1 + 1 + 0.75 + 0.5 = 3.25; v = 2 + 6t + 12t^2 = 8; a = 6 + 24t = 18; j = 24
  Segment s;
  s.name = "move";
  s.duration = 2;
  s.c = {1, 2, 3, 4, 0, 0, 0, 0};
  const Profile p({s});
  const State x = p.at(0.5);
  EXPECT_NEAR(x.q, 3.25, kEvalTol);
  EXPECT_NEAR(x.v, 8, kEvalTol);
  EXPECT_NEAR(x.a, 18, kEvalTol);
  EXPECT_NEAR(x.j, 24, kEvalTol);
}

TEST(ProfileTest, HoldsBoundaryStatesOutsideTheMove) {
  // q(t) = t^2 on [0, 1]: end state q = 1, v = 2, a = 2; jerk reported 0 outside
  Segment s;
  s.duration = 1;
  s.c[2] = 1;
  const Profile p({s});
  for (double t : {1.0, 1.5, 1e9}) {
    const State x = p.at(t);
    EXPECT_NEAR(x.q, 1, kEvalTol);
    EXPECT_NEAR(x.v, 2, kEvalTol);
    EXPECT_NEAR(x.a, 2, kEvalTol);
    EXPECT_EQ(x.j, 0);
  }
  const State before = p.at(-3);
  EXPECT_EQ(before.q, 0);
  EXPECT_EQ(before.v, 0);
  EXPECT_EQ(before.a, 2);
  EXPECT_EQ(p.at(NAN).q, 0) << "NaN time holds the start rather than propagating";
}

TEST(ProfileTest, FindsThePhaseContainingT) {
  // two phases: q = t on [0, 1], then q = 1 + 2 tau on [1, 3]
  Segment a, b;
  a.duration = 1;
  a.c[1] = 1;
  b.start = 1;
  b.duration = 2;
  b.c[0] = 1;
  b.c[1] = 2;
  const Profile p({a, b});
  EXPECT_DOUBLE_EQ(p.duration(), 3);
  EXPECT_NEAR(p.at(0.999).v, 1, kEvalTol);
  EXPECT_NEAR(p.at(1.0).v, 2, kEvalTol);
  EXPECT_NEAR(p.at(2.0).q, 3, kEvalTol);
}

TEST(ProfileTest, CubicSegmentsEvaluateBitForBitAsTheGeneralPath) {
  // random cubic phases: at() through the CubicSegments shortcut, through the checking
  // constructor (which finds them cubic) and Segment::eval_general give the same bits; a
  // quintic segment is evaluated in full by the checking constructor's profile
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Segment> segs;
  double start = 0;
  for (int k = 0; k < 7; ++k) {
    const double len = 0.1 + 0.2 * (u(rng) + 2);
    segs.push_back(Segment::from_state("phase", start, len, State{u(rng), u(rng), u(rng), u(rng)}));
    start += len;
  }
  const Profile tagged(segs, AfterEnd::frozen, CubicSegments{}), checked(segs);
  for (int i = 0; i <= 1000; ++i) {
    const double t = start * i / 1000;
    const State a = tagged.at(t), b = checked.at(t);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.v, b.v);
    EXPECT_EQ(a.a, b.a);
    EXPECT_EQ(a.j, b.j);
    if (i == 0 || i == 1000) continue;  // the boundary states (start_state, end_state)
    const Segment* s = &segs.back();
    while (s != &segs.front() && s->start > t) --s;
    const State g = s->eval_general(std::min(t - s->start, s->duration));
    EXPECT_EQ(a.q, g.q);
    EXPECT_EQ(a.v, g.v);
    EXPECT_EQ(a.a, g.a);
  }
  Segment quintic;
  quintic.duration = 1;
  quintic.c[5] = 1;  // q = tau^5
  const Profile p({quintic});
  EXPECT_DOUBLE_EQ(p.at(0.5).q, std::pow(0.5, 5));
  EXPECT_DOUBLE_EQ(p.at(0.5).j, 60 * 0.25);
}

TEST(ProfileTest, PeaksOfAKnownPolynomial) {
  // q = s^3 - s on [0, 2]: v = 3t^2 - 1 peaks at t = 2 (11); a = 6t peaks 12; j = 6
  Segment s;
  s.duration = 2;
  s.c = {0, -1, 0, 1, 0, 0, 0, 0};
  const auto pk = Profile({s}).peaks();
  EXPECT_NEAR(pk.velocity, 11, kEvalTol);
  EXPECT_NEAR(pk.acceleration, 12, kEvalTol);
  EXPECT_NEAR(pk.jerk, 6, kEvalTol);
  // an interior extremum: v = 1 - (t - 1)^2 = 2t - t^2 on [0, 2] peaks at t = 1 with 1
  Segment u;
  u.duration = 2;
  u.c = {0, 0, 1, -1.0 / 3, 0, 0, 0, 0};
  EXPECT_NEAR(Profile({u}).peaks().velocity, 1, kEvalTol);
}

TEST(ProfileProperty, ExactPeaksBoundDenseSamplingOnRandomSepticSegments) {
  // property: the root-based peak is >= every sample, and a fine sampling gets within 1e-6 of it
  std::mt19937_64 rng(testing::test_seed());
  std::uniform_real_distribution<double> coef(-5, 5), len(0.01, 20);
  const int cases = std::max(1, testing::test_cases() / 10);
  for (int n = 0; n < cases; ++n) {
    Segment s;
    s.duration = len(rng);
    // coefficients scaled so every term is O(1) on the segment
    for (int k = 0; k <= kMaxDegree; ++k) s.c[k] = coef(rng) / std::pow(s.duration, k);
    const Profile p({s});
    const Peaks exact = p.peaks();
    const Peaks sampled = testing::sampled_peaks(p, 4000);
    SCOPED_TRACE("seed " + std::to_string(testing::test_seed()) + " case " + std::to_string(n));
    for (auto [e, m] : {std::pair{exact.velocity, sampled.velocity},
                        {exact.acceleration, sampled.acceleration},
                        {exact.jerk, sampled.jerk}}) {
      ASSERT_GE(e, m * (1 - 1e-12));
      ASSERT_LE(e, m * (1 + 1e-5) + 1e-12) << "the exact peak is not attained by the sampled curve";
    }
  }
}

}  // namespace
}  // namespace trajsim::planners
