// `trajsim compare` end to end: the comparison and Pareto tables (moved from
// run_command_test.cpp; `check`: check_command_test.cpp), and --sweep on the sweep engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "support/files.hpp"
#include "support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using trajsim::testing::source_dir;
using trajsim::testing::read;

using trajsim::testing::expect_refused;
using trajsim::testing::run_command;

std::string bin() { return TRAJSIM_BIN; }

std::string temp(const std::string& name) { return trajsim::testing::temp_dir(name); }

TEST(CompareCommandTest, CompareWritesTheTables) {
  const std::string out = temp("compare");
  auto r = run_command(bin() + " compare " + source_dir() +
                       "/scenarios/scara_p2p.yaml --profiles trapezoidal,scurve --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(read(out + "/comparison.json"));
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][1]["profile"], "scurve");
  // cycle_time = move_time + settling.time, when settled
  const auto& run = j["runs"][1];
  if (!run["settling"]["time"].is_null()) {
    EXPECT_DOUBLE_EQ(run["cycle_time"].get<double>(),
                     run["move_time"].get<double>() + run["settling"]["time"].get<double>());
  }
  const std::string csv = read(out + "/comparison.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "profile,ok,move_time [s],settling_time [s],cycle_time [s],settled,overshoot [m],residual_pp [m],"
            "frequency [Hz],tool_rms [m],tool_max [m],peak_fraction_max [1],saturated_time [s],energy [J],"
            "arrival [s],peak_deviation [m],offset [m]");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(read(out + "/comparison.md").find("| scurve |"), std::string::npos);
}

TEST(CompareCommandTest, OmegaCompareWritesTheTablesAndThePareto) {
  const std::string out = temp("omega_compare");
  auto r = run_command(bin() + " compare " + source_dir() + "/scenarios/omega_ur5.yaml --pareto 0,0.001 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(read(out + "/comparison.json"));
  ASSERT_EQ(j["runs"].size(), 5u);
  const char* profiles[] = {"cubic_spline", "lspb", "bspline5", "scurve", "topp"};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(j["runs"][i]["profile"], profiles[i]);
    // equal execution time, but for the S-curve: time-optimal between the optimum's via states
    if (i < 3) {
      EXPECT_DOUBLE_EQ(j["runs"][i]["move_time"].get<double>(), j["runs"][2]["move_time"].get<double>());
    }
  }
  EXPECT_LT(j["runs"][3]["move_time"].get<double>(), j["runs"][2]["move_time"].get<double>());
  const std::string csv = read(out + "/comparison.csv");
  EXPECT_NE(csv.substr(0, csv.find('\n'))
                .find(",offset [m],max_jerk [rad/s^3],jerk_integral [rad^2/s^5],measured_max_jerk [rad/s^3],"
                      "measured_jerk_integral [rad^2/s^5],path_max_deviation [m],path_rms_deviation [m],"
                      "reference_max_deviation [m]"),
            std::string::npos)
      << csv;
  const std::string md = read(out + "/comparison.md");
  EXPECT_NE(md.find("## Along the path"), std::string::npos);
  // every profile against the time-optimal bound: topp's own row is 1x
  EXPECT_NE(md.find("## Against the time-optimal bound"), std::string::npos);
  EXPECT_NE(md.find("| topp | 1x | 1x |"), std::string::npos) << md;
  // pareto.csv: a header and one row per weight; the W_J = 0.001 optimum is the scenario's own
  const std::string pareto = read(out + "/pareto.csv");
  EXPECT_EQ(std::count(pareto.begin(), pareto.end(), '\n'), 3) << pareto;
  std::istringstream rows(pareto);
  std::string header, w0, w1;
  std::getline(rows, header);
  std::getline(rows, w0);
  std::getline(rows, w1);
  EXPECT_EQ(header,
            "weight_time [1/s],weight_jerk [s^5/rad^2],execution_time [s],jerk_integral [rad^2/s^5],max_jerk [rad/s^3],"
            "max_velocity [rad/s],iterations,solve_time [s],status");
  auto field = [](const std::string& row, int k) {
    std::istringstream ss(row);
    std::string f;
    for (int i = 0; i <= k; ++i) std::getline(ss, f, ',');
    return std::stod(f);
  };
  EXPECT_NEAR(field(w1, 2), j["runs"][2]["move_time"].get<double>(), 1e-6);  // printed to 9 digits
  // less weight on jerk: faster, jerkier (W_J = 0 is the bound-limited minimum time: jerk at jmax = 30)
  EXPECT_LT(field(w0, 2), field(w1, 2));
  EXPECT_GT(field(w0, 3), field(w1, 3));
  EXPECT_NEAR(field(w0, 4), 30.0, 1e-3);
  // topp, time-optimal along the cubic spline's path within vmax and amax (no jerk limit): faster
  // than the S-curve through the via states and than bspline5's fastest under jmax (W_J = 0)
  const double topp = j["runs"][4]["move_time"].get<double>();
  EXPECT_LT(topp, j["runs"][3]["move_time"].get<double>());
  EXPECT_LT(topp, field(w0, 2));
  // --pareto on a point-to-point scenario is bad input
  auto bad = run_command(bin() + " compare " + source_dir() + "/scenarios/scara_p2p.yaml --pareto 0 --out " +
                         temp("p"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--pareto: "), std::string::npos) << bad.err;
}

TEST(CompareCommandTest, ParetoRunsSimulateEachOptimumAndTabulateWhatTheyMeasured) {
  const std::string out = temp("omega_pareto_runs");
  auto r = run_command(bin() + " compare " + source_dir() +
                       "/scenarios/omega_ur5.yaml --profiles bspline5 --pareto 0,0.001 --pareto-runs --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  // one run per weight, its own optimum: the csv's execution time is the run's duration, and the
  // W_J = 0.001 run (the scenario's own weight) is the comparison's bspline5 run to the bit
  const std::string pareto = read(out + "/pareto.csv");
  std::istringstream rows(pareto);
  std::string header, line;
  std::getline(rows, header);
  EXPECT_EQ(
      header,
      "weight_time [1/s],weight_jerk [s^5/rad^2],execution_time [s],jerk_integral [rad^2/s^5],max_jerk [rad/s^3],"
      "max_velocity [rad/s],iterations,solve_time [s],status,"
      "path_max_deviation [m],path_rms_deviation [m],tool_max_error [m],residual_amplitude [m],settling_time [s]");
  auto fields = [](const std::string& row) {
    std::vector<std::string> f;
    std::istringstream ss(row);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (!row.empty() && row.back() == ',') f.push_back("");
    return f;
  };
  int checked = 0;
  for (const char* w : {"0", "0.001"}) {
    ASSERT_TRUE(std::getline(rows, line));
    const auto f = fields(line);
    ASSERT_EQ(f.size(), 14u) << line;
    const auto s = nlohmann::json::parse(read(out + "/pareto/W_J=" + w + "/summary.json"));
    EXPECT_NEAR(std::stod(f[2]), s["duration"].get<double>(), 1e-8 * s["duration"].get<double>()) << w;
    EXPECT_NEAR(std::stod(f[9]), s["path"]["max_deviation"].get<double>(), 1e-9) << w;
    EXPECT_NEAR(std::stod(f[10]), s["path"]["rms_deviation"].get<double>(), 1e-9) << w;
    EXPECT_NEAR(std::stod(f[11]), s["tracking"]["tool_max"].get<double>(), 1e-12) << w;
    EXPECT_TRUE(fs::exists(out + "/pareto/W_J=" + w + "/run.h5")) << w;
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  auto without_wall_time = [](nlohmann::json j) {
    j["planner"]["optimizer"].erase("solve_time");
    return j;
  };
  EXPECT_EQ(without_wall_time(nlohmann::json::parse(read(out + "/pareto/W_J=0.001/summary.json"))),
            without_wall_time(nlohmann::json::parse(read(out + "/bspline5/summary.json"))));
  EXPECT_NE(read(out + "/pareto.md").find("## In physics"), std::string::npos);
  // on a point-to-point scenario it is bad input
  auto bad = run_command(bin() + " compare " + source_dir() + "/scenarios/scara_p2p.yaml --pareto-runs --out " +
                         temp("pr"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--pareto-runs: "), std::string::npos) << bad.err;
}

TEST(CompareCommandTest, SweepRunsOnTheSweepEngineWithOneComparisonPerValue) {
  const std::string out = temp("compare_sweep");
  const std::string scenario = source_dir() + "/scenarios/scara_p2p.yaml";
  auto r = run_command(bin() + " compare " + scenario + " --profiles trapezoidal --sweep hold=0.2,0.3 --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("# compare --sweep hold (scara_p2p): 2 runs"), std::string::npos) << r.out;
  // the sweep's files (as `trajsim sweep` writes them) and each value's comparison
  for (const char* f : {"plan.json", "sweep.csv", "sweep.json", "sweep.md", "runs/r0000/run.h5",
                        "runs/r0001/summary.json", "hold=0.2/comparison.json", "hold=0.2/trapezoidal/run.h5",
                        "hold=0.3/comparison.csv", "hold=0.3/trapezoidal/summary.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  }
  const std::string csv = read(out + "/sweep.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "run,hold,profile,ok,move_time [s],settling_time [s],cycle_time [s],settled,overshoot [m],residual_pp [m],"
            "frequency [Hz],tool_rms [m],tool_max [m],peak_fraction_max [1],saturated_time [s],energy [J],"
            "arrival [s],peak_deviation [m],offset [m],error");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  // bad input: exit 2 and one line naming the option or the key, the value and the rule; nothing written
  const std::pair<const char*, const char*> cases[] = {
      {"--sweep hold", "trajsim compare: --sweep = 'hold': expected KEY=V1,V2,..."},
      {"--sweep hold=0.2,-1", "hold: -1 must not be negative"},
      {"--sweep hold=0.2 --render", "--render with --sweep"}};
  for (const auto& [args, expected] : cases) {
    SCOPED_TRACE(args);
    const std::string bad_out = temp("compare_sweep_bad");
    auto bad = run_command(bin() + " compare " + scenario + " --profiles trapezoidal " + args + " --out " + bad_out);
    EXPECT_EQ(bad.status, 2);
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
    EXPECT_NE(bad.err.find(expected), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(bad_out));
  }
}

TEST(CompareCommandTest, DuplicateProfilesSweepValuesAndBadWeightsAreRefusedFirst) {
  const std::string base = ::testing::TempDir() + "/trajsim_compare_refused_";
  const std::string scara = source_dir() + "/scenarios/scara_p2p.yaml";
  expect_refused(bin() + " compare " + scara + " --profiles scurve,quintic,scurve --out " + base + "dup",
                 "--profiles: 'scurve' is given twice", base + "dup");
  expect_refused(bin() + " compare " + scara + " --sweep hold=1,2,1 --out " + base + "sweep",
                 "--sweep hold: the value 1 is given twice", base + "sweep");
  for (const char* w : {"nan", "-1", "0,inf"}) {
    expect_refused(
        bin() + " compare " + source_dir() + "/scenarios/omega_ur5.yaml --pareto " + w + " --out " + base + "pareto",
        "a jerk weight W_J must be a finite number >= 0", base + "pareto");
  }
}

}  // namespace
