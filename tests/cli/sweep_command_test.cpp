// `trajsim sweep` end to end: the table is the same bytes whatever the worker count, --resume
// skips finished runs, an interrupt leaves only complete files, bad input exits 2 with one
// line (sharded and merged: merge_command_test.cpp).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "support/files.hpp"
#include "support/run_command.hpp"
#include "support/tiny_sweep.hpp"
#include "trajsim/records/h5_recorder.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using trajsim::testing::read;

using trajsim::testing::expect_same_tables;
using trajsim::testing::run_command;
using trajsim::testing::write_tiny_sweep;

std::string bin() { return TRAJSIM_BIN; }

fs::path temp(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_sweep_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(SweepCommandTest, OneAndTwoWorkersGiveByteIdenticalTables) {
  const fs::path dir = temp("jobs");
  const std::string sweep = write_tiny_sweep(dir);
  auto one = run_command(bin() + " sweep " + sweep + " --jobs 1 --out " + (dir / "j1").string());
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("6 of 6 runs (shard 0/1): 6 ran, 0 skipped"), std::string::npos) << one.out;
  auto two = run_command(bin() + " sweep " + sweep + " --jobs 2 --out " + (dir / "j2").string());
  ASSERT_EQ(two.status, 0) << two.err;
  expect_same_tables(dir / "j1", dir / "j2");
  // one row per run, in run order, with its values; and each run's own outputs
  const std::string csv = read(dir / "j1" / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  EXPECT_NE(csv.find("\nr0000,100,trapezoidal,true,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nr0005,300,scurve,true,"), std::string::npos) << csv;
  for (int i = 0; i < 6; ++i) {
    const fs::path run = dir / "j2" / "runs" / ("r000" + std::to_string(i));
    EXPECT_TRUE(fs::exists(run / "run.h5")) << run;
    EXPECT_TRUE(fs::exists(run / "summary.json")) << run;
  }
  // no progress line when stderr is not a terminal
  EXPECT_EQ(two.err, "");
}

TEST(SweepCommandTest, ResumeSkipsFinishedRuns) {
  const fs::path dir = temp("resume");
  const std::string sweep = write_tiny_sweep(dir);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_command(bin() + " sweep " + sweep + " --jobs 2 --out " + out.string()).status, 0);
  const std::string table = read(out / "sweep.csv");
  // two runs lost (one entirely, one its summary): only they run again
  fs::remove_all(out / "runs" / "r0002");
  fs::remove(out / "runs" / "r0004" / "summary.json");
  struct stat before {};
  ASSERT_EQ(::stat((out / "runs" / "r0001" / "run.h5").c_str(), &before), 0);
  auto r = run_command(bin() + " sweep " + sweep + " --jobs 2 --resume --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 ran, 4 skipped (complete)"), std::string::npos) << r.out;
  EXPECT_EQ(read(out / "sweep.csv"), table);
  struct stat after {};
  ASSERT_EQ(::stat((out / "runs" / "r0001" / "run.h5").c_str(), &after), 0);
  EXPECT_EQ(before.st_ino, after.st_ino) << "a complete run was rewritten";
  // everything complete: nothing runs
  r = run_command(bin() + " sweep " + sweep + " --resume --out " + out.string());
  EXPECT_NE(r.out.find("0 ran, 6 skipped"), std::string::npos) << r.out;
  // another sweep in the same directory is refused
  std::ofstream(dir / "other.yaml") << "scenario: base.yaml\ngrid:\n  profile: [quintic]\n";
  r = run_command(bin() + " sweep " + (dir / "other.yaml").string() + " --resume --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the directory holds another sweep"), std::string::npos) << r.err;
}

// #16 class 4: bytes that are not UTF-8 (a Latin-1 comment in the base scenario, a Latin-1
// model name in the robot's MJCF) once aborted the process on writing JSON, after run.h5 was
// committed. Now the sweep completes, its JSON files are valid UTF-8 (U+FFFD in place of the
// byte) and --resume recognises its own runs.
TEST(SweepCommandTest, TextThatIsNotUtf8RunsAndResumes) {
  const fs::path dir = temp("latin1");
  const std::string sweep = write_tiny_sweep(dir, 0.1, true);  // its own scara.xml
  std::string scenario =
      "# caf\xe9"
      " (Latin-1)\n" +
      read(dir / "base.yaml");
  std::string xml = read(dir / "scara.xml");
  const auto at = xml.find("<mujoco model=\"");
  ASSERT_NE(at, std::string::npos);
  xml.insert(at + 15,
             "b\xe4"
             "d_");  // the byte 0xe4 (Latin-1 \u00e4), then "d_"
  std::ofstream(dir / "scara.xml") << xml;
  std::ofstream(dir / "base.yaml") << scenario;
  const fs::path out = dir / "out";
  auto r = run_command(bin() + " sweep " + sweep + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const fs::path& f : {out / "plan.json", out / "sweep.json", out / "runs" / "r0000" / "summary.json"}) {
    EXPECT_TRUE(nlohmann::json::accept(read(f))) << f << " is not valid JSON (UTF-8)";
  }
  const auto summary = nlohmann::json::parse(read(out / "runs" / "r0000" / "summary.json"));
  EXPECT_EQ(summary["robot"].get<std::string>().rfind("b\xef\xbf\xbd"
                                                      "d_",
                                                      0),
            0u)
      << summary["robot"];
  r = run_command(bin() + " sweep " + sweep + " --resume --out " + out.string());
  EXPECT_NE(r.out.find("0 ran, 6 skipped"), std::string::npos) << r.out << r.err;
}

// starts `trajsim sweep` as a child process with stdout and stderr in files
pid_t spawn_sweep(const std::vector<std::string>& args, const fs::path& out_file, const fs::path& err_file) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

TEST(SweepCommandTest, InterruptLeavesOnlyCompleteRunsAndResumeFinishes) {
  const fs::path dir = temp("interrupt");
  // longer holds, one worker: the sweep takes several seconds, long enough to interrupt mid-way
  const std::string sweep = write_tiny_sweep(dir, 2.0);
  const fs::path out = dir / "out";
  const pid_t pid = spawn_sweep({bin(), "sweep", sweep, "--jobs", "1", "--out", out.string()}, dir / "stdout.txt",
                                dir / "stderr.txt");
  ASSERT_GT(pid, 0);
  // wait for the first complete run (summary.json is renamed into place last), then SIGINT
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out / "runs" / "r0000" / "summary.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of stopping cleanly";
  const std::string err = read(dir / "stderr.txt");
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the sweep finished before the signal arrived";
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;

  // no table, no temporary file; every run directory left holds a complete, readable run
  for (const char* f : {"sweep.csv", "sweep.json", "sweep.md"}) EXPECT_FALSE(fs::exists(out / f)) << f;
  int complete = 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << e.path();
  }
  for (const auto& run : fs::directory_iterator(out / "runs")) {
    ASSERT_TRUE(fs::exists(run.path() / "summary.json")) << "an incomplete run directory: " << run.path();
    auto h5 = trajsim::sim::read_run_h5((run.path() / "run.h5").string());
    EXPECT_TRUE(h5) << h5.error().message;
    ++complete;
  }
  EXPECT_GE(complete, 1);
  EXPECT_LT(complete, 6);

  // --resume runs the rest; the table equals an uninterrupted sweep's
  auto r = run_command(bin() + " sweep " + sweep + " --jobs 2 --resume --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(6 - complete) + " ran, " + std::to_string(complete) + " skipped"),
            std::string::npos)
      << r.out;
  ASSERT_EQ(run_command(bin() + " sweep " + sweep + " --jobs 2 --out " + (dir / "fresh").string()).status, 0);
  expect_same_tables(out, dir / "fresh");
}

TEST(SweepCommandTest, BadInputExitsTwoWithOneLine) {
  const fs::path dir = temp("bad");
  write_tiny_sweep(dir);
  std::ofstream(dir / "bad_key.yaml") << "scenario: base.yaml\ngrid:\n  profile.jmax: [100, 0]\n";
  std::ofstream(dir / "bad_range.yaml") << "scenario: base.yaml\ngrid:\n  hold: {from: 1, to: 2}\n";
  // valid values, but one run's plan is infeasible: found before anything runs
  std::ofstream(dir / "infeasible.yaml") << "scenario: base.yaml\ngrid:\n  profile.duration: [2.0, 0.01]\n";
  const std::pair<const char*, const char*> cases[] = {
      {"bad_key.yaml", "bad_key.yaml:3: grid.profile.jmax = 0:"},
      {"bad_range.yaml", "bad_range.yaml:3: grid.hold.step: missing"},
      {"infeasible.yaml", "infeasible.yaml: run r0001 (trapezoidal profile.duration=0.01):"},
      {"nowhere.yaml", "nowhere.yaml: no such file (the sweep file)"}};
  for (const auto& [file, expected] : cases) {
    SCOPED_TRACE(file);
    const fs::path out = dir / (std::string("out_") + file);
    auto r = run_command(bin() + " sweep " + (dir / file).string() + " --out " + out.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("trajsim sweep: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << "expected: " << expected << "\n     got: " << r.err;
    EXPECT_FALSE(fs::exists(out / "runs")) << "a run directory was written";
  }
  auto shard = run_command(bin() + " sweep " + (dir / "tiny_sweep.yaml").string() + " --shard 2/2 --out " +
                           (dir / "o").string());
  EXPECT_EQ(shard.status, 2);
  EXPECT_NE(shard.err.find("--shard = '2/2': I must be in 0..1"), std::string::npos) << shard.err;
}

TEST(SweepCommandTest, JobsOutOfRangeStatesTheRange) {
  auto r = run_command(bin() + " sweep nowhere.yaml --jobs 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--jobs: Value 0 not in range 1 to 4096"), std::string::npos) << r.err;  // was: to 1.8e308
}

}  // namespace
