#include "check_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_util.hpp"
#include "sweep_command.hpp"
#include "trajsim/campaign/compare.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/interrupted.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/io/xml_escape.hpp"

namespace trajsim::cli {
namespace {

namespace fs = std::filesystem;

struct CheckOptions {
  std::vector<std::string> inputs;
  std::string junit, out;
  bool require_checks = false;
  bool quiet = false;
  int jobs = 0;  // 0: the number of CPUs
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

// XML attribute text of a duration [s]
std::string seconds(double s) { return sim::format_value("%.3f", s); }

// a scenario that cannot be read or run: one testcase with an <error>, the rest still run
void junit_error(std::ostringstream& junit, const std::string& suite, const std::string& message, double time) {
  junit << "  <testsuite name=\"" << sim::xml_escape(suite) << "\" tests=\"1\" failures=\"0\" errors=\"1\" time=\""
        << seconds(time) << "\">\n"
        << "    <testcase classname=\"trajsim." << sim::xml_escape(suite) << "\" name=\"scenario\" time=\""
        << seconds(time) << "\">\n"
        << "      <error message=\"" << sim::xml_escape(message) << "\"/>\n    </testcase>\n  </testsuite>\n";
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
  // every scenario is read and validated before anything runs; one that is broken is reported
  // (stderr, and an <error> test case) and the others still run
  std::vector<std::optional<sim::Scenario>> scenarios;
  std::vector<std::string> load_errors;
  for (const auto& f : *files) {
    auto s = sim::load_scenario(f);
    std::optional<Error> e;
    if (!s) {
      e = s.error();
    } else if (auto m = sim::check_metric_paths(*s)) {
      e = m;  // a metric no summary has is bad input, found before anything runs, not a failed check
    } else if (auto p = sim::check_check_profiles(*s)) {
      e = p;
    }
    if (e) fail("check", *e);
    load_errors.push_back(e ? e->message : "");
    scenarios.push_back(e ? std::nullopt : std::optional<sim::Scenario>(std::move(s).value()));
  }
  const std::atomic<bool>* cancel = cancel_on_signals();
  const unsigned jobs = o.jobs > 0 ? static_cast<unsigned>(o.jobs) : std::max(1u, std::thread::hardware_concurrency());
  if (jobs > 1) serve_large_blocks_from_the_heap();
  std::ostringstream suites;
  int failed = 0, total = 0, errors = 0, unchecked = 0;
  const auto all_start = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // one progress line over every scenario's runs
  std::size_t runs_total = 0, runs_before = 0;
  for (const auto& s : scenarios) {
    if (s && !s->checks.empty()) runs_total += sim::profiles_in_checks(*s).size();
  }
  RunProgress overall(runs_total, o.quiet);
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const std::string stem = fs::path((*files)[i]).stem().string();
    if (!scenarios[i]) {
      junit_error(suites, stem, load_errors[i], 0);
      ++errors;
      continue;
    }
    const auto& s = *scenarios[i];
    if (s.checks.empty()) {
      // reported; with --require-checks a failure
      std::printf("%s: no checks%s\n", s.path.c_str(), o.require_checks ? " (FAIL: --require-checks)" : "");
      suites << "  <testsuite name=\"" << sim::xml_escape(s.name) << "\" tests=\"1\" failures=\""
             << (o.require_checks ? 1 : 0) << "\" skipped=\"" << (o.require_checks ? 0 : 1) << "\" time=\"0.000\">\n"
             << "    <testcase classname=\"trajsim." << sim::xml_escape(s.name)
             << "\" name=\"checks\" time=\"0.000\">\n"
             << (o.require_checks ? "      <failure message=\"the scenario has no checks (--require-checks)\"/>\n"
                                  : "      <skipped message=\"the scenario has no checks\"/>\n")
             << "    </testcase>\n  </testsuite>\n";
      ++unchecked;
      failed += o.require_checks;
      total += o.require_checks;
      continue;
    }
    const std::string out = o.out.empty() ? (fs::path("output") / s.name).string()
                                          : (fs::path(o.out) / s.name).string();
    const auto t0 = std::chrono::steady_clock::now();
    const auto profiles = sim::profiles_in_checks(s);
    const auto progress = [&](std::size_t done, std::size_t, const std::string& what) {
      overall.update(runs_before + done, s.name + " " + what);
    };
    auto c = sim::compare_scenario(s, profiles, out, progress, cancel, jobs);
    runs_before += profiles.size();
    if (!c && sim::interrupted(cancel)) {
      return fail_or_interrupted("check", c.error(), cancel, "finished runs stay; no JUnit file was written");
    }
    if (!c) {
      // a scenario that cannot run (an infeasible plan, a robot it does not fit): its error
      fail("check", c.error());
      junit_error(suites, s.name, c.error().message, since(t0));
      ++errors;
      continue;
    }
    const double suite_time = since(t0);
    const auto results = sim::evaluate_checks(s, *c);
    int suite_failed = 0;
    for (const auto& r : results) suite_failed += !r.passed;
    suites << "  <testsuite name=\"" << sim::xml_escape(s.name) << "\" tests=\"" << results.size() << "\" failures=\""
           << suite_failed << "\" errors=\"0\" time=\"" << seconds(suite_time) << "\">\n";
    std::printf("%s\n", s.path.c_str());
    for (const auto& r : results) {
      std::printf("  %-4s %-55s %s\n", r.passed ? "ok" : "FAIL", r.name.c_str(), r.message.c_str());
      // (the runs' time is the suite's; evaluating a check takes none worth stating)
      suites << "    <testcase classname=\"trajsim." << sim::xml_escape(s.name) << "\" name=\""
             << sim::xml_escape(r.name) << "\" time=\"0.000\">\n";
      if (!r.passed) suites << "      <failure message=\"" << sim::xml_escape(r.message) << "\"/>\n";
      suites << "      <system-out>" << sim::xml_escape(r.message) << "</system-out>\n    </testcase>\n";
    }
    suites << "  </testsuite>\n";
    failed += suite_failed;
    total += static_cast<int>(results.size());
  }
  std::ostringstream junit;
  junit << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"trajsim check\" tests=\""
        << total + errors + (o.require_checks ? 0 : unchecked) << "\" failures=\"" << failed << "\" errors=\"" << errors
        << "\" time=\"" << seconds(since(all_start)) << "\">\n"
        << suites.str() << "</testsuites>\n";
  if (!o.junit.empty()) {
    if (auto e = sim::write_file_atomic(o.junit, junit.str())) return fail("check", *e);
  }
  std::printf("%d passed, %d failed", total - failed, failed);
  if (errors > 0) std::printf(", %d scenario%s could not run", errors, errors == 1 ? "" : "s");
  if (unchecked > 0) std::printf(", %d without checks", unchecked);
  std::printf("\n");
  return errors > 0 ? 2 : failed == 0 ? 0 : 1;
}

}  // namespace

std::function<int()> add_check_command(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("check", "Run the checks: of scenarios (files or directories of *.yaml)");
  cmd->footer(
      "Runs the profiles each scenario's checks name, evaluates every check and prints a table.\n"
      "A scenario that cannot be read or run is reported on stderr and, in the JUnit file, as a\n"
      "test case with an <error>; the others still run. A scenario without checks is reported\n"
      "(skipped in JUnit; a failure with --require-checks). JUnit suites carry their runs' time.\n"
      "Exit status: 0 all checks pass, 1 a check failed, 2 bad input (a scenario that could not\n"
      "run, or bad arguments), 130 interrupted (SIGINT/SIGTERM: no JUnit file).");
  cmd->add_option("scenarios", o->inputs, "scenario files or directories")->required();
  cmd->add_option("--junit", o->junit, "write JUnit XML here (one testcase per check)");
  cmd->add_option("--out", o->out, "output root (default output/)");
  cmd->add_flag("--require-checks", o->require_checks, "a scenario without checks fails");
  cmd->add_flag("--quiet,-q", o->quiet,
                "no progress line (one over every scenario's runs, with rate and ETA; shown only on a terminal)");
  cmd->add_option("--jobs,-j", o->jobs, "a scenario's profiles run at once (default: the number of CPUs)")
      ->check(CLI::Range(1, 4096));
  return [o] { return run_check(*o); };
}

}  // namespace trajsim::cli
