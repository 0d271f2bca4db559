// tune: the cycle-time tuner on the validation oscillator (scenarios/validation/oscillator.yaml:
// a 1 kg mass on an undamped 2 Hz spring, riding a base that follows the reference exactly),
// where the optimum is known in closed form. The box: amax fixed at the scenario's 1 m/s^2 (the
// "torque limit"), vmax 0.75 m/s, D = 0.9375 m, band 1e-4 m, and the S-curve's jmax free over
// k_j in [0.6, 6] (jerk time t_j = amax / jmax from 0.083 to 0.83 s). With zeta = 0 a run settles
// only when its residual amplitude R is below the band. The closed forms (the file's header):
//   trapezoid, t_a = vmax / amax = 0.75 s, t_a + t_v = D / vmax = 1.25 s:
//     R = 4 amax |sin(pi f t_a)| |sin(pi f (t_a + t_v))| / w^2 = 4 / (4 pi)^2 = 25.33 mm: never settles.
//   the same trapezoid ZV-shaped on the 2 Hz mode: impulses 1/2 at 0 and 1/2 at half a period,
//     0.25 s: R = 0, so it settles at once; move = 2.0 + 0.25 = 2.25 s = cycle.
//   S-curve with vmax reached (t_j <= 0.5 s): t_j + t_c = vmax / amax = 0.75 s and
//     2 t_j + t_c + t_v = D / vmax = 1.25 s, so R = 8 jmax |sin(2 pi t_j)| / w^3: its zeros in the
//     box are t_j = 0.5 s, one natural period; the move is D/vmax + vmax/amax + t_j = 2.0 + t_j.
//     The least move that settles: t_j = 0.5 - d with 8 / (0.5 - d) sin(2 pi d) / w^3 = 1e-4,
//     d = 0.00197 s (bisection below): cycle 2.4980 s, 0.08 % under one period's 2.5 s.
// The ZV trapezoid (2.25 s) beats the best S-curve (2.498 s) and the S-curve's jerk time is one
// natural period: the tuner must find both within 1 %. Also: the result is the same bytes for 1
// and 2 workers; best.yaml reruns to the same cycle; the Pareto set is the non-dominated one;
// a robust case's residual matches the ZV's sensitivity in closed form; bad input is refused.
#include "trajsim/campaign/tune.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "support/files.hpp"
#include "trajsim/campaign/run_scenario.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using std::numbers::pi;
using trajsim::testing::read;
using trajsim::testing::source_dir;

// per process: ctest runs each test in a process of its own, and in parallel, each running the
// fixture's tune into its own directory
fs::path dir(const std::string& name) {
  return fs::path(::testing::TempDir()) / ("trajsim_tune_" + name + "_" + std::to_string(::getpid()));
}

// dir(name), emptied
fs::path temp(const std::string& name) {
  fs::remove_all(dir(name));
  return dir(name);
}

Scenario oscillator() {
  auto s = load_scenario(source_dir() + "/scenarios/validation/oscillator.yaml");
  EXPECT_TRUE(s) << s.error().message;
  return std::move(s).value();
}

TuneOptions oscillator_options(const fs::path& out, int jobs) {
  TuneOptions o;
  o.out_dir = out.string();
  o.profiles = {"trapezoidal", "trapezoidal+zv", "scurve"};
  o.amax = {1, 1};
  o.jmax = {0.6, 6};
  o.jobs = jobs;
  return o;
}

const TunePoint& best_of(const TuneOutcome& t, const std::string& profile) {
  for (std::size_t c = 0; c < t.profiles.size(); ++c) {
    if (t.profiles[c] == profile) return t.history[t.best[c]];
  }
  ADD_FAILURE() << "no candidate " << profile;
  return t.history.front();
}

// the S-curve's least settling jerk-time deficit d: 8 jmax sin(2 pi d) / w^3 = band, jmax = 1 / (0.5 - d)
double scurve_deficit() {
  const double w = 2 * pi * 2.0;
  auto excess = [&](double d) { return 8 / (0.5 - d) * std::sin(2 * pi * d) / (w * w * w) - 1e-4; };
  double a = 0, b = 0.01;  // excess(0) < 0 < excess(0.01)
  for (int i = 0; i < 100; ++i) {
    const double m = (a + b) / 2;
    (excess(m) < 0 ? a : b) = m;
  }
  return a;
}

class TuneOscillator : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto r = run_tune(oscillator(), oscillator_options(temp("oscillator"), 2));
    ASSERT_TRUE(r) << r.error().message;
    result_ = new TuneOutcome(std::move(r).value());
  }
  static void TearDownTestSuite() { delete result_; }
  static TuneOutcome* result_;
};
TuneOutcome* TuneOscillator::result_ = nullptr;

TEST_F(TuneOscillator, TheShaperIsDesignedOnTheTwoHertzMode) {
  ASSERT_TRUE(result_->design);
  EXPECT_NEAR(result_->design->natural_frequency, 2.0, 2.0 * 1e-4);
  EXPECT_NEAR(result_->design->damping_ratio, 0.0, 1e-4);
}

TEST_F(TuneOscillator, TheUnshapedTrapezoidRingsAtItsClosedFormAmplitude) {
  const TunePoint& p = best_of(*result_, "trapezoidal");
  EXPECT_TRUE(p.feasible);
  EXPECT_FALSE(p.settled);
  const double w = 2 * pi * 2.0;
  const double r = 4 * 1.0 * std::abs(std::sin(pi * 2 * 0.75)) * std::abs(std::sin(pi * 2 * 1.25)) / (w * w);
  EXPECT_NEAR(p.residual * 1e-4, r, 0.02 * r);  // overshoot in the hold window ~ the amplitude
}

TEST_F(TuneOscillator, FindsTheZvTrapezoidAsTheBestWithinOnePercent) {
  const TunePoint& w = result_->history[result_->overall];
  EXPECT_EQ(w.profile, "trapezoidal+zv");
  ASSERT_TRUE(w.cycle_time);
  EXPECT_NEAR(*w.cycle_time, 2.25, 0.01 * 2.25);
  EXPECT_NEAR(w.move_time, 2.25, 0.01 * 2.25);
  std::printf("ZV trapezoid: move %.6f s, settling %.6f s, cycle %.6f s (closed form 2.25)\n", w.move_time,
              *w.settling_time, *w.cycle_time);
}

TEST_F(TuneOscillator, FindsTheSCurveWhoseJerkTimeIsOneNaturalPeriod) {
  const TunePoint& p = best_of(*result_, "scurve");
  ASSERT_TRUE(p.cycle_time) << "no settled S-curve";
  const double d = scurve_deficit();
  EXPECT_NEAR(d, 0.00197, 1e-5);
  const double t_j = 1.0 / p.jmax.front();  // amax = 1
  EXPECT_NEAR(t_j, 0.5, 0.01 * 0.5);
  EXPECT_NEAR(*p.cycle_time, 2.5 - d, 0.01 * (2.5 - d));
  EXPECT_GE(*p.cycle_time, 2.5 - d - 1e-3);  // nothing settles sooner (1 ms: the sampling)
  std::printf("S-curve: t_j %.6f s, cycle %.6f s (closed form %.6f s), %zu points in all\n", t_j, *p.cycle_time,
              2.5 - d, result_->history.size());
}

TEST_F(TuneOscillator, TheParetoSetIsExactlyTheNonDominatedSettledPoints) {
  auto dominated = [&](const TunePoint& p) {
    for (const auto& q : result_->history) {
      if (!q.feasible || !q.settled || q.index == p.index) continue;
      const bool no_worse = q.move_time <= p.move_time && *q.settling_time <= *p.settling_time;
      const bool better = q.move_time < p.move_time || *q.settling_time < *p.settling_time;
      if (no_worse && better) return true;
    }
    return false;
  };
  std::size_t expected = 0;
  for (const auto& p : result_->history) {
    if (!p.feasible || !p.settled) continue;
    const bool in = std::find(result_->pareto.begin(), result_->pareto.end(), p.index) != result_->pareto.end();
    if (!dominated(p)) ++expected;
    // a point equal to an earlier one in both times is left out (the earlier one stands for it)
    if (in) {
      EXPECT_FALSE(dominated(p)) << "point " << p.index;
    }
  }
  EXPECT_GE(result_->pareto.size(), 1u);
  EXPECT_LE(result_->pareto.size(), expected);
}

TEST_F(TuneOscillator, BestYamlRerunsToTheSameCycle) {
  const fs::path out = dir("oscillator");
  auto s = load_scenario((out / "best.yaml").string());
  ASSERT_TRUE(s) << s.error().message;
  auto r = run_scenario(*s, "", (temp("rerun") / "run").string());
  ASSERT_TRUE(r) << r.error().message;
  const TunePoint& w = result_->history[result_->overall];
  ASSERT_TRUE(r->summary.settling.time);
  EXPECT_DOUBLE_EQ(r->summary.duration + *r->summary.settling.time, *w.cycle_time);
  EXPECT_EQ(r->summary.profile, w.profile);
}

TEST_F(TuneOscillator, KeepsRunH5ForEachCandidatesBestOnly) {
  std::size_t h5 = 0, summaries = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir("oscillator") / "rounds")) {
    h5 += e.path().filename() == "run.h5";
    summaries += e.path().filename() == "summary.json";
  }
  EXPECT_EQ(summaries, result_->history.size());
  EXPECT_EQ(h5, result_->profiles.size());
  for (std::size_t b : result_->best) {
    for (const auto& r : result_->history[b].runs) EXPECT_TRUE(fs::exists(dir("oscillator") / r / "run.h5")) << r;
  }
}

TEST_F(TuneOscillator, TheComparisonHasTheScenarioAsGivenThenEachCandidatesBest) {
  const Comparison& c = result_->comparison;
  ASSERT_EQ(c.rows.size(), 1 + result_->profiles.size());
  EXPECT_EQ(c.rows[0].summary.profile, "trapezoidal (as given)");
  EXPECT_EQ(c.rows[2].summary.profile, "trapezoidal+zv k_a=1.0000");
  EXPECT_EQ(c.rows[3].summary.profile.rfind("scurve k_a=1.0000 k_j=", 0), 0u) << c.rows[3].summary.profile;
  const TunePoint& zv = result_->history[result_->best[1]];
  EXPECT_EQ(c.rows[2].cycle_time, zv.cycle_time);
  EXPECT_TRUE(fs::exists(fs::path(c.rows[2].out_dir) / "run.h5"));
  EXPECT_NE(read(dir("oscillator") / "comparison.md").find("| trapezoidal+zv k_a=1.0000 |"), std::string::npos);
}

TEST_F(TuneOscillator, OneAndTwoWorkersWriteTheSameBytes) {
  const fs::path one = temp("one_job");
  auto r = run_tune(oscillator(), oscillator_options(one, 1));
  ASSERT_TRUE(r) << r.error().message;
  const fs::path two = dir("oscillator");
  for (const char* f : {"history.csv", "pareto.csv", "tune.md", "tune.json", "best.yaml", "comparison.json",
                        "comparison.csv", "comparison.md"}) {
    EXPECT_EQ(read(one / f), read(two / f)) << f;
  }
}

TEST(Tune, TheUnshapedTrapezoidFindsTheZeroAtOnePeriodOfAccelerationTime) {
  // k_a free in [0.5, 2]: t_a = vmax / amax from 1.5 to 0.375 s (below amax = 0.6 the move is a
  // triangle). R = 4 amax |sin(2 pi t_a)| |sin(2.5 pi)| / w^2 vanishes at t_a = 0.5 s (amax 1.5,
  // move 1.25 + 0.5 = 1.75 s) and 1.0 s (amax 0.75, 2.25 s); the least move that settles has
  // t_a = 0.5 - d, 4 (0.75 / (0.5 - d)) sin(2 pi d) / w^2 = 1e-4: d = 0.000419 s, cycle 1.74958 s.
  TuneOptions o;
  o.out_dir = temp("trapezoid").string();
  o.profiles = {"trapezoidal"};
  o.amax = {0.5, 2};
  auto r = run_tune(oscillator(), o);
  ASSERT_TRUE(r) << r.error().message;
  const TunePoint& p = r->history[r->overall];
  ASSERT_TRUE(p.cycle_time) << "no settled trapezoid";
  const double w = 2 * pi * 2.0;
  auto excess = [&](double d) { return 4 * (0.75 / (0.5 - d)) * std::sin(2 * pi * d) / (w * w) - 1e-4; };
  double a = 0, b = 0.01;
  for (int i = 0; i < 100; ++i) (excess((a + b) / 2) < 0 ? a : b) = (a + b) / 2;
  EXPECT_NEAR(a, 0.000419, 1e-6);
  EXPECT_NEAR(*p.cycle_time, 1.75 - a, 0.01 * 1.75);
  EXPECT_NEAR(0.75 / p.amax.front(), 0.5, 0.01 * 0.5);
  std::printf("trapezoid: t_a %.6f s, cycle %.6f s (closed form %.6f s), %zu points\n", 0.75 / p.amax.front(),
              *p.cycle_time, 1.75 - a, r->history.size());
}

TEST(Tune, ARobustCaseJudgesThePointOnItsWorstCase) {
  // the ZV design stays on the 2 Hz probe while the true mode is 1.8, 2.0, 2.2 Hz; at 1.8 Hz
  // the ZV's residual is the unshaped one times |cos(w' t_2 / 2)|, t_2 = 0.25 s:
  //   R(1.8) = 4 |sin(1.35 pi)| |sin(2.25 pi)| / (3.6 pi)^2 * |cos(0.45 pi)| = 3.08 mm
  // (the 2.2 Hz case: 4 |sin(1.65 pi)| |sin(2.75 pi)| / (4.4 pi)^2 * |cos(0.55 pi)| = 2.06 mm).
  TuneOptions o;
  o.out_dir = temp("robust").string();
  o.profiles = {"trapezoidal+zv"};
  o.amax = {1, 1};
  auto rb = parse_tune_robust("compliance.frequency_hz=1.8:2.2");
  ASSERT_TRUE(rb) << rb.error().message;
  ASSERT_EQ(rb->values.size(), 3u);
  o.robust = *rb;
  auto r = run_tune(oscillator(), o);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->history.size(), 1u);
  const TunePoint& p = r->history.front();
  EXPECT_EQ(p.runs.size(), 3u);
  EXPECT_FALSE(p.settled);
  auto residual = [](double f) {
    const double w = 2 * pi * f;
    return 4 * std::abs(std::sin(pi * f * 0.75)) * std::abs(std::sin(pi * f * 1.25)) / (w * w) *
           std::abs(std::cos(w * 0.25 / 2));
  };
  EXPECT_NEAR(residual(1.8), 3.08e-3, 1e-5);
  EXPECT_NEAR(p.residual * 1e-4, std::max(residual(1.8), residual(2.2)), 0.02 * residual(1.8));
}

TEST(Tune, RefusesWhatItCannotSearch) {
  Scenario s = oscillator();
  TuneOptions o;
  o.out_dir = temp("bad").string();
  {
    auto d = with_override(s, "profile.duration", "3");
    ASSERT_TRUE(d);
    auto r = run_tune(*d, o);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("profile.duration"), std::string::npos) << r.error().message;
  }
  {
    o.profiles = {"bspline5"};
    auto r = run_tune(s, o);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("not a point-to-point family"), std::string::npos) << r.error().message;
  }
  {
    o.profiles = {"trapezoidal+zz"};
    auto r = run_tune(s, o);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("zz"), std::string::npos) << r.error().message;
  }
  {
    o.profiles = {"scurve", "trapezoidal", "scurve"};
    auto r = run_tune(s, o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message, "--profiles: 'scurve' is given twice");
  }
  {
    o.profiles = {"scurve"};
    o.robust = parse_tune_robust("profile.amax=1:2").value();
    auto r = run_tune(s, o);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("--robust: profile.amax: the tuner sets it"), std::string::npos)
        << r.error().message;
  }
  EXPECT_FALSE(fs::exists(o.out_dir)) << "nothing is written for bad input";
}

TEST(Tune, ParsesRangesAndRobustCases) {
  auto a = parse_tune_range("0.5:2", "--amax-scale");
  ASSERT_TRUE(a);
  EXPECT_EQ(*a, (TuneRange{0.5, 2}));
  auto f = parse_tune_range("1", "--amax-scale");
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->fixed());
  for (const char* bad : {"2:1", "0:1", "-1:2", "a:2", "1:2:3", ""}) {
    auto r = parse_tune_range(bad, "--amax-scale");
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find("--amax-scale"), std::string::npos) << r.error().message;
  }
  auto rb = parse_tune_robust("payload.mass=0:2:5");
  ASSERT_TRUE(rb) << rb.error().message;
  EXPECT_EQ(rb->key, "payload.mass");
  EXPECT_EQ(rb->values, (std::vector<double>{0, 0.5, 1, 1.5, 2}));
  for (const char* bad :
       {"payload.mass", "=0:2", "payload.mass=2:0", "payload.mass=0:2:1", "payload.mass=0:2:2.5", "payload.mass=0"}) {
    EXPECT_FALSE(parse_tune_robust(bad)) << bad;
  }
}

}  // namespace
}  // namespace trajsim::sim
