// `trajsim check` end to end: exit codes, JUnit, and checks on the comparison's own columns
// (moved from compare_command_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "support/files.hpp"
#include "support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using trajsim::testing::read;
using trajsim::testing::source_dir;

using trajsim::testing::expect_refused;
using trajsim::testing::run_command;

std::string bin() { return TRAJSIM_BIN; }

std::string temp(const std::string& name) { return trajsim::testing::temp_dir(name); }

TEST(CheckCommandTest, CheckExitCodesAndJunit) {
  // a passing and a failing check on the same (fast) scenario
  const std::string dir = temp("check");
  fs::create_directories(dir);
  std::string text = read(source_dir() + "/scenarios/scara_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  std::ofstream(dir + "/pass.yaml") << text
                                    << "checks:\n  - metric: settling.overshoot\n    profile: quintic\n    max: 1.0\n";
  std::ofstream(dir + "/fail.yaml")
      << text << "checks:\n  - metric: settling.overshoot\n    profile: quintic\n    max: 1.0e-9\n";
  auto pass = run_command(bin() + " check " + dir + "/pass.yaml --out " + dir + "/out --junit " + dir + "/pass.xml");
  EXPECT_EQ(pass.status, 0) << pass.out << pass.err;
  EXPECT_NE(pass.out.find("1 passed, 0 failed"), std::string::npos) << pass.out;
  auto failing = run_command(bin() + " check " + dir + " --out " + dir + "/out --junit " + dir + "/all.xml");
  EXPECT_EQ(failing.status, 1) << failing.out << failing.err;
  const std::string xml = read(dir + "/all.xml");
  EXPECT_NE(xml.find("<failure message=\"settling.overshoot of quintic = "), std::string::npos) << xml;
  // one testcase per check (pass.yaml and fail.yaml), one failure
  size_t testcases = 0, failures = 0;
  for (size_t at = 0; (at = xml.find("<testcase ", at)) != std::string::npos; ++at) ++testcases;
  for (size_t at = 0; (at = xml.find("<failure ", at)) != std::string::npos; ++at) ++failures;
  EXPECT_EQ(testcases, 2u);
  EXPECT_EQ(failures, 1u);
  auto bad = run_command(bin() + " check " + dir + "/nope.yaml");
  EXPECT_EQ(bad.status, 2);
}

TEST(CheckCommandTest, OneProgressLineOverEveryScenarioOnATerminal) {
  // two scenarios checking quintic and trapezoidal, and quintic: 3 runs in all. Under
  // script(1) stderr is a terminal: the line counts all three with a rate and an ETA;
  // with -q, or without a terminal, there is none
  const std::string dir = temp("check_progress");
  fs::create_directories(dir + "/in");
  std::string text = read(source_dir() + "/scenarios/scara_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  std::ofstream(dir + "/in/a.yaml") << text << "checks:\n  - metric: settling.overshoot\n    profile: quintic\n"
                                    << "    max: 1.0\n  - metric: settling.overshoot\n    profile: trapezoidal\n"
                                    << "    max: 10.0\n";
  std::ofstream(dir + "/in/b.yaml") << text
                                    << "checks:\n  - metric: settling.overshoot\n    profile: quintic\n    max: 1.0\n";
  const std::string check = bin() + " check " + dir + "/in --jobs 1 --out " + dir + "/out";
  auto tty = run_command("script -qec '" + check + "' /dev/null");
  EXPECT_EQ(tty.status, 0) << tty.out << tty.err;
  for (const char* part : {"[1/3] 33% ", "[2/3] 66% ", "[3/3] 100% ", " runs/s ETA ", "scara_p2p quintic"}) {
    EXPECT_NE(tty.out.find(part), std::string::npos) << part << " in: " << tty.out;
  }
  auto quiet = run_command("script -qec '" + check + " -q' /dev/null");
  EXPECT_EQ(quiet.status, 0) << quiet.out << quiet.err;
  EXPECT_EQ(quiet.out.find("runs/s"), std::string::npos) << quiet.out;
  auto piped = run_command(check);
  EXPECT_EQ(piped.err.find("runs/s"), std::string::npos) << piped.err;
}

TEST(CheckCommandTest, ABrokenScenarioIsAnErrorCaseAndTheRestStillRun) {
  // a directory of four: one passing, one malformed YAML, one with a plan it cannot make, one
  // without checks
  const std::string dir = temp("check_broken");
  fs::create_directories(dir + "/in");
  std::string text = read(source_dir() + "/scenarios/scara_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  const std::string check = "checks:\n  - metric: settling.overshoot\n    profile: quintic\n    max: 1.0\n";
  std::ofstream(dir + "/in/a_pass.yaml") << text << check;
  std::ofstream(dir + "/in/b_broken.yaml") << "name: [unclosed\n";
  std::string infeasible = text;  // a duration far below the minimum: the plan fails when it runs
  infeasible.replace(infeasible.find("profile:"), 8, "profile:\n  duration: 0.001");
  std::ofstream(dir + "/in/c_infeasible.yaml") << infeasible << check;
  std::ofstream(dir + "/in/d_unchecked.yaml") << text;
  auto r = run_command(bin() + " check " + dir + "/in --out " + dir + "/out --junit " + dir + "/all.xml");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("trajsim check: " + dir + "/in/b_broken.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("duration"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("1 passed, 0 failed, 2 scenarios could not run, 1 without checks"), std::string::npos) << r.out;
  const std::string xml = read(dir + "/all.xml");
  EXPECT_NE(xml.find("<testsuite name=\"b_broken\" tests=\"1\" failures=\"0\" errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<error message=\"" + dir + "/in/b_broken.yaml:"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<skipped message=\"the scenario has no checks\"/>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testsuites name=\"trajsim check\" tests=\"4\" failures=\"0\" errors=\"2\" time=\""),
            std::string::npos)
      << xml;
  size_t errors = 0;
  for (size_t at = 0; (at = xml.find("<error ", at)) != std::string::npos; ++at) ++errors;
  EXPECT_EQ(errors, 2u);
  // the passing scenario ran, and its suite has the runs' time
  EXPECT_TRUE(fs::exists(dir + "/out/scara_p2p/quintic/summary.json"));
  // --require-checks: a scenario without checks fails (exit 1), reported as a failure
  auto strict = run_command(bin() + " check " + dir + "/in/d_unchecked.yaml " + dir + "/in/a_pass.yaml --out " + dir +
                            "/out2 --require-checks --junit " + dir + "/strict.xml");
  EXPECT_EQ(strict.status, 1) << strict.out << strict.err;
  EXPECT_NE(strict.out.find("no checks (FAIL: --require-checks)"), std::string::npos) << strict.out;
  EXPECT_NE(read(dir + "/strict.xml").find("<failure message=\"the scenario has no checks (--require-checks)\"/>"),
            std::string::npos);
}

TEST(CheckCommandTest, ChecksReadTheComparisonColumns) {
  // move_time and cycle_time are comparison columns, not summary.json keys: a check on
  // them reports the same numbers comparison.json holds
  const std::string dir = temp("check_columns");
  fs::create_directories(dir);
  std::string text = read(source_dir() + "/scenarios/scara_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  std::ofstream(dir + "/c.yaml") << text << "checks:\n"
                                 << "  - metric: move_time\n    profile: trapezoidal\n    min: 1.0e6\n"
                                 << "  - compare: cycle_time\n    lower: scurve\n    than: trapezoidal\n    by: 0.99\n";
  auto r = run_command(bin() + " check " + dir + "/c.yaml --out " + dir + "/out");
  EXPECT_EQ(r.status, 1) << r.out << r.err;  // both fail by construction
  const auto cmp = nlohmann::json::parse(read(dir + "/out/scara_p2p/comparison.json"));
  std::map<std::string, nlohmann::json> runs;
  for (const auto& run : cmp["runs"]) runs[run["profile"]] = run;
  ASSERT_TRUE(runs.count("trapezoidal") && runs.count("scurve")) << cmp.dump();
  char expect[200];
  std::snprintf(expect, sizeof expect, "move_time of trapezoidal = %.6g",
                runs["trapezoidal"]["move_time"].get<double>());
  EXPECT_NE(r.out.find(expect), std::string::npos) << expect << "\n" << r.out;
  std::snprintf(expect, sizeof expect, "scurve %.6g vs trapezoidal %.6g", runs["scurve"]["cycle_time"].get<double>(),
                runs["trapezoidal"]["cycle_time"].get<double>());
  EXPECT_NE(r.out.find(expect), std::string::npos) << expect << "\n" << r.out;
}

TEST(CheckCommandTest, AJunitFileThatCannotBeWrittenIsRefusedBeforeAnyRun) {
  const std::string out = ::testing::TempDir() + "/trajsim_check_refused";
  const std::string pd = source_dir() + "/scenarios/regression/ur5_pd.yaml --out " + out;
  expect_refused(bin() + " check " + pd + " --junit /nonexistent/x.xml",
                 "--junit /nonexistent/x.xml: /nonexistent is not a directory", out);
  expect_refused(bin() + " check " + pd + " --junit " + ::testing::TempDir(), ": a directory", out);
}

TEST(CheckCommandTest, AnUnknownMetricIsBadInputFoundBeforeAnyRun) {
  // it was a failed check (exit 1) after the simulations; it is the scenario's error (exit 2)
  const std::string dir = ::testing::TempDir() + "/trajsim_check_metric";
  std::filesystem::create_directories(dir);
  std::string text = read(source_dir() + "/scenarios/scara_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  const std::pair<const char*, const char*> cases[] = {
      {"metric: settling.nonsense", "settling.nonsense: 'nonsense' is not a key of settling (it has: settled time"},
      {"metric: setling.time", "setling.time: 'setling' is not a key of summary.json (it has: scenario"},
      {"metric: profile", "profile: not a number (text)"},
      {"compare: torque", "torque: not a number (a group)"},
      {"metric: settling.time\n    profile: scurvy",
       "checks: profile: 'scurvy' is not a point-to-point profile (cubic"}};
  for (const auto& [check, expected] : cases) {
    SCOPED_TRACE(check);
    const std::string file = dir + "/s.yaml";
    const std::string spec(check);
    std::string body = spec.rfind("compare", 0) == 0
                           ? "checks:\n  - " + spec + "\n    lower: scurve\n    than: quintic\n"
                       : spec.find("profile:") != std::string::npos
                           ? "checks:\n  - " + spec + "\n    max: 1\n"
                           : "checks:\n  - " + spec + "\n    profile: scurve\n    max: 1\n";
    std::ofstream(file) << text << body;
    expect_refused(bin() + " check " + file + " --out " + dir + "/out", expected, dir + "/out");
  }
  // what the shipped checks use is accepted: indices, the closed-loop modes, the comparison's columns
  std::ofstream(dir + "/ok.yaml") << text
                                  << "checks:\n  - metric: torque.peak[1]\n    profile: scurve\n    max: 1000\n"
                                     "  - metric: cycle_time\n    profile: scurve\n    max: 100\n";
  auto ok = run_command(bin() + " check " + dir + "/ok.yaml --out " + dir + "/ok_out");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

}  // namespace
