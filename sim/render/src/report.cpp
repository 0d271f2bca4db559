#include "trajsim/render/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/records/results_table.hpp"
#include "trajsim/io/xml_escape.hpp"

namespace trajsim::sim {
namespace {

// a relative path as a URL: segments percent-encoded, '/' kept
std::string url(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return xml_escape(out);
}

// where a file's bytes come from in the page: its relative link, or (embedded) a data: URI
struct Links {
  bool embed = false;
  std::string base_dir;
  std::string operator()(const std::string& path) const {
    if (!embed) return url(path);
    std::ifstream in(std::filesystem::path(base_dir) / path, std::ios::binary);
    if (!in) return url(path);  // left as a link: the page's script marks it missing
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string ext = std::filesystem::path(path).extension().string();
    const char* mime = ext == ".png" ? "image/png" : ext == ".mp4" ? "video/mp4" : "application/octet-stream";
    return std::string("data:") + mime + ";base64," + base64(bytes.str());
  }
};

// a plot, full size on click (a new tab: the data: URI of an embedded one opens there too)
std::string figure(const Links& link, const std::string& src, const std::string& caption) {
  const std::string target = link(src);
  return "<figure><a href=\"" + target + "\" target=\"_blank\"><img src=\"" + target + "\" alt=\"" +
         xml_escape(caption) + "\" title=\"click: full size\"></a><figcaption>" + xml_escape(caption) +
         "</figcaption></figure>\n";
}

std::string video(const Links& link, const std::string& src, const std::string& caption) {
  const std::string target = link(src);
  return "<figure class=\"video\"><video controls muted loop preload=\"metadata\" src=\"" + target +
         "\"></video><figcaption>" + xml_escape(caption) +
         (link.embed ? "" : " &middot; <a href=\"" + target + "\">download</a>") + "</figcaption></figure>\n";
}

// a list of numbers as text, a dash for none
std::string numbers(const std::vector<double>& v, const char* format = "%.4g") {
  return v.empty() ? "&ndash;" : format_list(v, format);
}

// the model group of a summary: springs, natural frequencies, closed-loop modes
std::string model_section(const std::optional<ModelSummary>& model) {
  std::string h = "<h2 id=\"model\">Model</h2>\n";
  if (!model) return h + "<p class=\"meta\">the runs' summaries carry no model group</p>\n";
  if (model->passive_joints.empty()) {
    return h +
           "<p>Rigid: no passive joint, so no structural mode; the residual vibration is the closed loop's "
           "own (the controller against the rigid-body dynamics).</p>\n";
  }
  h += "<table class=\"inputs\"><thead><tr><th>passive joint</th><th>stiffness</th><th>damping</th>"
       "<th>static deflection at the goal</th></tr></thead><tbody>\n";
  for (std::size_t i = 0; i < model->passive_joints.size(); ++i) {
    h += "<tr><td>" + xml_escape(model->passive_joints[i]) + "</td><td>" +
         format_value("%.6g", i < model->stiffness.size() ? model->stiffness[i] : NAN) + "</td><td>" +
         format_value("%.6g", i < model->damping.size() ? model->damping[i] : NAN) + "</td><td>" +
         format_value("%.4g", i < model->static_deflection.size() ? model->static_deflection[i] : NAN) + "</td></tr>\n";
  }
  h += "</tbody></table>\n<p class=\"meta\">units: N&middot;m/rad (N/m), N&middot;m&middot;s/rad (N&middot;s/m), "
       "rad (m)</p>\n<table class=\"inputs\"><tbody>\n";
  h += "<tr><td>natural frequencies, motors locked, at the goal [Hz]</td><td>" + numbers(model->natural_frequencies) +
       "</td></tr>\n";
  h += "<tr><td>the same at the start [Hz]</td><td>" + numbers(model->natural_frequencies_start) + "</td></tr>\n";
  h += "<tr><td>motors free, at the goal [Hz]</td><td>" + numbers(model->natural_frequencies_free) + "</td></tr>\n";
  h += "</tbody></table>\n";
  if (model->closed_loop) {
    const ModeTable& g = model->closed_loop->goal;
    h += "<p>Closed-loop modes at the goal (the robot and its controller linearized about rest):</p>\n"
         "<table class=\"inputs\"><thead><tr><th>damped frequency [Hz]</th><th>natural frequency [Hz]</th>"
         "<th>damping ratio</th><th>tool gain [m/rad]</th></tr></thead><tbody>\n";
    for (std::size_t i = 0; i < g.frequency.size(); ++i) {
      h += "<tr><td>" + format_value("%.4g", g.frequency[i]) + "</td><td>" +
           format_value("%.4g", i < g.natural_frequency.size() ? g.natural_frequency[i] : NAN) + "</td><td>" +
           format_value("%.3g", i < g.damping_ratio.size() ? g.damping_ratio[i] : NAN) + "</td><td>" +
           format_value("%.3g", i < g.tool_gain.size() ? g.tool_gain[i] : NAN) + "</td></tr>\n";
    }
    h += "</tbody></table>\n";
  }
  return h;
}

// a plot's caption: its file name without the extension
std::string caption_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

constexpr const char* kStyle = R"(
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2em auto; max-width: 1400px;
       padding: 0 1.5em; color: #1d232a; background: #fafbfc; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { margin-top: 2em; border-bottom: 1px solid #d0d7de; }
.meta { color: #57606a; }
table { border-collapse: collapse; margin: 1em 0; font-variant-numeric: tabular-nums; }
th, td { padding: 0.35em 0.7em; border-bottom: 1px solid #d0d7de; text-align: right; }
th { background: #eef1f4; } td:first-child, th:first-child { text-align: left; }
tr.best td { font-weight: 600; background: #e6f4ea; } tr.failed td { color: #b3261e; }
.grid { display: grid; grid-template-columns: minmax(0, 1fr); gap: 1.5em; }
figure img { max-width: 1200px; } figure video { max-width: 1280px; }
figure { margin: 0; } figure img, figure video { width: 100%; height: auto; border: 1px solid #d0d7de;
        background: #fff; } figcaption { color: #57606a; font-size: 0.9em; }
.missing { color: #b3261e; font-weight: 600; }
table.inputs td, table.inputs th { text-align: left; } tr.fail td { color: #b3261e; font-weight: 600; }
pre { white-space: pre-wrap; background: #f0f2f5; padding: 0.8em; border: 1px solid #d0d7de; font-size: 0.85em; }
th { font-size: 0.9em; } table#comparison td, table#bound td { white-space: nowrap; }
table#comparison, table#bound { font-size: 0.9em; } table#comparison th, table#comparison td { padding: 0.3em 0.45em; }
.wide { overflow-x: auto; max-width: 100%; }
table.inputs td { overflow-wrap: anywhere; }
.definitions dt { font-weight: 600; margin-top: 0.4em; } .definitions dd { margin: 0 0 0 1.5em; color: #3d444d; }
)";

constexpr const char* kScript = R"(
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; ++i) {
    var im = imgs[i];
    if (im.complete && im.naturalWidth > 0) { ++ok; continue; }
    var note = document.createElement('p');
    note.className = 'missing';
    note.textContent = 'image not found: ' + im.getAttribute('src');
    im.parentNode.insertBefore(note, im.nextSibling);
  }
  var page = document.scrollingElement || document.documentElement;
  document.body.setAttribute('data-horizontal-overflow', String(page.scrollWidth - page.clientWidth));
  document.body.setAttribute('data-images-loaded', String(ok));
  document.body.setAttribute('data-images-total', String(imgs.length));
});
)";

// a column's heading as HTML
std::string heading(const char* key) { return xml_escape(plain_heading(result_column(key))); }

// the columns' definitions, in the registry's words (trajsim metrics, docs/ARCHITECTURE.md)
std::string definitions(const std::vector<const char*>& keys) {
  std::string h = "<details class=\"definitions\"><summary>What the columns mean</summary>\n<dl>\n";
  for (const char* k : keys) {
    const ResultColumn& c = result_column(k);
    h += "<dt>" + heading(k) + " <code>" + xml_escape(c.key) + "</code></dt><dd>" + xml_escape(c.definition) +
         "</dd>\n";
  }
  return h + "</dl>\n</details>\n";
}

}  // namespace

std::string report_html(const ReportInput& in) {
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<title>" + xml_escape(in.scenario) + " &middot; trajsim comparison</title>\n";
  h += "<style>" + std::string(kStyle) + "</style>\n<script>" + kScript + "</script>\n</head>\n<body>\n";
  h += "<h1>" + xml_escape(in.scenario) + "</h1>\n<p class=\"meta\">robot " + xml_escape(in.robot) +
       " &middot; controller " + xml_escape(in.controller) + " &middot; settling band " +
       format_value("%.4g", 1e3 * in.band) + " mm &middot; hold " + format_value("%.4g", in.hold) + " s" +
       (in.generator.empty() ? "" : " &middot; " + xml_escape(in.generator)) + "</p>\n";

  const Links link{in.embed, in.base_dir};
  h += "<nav class=\"meta\"><a href=\"#inputs\">inputs</a> &middot; <a href=\"#model\">model</a> &middot; "
       "<a href=\"#checks\">checks</a> &middot; <a href=\"#comparison-table\">comparison</a>";
  for (const auto& run : in.runs)
    h += " &middot; <a href=\"#" + url(run.row.summary.profile) + "\">" + xml_escape(run.row.summary.profile) + "</a>";
  h += "</nav>\n";

  // the inputs: the figures, then the scenario as given
  h += "<h2 id=\"inputs\">Inputs</h2>\n<table class=\"inputs\"><tbody>\n";
  for (const auto& [label, value] : in.inputs) {
    h += "<tr><td>" + xml_escape(label) + "</td><td>" + xml_escape(value) + "</td></tr>\n";
  }
  h += "</tbody></table>\n";
  if (!in.scenario_text.empty()) {
    h += "<details><summary>the scenario file as given</summary>\n<pre>" + xml_escape(in.scenario_text) +
         "</pre></details>\n";
  }

  // the model's modes (the robot is the same in every run)
  h += model_section(in.runs.empty() ? std::optional<ModelSummary>() : in.runs.front().row.summary.model);

  // the checks
  h += "<h2 id=\"checks\">Checks</h2>\n";
  if (!in.has_checks) {
    h += "<p class=\"meta\">The scenario has no <code>checks:</code>; add some to make this comparison a test "
         "(trajsim check).</p>\n";
  } else {
    std::size_t passed = 0;
    for (const auto& c : in.checks) passed += c.passed;
    h += "<p>" + std::to_string(passed) + " passed, " + std::to_string(in.checks.size() - passed) +
         " failed.</p>\n<table id=\"checks-table\" class=\"inputs\"><thead><tr><th>check</th><th>result</th>"
         "<th>measured</th></tr></thead><tbody>\n";
    for (const auto& c : in.checks) {
      h += std::string("<tr class=\"") + (c.passed ? "pass" : "fail") + "\"><td><code>" + xml_escape(c.name) +
           "</code></td><td>" + (c.passed ? "pass" : "FAIL") + "</td><td>" + xml_escape(c.message) + "</td></tr>\n";
    }
    h += "</tbody></table>\n";
  }

  // the table; the shortest cycle (move + settling) is highlighted
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < in.runs.size(); ++i) {
    const auto& r = in.runs[i].row;
    if (r.summary.ok && r.cycle_time && (!best || *r.cycle_time < *in.runs[*best].row.cycle_time)) best = i;
  }
  const auto& columns = result_tables::report_html;
  h +=
      "<h2 id=\"comparison-table\">Comparison</h2>\n<div class=\"wide\"><table id=\"comparison\">\n<thead><tr><th>profile</th><th>ok</th>";
  for (const char* k : columns) h += "<th>" + heading(k) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < in.runs.size(); ++i) {
    const auto& s = in.runs[i].row.summary;
    const char* cls = !s.ok ? " class=\"failed\"" : (best && *best == i ? " class=\"best\"" : "");
    h += std::string("<tr") + cls + "><td>" + xml_escape(s.profile) + "</td><td>" +
         (s.ok ? "yes" : "no: " + xml_escape(s.error.value_or(""))) + "</td>";
    for (const char* k : columns) h += "<td>" + html_cell(result_column(k), s) + "</td>";
    h += "</tr>\n";
  }
  h += "</tbody>\n</table></div>\n";
  if (best) {
    h += "<p class=\"meta\">The highlighted row (" + xml_escape(in.runs[*best].row.summary.profile) +
         ") has the shortest cycle (move + settling) of the runs that completed and settled.</p>\n";
  }
  h += definitions(columns);

  // against the time-optimal bound (a path comparison with a topp run)
  Comparison rows;
  for (const auto& run : in.runs) rows.rows.push_back(run.row);
  if (const ComparisonRow* bound = time_optimal_row(rows)) {
    const auto& bound_columns = result_tables::bound;
    h += "<h2>Against the time-optimal bound</h2>\n<p class=\"meta\">" + std::string(kTimeOptimalProfile) +
         ": the fastest motion along the cubic spline's path within the limits (vmax, amax, torque; no jerk "
         "limit); each profile's move and cycle as multiples of its</p>\n<table id=\"bound\">\n<thead><tr><th>"
         "profile</th><th>move / " +
         kTimeOptimalProfile + "</th><th>cycle / " + kTimeOptimalProfile + "</th>";
    for (const char* k : bound_columns) h += "<th>" + heading(k) + "</th>";
    h += "</tr></thead>\n<tbody>\n";
    for (const auto& r : rows.rows) {
      if (!r.summary.ok) continue;
      h += "<tr><td>" + xml_escape(r.summary.profile) + "</td><td>" + ratio_cell(r.move_time, bound->move_time) +
           "</td><td>" + ratio_cell(r.cycle_time, bound->cycle_time) + "</td>";
      for (const char* k : bound_columns) h += "<td>" + html_cell(result_column(k), r.summary) + "</td>";
      h += "</tr>\n";
    }
    h += "</tbody>\n</table>\n";
  }

  // the Pareto front of the bspline5 optimum
  if (!in.pareto_plot.empty()) {
    h += "<h2>Pareto: execution time against jerk</h2>\n<p class=\"meta\">the bspline5 optimum for each jerk "
         "weight W_J (pareto.csv, pareto.md)</p>\n<div class=\"grid\">\n" +
         figure(link, in.pareto_plot, "pareto") + "</div>\n";
  }

  // settling, overlaid
  if (!in.comparison_plots.empty()) {
    h += "<h2>Settling</h2>\n<div class=\"grid\">\n";
    for (const auto& p : in.comparison_plots) h += figure(link, p, caption_of(p));
    h += "</div>\n";
  }
  if (!in.side_by_side.empty()) {
    h += "<h2>Side by side</h2>\n<p class=\"meta\">the same move and camera on one clock; a profile that has "
         "finished holds its last recorded state</p>\n";
    h += video(link, in.side_by_side, "all profiles");
  }

  // each profile
  for (const auto& run : in.runs) {
    const std::string& p = run.row.summary.profile;
    h += "<h2 id=\"" + xml_escape(p) + "\">" + xml_escape(p) + "</h2>\n<div class=\"grid\">\n";
    if (!run.video.empty()) h += video(link, run.video, p);
    for (const auto& plot : run.plots) h += figure(link, plot, p + ": " + caption_of(plot));
    h += "</div>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

std::string sweep_page_html(const std::string& title, const std::string& markdown,
                            const std::vector<std::string>& plots, bool embed, const std::string& base_dir) {
  const Links link{embed, base_dir};
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + xml_escape(title) +
                  " &middot; trajsim sweep</title>\n<style>" + std::string(kStyle) + "</style>\n<script>" + kScript +
                  "</script>\n</head>\n<body>\n<h1>" + xml_escape(title) + "</h1>\n";
  h += "<div class=\"grid\">\n";
  for (const auto& p : plots) h += figure(link, p, caption_of(p));
  h += "</div>\n<h2>The table</h2>\n<pre>" + xml_escape(markdown) + "</pre>\n</body>\n</html>\n";
  return h;
}

std::string base64(std::string_view bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += alphabet[(v >> k) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? alphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::optional<Error> write_report(const std::string& path, const ReportInput& input) {
  return write_file_atomic(path, report_html(input));
}

}  // namespace trajsim::sim
