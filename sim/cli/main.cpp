// trajsim: physics validation of robot motion profiles. The executable only
// parses the command line and calls the libraries.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>

#include "cli_util.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/io/version.hpp"
#include "ik_command.hpp"
#include "plan_command.hpp"
#ifdef TRAJSIM_HAVE_SIM
#include "check_command.hpp"
#include "compare_command.hpp"
#include "merge_command.hpp"
#include "run_command.hpp"
#include "sweep_command.hpp"
#include "map_command.hpp"
#include "tune_command.hpp"
#endif

int main(int argc, char** argv) {
  CLI::App app{"trajsim: plan motion profiles and check them in physics"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("trajsim ") + trajsim::kTrajsimVersion);

  std::map<std::string, std::function<int()>> commands;
  commands["plan"] = trajsim::cli::add_plan_command(app);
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
    // one line, exit 2, like every other bad input
    std::fprintf(stderr, "trajsim: %s (see trajsim --help)\n", e.what());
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
