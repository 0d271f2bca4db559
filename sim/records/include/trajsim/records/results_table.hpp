// The results-row schema: one list of the columns a run contributes to every table
// (comparison.{csv,md}, sweep.{csv,md}, report.html, the move/cycle keys of comparison.json
// and sweep.json). Each column says once what it is called, its unit, how it is read off a
// run's Summary and how it is printed; the table writers only choose which columns they
// show, in which order. Adding a metric to every table is adding it to Summary
// (records/summary.*) and one entry to result_columns() (results_table.cpp).
//
// Values are SI in the Summary; `scale` converts them to the unit of the heading for the
// tables people read (Markdown, HTML: m -> mm). CSV keeps SI and 9 significant digits, and
// names each column with its unit: `key [unit]`.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trajsim/records/comparison.hpp"
#include "trajsim/records/summary.hpp"

namespace trajsim::sim {

/// One column of the results tables.
struct ResultColumn {
  const char* key;      //!< CSV header and JSON key, e.g. "settling_time"
  const char* heading;  //!< Markdown/HTML heading with its unit, e.g. "settling [s]"
  const char* unit;     //!< SI unit of the value ("s", "m", "J", "1" for ratios, "" for flags)
  /// What the value is, in one or two sentences: the one definition that docs/ARCHITECTURE.md
  /// ("Column definitions"), `trajsim metrics`, the commands' --help and report.html quote.
  const char* definition;
  /// The value in SI units; unset when the run has none (not settled, no frequency, no path).
  std::optional<double> (*value)(const Summary& s);
  const char* format = "%.4g";  //!< printf format in Markdown/HTML, applied to value * scale
  double scale = 1;             //!< table unit / SI unit (1e3: m -> mm)
  const char* missing = "—";    //!< Markdown/HTML text when the value is unset
  bool flag = false;            //!< a yes/no value: CSV "true"/"false" (value 1 or 0)
};

/// Every column, each key once: the registry the tables choose from.
const std::vector<ResultColumn>& result_columns();

/// The column with that key; an unknown key is a programmer error (std::logic_error).
const ResultColumn& result_column(std::string_view key);

/// The keys of each table, in order (after the leading profile/ok/run columns each writer adds).
namespace result_tables {
/// comparison.csv and sweep.csv
extern const std::vector<const char*> csv;
/// comparison.csv's extra columns when the runs are of a path scenario
extern const std::vector<const char*> csv_path;
/// comparison.md (and the terminal table)
extern const std::vector<const char*> comparison_markdown;
/// comparison.md's "Along the path" table
extern const std::vector<const char*> path_markdown;
/// comparison.md's "Vibration" table (runs whose hold window rings)
extern const std::vector<const char*> vibration_markdown;
/// comparison.csv's extra columns when the runs were stopped part-way (disturbances.stop)
extern const std::vector<const char*> csv_stop;
/// comparison.md's "Stop" table
extern const std::vector<const char*> stop_markdown;
/// sweep.md (both sweep commands)
extern const std::vector<const char*> sweep_markdown;
/// report.html's comparison table
extern const std::vector<const char*> report_html;
/// the hold window's figures, whose definitions run's and compare's --help print
extern const std::vector<const char*> hold_window;
/// comparison.md's and report.html's table against the time-optimal bound (after the two ratios)
extern const std::vector<const char*> bound;
}  // namespace result_tables

/// The profile a path comparison measures the others against: the time-optimal motion along
/// the cubic spline's path within the limits (planners::plan_topp).
inline constexpr const char* kTimeOptimalProfile = "topp";

/// The comparison's kTimeOptimalProfile row when that run succeeded, else nullptr.
const ComparisonRow* time_optimal_row(const Comparison& c);

/// value / bound as "1.439x" (4 significant digits); "—" when either is unset or the bound is
/// not positive.
std::string ratio_cell(std::optional<double> value, std::optional<double> bound);

/// A CSV field: the value with 9 significant digits ("" when unset; a flag as true/false).
std::string csv_cell(const ResultColumn& c, const Summary& s);

/// A Markdown cell: format(value * scale), or `missing`.
std::string markdown_cell(const ResultColumn& c, const Summary& s);

/// An HTML cell's text: as Markdown, with a non-finite value or an unset one as "&ndash;"
/// (or the column's own `missing` text when it is not the dash).
std::string html_cell(const ResultColumn& c, const Summary& s);

/// A column's heading as plain text: the Markdown escapes (`\|`) dropped, for the terminal and HTML.
std::string plain_heading(const ResultColumn& c);

/// A column's CSV header field: its key and its SI unit, `settling_time [s]` (a flag's, with no
/// unit, the key alone).
std::string csv_name(const ResultColumn& c);

/// The CSV header fields of `keys` (csv_name), comma-separated, each preceded by a comma.
std::string csv_header(const std::vector<const char*>& keys);

/// The CSV fields of one run for `keys`, each preceded by a comma.
std::string csv_fields(const std::vector<const char*>& keys, const Summary& s);

/// The Markdown heading cells of `keys` (" a | b |") and the matching alignment row ("---:|").
std::string markdown_header(const std::vector<const char*>& keys);
std::string markdown_rule(const std::vector<const char*>& keys);

/// The Markdown cells of one run for `keys` (" x | y |").
std::string markdown_fields(const std::vector<const char*>& keys, const Summary& s);

/// The definitions of `keys` (every column when empty) as plain text: for each, its CSV name
/// and its table heading on one line, then the definition wrapped at `width` columns and
/// indented by four (what `trajsim metrics` and the commands' --help print).
std::string definitions_text(const std::vector<const char*>& keys = {}, std::size_t width = 92);

/// Every column's definition as a Markdown table, `| key | heading | unit | definition |`
/// (docs/ARCHITECTURE.md "Column definitions" is this table; a test holds the two equal).
std::string definitions_markdown();

/// The move time plus the settling time [s]; unset when the run did not settle.
std::optional<double> cycle_time(const Summary& s);

}  // namespace trajsim::sim
