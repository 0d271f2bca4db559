#include "check_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "sweep_command.hpp"
#include "trajsim/campaign/compare.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/xml_escape.hpp"

namespace trajsim::cli {
namespace {

namespace fs = std::filesystem;

struct CheckOptions {
  std::vector<std::string> inputs;
  std::string junit, out;
};

// scenario files named directly, or every *.yaml below a directory (sorted)
Result<std::vector<std::string>> scenario_files(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::recursive_directory_iterator(in)) {
        if (e.is_regular_file() && e.path().extension() == ".yaml") found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) return Error{in + ": no .yaml scenarios in this directory"};
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(in, ec)) {
      files.push_back(in);
    } else {
      return Error{in + ": no such scenario file or directory"};
    }
  }
  return files;
}

int run_check(const CheckOptions& o) {
  auto files = scenario_files(o.inputs);
  if (!files) return fail("check", files.error());
  // the JUnit file's place is checked before anything runs, not after every simulation
  if (!o.junit.empty()) {
    const fs::path parent = fs::path(o.junit).parent_path().empty() ? fs::path(".") : fs::path(o.junit).parent_path();
    std::error_code ec;
    if (!fs::is_directory(parent, ec)) {
      return fail("check", Error{"--junit " + o.junit + ": " + parent.string() + " is not a directory"});
    }
    if (fs::is_directory(o.junit, ec)) return fail("check", Error{"--junit " + o.junit + ": a directory"});
    if (::access(parent.c_str(), W_OK) != 0) {
      return fail("check", Error{"--junit " + o.junit + ": " + parent.string() + " is not writable"});
    }
  }
  // every scenario is read and validated before anything runs
  std::vector<sim::Scenario> scenarios;
  for (const auto& f : *files) {
    auto s = sim::load_scenario(f);
    if (!s) return fail("check", s.error());
    // a metric no summary has is bad input (exit 2), found before anything runs, not a failed check
    if (auto e = sim::check_metric_paths(*s)) return fail("check", *e);
    if (auto e = sim::check_check_profiles(*s)) return fail("check", *e);
    scenarios.push_back(std::move(s).value());
  }
  const std::atomic<bool>* cancel = cancel_on_signals();
  std::ostringstream junit;
  int failed = 0, total = 0;
  junit << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"trajsim check\">\n";
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const auto& s = scenarios[i];
    if (s.checks.empty()) {
      std::printf("%s: no checks\n", s.path.c_str());
      continue;
    }
    const std::string out = o.out.empty() ? (fs::path("output") / s.name).string()
                                          : (fs::path(o.out) / s.name).string();
    auto c = sim::compare_scenario(s, sim::profiles_in_checks(s), out, terminal_progress, cancel);
    if (!c) return fail_or_interrupted("check", c.error(), cancel, "finished runs stay; no JUnit file was written");
    const auto results = sim::evaluate_checks(s, *c);
    int suite_failed = 0;
    for (const auto& r : results) suite_failed += !r.passed;
    junit << "  <testsuite name=\"" << sim::xml_escape(s.name) << "\" tests=\"" << results.size() << "\" failures=\""
          << suite_failed << "\">\n";
    std::printf("%s\n", s.path.c_str());
    for (const auto& r : results) {
      std::printf("  %-4s %-55s %s\n", r.passed ? "ok" : "FAIL", r.name.c_str(), r.message.c_str());
      junit << "    <testcase classname=\"trajsim." << sim::xml_escape(s.name) << "\" name=\""
            << sim::xml_escape(r.name) << "\">\n";
      if (!r.passed) junit << "      <failure message=\"" << sim::xml_escape(r.message) << "\"/>\n";
      junit << "      <system-out>" << sim::xml_escape(r.message) << "</system-out>\n    </testcase>\n";
    }
    junit << "  </testsuite>\n";
    failed += suite_failed;
    total += static_cast<int>(results.size());
  }
  junit << "</testsuites>\n";
  if (!o.junit.empty()) {
    if (auto e = sim::write_file_atomic(o.junit, junit.str())) return fail("check", *e);
  }
  std::printf("%d passed, %d failed\n", total - failed, failed);
  return failed == 0 ? 0 : 1;
}

}  // namespace

std::function<int()> add_check_command(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("check", "Run the checks: of scenarios (files or directories of *.yaml)");
  cmd->footer(
      "Runs the profiles each scenario's checks name, evaluates every check and prints a table.\n"
      "Exit status: 0 all checks pass, 1 a check failed, 2 bad input, 130 interrupted (SIGINT/SIGTERM).");
  cmd->add_option("scenarios", o->inputs, "scenario files or directories")->required();
  cmd->add_option("--junit", o->junit, "write JUnit XML here (one testcase per check)");
  cmd->add_option("--out", o->out, "output root (default output/)");
  return [o] { return run_check(*o); };
}

}  // namespace trajsim::cli
