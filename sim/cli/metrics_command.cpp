#include "metrics_command.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "trajsim/records/results_table.hpp"

namespace trajsim::cli {
namespace {

struct MetricsOptions {
  std::vector<std::string> keys;
  bool markdown = false;
};

int run_metrics(const MetricsOptions& o) {
  if (o.markdown) {
    std::fputs(sim::definitions_markdown().c_str(), stdout);
    return 0;
  }
  std::vector<const char*> keys;
  for (const std::string& k : o.keys) {
    const char* found = nullptr;
    for (const auto& c : sim::result_columns()) {
      if (k == c.key || k == sim::csv_name(c)) found = c.key;
    }
    if (!found) {
      std::string known;
      for (const auto& c : sim::result_columns()) {
        known += known.empty() ? "" : ", ";
        known += c.key;
      }
      return fail("metrics", Error{"no metric '" + k + "' (the metrics: " + known + ")"});
    }
    keys.push_back(found);
  }
  std::fputs(sim::definitions_text(keys).c_str(), stdout);
  return 0;
}

}  // namespace

std::function<int()> add_metrics_command(CLI::App& app) {
  auto o = std::make_shared<MetricsOptions>();
  CLI::App* m = app.add_subcommand("metrics", "Define the columns of the result tables (every one, or those named)");
  m->footer(
      "Each column of comparison.{csv,md}, sweep.{csv,md} and report.html: its CSV name with its SI\n"
      "unit, its heading in the Markdown and HTML tables, and its definition. d is the tool's\n"
      "deviation from its target (the plant's tool at rest at the goal), T the move's end, the hold\n"
      "window [T, T + hold]. docs/ARCHITECTURE.md \"Column definitions\" is the same text.");
  m->add_option("key", o->keys, "a column's key (settling_time) or CSV name (\"settling_time [s]\")");
  m->add_flag("--markdown", o->markdown, "print every definition as the Markdown table of the docs");
  return [o] { return run_metrics(*o); };
}

}  // namespace trajsim::cli
