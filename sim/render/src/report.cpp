#include "trajsim/render/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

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

std::string figure(const std::string& src, const std::string& caption) {
  return "<figure><a href=\"" + url(src) + "\"><img src=\"" + url(src) + "\" alt=\"" + xml_escape(caption) +
         "\"></a><figcaption>" + xml_escape(caption) + "</figcaption></figure>\n";
}

std::string video(const std::string& src, const std::string& caption) {
  return "<figure class=\"video\"><video controls muted loop preload=\"metadata\" src=\"" + url(src) +
         "\"></video><figcaption>" + xml_escape(caption) + " &middot; <a href=\"" + url(src) +
         "\">download</a></figcaption></figure>\n";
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
.grid { display: grid; grid-template-columns: repeat(auto-fill, minmax(520px, 1fr)); gap: 1em; }
figure { margin: 0; } figure img, figure video { width: 100%; height: auto; border: 1px solid #d0d7de;
        background: #fff; } figcaption { color: #57606a; font-size: 0.9em; }
.missing { color: #b3261e; font-weight: 600; }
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
  document.body.setAttribute('data-images-loaded', String(ok));
  document.body.setAttribute('data-images-total', String(imgs.length));
});
)";

// the columns' definitions, in the registry's words (trajsim metrics, docs/ARCHITECTURE.md)
std::string definitions(const std::vector<const char*>& keys) {
  std::string h = "<details class=\"definitions\"><summary>What the columns mean</summary>\n<dl>\n";
  for (const char* k : keys) {
    const ResultColumn& c = result_column(k);
    h += "<dt>" + xml_escape(c.heading) + " <code>" + xml_escape(c.key) + "</code></dt><dd>" +
         xml_escape(c.definition) + "</dd>\n";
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

  // the table; the shortest cycle (move + settling) is highlighted
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < in.runs.size(); ++i) {
    const auto& r = in.runs[i].row;
    if (r.summary.ok && r.cycle_time && (!best || *r.cycle_time < *in.runs[*best].row.cycle_time)) best = i;
  }
  const auto& columns = result_tables::report_html;
  h += "<h2>Comparison</h2>\n<table id=\"comparison\">\n<thead><tr><th>profile</th><th>ok</th>";
  for (const char* k : columns) h += "<th>" + xml_escape(result_column(k).heading) + "</th>";
  h += "</tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < in.runs.size(); ++i) {
    const auto& s = in.runs[i].row.summary;
    const char* cls = !s.ok ? " class=\"failed\"" : (best && *best == i ? " class=\"best\"" : "");
    h += std::string("<tr") + cls + "><td>" + xml_escape(s.profile) + "</td><td>" +
         (s.ok ? "yes" : "no: " + xml_escape(s.error.value_or(""))) + "</td>";
    for (const char* k : columns) h += "<td>" + html_cell(result_column(k), s) + "</td>";
    h += "</tr>\n";
  }
  h += "</tbody>\n</table>\n";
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
    for (const char* k : bound_columns) h += "<th>" + xml_escape(result_column(k).heading) + "</th>";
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

  // settling, overlaid
  if (!in.comparison_plots.empty()) {
    h += "<h2>Settling</h2>\n<div class=\"grid\">\n";
    for (const auto& p : in.comparison_plots) h += figure(p, caption_of(p));
    h += "</div>\n";
  }
  if (!in.side_by_side.empty()) {
    h += "<h2>Side by side</h2>\n<p class=\"meta\">the same move and camera on one clock; a profile that has "
         "finished holds its last recorded state</p>\n";
    h += video(in.side_by_side, "all profiles");
  }

  // each profile
  for (const auto& run : in.runs) {
    const std::string& p = run.row.summary.profile;
    h += "<h2 id=\"" + xml_escape(p) + "\">" + xml_escape(p) + "</h2>\n<div class=\"grid\">\n";
    if (!run.video.empty()) h += video(run.video, p);
    for (const auto& plot : run.plots) h += figure(plot, p + ": " + caption_of(plot));
    h += "</div>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

std::optional<Error> write_report(const std::string& path, const ReportInput& input) {
  return write_file_atomic(path, report_html(input));
}

}  // namespace trajsim::sim
