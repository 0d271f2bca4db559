// Jerk-limited moves between arbitrary states: worked examples in closed form, Ruckig's
// durations on the outside reference data (tests/data/ruckig/), the trapezoid from a start
// beyond vmax, and a seeded property test over random problems (boundary states, limits,
// continuity, no shorter duration, fits at allowed durations).
#include "trajsim/planners/scurve_general.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/test_env.hpp"
#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/scurve.hpp"
#include "trajsim/planners/trapezoidal.hpp"

namespace trajsim::planners {
namespace {

// closed form against closed form: a few ulps of the solver's normalized arithmetic
constexpr double kClosedFormTol = 1e-12;
// against Ruckig's durations (the bound), relative
constexpr double kReferenceTol = 1e-9;
// boundary states, continuity, limits, fitted durations: relative to each quantity's scale.
// Rounding alone gives ~1e-14 here; 1e-9 (the bound) misses no real bug
constexpr double kPlannerTol = 1e-9;
// "no shorter duration": a profile of (1 - kShorter) T must not exist
constexpr double kShorter = 1e-6;

StateMove move(double q0, double v0, double a0, double qf, double vf, double af) { return {q0, v0, a0, qf, vf, af}; }

std::string describe(const StateMove& m, const KinematicLimits& l) {
  std::ostringstream o;
  o.precision(17);
  o << "q0 " << m.q0 << " v0 " << m.v0 << " a0 " << m.a0 << " qf " << m.qf << " vf " << m.vf << " af " << m.af
    << " vmax " << l.vmax << " amax " << l.amax << " jmax " << l.jmax;
  if (l.vmin != 0 || l.amin != 0) o << " vmin " << l.vmin << " amin " << l.amin;
  return o.str();
}

JerkLimitedPlan plan_ok(const StateMove& m, const KinematicLimits& l) {
  auto p = plan_jerk_limited(m, l);
  if (!p) ADD_FAILURE() << p.error().message << " for " << describe(m, l);
  return p ? *p : JerkLimitedPlan{};
}

TEST(SCurveGeneral, RestToRestEqualsTheClosedForm) {
  // 1 m under vmax = amax = jmax = 1: neither vmax nor amax is reached, four jerk phases of
  // tj with 2 jmax tj^3 = 1: tj = 2^(-1/3), T = 4 tj = 3.1748...
  auto p = plan_ok(move(0, 0, 0, 1, 0, 0), {1, 1, 1});
  EXPECT_NEAR(p.durations.t_min, 4 * std::cbrt(0.5), kClosedFormTol);
  EXPECT_EQ(p.durations.blocked_count, 0);
  // and the rest-to-rest S-curve of scurve.cpp for a move that reaches both limits
  AxisRequest r;
  r.qf = 10;
  r.limits = {2, 1, 3};
  auto rest = plan_jerk_limited(move(0, 0, 0, 10, 0, 0), {2, 1, 3});
  ASSERT_TRUE(rest);
  EXPECT_NEAR(rest->durations.t_min, *scurve_min_duration(r), kClosedFormTol * 10);
}

TEST(SCurveGeneral, CruisingStartStops) {
  // v0 = vmax = 1, amax = jmax = 1, to rest 3 m ahead: the stop from (1, 0) is jerk -1 for
  // 1 s (a = -1, v = 1/2) and +1 for 1 s (v = 0), covering 1 m (its velocity is point-
  // symmetric about 1/2); the other 2 m cruise at 1 for 2 s: T = 4 s
  auto p = plan_ok(move(0, 1, 0, 3, 0, 0), {1, 1, 1});
  EXPECT_NEAR(p.durations.t_min, 4, kClosedFormTol * 4);
  const State mid = p.fastest.at(1);  // in the cruise
  EXPECT_NEAR(mid.v, 1, kClosedFormTol);
  EXPECT_NEAR(mid.q, 1, kClosedFormTol);
}

TEST(SCurveGeneral, NonZeroTargetVelocity) {
  // from rest to vf = vmax = 1 (amax = jmax = 1): jerk +1 for 1 s and -1 for 1 s, covering
  // 1 m; a target 2 m ahead adds a 1 s cruise at 1: T = 3 s. After T the profile holds its
  // end state (q = 2, v = 1): it does not integrate on
  auto p = plan_ok(move(0, 0, 0, 2, 1, 0), {1, 1, 1});
  EXPECT_NEAR(p.durations.t_min, 3, kClosedFormTol * 3);
  const State end = p.fastest.at(5);
  EXPECT_NEAR(end.q, 2, kClosedFormTol);
  EXPECT_NEAR(end.v, 1, kClosedFormTol);
  EXPECT_EQ(end.j, 0);
  // 1 m ahead: the velocity change alone, T = 2 s
  EXPECT_NEAR(plan_ok(move(0, 0, 0, 1, 1, 0), {1, 1, 1}).durations.t_min, 2, kClosedFormTol * 2);
}

TEST(SCurveGeneral, StartAboveVmaxBrakesIntoTheStop) {
  // v0 = 2 over vmax = 1 (amax = jmax = 1), to rest 3 m ahead. The brake: jerk -1 for 1 s
  // (a = -1, v = 1.5, 11/6 m), a = -1 for 0.5 s (v = vmax, 0.625 m). From there the stop
  // holds a = -1 for 0.5 s (v = 0.5, 0.375 m) and ends with jerk +1 for 1 s (1/6 m): in all
  // 11/6 + 0.625 + 0.375 + 1/6 = 3 m in 1 + 0.5 + 0.5 + 1 = 3 s, one S-shaped stop
  auto p = plan_ok(move(0, 2, 0, 3, 0, 0), {1, 1, 1});
  EXPECT_NEAR(p.durations.t_min, 3, kClosedFormTol * 3);
  EXPECT_EQ(p.fastest.brake_phases, 2);
  EXPECT_NEAR(p.fastest.t[0], 1, kClosedFormTol);
  EXPECT_NEAR(p.fastest.t[1], 0.5, kClosedFormTol);
  const State after_brake = p.fastest.at(1.5);
  EXPECT_NEAR(after_brake.v, 1, kClosedFormTol);
  EXPECT_NEAR(after_brake.a, -1, kClosedFormTol);
  EXPECT_NEAR(after_brake.q, 11.0 / 6 + 0.625, kClosedFormTol);
}

TEST(SCurveGeneral, TargetOutsideTheLimitsIsRefused) {
  EXPECT_FALSE(plan_jerk_limited(move(0, 0, 0, 1, 1.5, 0), {1, 1, 1}));
  EXPECT_FALSE(plan_jerk_limited(move(0, 0, 0, 1, 0, 1.5), {1, 1, 1}));
  // vf = 0.9 with af = -1 under jmax 1: the velocity just before was 0.9 + 1/2 > vmax
  auto p = plan_jerk_limited(move(0, 0, 0, 1, 0.9, -1), {1, 1, 1});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("af = -1: the target cannot be reached within vmax = 1"), std::string::npos);
}

TEST(SCurveGeneral, LimitsMoreThan1000TimesApartAreRefused) {
  // the fuzzer's input (fuzz/regressions/fuzz_planners/scurve_asymmetric_limits_1e12_apart):
  // vmin = -0.3 against vmax = 1.04e-13 (and amin = -0.5 against amax = 1.04e-13); it had
  // been planned in 2.8e19 s, ending 3.5e12 away from its target
  const StateMove fuzz = move(-1.8325508488593162e-06, -1.8325506472120096e-06, -0.12401960771580442,
                              -1.8325506472120096e-06, -1.8325506472120096e-06, 1.0387856152602562e-13);
  auto p = plan_jerk_limited(fuzz, {1.0387856152602562e-13, 1.0387856152602562e-13, 10.000000000029212, -0.3, -0.5});
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("vmin = -0.3: more than 1000 times vmax = 1.0387856152602562e-13 in magnitude "
                                   "(too asymmetric to plan exactly)"),
            std::string::npos)
      << p.error().message;
  // each side, each limit: 1000 times apart is planned, beyond it is refused
  const StateMove m = move(0, 0, 0, 1, 0, 0);
  EXPECT_TRUE(plan_jerk_limited(m, {1, 1, 1, -1e3, 0}));
  EXPECT_TRUE(plan_jerk_limited(m, {1, 1, 1, -1e-3, 0}));
  EXPECT_TRUE(plan_jerk_limited(m, {1, 1, 1, 0, -1e3}));
  EXPECT_TRUE(plan_jerk_limited(m, {1, 1, 1, 0, -1e-3}));
  const std::pair<KinematicLimits, const char*> refused[] = {
      {{1, 1, 1, -2e3, 0}, "vmin = -2000: more than 1000 times vmax = 1"},
      {{1, 1, 1, -5e-4, 0}, "vmin = -0.0005: less than 1/1000 of vmax = 1"},
      {{1, 1, 1, 0, -2e3}, "amin = -2000: more than 1000 times amax = 1"},
      {{1, 1, 1, 0, -5e-4}, "amin = -0.0005: less than 1/1000 of amax = 1"}};
  for (const auto& [l, text] : refused) {
    auto r = plan_jerk_limited(m, l);
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(text), std::string::npos) << r.error().message;
  }
}

TEST(SCurveGeneral, FitsAndRefusals) {
  // the cruising start of CruisingStartStops fitted to 5 s: allowed (every duration from 4 s),
  // the end state met; below the minimum refused with it in the message
  const StateMove m = move(0, 1, 0, 3, 0, 0);
  const KinematicLimits l{1, 1, 1};
  auto p = plan_ok(m, l);
  auto f = fit_jerk_limited(m, l, p, 5);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_NEAR(f->duration(), 5, kPlannerTol * 5);
  EXPECT_NEAR(f->at(5).q, 3, kPlannerTol * 3);
  EXPECT_NEAR(f->at(5).v, 0, kPlannerTol);
  auto short_fit = fit_jerk_limited(m, l, p, 3.9);
  ASSERT_FALSE(short_fit);
  EXPECT_NE(short_fit.error().message.find("shorter than the minimum 4"), std::string::npos);
}

// ---- second order ----

TEST(TrapezoidalGeneral, BlockedIntervalWorkedExample) {
  // v0 = vf = -1 = -vmax (amax 1), the target 0.1 behind (dq = -0.1). Cruising there takes
  // 0.1 s; a dip of the speed (accelerate up to vp, back to -1) takes T = 2 + 2 vp with
  // amax dq + (v0^2 + vf^2)/2 = vp^2 = 0.9: vp = -sqrt(0.9) gives 2 - 2 sqrt(0.9) = 0.10263 s,
  // the longest such; turning round needs vp = +sqrt(0.9): 2 + 2 sqrt(0.9) = 3.89737 s.
  // Allowed: [0.1, 0.10263] U [3.89737, inf)
  AxisRequest r;
  r.qf = -0.1;
  r.v0 = -1;
  r.vf = -1;
  r.limits.vmax = 1;
  r.limits.amax = 1;
  auto d = trapezoidal_durations(r);
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_NEAR(d->t_min, 0.1, kClosedFormTol);
  ASSERT_EQ(d->blocked_count, 1);
  EXPECT_NEAR(d->blocked[0][0], 2 - 2 * std::sqrt(0.9), kClosedFormTol);
  EXPECT_NEAR(d->blocked[0][1], 2 + 2 * std::sqrt(0.9), kClosedFormTol);
  r.duration = 1.0;  // blocked: the message says the allowed durations
  auto blocked = plan_trapezoidal(r);
  ASSERT_FALSE(blocked);
  EXPECT_NE(
      blocked.error().message.find("duration = 1: inside the blocked interval of this move: its durations are [0.1"),
      std::string::npos)
      << blocked.error().message;
  r.duration = 4.0;
  auto p = plan_trapezoidal(r);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_NEAR(p->end_state().q, -0.1, kPlannerTol);
  EXPECT_NEAR(p->end_state().v, -1, kPlannerTol);
  // synchronized with an axis whose own minimum (1 s) falls in the blocked interval: the
  // earliest common duration is the interval's right end
  AxisRequest other;
  other.qf = 0.25;  // triangular at amax 1: T = 2 sqrt(0.25) = 1 s
  other.limits.vmax = 1;
  other.limits.amax = 1;
  r.duration.reset();
  auto sync = plan_synchronized(Family::trapezoidal, {r, other});
  ASSERT_TRUE(sync) << sync.error().message;
  EXPECT_NEAR(sync->duration(), 2 + 2 * std::sqrt(0.9), kPlannerTol * 4);
}

TEST(TrapezoidalGeneral, StartBeyondVmaxBrakesAtAmax) {
  // v0 = 3 over vmax 1 (amax 2): the brake takes (3 - 1)/2 = 1 s and 2 m; from (2, 1) to rest
  // at 4: 0.25 m of ramp down leaves 1.75 m of cruise: T = 1 + 1.75 + 0.5 = 3.25 s
  AxisRequest r;
  r.qf = 4;
  r.v0 = 3;
  r.limits.vmax = 1;
  r.limits.amax = 2;
  auto p = plan_trapezoidal(r);
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_NEAR(p->duration(), 3.25, kClosedFormTol * 4);
  EXPECT_STREQ(p->segments().front().name, "brake");
  EXPECT_NEAR(p->at(1).q, 2, kClosedFormTol * 2);
  EXPECT_NEAR(p->at(1).v, 1, kClosedFormTol);
  EXPECT_NEAR(p->end_state().q, 4, kPlannerTol * 4);
  EXPECT_NEAR(*trapezoidal_min_duration(r), 3.25, kClosedFormTol * 4);
}

// ---- Ruckig's durations ----

struct ReferenceRow {
  int id = 0;
  std::vector<StateMove> moves;
  std::vector<KinematicLimits> limits;
  int result = 0;
  double duration = 0;
};

// columns per axis: 9 (p0, v0, a0, pf, vf, af, vmax, amax, jmax) or, with asymmetric
// limits, 11 (p0, v0, a0, pf, vf, af, vmax, vmin, amax, amin, jmax)
std::vector<ReferenceRow> read_reference(const std::string& name, int axes, int columns = 9) {
  std::istringstream in(testing::read(std::filesystem::path(testing::source_dir()) / "tests/data/ruckig" / name));
  std::vector<ReferenceRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> x;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) x.push_back(std::stod(cell));
    if (x.size() != static_cast<size_t>(3 + columns * axes)) continue;
    ReferenceRow r;
    r.id = static_cast<int>(x[0]);
    for (int d = 0; d < axes; ++d) {
      const double* p = &x[1 + columns * d];
      r.moves.push_back({p[0], p[1], p[2], p[3], p[4], p[5]});
      if (columns == 9) {
        r.limits.push_back({p[6], p[7], p[8]});
      } else {
        r.limits.push_back({p[6], p[8], p[10], p[7], p[9]});
      }
    }
    r.result = static_cast<int>(x[1 + columns * axes]);
    r.duration = x[2 + columns * axes];
    rows.push_back(r);
  }
  return rows;
}

// Ruckig's refusals (result -100) are targets its input validation rejects; ours must be
// refused too, and for the same reason (the target's velocity before it beyond vmax)
void check_reference(const std::string& name, int axes, int expected_rows, int expected_refused, int columns = 9) {
  const auto rows = read_reference(name, axes, columns);
  ASSERT_EQ(static_cast<int>(rows.size()), expected_rows) << name;
  int refused = 0;
  double max_rel = 0;
  for (const ReferenceRow& row : rows) {
    std::vector<DurationSet> sets;
    std::vector<AxisRequest> requests;
    bool ours_refused = false;
    double from = 0;
    for (int d = 0; d < axes; ++d) {
      auto p = plan_jerk_limited(row.moves[d], row.limits[d]);
      if (!p) {
        ours_refused = true;
        EXPECT_NE(p.error().message.find("the target cannot be reached"), std::string::npos) << p.error().message;
        continue;
      }
      sets.push_back(p->durations);
      from = std::max(from, p->durations.t_min);
      AxisRequest r;
      r.q0 = row.moves[d].q0;
      r.v0 = row.moves[d].v0;
      r.a0 = row.moves[d].a0;
      r.qf = row.moves[d].qf;
      r.vf = row.moves[d].vf;
      r.af = row.moves[d].af;
      r.limits = {row.limits[d].vmax, row.limits[d].amax, row.limits[d].jmax};
      if (row.limits[d].vmin != 0) r.limits.vmin = row.limits[d].vmin;
      if (row.limits[d].amin != 0) r.limits.amin = row.limits[d].amin;
      requests.push_back(r);
    }
    ASSERT_EQ(ours_refused, row.result != 0) << name << " case " << row.id;
    if (ours_refused) {
      ++refused;
      continue;
    }
    const double T = earliest_common_duration(sets, from);
    const double rel = std::abs(T - row.duration) / row.duration;
    max_rel = std::max(max_rel, rel);
    EXPECT_LE(rel, kReferenceTol) << name << " case " << row.id << ": " << T << " vs Ruckig's " << row.duration;
    // the synchronized plan itself: that duration, every axis at its target
    auto sync = plan_synchronized(Family::scurve, requests);
    ASSERT_TRUE(sync) << name << " case " << row.id << ": " << sync.error().message;
    EXPECT_LE(std::abs(sync->duration() - row.duration), kReferenceTol * row.duration) << name << " case " << row.id;
    for (size_t d = 0; d < requests.size(); ++d) {
      const State e = sync->axis(d).end_state();
      const double qs = 1 + std::abs(requests[d].qf) + *requests[d].limits.vmax * sync->duration();
      EXPECT_NEAR(e.q, requests[d].qf, kPlannerTol * qs) << name << " case " << row.id << " axis " << d;
      const double vs = std::max(*requests[d].limits.vmax, -requests[d].limits.vmin.value_or(0));
      const double as = std::max(*requests[d].limits.amax, -requests[d].limits.amin.value_or(0));
      EXPECT_NEAR(e.v, requests[d].vf, kPlannerTol * vs) << name << " case " << row.id;
      EXPECT_NEAR(e.a, requests[d].af, kPlannerTol * as) << name << " case " << row.id;
    }
  }
  EXPECT_EQ(refused, expected_refused) << name;
  std::printf("%s: %d problems, %d refused by both, max relative difference to Ruckig %.3g\n", name.c_str(),
              static_cast<int>(rows.size()), refused, max_rel);
}

TEST(SCurveGeneralReference, OneAxisDurationsEqualRuckigs) {
  // 300 problems, 2 refused by Ruckig (README beside the data)
  check_reference("ruckig_general_1axis_sample.csv", 1, 300, 2);
}

TEST(SCurveGeneralReference, SixAxisSynchronizedDurationsEqualRuckigs) {
  // 100 problems, 3 refused by Ruckig
  check_reference("ruckig_general_6axis_sample.csv", 6, 100, 3);
}

TEST(SCurveGeneralReference, AsymmetricLimitsOneAxisDurationsEqualRuckigs) {
  // 1000 problems with vmin != -vmax and amin != -amax, made by gen_asym.cpp beside the data
  // (README there); 5 targets Ruckig refuses
  check_reference("ruckig_asymmetric_1axis.csv", 1, 1000, 5, 11);
}

TEST(SCurveGeneralReference, AsymmetricLimitsSixAxisSynchronizedDurationsEqualRuckigs) {
  // 200 problems, 4 with a target Ruckig refuses
  check_reference("ruckig_asymmetric_6axis.csv", 6, 200, 4, 11);
}

// ---- properties ----

// a random problem: limits over a decade each, positions within +-2, 15% of the starts
// beyond a limit (velocity or acceleration up to 1.5x), targets within the limits
struct Problem {
  StateMove m;
  KinematicLimits l;
};

// With `asymmetric`, the minima are -vmax and -amax times a factor log-uniform in [1/4, 4]
// each, and the states are drawn within [vmin, vmax] and [amin, amax].
Problem random_problem(std::mt19937_64& rng, bool asymmetric = false) {
  std::uniform_real_distribution<double> u(0, 1);
  Problem p;
  p.l = {0.3 * std::pow(10, u(rng)), 1 * std::pow(10, u(rng)), 5 * std::pow(10, 1.3 * u(rng))};
  if (asymmetric) {
    p.l.vmin = -p.l.vmax * std::pow(4, 2 * u(rng) - 1);
    p.l.amin = -p.l.amax * std::pow(4, 2 * u(rng) - 1);
  }
  const double vlo = p.l.v_lower(), alo = p.l.a_lower();
  // (symmetric: (2u - 1) x, bit for bit the generator before the minima)
  auto in_range = [&](double lo, double hi) {
    const double x = u(rng);
    return asymmetric ? lo + (hi - lo) * x : (2 * x - 1) * hi;
  };
  auto in_v = [&] { return in_range(vlo, p.l.vmax); };
  auto in_a = [&] { return in_range(alo, p.l.amax); };
  p.m.q0 = 4 * u(rng) - 2;
  p.m.qf = 4 * u(rng) - 2;
  p.m.v0 = in_v();
  p.m.a0 = in_a();
  // (the draws in the order of the symmetric generator before the minima, as GCC evaluated
  // its copysign(limit (1 + 0.5 u), 2 u - 1), the sign first: its seeds' figures below stay
  // reproducible)
  const double outside = u(rng);
  auto beyond = [&](double hi, double lo) {
    const bool up = 2 * u(rng) - 1 >= 0;
    return (up ? hi : lo) * (1 + 0.5 * u(rng));
  };
  if (outside < 0.075) p.m.v0 = beyond(p.l.vmax, vlo);
  if (outside >= 0.075 && outside < 0.15) p.m.a0 = beyond(p.l.amax, alo);
  const int kind = static_cast<int>(4 * u(rng));
  p.m.vf = kind == 0 ? 0.0 : in_v();
  p.m.af = kind <= 1 ? 0.0 : in_a();
  if (kind == 3) p.m.v0 = p.m.a0 = 0;  // from rest to a moving target
  return p;
}

// the checkpoints of a profile in time order: each phase's start and its interior velocity
// extremum, the end. The brake phases of a start beyond the limits apply full effort (jerk
// +-jmax, or a held at +-amax; a start with a0 > 0 above vmax still speeds up until a is
// zero, whatever the jerk); from the brake's end, what is left of the violation only
// shrinks (monotone return) and the limits then hold
::testing::AssertionResult limits_and_continuity(const PhaseProfile& p, const KinematicLimits& l) {
  const double vlo = l.v_lower(), alo = l.a_lower();
  const double vtol = kPlannerTol * std::max(l.vmax, -vlo), atol = kPlannerTol * std::max(l.amax, -alo);
  for (int k = 0; k < p.brake_phases; ++k) {
    const bool full_jerk = std::abs(std::abs(p.j[k]) - l.jmax) <= 1e-12 * l.jmax;
    const bool held = p.j[k] == 0 && (std::abs(p.b[k].a - l.amax) <= atol || std::abs(p.b[k].a - alo) <= atol);
    if (!full_jerk && !held) return ::testing::AssertionFailure() << "brake phase " << k << " not at full effort";
  }
  // the allowance beyond each limit, on each side (a violation never switches sides)
  const State& braked = p.b[p.brake_phases];
  double v_over = std::max(0.0, braked.v - l.vmax), v_under = std::max(0.0, vlo - braked.v);
  double a_over = std::max(0.0, braked.a - l.amax), a_under = std::max(0.0, alo - braked.a);
  auto check = [&](double v, double a, double t) -> ::testing::AssertionResult {
    const double vo = v - l.vmax, vu = vlo - v, ao = a - l.amax, au = alo - a;
    if (vo > v_over + vtol || vu > v_under + vtol)
      return ::testing::AssertionFailure() << "v = " << v << " at t = " << t;
    if (ao > a_over + atol || au > a_under + atol)
      return ::testing::AssertionFailure() << "a = " << a << " at t = " << t;
    v_over = std::max(0.0, vo);
    v_under = std::max(0.0, vu);
    a_over = std::max(0.0, ao);
    a_under = std::max(0.0, au);
    return ::testing::AssertionSuccess();
  };
  for (int k = 0; k < p.count; ++k) {
    const State& s = p.b[k];
    if (std::abs(p.j[k]) > l.jmax * (1 + 1e-12)) return ::testing::AssertionFailure() << "jerk " << p.j[k];
    if (p.t[k] < 0) return ::testing::AssertionFailure() << "phase " << k << " of negative length " << p.t[k];
    const double a1 = s.a + p.j[k] * p.t[k];
    const bool braking = k < p.brake_phases;
    if (auto r = braking ? ::testing::AssertionSuccess() : check(s.v, s.a, p.start[k]); !r) return r;
    if (!braking && p.j[k] != 0 && (s.a < 0) != (a1 < 0)) {
      const double tau = -s.a / p.j[k];
      if (auto r = check(s.v + s.a * tau + p.j[k] * tau * tau / 2, 0, p.start[k] + tau); !r) return r;
    }
    // continuity: the phase's own end against the next phase's start state
    const double tau = p.t[k];
    const State e{s.q + tau * (s.v + tau * (s.a / 2 + tau * p.j[k] / 6)), s.v + tau * (s.a + tau * p.j[k] / 2), a1, 0};
    const State& n = p.b[k + 1];
    const double qs = 1 + std::abs(s.q) + std::max(l.vmax, -vlo) * p.duration();
    if (std::abs(e.q - n.q) > kPlannerTol * qs || std::abs(e.v - n.v) > vtol || std::abs(e.a - n.a) > atol) {
      return ::testing::AssertionFailure() << "discontinuity after phase " << k;
    }
  }
  const State& e = p.b[p.count];
  return check(e.v, e.a, p.duration());
}

::testing::AssertionResult meets(const PhaseProfile& p, const StateMove& m, const KinematicLimits& l, double T) {
  const double vs = std::max(l.vmax, -l.v_lower()), as = std::max(l.amax, -l.a_lower());
  const double qs = 1 + std::abs(m.q0) + std::abs(m.qf) + vs * T;
  const State s = p.at(0), e = p.at(T);
  if (std::abs(p.duration() - T) > kPlannerTol * std::max(1.0, T)) {
    return ::testing::AssertionFailure() << "duration " << p.duration() << " for " << T;
  }
  if (std::abs(s.q - m.q0) > kPlannerTol * qs || std::abs(s.v - m.v0) > kPlannerTol * vs ||
      std::abs(s.a - m.a0) > kPlannerTol * as) {
    return ::testing::AssertionFailure() << "start state missed";
  }
  if (std::abs(e.q - m.qf) > kPlannerTol * qs || std::abs(e.v - m.vf) > kPlannerTol * vs ||
      std::abs(e.a - m.af) > kPlannerTol * as) {
    return ::testing::AssertionFailure() << "end state missed: q " << e.q << " v " << e.v << " a " << e.a;
  }
  return limits_and_continuity(p, l);
}

// every random move: the time-optimal plan meets its states and limits, no shorter profile
// and none inside a blocked interval exists, and fits at allowed durations do as well
struct RandomMoveCounts {
  int refused = 0, with_blocked = 0, fits = 0, fit_failures = 0, braked = 0;
};

void check_random_moves(std::mt19937_64& rng, int n, bool asymmetric, RandomMoveCounts& counts) {
  int& refused = counts.refused;
  int& with_blocked = counts.with_blocked;
  int& fits = counts.fits;
  int& fit_failures = counts.fit_failures;
  int& braked = counts.braked;
  for (int i = 0; i < n; ++i) {
    const Problem pb = random_problem(rng, asymmetric);
    const StateMove& m = pb.m;
    const KinematicLimits& l = pb.l;
    auto plan = plan_jerk_limited(m, l);
    if (!plan) {
      // only a target the limits cannot reach is refused
      ASSERT_NE(plan.error().message.find("af = "), std::string::npos)
          << plan.error().message << ": " << describe(m, l);
      ++refused;
      continue;
    }
    const DurationSet& d = plan->durations;
    braked += plan->fastest.brake_phases > 0;
    ASSERT_TRUE(meets(plan->fastest, m, l, d.t_min)) << describe(m, l);
    // no shorter duration, nothing inside a blocked interval (the fitting cases searched
    // without consulting the plan)
    ASSERT_FALSE(find_jerk_limited(m, l, d.t_min * (1 - kShorter))) << "a shorter profile: " << describe(m, l);
    with_blocked += d.blocked_count > 0;
    std::vector<double> allowed = {d.t_min, d.t_min * (1 + kShorter), d.t_min * 1.01, d.t_min * 1.3, d.t_min * 2.5};
    for (int b = 0; b < d.blocked_count; ++b) {
      ASSERT_LT(d.blocked[b][0], d.blocked[b][1]);
      const double mid = 0.5 * (d.blocked[b][0] + d.blocked[b][1]);
      ASSERT_FALSE(find_jerk_limited(m, l, mid)) << "a profile inside a blocked interval: " << describe(m, l);
      ASSERT_TRUE(meets(plan->after_blocked[b], m, l, d.blocked[b][1])) << describe(m, l);
      allowed.push_back(d.blocked[b][1] * (1 + kShorter));
      allowed.push_back(d.blocked[b][1] * 1.2);
    }
    for (double T : allowed) {
      if (!d.allows(T)) continue;
      ++fits;
      auto f = fit_jerk_limited(m, l, *plan, T);
      if (!f) {
        ++fit_failures;
        std::printf("no fit at %.17g s (t_min %.17g): %s\n", T, d.t_min, describe(m, l).c_str());
        continue;
      }
      ASSERT_TRUE(meets(*f, m, l, T)) << "fitted to " << T << ": " << describe(m, l);
    }
  }
}

// check_random_moves over n moves, its counts printed; more than one fit in 10^6 not found
// is a regression (the fitting cases are not proven complete)
void check_and_count(std::mt19937_64& rng, int n, bool asymmetric) {
  RandomMoveCounts c;
  check_random_moves(rng, n, asymmetric, c);
  std::printf(
      "%d random moves%s: %d refused (target beyond the limits), %d braked, %d with a blocked interval; "
      "%d fits, %d not found\n",
      n, asymmetric ? " (asymmetric limits)" : "", c.refused, c.braked, c.with_blocked, c.fits, c.fit_failures);
  EXPECT_LE(c.fit_failures, c.fits / 1000000);
  EXPECT_LT(c.refused, n / 2);
}

TEST(SCurveGeneralProperty, RandomMoves) {
  // Seed 20261212, 10^6 moves: 115 misses in 4,717,204 fits before the cases with peaks held
  // at the limit, 0 since; seed 1: 0 of 4,715,753; seed 2: 1 of 4,714,300 (a start beyond
  // vmax, fitted at t_min (1 + 1e-6))
  std::mt19937_64 rng(testing::test_seed());
  check_and_count(rng, testing::test_cases(), false);
}

TEST(SCurveGeneralProperty, RandomMovesWithAsymmetricLimits) {
  // the same checks with vmin != -vmax and amin != -amax (a factor in [1/4, 4] each); the
  // limits checked are the asymmetric ones, on both sides. Seed 20261212, 10^6 moves:
  // 4,609,514 fits, 0 not found
  std::mt19937_64 rng(testing::test_seed() + 11);
  check_and_count(rng, testing::test_cases(), true);
}

TEST(SCurveGeneralProperty, MirroredAsymmetricMoveTakesTheSameDurations) {
  // an independent path through the solver: the mirror image of a move (every state negated,
  // vmax <-> -vmin and amax <-> -amin) takes the same durations, though it is normalized by
  // the other acceleration limit and its brake and cases run in the other direction
  std::mt19937_64 rng(testing::test_seed() + 13);
  const int n = testing::test_cases();
  double worst = 0;
  int compared = 0;
  for (int i = 0; i < n; ++i) {
    const Problem pb = random_problem(rng, true);
    const StateMove& m = pb.m;
    const KinematicLimits& l = pb.l;
    const StateMove mm{-m.q0, -m.v0, -m.a0, -m.qf, -m.vf, -m.af};
    const KinematicLimits ml{-l.vmin, -l.amin, l.jmax, -l.vmax, -l.amax};
    auto p = plan_jerk_limited(m, l), q = plan_jerk_limited(mm, ml);
    ASSERT_EQ(static_cast<bool>(p), static_cast<bool>(q)) << describe(m, l);
    if (!p) continue;
    ++compared;
    const DurationSet &a = p->durations, &b = q->durations;
    const double rel = std::abs(a.t_min - b.t_min) / a.t_min;
    worst = std::max(worst, rel);
    ASSERT_LE(rel, kPlannerTol) << describe(m, l);
    ASSERT_EQ(a.blocked_count, b.blocked_count) << describe(m, l);
    for (int k = 0; k < a.blocked_count; ++k) {
      for (int e = 0; e < 2; ++e) ASSERT_NEAR(a.blocked[k][e], b.blocked[k][e], kPlannerTol * a.blocked[k][e]);
    }
  }
  std::printf("%d asymmetric moves and their mirror images: durations within %.3g (relative)\n", compared, worst);
}

// each move fitted at 64 durations over [t_min, 1.25 t_min] and past each blocked interval
void check_dense_fits(std::mt19937_64& rng, int n, bool asymmetric);

TEST(SCurveGeneralProperty, EveryAllowedDurationFitsOnADenseGrid) {
  // the fits above are tried at five durations per move; the gaps the via-point S-curve found
  // were narrow (0.2-1% above t_min). Here each move is fitted at 64 durations spread over
  // [t_min, 1.25 t_min] and past each blocked interval, every one checked like the others.
  // Measured at TRAJSIM_TEST_CASES=10^6 (10^5 moves): 6,070,773 fits, 0 not found (seed 5:
  // 6,060,638, 0); before the cases with peaks held at the limit the Omega's via-point
  // S-curve hit a gap of 0.6706-0.6885 s in one move
  std::mt19937_64 rng(testing::test_seed() + 7);
  const int n = std::max(1, testing::test_cases() / 10);
  check_dense_fits(rng, n, false);
}

TEST(SCurveGeneralProperty, EveryAllowedDurationFitsOnADenseGridWithAsymmetricLimits) {
  // the same with asymmetric limits. Measured at TRAJSIM_TEST_CASES=10^6 (10^5 moves):
  // 5,935,150 fits, 0 not found (with the random draws in another order, 4 of 5,935,707 had
  // no profile before the cases with a plateau beside one held at the limit)
  std::mt19937_64 rng(testing::test_seed() + 17);
  const int n = std::max(1, testing::test_cases() / 10);
  check_dense_fits(rng, n, true);
}

void check_dense_fits(std::mt19937_64& rng, int n, bool asymmetric) {
  long fits = 0, failures = 0;
  for (int i = 0; i < n; ++i) {
    const Problem pb = random_problem(rng, asymmetric);
    auto plan = plan_jerk_limited(pb.m, pb.l);
    if (!plan) continue;
    const DurationSet& d = plan->durations;
    std::vector<double> from = {d.t_min};
    for (int b = 0; b < d.blocked_count; ++b) from.push_back(d.blocked[b][1]);
    for (double t0 : from) {
      for (int k = 1; k <= 64; ++k) {
        const double T = t0 * (1 + 0.25 * k * k / (64.0 * 64.0));  // denser near t0
        if (!d.allows(T)) continue;
        ++fits;
        auto f = fit_jerk_limited(pb.m, pb.l, *plan, T);
        if (!f) {
          ++failures;
          std::printf("no fit at %.17g s (t_min %.17g): %s\n", T, d.t_min, describe(pb.m, pb.l).c_str());
          continue;
        }
        ASSERT_TRUE(meets(*f, pb.m, pb.l, T)) << "fitted to " << T << ": " << describe(pb.m, pb.l);
      }
    }
  }
  std::printf("%d moves%s, %ld fits on the dense grid, %ld not found\n", n, asymmetric ? " (asymmetric limits)" : "",
              fits, failures);
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace trajsim::planners
