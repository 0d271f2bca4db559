// `trajsim plan` end to end: the JSON and CSV contracts of docs/ARCHITECTURE.md and the exit-2 error line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/run_command.hpp"

namespace {

using trajsim::testing::run_command;
using trajsim::testing::source_dir;

// appended in place: GCC 12 at -O3 warns (-Warray-bounds, a known false positive) on the
// temporary of std::string(TRAJSIM_BIN) + " plan " + args
std::string plan(const std::string& args) {
  std::string line = TRAJSIM_BIN;
  line += " plan ";
  line += args;
  return line;
}

TEST(PlanCommandTest, TextbookTrapezoidAsJson) {
  // 1.5 m at 1 m/s and 2 m/s^2: 0.5 s ramps and a 1 s cruise, T = 2 s (see trapezoidal_test)
  auto r = run_command(plan("--profile trapezoidal --q0 0 --qf 1.5 --vmax 1 --amax 2 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["profile"], "trapezoidal");
  EXPECT_NEAR(j["duration"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j["peak"]["velocity"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["peak"]["acceleration"].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(j["peak"]["jerk"].get<double>(), 0.0);
  ASSERT_EQ(j["phases"].size(), 3u);
  EXPECT_EQ(j["phases"][1]["name"], "cruise");
  EXPECT_NEAR(j["phases"][1]["start"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(j["phases"][1]["duration"].get<double>(), 1.0, 1e-12);
  EXPECT_FALSE(j.contains("coefficients"));
}

TEST(PlanCommandTest, ToppThroughViaPoints) {
  // one joint through 0, 0.75, 1.5: any timing of the path is a motion of the joint from 0 to
  // 1.5, so the time-optimal one within 1 and 2 is the trapezoid, T = 1.5 / 1 + 1 / 2 = 2 s. The
  // spline's tangent vanishes at its ends (zero end velocities) and TOPP-RA's error is of first
  // order: measured 2.00812 s at the 1000 grid intervals plan uses; the peaks pass the limits
  // between grid points by 3.6e-6 (velocity) and 6.4e-8 (acceleration) relative.
  auto r = run_command(plan("--profile topp --q0 0 --via 0.75 --qf 1.5 --times 0,1,2 --vmax 1 --amax 2 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["duration"].get<double>(), 2.0, 1e-2);
  EXPECT_GT(j["duration"].get<double>(), 2.0);
  EXPECT_NEAR(j["peak"]["velocity"].get<double>(), 1.0, 1e-5);
  EXPECT_NEAR(j["peak"]["acceleration"].get<double>(), 2.0, 1e-5);
  EXPECT_GE(j["phases"].size(), 1000u);
  // the table gives the count of phases, not a thousand lines
  auto t = run_command(plan("--profile topp --q0 0 --via 0.75 --qf 1.5 --times 0,1,2 --vmax 1 --amax 2"));
  EXPECT_NE(t.out.find("phases 'topp' (--json lists them)"), std::string::npos) << t.out;
  auto bad = run_command(plan("--profile topp --q0 0 --via 0.75 --qf 1.5 --times 0,1,2 --vmax 1"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "trajsim plan: --vmax and --amax: required for topp (or --robot FILE for its limits)\n");
}

TEST(PlanCommandTest, ToppWithARobotKeepsItsTorqueLimits) {
  // the SCARA's quill alone, 0.15 m down (tests/sim/physics/path_dynamics_test.cpp derives it):
  // M = 2.5 kg, gravity 14.715 N, |tau| <= 150 N, 1.1 m/s: A = (150 + 14.715) / 2.5, D = (150 -
  // 14.715) / 2.5, T = L / V + V / 2A + V / 2D = 0.154875 s. The spline between the two points
  // has a zero tangent at its ends: measured 0.155343 s (+0.30 %, first order). The quill's
  // torque reaches its limit at the grid points and its acceleration A.
#ifndef TRAJSIM_HAVE_SIM
  GTEST_SKIP() << "plan --robot needs the simulation build (TRAJSIM_BUILD_SIM=ON)";
#endif
  const std::string scara = source_dir() + "/models/scara/scara.xml";
  auto r = run_command(
      plan("--profile topp --robot " + scara + " --q0 0.3,0.8,0.03,0 --qf 0.3,0.8,0.18,0 --times 0,1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double g = 1.5 * 9.81, A = (150 + g) / 2.5, D = (150 - g) / 2.5, T = 0.15 / 1.1 + 1.1 / (2 * A) + 1.1 / (2 * D);
  EXPECT_GT(j["duration"].get<double>(), T);
  EXPECT_LT(j["duration"].get<double>(), T * 1.005);
  EXPECT_NEAR(j["peak_torque_fraction"][2].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["axes"][2]["peak"]["acceleration"].get<double>(), A, 1e-4 * A);
  EXPECT_NEAR(j["axes"][2]["peak"]["velocity"].get<double>(), 1.1, 1e-4);
  // the table's line, and what --robot refuses
  auto t = run_command(plan("--profile topp --robot " + scara +
                            " --q0 0.3,0.8,0.03,0 --qf 0.3,0.8,0.18,0 --times 0,1 --torque-fraction 0.5"));
  EXPECT_NE(t.out.find("peak torque / limit at the grid points (limit x 0.5 planned): 0.0000 0.0000 0.5000 0.0000"),
            std::string::npos)
      << t.out;
  const std::pair<std::string, std::string> bad[] = {
      {"--profile topp --robot " + scara + " --q0 0 --qf 1 --times 0,1",
       "trajsim plan: --q0: 1 values for a robot of 4 joints (" + scara + ")\n"},
      {"--profile cubic_spline --robot " + scara + " --q0 0 --qf 1 --times 0,1",
       "trajsim plan: --robot: only for the topp profile (its torque limits)\n"},
      {"--profile topp --payload 2 --q0 0 --qf 1 --times 0,1 --vmax 1 --amax 1",
       "trajsim plan: --payload: needs --robot\n"},
      {"--profile topp --robot " + scara + " --q0 0.3,0.8,0.03,0 --qf 0.3,0.8,0.18,0 --times 0,1 --torque-fraction 2",
       "trajsim plan: --torque-fraction = 2: must be in (0, 1]\n"},
  };
  for (const auto& [args, message] : bad) {
    auto e = run_command(plan(args));
    EXPECT_EQ(e.status, 2) << args;
    EXPECT_EQ(e.err, message) << args;
  }
}

TEST(PlanCommandTest, SCurveBetweenArbitraryStates) {
  // from v0 = vmax = 1 (amax = jmax = 1) to rest 3 ahead: a 2 s cruise and the 2 s stop
  // (jerk -1, +1 for 1 s each, 1 m), T = 4 s (scurve_general_test CruisingStartStops)
  auto r = run_command(plan("--profile scurve --q0 0 --qf 3 --v0 1 --vmax 1 --amax 1 --jmax 1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["duration"].get<double>(), 4.0, 1e-12);
  EXPECT_NEAR(j["peak"]["velocity"].get<double>(), 1.0, 1e-12);
  ASSERT_EQ(j["phases"].size(), 7u);
  EXPECT_EQ(j["phases"][3]["name"], "cruise");
  EXPECT_NEAR(j["phases"][3]["duration"].get<double>(), 2.0, 1e-12);
  // per-axis lists: the second axis from v0 = 2 over vmax brakes first, T = 3 s on its own
  // (StartAboveVmaxBrakesIntoTheStop), so the first axis' 4 s set the common duration
  r = run_command(plan("--profile scurve --q0 0,0 --qf 3,3 --v0 1,2 --vmax 1 --amax 1 --jmax 1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto k = nlohmann::json::parse(r.out);
  EXPECT_NEAR(k["duration"].get<double>(), 4.0, 1e-9);
  EXPECT_EQ(k["axes"][1]["phases"][0]["name"], "brake");
  // the trapezoid from v0 = 3 over vmax 1 (amax 2): brake 1 s, then 1.75 s cruise, 0.5 s ramp
  r = run_command(plan("--profile trapezoidal --q0 0 --qf 4 --v0 3 --vmax 1 --amax 2 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["duration"].get<double>(), 3.25, 1e-12);
}

TEST(PlanCommandTest, SCurveWithAsymmetricLimits) {
  // 10 from rest to rest under vmax = amax = jmax = 1 and amin = -0.5 (by hand): up to vmax
  // in 2 s over 1 (jerk +1, -1 for 1 s each); down from vmax at most 0.5 deep: jerk -1 for
  // 0.5 s, 1.5 s at -0.5, +1 for 0.5 s, 2.5 s over 1.25 (v(t) + v(2.5 - t) = 1); the cruise
  // covers 7.75 in 7.75 s. T = 2 + 7.75 + 2.5 = 12.25 s (symmetric limits: 12 s)
  auto r = run_command(plan("--profile scurve --q0 0 --qf 10 --vmax 1 --amax 1 --amin -0.5 --jmax 1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["duration"].get<double>(), 12.25, 1e-12);
  EXPECT_NEAR(j["phases"][5]["duration"].get<double>(), 1.5, 1e-12);  // dec-const at amin
  // backwards, the move starts at amin: the same duration (time reversal)
  r = run_command(plan("--profile scurve --q0 0 --qf -10 --vmax 1 --amax 1 --amin -0.5 --jmax 1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["duration"].get<double>(), 12.25, 1e-12);
  // vmin = -0.5 bounds the backward cruise: to -0.5 and back each take 2 sqrt(0.5) s (peak
  // sqrt(0.5) < amax) over sqrt(0.5)/2, the cruise (10 - sqrt(0.5)) / 0.5: T = 20 + sqrt(2)
  r = run_command(plan("--profile scurve --q0 0 --qf -10 --vmax 1 --vmin -0.5 --amax 1 --jmax 1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["duration"].get<double>(), 20 + std::sqrt(2.0), 1e-12);
}

TEST(PlanCommandTest, TheTableShowsTwelveDigitsAndJsonEvery) {
  // the 7-segment S-curve of 1 m under vmax 1, amax 1, jmax 1 lasts 4 2^(-1/3) =
  // 3.1748021039363987 s (scurve_general_test, by hand): the table rounds it to 12
  // significant digits, the JSON keeps the double
  auto r = run_command(plan("--profile scurve --q0 0 --qf 1 --vmax 1 --amax 1 --jmax 1"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "scurve: duration 3.17480210394 s");
  r = run_command(plan("--profile scurve --q0 0 --qf 1 --vmax 1 --amax 1 --jmax 1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["duration"].get<double>(), 4 * std::cbrt(0.5), 1e-15);
}

TEST(PlanCommandTest, PolynomialCoefficients) {
  // cubic 0 -> 1.5 in 2 s: c = [0, 0, 3h/T^2, -2h/T^3] = [0, 0, 1.125, -0.375]
  auto r = run_command(plan("--profile cubic --q0 0 --qf 1.5 --duration 2 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto c = nlohmann::json::parse(r.out)["coefficients"].get<std::vector<double>>();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR(c[2], 1.125, 1e-12);
  EXPECT_NEAR(c[3], -0.375, 1e-12);
}

TEST(PlanCommandTest, SeveralAxesShareTheDuration) {
  // see joint_trajectory_test: Y is slowest at 230/400 + 400/2000 = 0.775 s
  auto r = run_command(plan("--profile trapezoidal --q0 0,0,0 --qf 250,230,-50 --vmax 500,400,600 --amax 2000 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["duration"].get<double>(), 0.775, 1e-12);
  ASSERT_EQ(j["axes"].size(), 3u);
  for (const auto& a : j["axes"]) EXPECT_NEAR(a["duration"].get<double>(), 0.775, 1e-12);
}

TEST(PlanCommandTest, SamplesCsvIncludesTheFinalInstant) {
  // T = 2 s at dt = 0.3: rows at 0, 0.3, ..., 1.8 (7) and the final 2.0: 8 rows + header
  const std::string file = ::testing::TempDir() + "plan_samples.csv";
  auto r = run_command(plan("--profile trapezoidal --q0 0 --qf 1.5 --vmax 1 --amax 2 --samples " + file + " --dt 0.3"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 9u);
  EXPECT_EQ(lines[0], "t [s],q [u],v [u/s],a [u/s^2],j [u/s^3]");
  EXPECT_EQ(lines.back().substr(0, 4), "2,1.");  // t = 2, q = 1.5 (up to rounding)
  double t, q;
  ASSERT_EQ(std::sscanf(lines.back().c_str(), "%lf,%lf", &t, &q), 2);
  EXPECT_NEAR(q, 1.5, 1e-12);
  // several axes: t,axis0_q,axis0_v,axis0_a,axis0_j,axis1_q,... (not q0: that is --q0)
  r = run_command(plan("--profile quintic --q0 0,0 --qf 1,2 --duration 1 --samples " + file + " --dt 0.5"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in2(file);
  std::getline(in2, line);
  EXPECT_EQ(line,
            "t [s],axis0_q [u],axis0_v [u/s],axis0_a [u/s^2],axis0_j [u/s^3],axis1_q [u],axis1_v [u/s],axis1_a [u/s^2],"
            "axis1_j [u/s^3]");
}

TEST(PlanCommandTest, ViaPointProfiles) {
  auto r = run_command(plan("--profile cubic_spline --q0 0 --via '1;0.5' --qf 2 --times 0,1,2.5,4 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["duration"].get<double>(), 4, 1e-12);
  r = run_command(plan("--profile lspb --q0 0 --via 1 --qf 3 --times 0,2,4 --blend 0.4 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["phases"].size(), 5u);  // blend linear blend linear blend
}

TEST(PlanCommandTest, ShapedMoveListsItsImpulsesAndIsTheKnownZvTrapezoid) {
  // tests/planners/shaper_test.cpp's worked case: a 2 m trapezoid at 1 m/s, 2 m/s^2 shaped by an
  // undamped ZV at 1 Hz (halves at 0 and 0.5 s) is the trapezoid with half the acceleration
  // over twice the time: 3 s, |a| 1, acceleration steps of 1
  auto r = run_command(plan("--profile trapezoidal --q0 0 --qf 2 --vmax 1 --amax 2 --shaper zv:1 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["profile"], "trapezoidal+zv");
  EXPECT_NEAR(j["duration"].get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(j["peak"]["velocity"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["peak"]["acceleration"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["acceleration_step"].get<double>(), 1.0, 1e-12);
  ASSERT_EQ(j["shaper"]["impulses"].size(), 2u);
  EXPECT_NEAR(j["shaper"]["impulses"][1]["amplitude"].get<double>(), 0.5, 1e-15);
  EXPECT_NEAR(j["shaper"]["impulses"][1]["time"].get<double>(), 0.5, 1e-15);
  EXPECT_NEAR(j["shaper"]["duration"].get<double>(), 0.5, 1e-15);
  // two modes: the shapers convolved (2 x 3 impulses), the move longer by both lengths
  r = run_command(
      plan("--profile scurve --q0 0 --qf 1 --vmax 1 --amax 4 --jmax 40 --shaper zv:4 --shaper "
           "zvd:10:0.05 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["profile"], "scurve+zv+zvd");
  EXPECT_EQ(j["shaper"]["impulses"].size(), 6u);
  const double len = 0.125 + 1 / (10 * std::sqrt(1 - 0.05 * 0.05));
  EXPECT_NEAR(j["shaper"]["duration"].get<double>(), len, 1e-15);
  EXPECT_EQ(j["acceleration_step"].get<double>(), 0.0);  // an S-curve's acceleration stays continuous
  // the table prints the impulses first
  r = run_command(plan("--profile trapezoidal --q0 0 --qf 2 --vmax 1 --amax 2 --shaper zv:1"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("shaper: 2 impulses over 0.5 s", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("trapezoidal+zv: duration 3 s"), std::string::npos) << r.out;
}

struct BadInput {
  std::string args, message;
};

TEST(PlanCommandTest, BadInputIsExitTwoWithOneLineNamingTheField) {
  const BadInput cases[] = {
      {"--profile trapezoidal --q0 0 --qf 1 --vmax -1 --amax 2",
       "trajsim plan: vmax = -1: must be a positive finite number\n"},
      {"--profile trapezoidal --q0 0 --qf nan --vmax 1 --amax 2", "trajsim plan: qf = nan: must be a finite number\n"},
      {"--profile trapezoidal --q0 0 --qf 1.5 --vmax 1 --amax 2 --duration 1",
       "trajsim plan: duration = 1: shorter than the minimum 2 s for this move under vmax and amax\n"},
      {"--profile wobble --q0 0 --qf 1",
       "trajsim plan: --profile = 'wobble': unknown (cubic quintic septic trapezoidal scurve cubic_spline lspb bspline5 topp)\n"},
      {"--profile trapezoidal --q0 0 --qf 1,2,3 --vmax 1 --amax 1",
       "trajsim plan: --qf: 3 values for 1 axes (give one, or one per axis)\n"},
      {"--profile trapezoidal --q0 0 --qf abc --vmax 1 --amax 1",
       "trajsim plan: --qf: 'abc' is not a number (in 'abc')\n"},
      {"--profile quintic --q0 0 --qf 1 --duration 1 --samples /tmp/x.csv",
       "trajsim plan: --dt: required with --samples\n"},
      {"--profile quintic --q0 0 --qf 1 --duration 1 --samples /tmp/x.csv --dt 1e-8",
       "trajsim plan: --dt = 1e-08: would write 100000001 samples (the limit is 1e7)\n"},
      {"--profile trapezoidal --q0 0 --qf 1 --vmax 1 --amax 2 --shaper zq:1",
       "trajsim plan: --shaper = 'zq:1': 'zq' is not a shaper (zv, zvd, zvdd, mzv, ei, 2hump_ei)\n"},
      {"--profile trapezoidal --q0 0 --qf 1 --vmax 1 --amax 2 --shaper zv",
       "trajsim plan: --shaper = 'zv': expected TYPE:FREQUENCY_HZ[:DAMPING_RATIO], e.g. zvd:9.8:0.04\n"},
      {"--profile trapezoidal --q0 0 --qf 1 --vmax 1 --amax 2 --shaper zv:5:1",
       "trajsim plan: --shaper = 'zv:5:1': damping_ratio = 1: must be in [0, 1) (a vibrating mode)\n"},
      {"--profile quintic --q0 0 --qf 1 --vmax 1 --vmin -0.5",
       "trajsim plan: vmin = -0.5: asymmetric limits are taken by the scurve profile only, not by the quintic "
       "polynomial\n"},
      {"--profile scurve --q0 0 --qf 1 --vmax 1 --amax 1 --jmax 1 --amin 0.5",
       "trajsim plan: amin = 0.5: must be a negative finite number\n"},
      {"--profile scurve --q0 0 --qf 1 --vmax 1 --amax 1 --jmax 1 --vmin -0.5 --vf -0.7",
       "trajsim plan: vf = -0.7: outside [vmin, vmax] = [-0.5, 1]\n"},
      {"--profile trapezoidal --q0 0 --qf 1 --v0 0.5 --vmax 1 --amax 2 --shaper zv:5",
       "trajsim plan: --shaper: axis 0: shaping needs a move that starts and ends at rest (start velocity 0.5, "
       "end velocity 0)\n"},
  };
  for (const auto& c : cases) {
    auto r = run_command(plan(c.args));
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err, c.message) << c.args;
    EXPECT_EQ(r.out, "") << c.args;
  }
  // #16 class 5: via points beyond what the optimizer (or any plan) takes, refused at once
  std::string via, many, times = "0";
  // appended piecewise: GCC 12 warns falsely (-Wstringop-overflow) on "x" + std::string
  for (int i = 1; i <= 999; ++i) {
    if (i > 1) via += ';';
    via += std::to_string(i / 1000.0);
  }
  for (int i = 1; i <= 10000; ++i) {
    if (i > 1) many += ';';
    many += std::to_string(i);
  }
  for (int i = 1; i <= 10001; ++i) {
    times += ',';
    times += std::to_string(i);
  }
  const BadInput counts[] = {
      {"--profile bspline5 --q0 0 --qf 1 --vmax 1 --amax 1 --jmax 10 --via '" + via + "'",
       "trajsim plan: --via: 999 points (1001 via points with --q0 and --qf); the bspline5 optimizer takes at most 1000 "
       "(a bound on its time; give --times to skip it)\n"},
      {"--profile cubic_spline --q0 0 --qf 1 --via '" + many + "' --times " + times,
       "trajsim plan: --via: 10000 points (10002 via points with --q0 and --qf); a plan takes at most 10000\n"},
  };
  for (const auto& c : counts) {
    auto r = run_command(plan(c.args));
    EXPECT_EQ(r.status, 2) << c.args.substr(0, 80);
    EXPECT_EQ(r.err, c.message) << c.args.substr(0, 80);
  }
  // a usage error from the parser is one line too
  auto r = run_command(plan("--q0 0"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--profile"), std::string::npos) << r.err;
}

TEST(PlanCommandTest, QuinticBSplineThroughViaPoints) {
  // given times: interpolation, duration = the last time
  auto r = run_command(plan("--profile bspline5 --q0 0 --via '1;0.5' --qf 2 --times 0,1,2.5,4 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["duration"].get<double>(), 4, 1e-12);
  // no times: the optimizer picks them within the limits
  r = run_command(plan("--profile bspline5 --q0 0 --via '1;0.5' --qf 2 --vmax 1 --amax 2 --jmax 10 --json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // the path travels 1 + 0.5 + 1.5 = 3 rad at no more than 1 rad/s: T >= 3 s
  EXPECT_GE(j["duration"].get<double>(), 3.0);
  EXPECT_LE(j["peak"]["velocity"].get<double>(), 1 + 1e-9);
  EXPECT_LE(j["peak"]["acceleration"].get<double>(), 2 + 1e-9);
  EXPECT_LE(j["peak"]["jerk"].get<double>(), 10 + 1e-9);
}

TEST(PlanCommandTest, SCurveThroughViaPoints) {
  // the via states of the bspline5 optimum, time-optimal between them: no longer than it, within
  // the limits
  const std::string points = "--q0 0 --via '1;0.5' --qf 2 --vmax 1 --amax 2 --jmax 10 --json";
  auto b = run_command(plan("--profile bspline5 " + points));
  auto s = run_command(plan("--profile scurve " + points));
  ASSERT_EQ(b.status, 0) << b.err;
  ASSERT_EQ(s.status, 0) << s.err;
  const auto jb = nlohmann::json::parse(b.out), js = nlohmann::json::parse(s.out);
  EXPECT_LE(js["duration"].get<double>(), jb["duration"].get<double>() * (1 + 1e-12));
  EXPECT_LE(js["peak"]["velocity"].get<double>(), 1 + 1e-9);
  EXPECT_LE(js["peak"]["acceleration"].get<double>(), 2 + 1e-9);
  EXPECT_LE(js["peak"]["jerk"].get<double>(), 10 + 1e-9);
  // seven S-curve phases per segment, three segments
  EXPECT_EQ(js["phases"].size(), 21u);
  // no --times (its times are its own), and every limit is needed
  auto t = run_command(plan("--profile scurve --q0 0 --via 1 --qf 2 --times 0,1,2 --vmax 1 --amax 2 --jmax 10"));
  EXPECT_EQ(t.status, 2);
  EXPECT_EQ(t.err.rfind("trajsim plan: --times: not for scurve through via points", 0), 0u) << t.err;
  auto l = run_command(plan("--profile scurve --q0 0 --via 1 --qf 2 --vmax 1 --amax 2"));
  EXPECT_EQ(l.status, 2);
  EXPECT_EQ(l.err,
            "trajsim plan: --vmax, --amax and --jmax: required for scurve through via points (joint 0 lacks one)\n");
  // without --via, scurve is the point-to-point S-curve
  auto p2p = run_command(plan("--profile scurve --q0 0 --qf 2 --vmax 1 --amax 2 --jmax 10 --json"));
  ASSERT_EQ(p2p.status, 0) << p2p.err;
  EXPECT_EQ(nlohmann::json::parse(p2p.out)["phases"].size(), 7u);
}

TEST(PlanCommandTest, HelpExitsZero) {
  auto r = run_command(plan("--help"));
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--samples"), std::string::npos);
}

}  // namespace
