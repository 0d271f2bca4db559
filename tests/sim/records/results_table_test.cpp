// The results-row schema: one registry of columns, cells formatted as documented, every
// table's keys in the registry.
#include "trajsim/records/results_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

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

TEST(ResultsTableTest, EveryColumnIsDefinedInASentence) {
  for (const auto& c : result_columns()) {
    const std::string d = c.definition;
    EXPECT_GE(d.size(), 20u) << c.key;
    EXPECT_TRUE(std::isupper(static_cast<unsigned char>(d[0])) || d.rfind(c.key, 0) == 0 ||
                d.rfind("move_time", 0) == 0)
        << c.key << ": " << d;
    EXPECT_EQ(d.back(), '.') << c.key;
    EXPECT_EQ(d.find('\n'), std::string::npos) << c.key;
  }
  // the text form: the CSV name and the heading, then the definition wrapped at the width
  const std::string t = definitions_text({"overshoot", "arrival"}, 60);
  EXPECT_EQ(t.rfind("overshoot [m]   (tables: overshoot [mm])\n    How far the tool passes", 0), 0u) << t;
  EXPECT_NE(t.find("\narrival [s]   (tables: arrival [s])\n"), std::string::npos) << t;
  std::size_t start = 0;
  for (std::size_t end = t.find('\n'); end != std::string::npos; start = end + 1, end = t.find('\n', start)) {
    EXPECT_LE(end - start, 60u) << t.substr(start, end - start);
  }
  // words are kept whole: unwrapped, the text is the definition
  std::string joined;
  for (std::size_t p = t.find("\n    ") + 5; p < t.find("\narrival"); ++p) {
    if (t.compare(p, 5, "\n    ") == 0) {
      joined += ' ';
      p += 4;
    } else {
      joined += t[p];
    }
  }
  EXPECT_EQ(joined, result_column("overshoot").definition);
  // the Markdown table: one row per column, | escaped inside a cell
  const std::string md = definitions_markdown();
  EXPECT_EQ(static_cast<std::size_t>(std::count(md.begin(), md.end(), '\n')), result_columns().size() + 2);
  EXPECT_NE(md.find("| `joint_max` | joint max err [mrad] | rad | Largest \\|q_ref - q\\| over"), std::string::npos)
      << md;
}

// peak torque and joint error in one unit: the revolute joints only, when the summary says
TEST(ResultsTableTest, JointMaximaAreTakenOverTheRevoluteJoints) {
  Summary s = run();
  s.tracking.joint_max = {0.002, 0.004, 0.009};            // the third a lift in m
  s.torque.peak = {10, 20, 300};                           // its force in N
  EXPECT_EQ(*result_column("joint_max").value(s), 0.009);  // no joint units: all of them
  s.joints = JointsSummary{{"a", "b", "lift"}, {"rad", "rad", "m"}};
  EXPECT_EQ(*result_column("joint_max").value(s), 0.004);
  EXPECT_EQ(*result_column("peak_torque").value(s), 20);
  s.joints->units = {"m", "m", "m"};
  EXPECT_FALSE(result_column("joint_max").value(s).has_value());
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
