// The two executables (sim/cli/main.cpp): trajsim runs plan, ik and --version itself and
// hands every other command line to trajsim-sim beside it, unchanged.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/run_command.hpp"
#include "support/files.hpp"

namespace {

namespace fs = std::filesystem;
using trajsim::testing::run_command;

TEST(MainTest, SimulationCommandsAndHelpAreHandedOverWithTheirExitStatus) {
  // --help lists every command (trajsim-sim's), a simulation command's bad input keeps its
  // one line and exit 2, and --version is the front's own
  auto r = run_command(std::string(TRAJSIM_BIN) + " --help");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("compare"), std::string::npos) << r.out;
  r = run_command(std::string(TRAJSIM_BIN) + " run /nonexistent.yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("trajsim run:"), std::string::npos) << r.err;
  EXPECT_EQ(run_command(std::string(TRAJSIM_BIN) + " --version").out,
            run_command(std::string(TRAJSIM_SIM_BIN) + " --version").out);
}

TEST(MainTest, AnUnknownFlagSuggestsTheNearestAndTheCommandsHelp) {
  // one line, exit 2: the flag one or two edits away, and the command's own --help
  auto r = run_command(std::string(TRAJSIM_BIN) + " plan --profile scurve --q0 0 --qf 1 --vmaxx 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "trajsim: The following arguments were not expected: 1 --vmaxx; did you mean --vmax? "
            "(see trajsim plan --help)\n");
  r = run_command(std::string(TRAJSIM_BIN) + " run scenarios/scara_p2p.yaml --zzzzzz");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "trajsim: The following argument was not expected: --zzzzzz (see trajsim run --help)\n");
}

TEST(MainTest, ProfileAndProfilesAndQuietAreTheSameFlagsEverywhere) {
  // compare --profile is --profiles (the profile's name is then what is checked), run
  // --profiles is --profile, and -q is --quiet
  const std::string scenario = trajsim::testing::source_dir() + "/scenarios/scara_p2p.yaml";
  auto r = run_command(std::string(TRAJSIM_BIN) + " compare " + scenario + " --profile wobble -q");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("wobble"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("not expected"), std::string::npos) << r.err;
  r = run_command(std::string(TRAJSIM_BIN) + " run " + scenario + " --profiles wobble -q");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("wobble"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("not expected"), std::string::npos) << r.err;
}

TEST(MainTest, AMissingSimulationExecutableIsOneLineAndExit70) {
  // the front alone in a directory: the calculator works, a simulation command says what is
  // missing
  const fs::path dir = fs::temp_directory_path() / ("trajsim_main_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(TRAJSIM_BIN, dir / "trajsim", fs::copy_options::overwrite_existing);
  const std::string front = (dir / "trajsim").string();
  auto r = run_command(front + " plan --profile trapezoidal --q0 0 --qf 1.5 --vmax 1 --amax 2");
  EXPECT_EQ(r.status, 0) << r.err;
  r = run_command(front + " run scenarios/scara_p2p.yaml");
  EXPECT_EQ(r.status, 70);
  EXPECT_NE(r.err.find("trajsim: cannot start " + (dir / "trajsim-sim").string()), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
