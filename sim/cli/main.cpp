// trajsim: physics validation of robot motion profiles. The executable only
// parses the command line and calls the libraries.
//
// Two executables are built from this file (sim/cli/CMakeLists.txt): `trajsim`, which links
// the planners only and runs `plan`, `ik` and `--version` itself, and `trajsim-sim` beside
// it, which has every command and the simulation's libraries (MuJoCo, HDF5, assimp, OpenSSL:
// ~30 M instructions of symbol relocation at each start). `trajsim` hands every other
// command line to `trajsim-sim` unchanged (execv: same process, arguments, exit status and
// signals), so the calculator starts in a few milliseconds and the simulation commands at
// the cost of what they use.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>
#ifdef TRAJSIM_SIM_EXECUTABLE
#include <unistd.h>

#include <climits>
#endif

#include "cli_util.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/io/version.hpp"
#include "ik_command.hpp"
#include "plan_command.hpp"
#ifdef TRAJSIM_HAVE_SIM
#include "check_command.hpp"
#include "compare_command.hpp"
#include "inspect_command.hpp"
#include "merge_command.hpp"
#include "metrics_command.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"
#include "map_command.hpp"
#include "tune_command.hpp"
#include "trajsim/model/robot.hpp"
#include "trajsim/physics/path_dynamics.hpp"
#endif

namespace {

#ifdef TRAJSIM_HAVE_SIM
// `plan --profile topp --robot FILE`: the robot's torques along a path and its limits
trajsim::Result<trajsim::cli::PlanRobot> load_plan_robot(const std::string& file, double payload) {
  auto robot = trajsim::sim::Robot::load(file);
  if (!robot) return robot.error();
  auto loaded = robot->with_payload(payload);
  if (!loaded) return trajsim::Error{"--payload: " + loaded.error().message};
  trajsim::cli::PlanRobot out;
  out.dynamics = std::make_unique<trajsim::sim::RobotPathDynamics>(*loaded);
  const auto effort = loaded->effort_limits(), velocity = loaded->velocity_limits();
  out.effort.assign(effort.begin(), effort.end());
  out.velocity.assign(velocity.begin(), velocity.end());
  return out;
}
#endif

// edit distance (Levenshtein) of two short strings
size_t distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// "; did you mean --profiles?" for an unexpected flag of CLI11's message that is one or two
// edits from one of the command's own (its long names), else ""
std::string did_you_mean(const CLI::App& command, const std::string& message) {
  const std::string marker = "not expected: ";
  const size_t at = message.find(marker);
  if (at == std::string::npos) return "";
  // the unexpected words, space-separated (CLI11 lists them last first): the first flag
  std::string given;
  size_t from = at + marker.size();
  while (from < message.size() && given.empty()) {
    const size_t end = std::min(message.find(' ', from), message.size());
    const std::string word = message.substr(from, end - from);
    if (word.rfind("--", 0) == 0) given = word.substr(2, word.find('=') - 2);  // (npos - 2: to the end)
    from = end + 1;
  }
  if (given.empty()) return "";
  std::string best;
  size_t best_distance = 3;
  for (const CLI::Option* opt : command.get_options()) {
    for (const std::string& name : opt->get_lnames()) {
      const size_t d = distance(given, name);
      if (d < best_distance) {
        best_distance = d;
        best = "--" + name;
      }
    }
  }
  return best.empty() ? "" : "; did you mean " + best + "?";
}

}  // namespace

#ifdef TRAJSIM_SIM_EXECUTABLE
namespace {

// whether this executable runs the command line itself: its command (the first argument
// that is not a flag) is plan or ik, or it is just --version; everything else, --help
// included (it lists every command), and a plan with --robot (the robot's dynamics), is
// trajsim-sim's
bool runs_here(int argc, char** argv) {
  if (argc == 2 && std::string_view(argv[1]) == "--version") return true;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (!a.empty() && a[0] == '-') return false;  // a top-level flag before the command
    if (a == "plan") {
      for (int k = i + 1; k < argc; ++k) {
        const std::string_view f = argv[k];
        if (f == "--robot" || f.substr(0, 8) == "--robot=") return false;
      }
    }
    return a == "plan" || a == "ik";
  }
  return false;
}

// execs trajsim-sim from this executable's own directory; returns only on failure
int hand_over(char** argv) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  std::string path;
  if (n > 0) {
    path.assign(self, static_cast<size_t>(n));
    path.erase(path.find_last_of('/') + 1);
  }
  path += TRAJSIM_SIM_EXECUTABLE;
  execv(path.c_str(), argv);
  std::fprintf(stderr, "trajsim: cannot start %s (the simulation commands' executable): %s\n", path.c_str(),
               std::strerror(errno));
  return trajsim::cli::kExitInternal;
}

}  // namespace
#endif

int main(int argc, char** argv) {
#ifdef TRAJSIM_SIM_EXECUTABLE
  if (!runs_here(argc, argv)) return hand_over(argv);
#endif
  CLI::App app{"trajsim: plan motion profiles and check them in physics"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("trajsim ") + trajsim::kTrajsimVersion);

  std::map<std::string, std::function<int()>> commands;
#ifdef TRAJSIM_HAVE_SIM
  commands["plan"] = trajsim::cli::add_plan_command(app, load_plan_robot);
#else
  commands["plan"] = trajsim::cli::add_plan_command(app);
#endif
  commands["ik"] = trajsim::cli::add_ik_command(app);
#ifdef TRAJSIM_HAVE_SIM
  commands["run"] = trajsim::cli::add_run_command(app);
  commands["compare"] = trajsim::cli::add_compare_command(app);
  commands["check"] = trajsim::cli::add_check_command(app);
  commands["sweep"] = trajsim::cli::add_sweep_command(app);
  commands["merge"] = trajsim::cli::add_merge_command(app);
  commands["map"] = trajsim::cli::add_map_command(app);
  commands["residual"] = trajsim::cli::add_residual_command(app);
  commands["tune"] = trajsim::cli::add_tune_command(app);
  commands["metrics"] = trajsim::cli::add_metrics_command(app);
  commands["inspect"] = trajsim::cli::add_inspect_command(app);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // one line, exit 2, like every other bad input; for a command's unknown flag, the flag it
    // may have meant and the command's help
    const auto parsed = app.get_subcommands();
    const CLI::App* command = parsed.empty() ? nullptr : parsed.back();
    const std::string hint = command ? did_you_mean(*command, e.what()) : "";
    const std::string help = command ? command->get_name() + " --help" : "--help";
    std::fprintf(stderr, "trajsim: %s%s (see trajsim %s)\n", e.what(), hint.c_str(), help.c_str());
    return trajsim::cli::kExitBadInput;
  }
  for (const auto& [name, run] : commands) {
    if (!app.got_subcommand(name)) continue;
    // the last resort: whatever escapes a command is one line and an exit status, never an
    // abort (every input error is meant to come back as an Error long before this)
    try {
      return run();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "trajsim %s: internal error: %s (a bug: please report it with the input)\n", name.c_str(),
                   trajsim::sim::one_line(e.what()).c_str());
    } catch (...) {
      std::fprintf(stderr, "trajsim %s: internal error (a bug: please report it with the input)\n", name.c_str());
    }
    return trajsim::cli::kExitInternal;
  }
  return trajsim::cli::kExitBadInput;
}
