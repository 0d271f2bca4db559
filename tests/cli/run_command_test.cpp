// `trajsim run` end to end: outputs, exit codes, and the bad-scenario corpus (`compare` and
// `check`: compare_command_test.cpp).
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

TEST(RunCommandTest, RunsTheDefaultScenario) {
  const std::string out = temp("run");
  auto r = run_command(bin() + " run " + source_dir() + "/scenarios/ur5_p2p.yaml --profile quintic --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ur5_p2p / quintic / pd on ur5: ok"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(out + "/summary.json"));
  EXPECT_EQ(j["profile"], "quintic");
  EXPECT_EQ(j["ok"], true);
  EXPECT_TRUE(fs::exists(out + "/run.h5"));
}

TEST(RunCommandTest, TheVerdictLineAndStrict) {
  // ur5_p2p under computed torque with kp 1e12: the loop saturates every actuator and the tool
  // misses by metres, yet nothing diverges (ok); the verdict says so, and --strict fails
  const std::string dir = temp("verdict");
  fs::create_directories(dir);
  std::string text = read(source_dir() + "/scenarios/ur5_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  for (auto [from, to] : {std::pair{"  type: pd", "  type: computed_torque #"},
                          {"  kp: [", "  kp: 1.0e12 #["},
                          {"  kd: [", "  kd: 2.0e6 #["}}) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, std::string(from).size(), to);
  }
  std::ofstream(dir + "/bad.yaml") << text;
  auto r = run_command(bin() + " run " + dir + "/bad.yaml --out " + dir + "/bad --strict");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("computed_torque on ur5: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  verdict: torque_saturated ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", not_settled, tracking_error (tool max "), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(dir + "/bad/summary.json"));
  EXPECT_EQ(j["ok"], true);
  EXPECT_EQ(j["verdict"]["flags"], (nlohmann::json{"torque_saturated", "not_settled", "tracking_error"}));
  // without --strict the same run exits 0; the default scenario raises no flag
  EXPECT_EQ(run_command(bin() + " run " + dir + "/bad.yaml --out " + dir + "/bad2").status, 0);
  auto good = run_command(bin() + " run " + source_dir() + "/scenarios/ur5_p2p.yaml --strict --out " + dir + "/good");
  EXPECT_EQ(good.status, 0) << good.out << good.err;
  EXPECT_NE(good.out.find("  verdict: no flag"), std::string::npos) << good.out;
}

TEST(RunCommandTest, RenderWritesAVideoOfTheWholeRunAndThePlots) {
  if (run_command("command -v ffmpeg >/dev/null && command -v gnuplot >/dev/null").status != 0) {
    GTEST_SKIP() << "ffmpeg or gnuplot is not installed (tools/install-deps.sh)";
  }
  // the SCARA move with a short hold, filmed small
  const std::string dir = temp("render");
  fs::create_directories(dir);
  std::string text = read(source_dir() + "/scenarios/scara_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  const size_t hold = text.find("\nhold:");
  ASSERT_NE(hold, std::string::npos);
  text.replace(hold, text.find('\n', hold + 1) - hold, "\nhold: 0.3\nrender: {width: 160, height: 120, fps: 10}");
  std::ofstream(dir + "/s.yaml") << text;

  const std::string out = dir + "/out";
  auto r = run_command(bin() + " run " + dir + "/s.yaml --profile quintic --render --fps 20 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("at 160x120"), std::string::npos) << r.out;
  const auto probe = run_command(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,r_frame_rate,nb_read_frames -of json '" +
      out + "/video.mp4'");
  ASSERT_EQ(probe.status, 0) << probe.err;
  const auto st = nlohmann::json::parse(probe.out)["streams"][0];
  EXPECT_EQ(st["codec_name"], "h264");
  EXPECT_EQ(st["width"], 160);
  EXPECT_EQ(st["height"], 120);
  EXPECT_EQ(st["r_frame_rate"], "20/1");  // the flag overrides the scenario's 10
  // frames at k / fps over [0, move + hold]: floor((T + 0.3) * 20) + 1
  const double T = nlohmann::json::parse(read(out + "/summary.json"))["duration"].get<double>();
  EXPECT_NEAR(std::stol(st["nb_read_frames"].get<std::string>()), std::floor((T + 0.3) * 20) + 1, 1);
  for (const char* plot : {"q", "qd", "qdd", "jerk", "torque", "error", "tool_deviation"}) {
    EXPECT_TRUE(fs::exists(out + "/plots/" + plot + ".png")) << plot;
  }
  EXPECT_FALSE(fs::exists(out + "/frames")) << "frames only with --frames";

  // bad render flags are bad input, found before anything is written
  auto bad = run_command(bin() + " run " + dir + "/s.yaml --render --size 100x75 --out " + dir + "/bad");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--size 100x75: width and height must be even numbers of pixels in [16, 8192]"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
}

// every file in tests/data/bad starts with one or more "# expect: <text>" lines: the one line the run must print holds each
TEST(RunCommandTest, BadScenarioCorpus) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(source_dir() + "/tests/data/bad")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    // one or more leading "# expect: TEXT" lines: the message holds each TEXT
    std::ifstream in(e.path());
    std::vector<std::string> expected;
    for (std::string line; std::getline(in, line) && line.rfind("# expect: ", 0) == 0;)
      expected.push_back(line.substr(10));
    ASSERT_FALSE(expected.empty()) << e.path() << " lacks its '# expect:' line";
    const std::string out = temp("bad_" + e.path().stem().string());
    auto r = run_command(bin() + " run " + e.path().string() + " --out " + out);
    SCOPED_TRACE(e.path().filename().string());
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("trajsim run: ", 0), 0u) << r.err;
    for (const auto& x : expected)
      EXPECT_NE(r.err.find(x), std::string::npos) << "expected: " << x << "\n     got: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "an output directory was left behind";
  }
  EXPECT_GE(files, 12);
}

// #16 class 5: the recording's size is estimated against the free space before anything is
// written. A 2 MiB tmpfs (mounted only where the test may: as root, in a machine that allows
// it; skipped elsewhere) takes the SCARA's 1 s hold (0.56 MB) but not a 60 s one (18.7 MB).
TEST(RunCommandTest, ARunLargerThanTheFreeSpaceIsRefusedBeforeAnythingIsWritten) {
  const std::string mnt = temp("small_fs");
  fs::create_directories(mnt);
  if (run_command("mount -t tmpfs -o size=2m tmpfs " + mnt + " 2>/dev/null").status != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (not root, or not allowed)";
  }
  const std::string dir = temp("small_fs_scenarios");
  fs::create_directories(dir);
  std::string text = read(source_dir() + "/scenarios/scara_p2p.yaml");
  text.replace(text.find("../models"), 9, source_dir() + "/models");
  std::ofstream(dir + "/fits.yaml") << text;
  text.replace(text.find("hold: 1.0"), 9, "hold: 60");
  std::ofstream(dir + "/long.yaml") << text;
  const auto refused = run_command(bin() + " run " + dir + "/long.yaml --out " + mnt + "/long");
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("about 18.7 MB of run.h5, and only 2.1 MB are free on " + mnt), std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(mnt + "/long"));
  const auto fits = run_command(bin() + " run " + dir + "/fits.yaml --out " + mnt + "/fits");
  EXPECT_EQ(fits.status, 0) << fits.err;
  run_command("umount " + mnt);
}

TEST(RunCommandTest, OmegaRunPrintsThePathAndOptimizer) {
  const std::string out = temp("omega_run");
  auto r = run_command(bin() + " run " + source_dir() + "/scenarios/omega_ur5.yaml --profile lspb --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("omega_ur5 / lspb / computed_torque on ur5: ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("path: 33 via points, deviation from the curve max "), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read(out + "/summary.json"));
  // the base keys (docs/ARCHITECTURE.md "summary.json") first and unchanged, then the path groups
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  for (const char* k : {"scenario", "robot", "profile", "controller", "duration", "ok", "error", "tracking", "torque",
                        "settling", "path", "planner", "measured_jerk"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  }
  for (const char* k : {"max_deviation", "rms_deviation"}) EXPECT_GT(j["path"][k].get<double>(), 0) << k;
  for (const char* k : {"execution_time", "iterations", "solve_time", "weight_time", "weight_jerk"}) {
    EXPECT_TRUE(j["planner"].contains(k) || j["planner"]["optimizer"].contains(k)) << k;
  }
  EXPECT_EQ(j["planner"]["peak_jerk"].size(), 6u);
}

TEST(RunCommandTest, RenderFlagsOutOfRangeAreRefused) {
  const std::string out = ::testing::TempDir() + "/trajsim_run_refused";
  const std::string ur5 = source_dir() + "/scenarios/ur5_p2p.yaml --render --out " + out;
  expect_refused(bin() + " run " + ur5 + " --fps 0", "--fps 0: must be in (0, 1000]", out);  // was: silently 30
  expect_refused(bin() + " run " + ur5 + " --size 4294967360x64", "--size 4294967360x64: expected WIDTHxHEIGHT", out);
  expect_refused(bin() + " run " + ur5 + " --size -64x64", "--size -64x64: expected WIDTHxHEIGHT", out);
  expect_refused(bin() + " run " + ur5 + " --size 642x479", "width and height must be even", out);
}

}  // namespace
