// report.html: one page per comparison, for a design review — the inputs (the scenario's
// figures and its YAML), the model's modes, the checks with pass/fail, the comparison
// table with its highlighted row explained and its columns defined, the table against the
// time-optimal bound, the Pareto plot, the settling plots overlaid per profile, the
// side-by-side video and each profile's video and plots (a path scenario's tool path among
// them). Every plot opens full size on click. The page needs nothing from the network (inline
// CSS, no external scripts); images and videos are linked by relative paths, so the output
// directory can be moved or archived as a whole, or, with `embed`, carried in the page
// itself as data: URIs (one self-contained file).
//
// A small inline script counts the images that loaded and writes
// data-images-loaded / data-images-total on <body> (and marks a broken image
// with a visible note), so a headless browser can check the page.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/records/comparison.hpp"

namespace trajsim::sim {

/// One profile in the report.
struct ReportRun {
  ComparisonRow row;               //!< its results
  std::string video;               //!< its video, relative to the report; "" when none
  std::vector<std::string> plots;  //!< its plots, relative to the report
};

/// Everything report_html shows.
struct ReportInput {
  std::string scenario;                       //!< scenario name
  std::string robot;                          //!< robot name
  std::string controller;                     //!< controller name
  double band = 1e-4;                         //!< settling band [m]
  double hold = 1.0;                          //!< hold window [s]
  std::vector<ReportRun> runs;                //!< in table order
  std::string side_by_side;                   //!< the side-by-side video, relative; "" when none
  std::vector<std::string> comparison_plots;  //!< relative
  std::string generator;                      //!< e.g. "trajsim 0.1.0, MuJoCo 2.2.2"
  /// The inputs as label and value ("controller", "computed_torque, kp 40000 1/s², kd 400 1/s").
  std::vector<std::pair<std::string, std::string>> inputs;
  std::string scenario_text;        //!< the scenario's YAML as given
  std::vector<CheckResult> checks;  //!< the scenario's checks, evaluated
  bool has_checks = false;          //!< the scenario has a checks: list (empty when none ran)
  std::string pareto_plot;          //!< relative; "" when none (path comparisons)
  /// Carry every image and video in the page as a data: URI instead of a link (one file);
  /// they are read from `base_dir`, the directory the relative paths start from.
  bool embed = false;
  std::string base_dir;
};

/// The page's HTML (UTF-8). Numbers are shown in the table's units: times
/// [s], tool distances [mm], energy [J]. With `embed`, a file that cannot be read is left
/// as its link (and the page's script marks it missing).
std::string report_html(const ReportInput& input);

/// A sweep's page (`trajsim map`: map.html or lines.html beside its plots): the title, the
/// table as its Markdown text, each plot (relative to the page, full size on click), with
/// each embedded as a data: URI when `embed` (read from `base_dir`).
std::string sweep_page_html(const std::string& title, const std::string& markdown,
                            const std::vector<std::string>& plots, bool embed = false,
                            const std::string& base_dir = "");

/// RFC 4648 base64 of `bytes` (with padding).
std::string base64(std::string_view bytes);

/// Writes report_html(input) to `path`, atomically.
[[nodiscard]] std::optional<Error> write_report(const std::string& path, const ReportInput& input);

}  // namespace trajsim::sim
