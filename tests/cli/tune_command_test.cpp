// `trajsim tune` end to end: on the validation oscillator it names the ZV-shaped trapezoid
// (2.25 s: the move 2.0 s + the ZV's half period 0.25 s, settled at once; tune_test.cpp derives
// it) and writes its files; bad input exits 2 with one line and writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/files.hpp"
#include "support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using trajsim::testing::read;
using trajsim::testing::run_command;
using trajsim::testing::source_dir;

std::string bin() { return TRAJSIM_BIN; }

fs::path temp(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_tune_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

const std::string kOscillator = source_dir() + "/scenarios/validation/oscillator.yaml";

TEST(TuneCommandTest, NamesTheZvTrapezoidOnTheOscillator) {
  const fs::path out = temp("oscillator");
  auto r = run_command(bin() + " tune " + kOscillator +
                       " --profiles trapezoidal,trapezoidal+zv --amax-scale 1 --jobs 2 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("best: trapezoidal+zv k_a 1.0000: move 2.2500 s + settling 0.0000 s = cycle 2.2500 s"),
            std::string::npos)
      << r.out;
  for (const char* f : {"tune.md", "tune.json", "history.csv", "pareto.csv", "best.yaml", "probe/summary.json",
                        "comparison.md", "comparison.csv", "comparison.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_NE(read(out / "best.yaml").find("type: trapezoidal+zv"), std::string::npos);
  // the tuned scenario runs as it is
  auto run = run_command(bin() + " run " + (out / "best.yaml").string() + " --quiet --out " + (out / "rerun").string());
  EXPECT_EQ(run.status, 0) << run.err;
}

TEST(TuneCommandTest, BadInputExitsTwoWithOneLine) {
  const std::pair<std::string, std::string> cases[] = {
      {kOscillator + " --amax-scale 2:1", "--amax-scale = '2:1': HI < LO"},
      {kOscillator + " --jmax-scale 0:1", "--jmax-scale = '0:1': the factors must be > 0"},
      {kOscillator + " --robust payload.mass=0:2:1", "N must be a whole number from 2 to 50"},
      {kOscillator + " --robust bogus=0:2", "--robust: "},
      {kOscillator + " --profiles lspb", "'lspb': not a point-to-point family"},
      {source_dir() + "/scenarios/omega_ur5.yaml", "a path scenario"},
      {"nowhere.yaml", "nowhere.yaml: no such file"}};
  for (const auto& [args, expected] : cases) {
    SCOPED_TRACE(args);
    const fs::path out = temp("bad");
    auto r = run_command(bin() + " tune " + args + " --out " + out.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("trajsim tune: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << "expected: " << expected << "\n     got: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "something was written";
  }
}

TEST(TuneCommandTest, HelpStatesTheSearchAndTheDefaults) {
  auto r = run_command(bin() + " tune --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"--robust", "--amax-scale", "--jmax-scale", "--keep-runs", "default 0.25:2",
                        "Default candidates: cubic,quintic,septic,trapezoidal,scurve,trapezoidal+zv", "Exit status"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  }
}

}  // namespace
