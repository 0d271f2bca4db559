// The results-row schema: one registry of columns, cells formatted as documented, every
// table's keys in the registry.
#include "trajsim/records/results_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace trajsim::sim {
namespace {

// a run by hand: T = 1.25 s, settled 0.0625 s after T (cycle 1.3125 s), 0.5 mm overshoot
Summary run() {
  Summary s;
  s.profile = "scurve";
  s.ok = true;
  s.duration = 1.25;
  s.settling.settled = true;
  s.settling.time = 0.0625;
  s.settling.overshoot = 5e-4;
  s.settling.residual_pp = 2.5e-4;
  s.tracking.tool_max = 1.5e-3;
  s.tracking.joint_max = {0.002, 0.004, 0.001};
  s.torque.peak_fraction = {0.25, 0.75};
  s.torque.energy = 12.5;
  return s;
}

TEST(ResultsTableTest, EveryKeyOnceAndEveryTableFromTheRegistry) {
  std::set<std::string> keys;
  for (const auto& c : result_columns()) EXPECT_TRUE(keys.insert(c.key).second) << c.key << " twice";
  for (const auto* table : {&result_tables::csv, &result_tables::csv_path, &result_tables::comparison_markdown,
                            &result_tables::path_markdown, &result_tables::vibration_markdown,
                            &result_tables::sweep_markdown, &result_tables::report_html, &result_tables::bound}) {
    EXPECT_FALSE(table->empty());
    for (const char* k : *table) EXPECT_EQ(keys.count(k), 1u) << k;
  }
  EXPECT_THROW(result_column("no_such_metric"), std::logic_error);
}

TEST(ResultsTableTest, TheTimeOptimalRowAndTheRatiosToIt) {
  Comparison c;
  c.rows.resize(3);
  c.rows[0].summary.profile = "bspline5";
  c.rows[0].summary.ok = true;
  c.rows[1].summary.profile = "topp";
  c.rows[1].summary.ok = false;  // a failed topp is no bound
  EXPECT_EQ(time_optimal_row(c), nullptr);
  c.rows[1].summary.ok = true;
  EXPECT_EQ(time_optimal_row(c), &c.rows[1]);
  EXPECT_EQ(ratio_cell(3.4675, 2.4099), "1.439x");
  EXPECT_EQ(ratio_cell(2.4099, 2.4099), "1x");
  EXPECT_EQ(ratio_cell(std::nullopt, 2.0), "—");  // not settled: no cycle
  EXPECT_EQ(ratio_cell(1.0, std::nullopt), "—");
  EXPECT_EQ(ratio_cell(1.0, 0.0), "—");
}

TEST(ResultsTableTest, CellsAreFormattedAsDocumented) {
  const Summary s = run();
  // CSV: SI, 9 significant digits; flags true/false; unset empty
  EXPECT_EQ(csv_cell(result_column("move_time"), s), "1.25");
  EXPECT_EQ(csv_cell(result_column("cycle_time"), s), "1.3125");
  EXPECT_EQ(csv_cell(result_column("settled"), s), "true");
  EXPECT_EQ(csv_cell(result_column("overshoot"), s), "0.0005");
  EXPECT_EQ(csv_cell(result_column("frequency"), s), "");
  EXPECT_EQ(csv_cell(result_column("peak_fraction_max"), s), "0.75");
  // Markdown: the heading's unit (mm = 1e3 m), its format, its missing text
  EXPECT_EQ(markdown_cell(result_column("move_time"), s), "1.2500");
  EXPECT_EQ(markdown_cell(result_column("overshoot"), s), "0.5");
  EXPECT_EQ(markdown_cell(result_column("joint_max"), s), "4");  // max over joints, mrad
  EXPECT_EQ(markdown_cell(result_column("frequency"), s), "—");
  EXPECT_EQ(markdown_cell(result_column("peak_fraction_max"), s), "0.75");
  // HTML: the dash as an entity, a non-finite value as a dash too
  EXPECT_EQ(html_cell(result_column("frequency"), s), "&ndash;");
  Summary nan = s;
  nan.torque.energy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(html_cell(result_column("energy"), nan), "&ndash;");
  EXPECT_EQ(markdown_cell(result_column("energy"), nan), "nan");
  // not settled: no settling or cycle time, each table's words for it
  Summary open = s;
  open.settling.settled = false;
  open.settling.time.reset();
  EXPECT_FALSE(cycle_time(open).has_value());
  EXPECT_EQ(markdown_cell(result_column("settling_time"), open), "not settled");
  EXPECT_EQ(html_cell(result_column("settling_time"), open), "not settled");
  EXPECT_EQ(markdown_cell(result_column("cycle_time"), open), "—");
  EXPECT_EQ(csv_cell(result_column("settled"), open), "false");
}

TEST(ResultsTableTest, RowsAndHeadersJoinTheCells) {
  const Summary s = run();
  const std::vector<const char*> keys = {"move_time", "settling_time", "energy"};
  EXPECT_EQ(csv_header(keys), ",move_time [s],settling_time [s],energy [J]");
  EXPECT_EQ(csv_fields(keys, s), ",1.25,0.0625,12.5");
  EXPECT_EQ(markdown_header(keys), " move [s] | settling [s] | energy [J] |");
  EXPECT_EQ(markdown_rule(keys), "---:|---:|---:|");
  EXPECT_EQ(markdown_fields(keys, s), " 1.2500 | 0.0625 | 12.5 |");
  // path columns of a run without the path groups: empty in CSV, a dash in Markdown
  EXPECT_EQ(csv_fields(result_tables::csv_path, s), ",,,,,,,");
  EXPECT_EQ(markdown_cell(result_column("path_max_deviation"), s), "—");
}

}  // namespace
}  // namespace trajsim::sim
