// SIGKILL in the middle of `trajsim run`: whenever the process dies, the final names
// run.h5 and summary.json hold complete files only, and as a pair: the ones that were there
// before (intact), or the new run's (byte for byte what an uninterrupted run writes), or, for
// the instant the pair is being renamed, a run.h5 without summary.json (an incomplete run),
// never one run's run.h5 beside another's summary.json (commit_with_record).
// Files are written under temporary names and renamed when complete (atomic_path.hpp);
// a killed process cannot clean up, so its temporaries may stay, under their own names.
// And 8 runs started at once into one directory: one writer at a time (DirectoryLock), the
// others refused with a message, the pair left consistent.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/files.hpp"
#include "support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using trajsim::testing::source_dir;
using trajsim::testing::read;

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// the default scenario, its robot found from anywhere, with a hold of `hold` seconds
std::string scenario_with_hold(const std::string& hold) {
  std::string text = read(source_dir() + "/scenarios/ur5_p2p.yaml");
  const auto replace_line = [&](const std::string& key, const std::string& line) {
    const auto at = text.find("\n" + key);
    ASSERT_NE(at, std::string::npos) << key;
    text.replace(at + 1, text.find('\n', at + 1) - at - 1, line);
  };
  replace_line("robot:", "robot: " + source_dir() + "/models/ur5/ur5.urdf");
  replace_line("hold:", "hold: " + hold);
  return text;
}

// starts `trajsim ARGS...`, stdout discarded, stderr into `err` (default discarded)
pid_t start(const std::vector<std::string>& args, const fs::path& err = "/dev/null") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (FILE* null = std::fopen("/dev/null", "w")) dup2(fileno(null), 1);
    if (FILE* e = std::fopen(err.c_str(), "w")) dup2(fileno(e), 2);
    std::vector<char*> argv{const_cast<char*>(TRAJSIM_BIN)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(TRAJSIM_BIN, argv.data());
    _exit(127);
  }
  return pid;
}

// starts `trajsim run SCENARIO --out DIR --quiet`, stdout and stderr discarded
pid_t start_run(const fs::path& scenario, const fs::path& out) {
  return start({"run", scenario.string(), "--out", out.string(), "--quiet"});
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// a fresh empty directory for one test, unique to this process
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("trajsim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(KillTest, SigkillMidRunLeavesOnlyCompleteFilesUnderTheFinalNames) {
  const fs::path dir = fresh_dir("kill");
  const fs::path old_scenario = dir / "old.yaml", new_scenario = dir / "new.yaml";
  write(old_scenario, scenario_with_hold("1.0"));
  // 20 s of hold: some 21,000 rows streamed into run.h5 over about a second of wall time
  write(new_scenario, scenario_with_hold("20.0"));

  // what was there before, and what a whole new run writes (runs are deterministic to the byte)
  const fs::path out = dir / "out", reference = dir / "reference";
  ASSERT_EQ(WEXITSTATUS(wait_for(start_run(old_scenario, out))), 0);
  const std::string old_h5 = read(out / "run.h5"), old_json = read(out / "summary.json");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(WEXITSTATUS(wait_for(start_run(new_scenario, reference))), 0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string new_h5 = read(reference / "run.h5"), new_json = read(reference / "summary.json");
  ASSERT_NE(old_h5, new_h5);
  ASSERT_NE(old_json, new_json);

  // kills spread over the whole run, from its first milliseconds to past its end (as the
  // reference run paced it)
  constexpr int kKills = 16;
  int killed = 0, kept_old = 0, got_new = 0, mid_write = 0, between_renames = 0;
  for (int k = 0; k < kKills; ++k) {
    fs::remove_all(out);
    fs::create_directories(out);
    write(out / "run.h5", old_h5);
    write(out / "summary.json", old_json);
    const pid_t pid = start_run(new_scenario, out);
    std::this_thread::sleep_for(std::chrono::duration<double>(wall * (k + 0.5) / (kKills - 2)));
    kill(pid, SIGKILL);
    const int status = wait_for(pid);
    const bool was_killed = WIFSIGNALED(status);
    killed += was_killed;
    SCOPED_TRACE("kill " + std::to_string(k) + " at " + std::to_string(wall * (k + 0.5) / (kKills - 2)) + " s of " +
                 std::to_string(wall) + " s");
    // each final name: the old file intact, or the new one complete; the pair one run's
    ASSERT_TRUE(fs::exists(out / "run.h5"));
    const std::string h5 = read(out / "run.h5");
    const bool has_json = fs::exists(out / "summary.json");
    const std::string json = has_json ? read(out / "summary.json") : std::string();
    EXPECT_TRUE(h5 == old_h5 || h5 == new_h5)
        << "run.h5 is neither the old file nor the complete new one (" << h5.size() << " bytes; old " << old_h5.size()
        << ", new " << new_h5.size() << ")";
    if (has_json) {
      EXPECT_TRUE((h5 == old_h5 && json == old_json) || (h5 == new_h5 && json == new_json))
          << "run.h5 and summary.json are not one run's pair";
    }
    between_renames += !has_json;
    // a run that finished before its kill wrote both new files
    if (!was_killed) {
      EXPECT_EQ(h5, new_h5) << "a finished run left an old run.h5";
      EXPECT_EQ(json, new_json) << "a finished run left an old summary.json";
    }
    kept_old += h5 == old_h5;
    got_new += json == new_json;
    // nothing else under a final-looking name: only the two files and temporaries beside them
    bool temporary = false;
    for (const auto& entry : fs::directory_iterator(out)) {
      const std::string name = entry.path().filename().string();
      temporary = temporary || name.find(".tmp-") != std::string::npos;
      EXPECT_TRUE(name == "run.h5" || name == "summary.json" || name.find(".tmp-") != std::string::npos) << name;
    }
    // a temporary left behind: the kill came while a file was being written
    mid_write += temporary;
  }
  // the kills did land mid-run: some while a file was being written, and then the old
  // run.h5 stayed (how many depends on the machine's load, which changes the run's pace)
  EXPECT_GE(mid_write, 1);
  EXPECT_GE(kept_old, 1);
  std::printf(
      "SIGKILL: %d of %d runs killed, %d while writing, %d between the pair's renames; run.h5 kept old %d times;"
      " summary.json new %d times (run %.2f s)\n",
      killed, kKills, mid_write, between_renames, kept_old, got_new, wall);
  fs::remove_all(dir);
}

TEST(KillTest, EightRunsStartedAtOnceIntoOneDirectoryTakeTurnsOrAreRefused) {
  const fs::path dir = fresh_dir("concurrent");
  const fs::path scenario = dir / "s.yaml", out = dir / "out";
  write(scenario, scenario_with_hold("2.0"));
  constexpr int kRuns = 8;
  std::vector<pid_t> pids;
  std::vector<fs::path> errs;
  for (int i = 0; i < kRuns; ++i) {
    errs.push_back(dir / ("err" + std::to_string(i)));
    pids.push_back(start({"run", scenario.string(), "--out", out.string()}, errs.back()));
  }
  int ran = 0, refused = 0;
  for (int i = 0; i < kRuns; ++i) {
    const int status = wait_for(pids[i]);
    ASSERT_TRUE(WIFEXITED(status));
    const std::string err = read(errs[i]);
    if (WEXITSTATUS(status) == 0) {
      ++ran;
    } else {
      // refused: the one-line message naming the directory and the other writer
      EXPECT_NE(err.find(out.string() + ": the output directory is being written by another trajsim process"),
                std::string::npos)
          << "exit " << WEXITSTATUS(status) << ": " << err;
      ++refused;
    }
  }
  EXPECT_GE(ran, 1);
  EXPECT_EQ(ran + refused, kRuns);
  // the pair left is one run's: summary.json records the run.h5 beside it
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  const std::string h5 = read(out / "run.h5");
  EXPECT_EQ(summary["record"]["run_h5_bytes"].get<std::size_t>(), h5.size());
  const auto sum = trajsim::testing::run_command("sha256sum " + (out / "run.h5").string());
  ASSERT_EQ(sum.status, 0) << sum.err;
  EXPECT_EQ(sum.out.substr(0, 64), summary["record"]["run_h5_sha256"].get<std::string>());
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "run.h5" || name == "summary.json") << "left behind: " << name;
  }
  std::printf("8 concurrent runs into one directory: %d ran, %d refused\n", ran, refused);
  fs::remove_all(dir);
}

// under AddressSanitizer (tools/sanitize.sh) OSMesa's own allocations (glLabelObjectEXT,
// OSMesaMakeCurrent: code not ours) are reported as leaks at exit, as in the render-labelled
// tests that sanitize.sh leaves out; the SIGTERM test films only in the ordinary build
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
#else
constexpr bool kUnderAddressSanitizer = false;
#endif

// every name under dir holding a temporary (".tmp-"), recursively
std::vector<std::string> temporaries_under(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->path().filename().string().find(".tmp-") != std::string::npos) found.push_back(it->path().string());
  }
  return found;
}

// #16 class 7: SIGTERM to `run`, `run --render` and `compare` at several moments of their
// work: each stops with exit 130 (or had finished: 0; or was still starting, before its
// handler: killed by the signal), and no temporary is left anywhere under its output; a
// complete pair that was there before a `run` stays intact.
TEST(KillTest, SigtermStopsRunRenderAndCompareLeavingNoTemporaries) {
  const bool pictures =
      !kUnderAddressSanitizer &&
      trajsim::testing::run_command("command -v ffmpeg >/dev/null && command -v gnuplot >/dev/null").status == 0;
  const fs::path dir = fresh_dir("sigterm");
  const fs::path long_run = dir / "long.yaml", short_run = dir / "short.yaml";
  write(long_run, scenario_with_hold("20.0"));
  write(short_run, scenario_with_hold("2.0"));
  struct Case {
    std::string name;
    std::vector<std::string> args;
    bool needs_pictures;
  };
  const std::string out = (dir / "out").string();
  const std::vector<Case> cases = {
      {"run", {"run", long_run.string(), "--out", out, "--quiet"}, false},
      {"run --render", {"run", short_run.string(), "--out", out, "--render", "--size", "320x180", "--quiet"}, true},
      {"compare",
       {"compare", long_run.string(), "--profiles", "quintic,trapezoidal,scurve", "--out", out, "--quiet"},
       false},
  };
  for (const auto& c : cases) {
    if (c.needs_pictures && !pictures) continue;
    int interrupted = 0;
    for (double delay : {0.2, 0.4, 0.8, 1.6}) {
      SCOPED_TRACE(c.name + ", SIGTERM after " + std::to_string(delay) + " s");
      fs::remove_all(out);
      fs::create_directories(out);
      // a complete pair from before (what `run` must leave intact when it is stopped)
      write(fs::path(out) / "run.h5", "old run.h5");
      write(fs::path(out) / "summary.json", "old summary.json");
      const pid_t pid = start(c.args);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      kill(pid, SIGTERM);
      const int status = wait_for(pid);
      const bool stopped = WIFEXITED(status) && WEXITSTATUS(status) == 130;
      EXPECT_TRUE(stopped || (WIFEXITED(status) && WEXITSTATUS(status) == 0) ||
                  (WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM))
          << "status " << status;
      interrupted += stopped;
      EXPECT_EQ(temporaries_under(out), std::vector<std::string>{}) << "temporaries left behind";
      if (stopped && c.name == "run") {
        EXPECT_EQ(read(fs::path(out) / "run.h5"), "old run.h5");
        EXPECT_EQ(read(fs::path(out) / "summary.json"), "old summary.json");
      }
    }
    EXPECT_GE(interrupted, 1) << c.name << ": no SIGTERM landed while it worked";
    std::printf("SIGTERM, %s: %d of 4 stopped mid-work with exit 130\n", c.name.c_str(), interrupted);
  }
  fs::remove_all(dir);
}

// A process killed with SIGKILL leaves its temporaries; the next writer of the directory
// (holding its lock) removes those of processes that no longer exist, and nothing else.
TEST(KillTest, TheNextRunRemovesTheTemporariesOfDeadProcesses) {
  const fs::path dir = fresh_dir("stale");
  fs::create_directories(dir / "out");
  const fs::path scenario = dir / "s.yaml";
  write(scenario, scenario_with_hold("1.0"));
  // a pid that names no process: one of a child that has exited and been reaped
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  wait_for(dead);
  const std::string stale = "summary.json.tmp-" + std::to_string(dead) + "-0-0123456789abcdef";
  const std::string stale_dir = "frames.tmp-" + std::to_string(dead) + "-3-fedcba9876543210";
  const std::string alive = "run.h5.tmp-1-0-0123456789abcdef";  // pid 1 lives
  const std::string user = "notes.tmp-draft";                   // not a temporary's name
  for (const auto& f : {stale, alive, user}) write(dir / "out" / f, "x");
  fs::create_directories(dir / "out" / stale_dir);
  write(dir / "out" / stale_dir / "frame_00000.png", "x");
  const pid_t pid = start({"run", scenario.string(), "--out", (dir / "out").string(), "--quiet"});
  ASSERT_EQ(WEXITSTATUS(wait_for(pid)), 0);
  EXPECT_FALSE(fs::exists(dir / "out" / stale));
  EXPECT_FALSE(fs::exists(dir / "out" / stale_dir));
  EXPECT_TRUE(fs::exists(dir / "out" / alive));
  EXPECT_TRUE(fs::exists(dir / "out" / user));
  fs::remove_all(dir);
}

}  // namespace
