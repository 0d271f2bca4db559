#include "trajsim/render/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>

#include "trajsim/io/subprocess.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/metrics/vibration.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// floor of the log-scale deviation plots [mm]: a deviation of exactly 0 has no logarithm
constexpr double kLogFloorMm = 1e-6;
// series colours, one per profile (matplotlib's tab10: distinct on white and in print)
constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr const char* kReferenceColour = "#2ca02c";
// every script: a fixed left margin so stacked panels share their time axis; %g tick labels;
// the legend in one row above each panel's frame, where it covers no trace
constexpr const char* kPreamble =
    "set encoding utf8\nset grid\nset key horizontal tmargin right font ',9' samplen 2\nset lmargin 12\n"
    "set format y '%g'\n";
constexpr const char* kMeasuredColour = "#d95f02";

// a gnuplot double-quoted string
std::string dq(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string num(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// the rows plotted: every stride-th and the last
std::vector<std::size_t> decimated(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> rows;
  if (n == 0) return rows;
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / std::max<std::size_t>(1, max_points));
  for (std::size_t i = 0; i < n; i += stride) rows.push_back(i);
  if (rows.back() != n - 1) rows.push_back(n - 1);
  return rows;
}

// central differences of y(t) (one-sided at the ends)
std::vector<double> derivative(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = y.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
    const double dt = t[b] - t[a];
    d[i] = dt > 0 ? (y[b] - y[a]) / dt : 0.0;
  }
  return d;
}

std::vector<double> column(const Table<double>& table, std::size_t col) {
  std::vector<double> v(table.rows);
  for (std::size_t r = 0; r < table.rows; ++r) v[r] = table(r, col);
  return v;
}

// the range [lo, hi] of the values, and its span
std::pair<double, double> value_range(std::initializer_list<const std::vector<double>*> vs) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* v : vs) {
    for (double x : *v) {
      if (!std::isfinite(x)) continue;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  return {lo, hi};
}

// [lo, hi] padded by a quarter of its span on each side (1.5x the span), the span first
// widened about its middle to at least `least` (so a signal at rounding-noise level, 1e-9 on a
// joint that hardly moves, is drawn flat at the scale of the others rather than blown up)
std::pair<double, double> padded_range(std::pair<double, double> r, double least) {
  auto [lo, hi] = r;
  if (!(lo <= hi)) return {-1, 1};
  if (hi - lo < least) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * least;
    hi = mid + 0.5 * least;
  }
  const double span = hi - lo;
  const double pad = span > 0 ? 0.25 * span : std::max(1e-9, 0.25 * std::abs(hi));
  return {lo - pad, hi + pad};
}

// tool deviation |tool - tool_ref| [mm] per sample
std::vector<double> tool_deviation_mm(const RunData& run) {
  std::vector<double> d(run.rows());
  for (std::size_t r = 0; r < run.rows(); ++r) {
    double s = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const double e = run.tool(r, c) - run.tool_ref(r, c);
      s += e * e;
    }
    d[r] = 1e3 * std::sqrt(s);
  }
  return d;
}

// runs a gnuplot script whose outputs are the temporary names of `outputs`, then renames them
std::optional<Error> run_gnuplot(const std::string& script, std::vector<AtomicPath>& outputs) {
  auto gp = detail::Subprocess::start({"gnuplot"});
  if (!gp) return gp.error();
  if (auto e = (*gp)->write(script)) {
    auto why = (*gp)->finish();
    return why ? *why : *e;
  }
  if (auto e = (*gp)->finish()) return e;
  for (auto& out : outputs) {
    if (!fs::exists(out.temp_path())) return Error{out.final_path() + ": gnuplot wrote no image"};
    if (auto e = out.commit()) return e;
  }
  return std::nullopt;
}

std::string terminal(const PlotOptions& o, int rows) {
  return "set terminal pngcairo noenhanced size " + std::to_string(o.width) + "," +
         std::to_string(rows * o.panel_height + 60) + " font 'Sans,10'\n";
}

std::optional<Error> make_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error{dir + ": cannot create the plot directory (" + ec.message() + ")"};
  return std::nullopt;
}

}  // namespace

Result<std::vector<std::string>> write_run_plots(const RunData& run, const PlotInfo& info, const std::string& dir,
                                                 const PlotOptions& options) {
  const std::size_t n = run.rows();
  const std::size_t joints = run.q.cols;
  if (n < 2 || joints == 0) return Error{dir + ": nothing to plot (" + std::to_string(n) + " samples)"};
  if (auto e = make_dir(dir)) return *e;
  const auto name = [&](std::size_t j) {
    return j < info.joint_names.size() ? info.joint_names[j] : "joint " + std::to_string(j);
  };
  const auto prismatic = [&](std::size_t j) { return j < info.prismatic.size() && info.prismatic[j]; };

  // per joint: q_ref q qd_ref qd qdd_ref qdd qddd_ref qddd error torque (10 columns after t)
  constexpr std::size_t kCols = 10;
  std::vector<std::vector<double>> cols(joints * kCols);
  // per quantity (q, qd, qdd, jerk) and joint: the y range drawn
  std::vector<std::pair<double, double>> ranges[4];
  for (std::size_t j = 0; j < joints; ++j) {
    auto* c = &cols[j * kCols];
    c[0] = column(run.q_ref, j);
    c[1] = column(run.q, j);
    c[2] = column(run.qd_ref, j);
    c[3] = column(run.qd, j);
    c[4] = column(run.qdd_ref, j);
    c[5] = derivative(run.time, c[3]);
    c[6] = column(run.qddd_ref, j);
    c[7] = derivative(run.time, c[5]);
    c[8].resize(n);
    for (std::size_t r = 0; r < n; ++r) c[8][r] = 1e3 * (c[0][r] - c[1][r]);
    c[9] = j < run.torque.cols ? column(run.torque, j) : std::vector<double>(n, NAN);
  }
  // q and qd: the reference and the measured; qdd and jerk: the reference only (the measured are
  // finite differences, clipped to it); each at least 1e-3 of the largest reference span of
  // that quantity over the joints
  for (int qt = 0; qt < 4; ++qt) {
    double widest = 0;
    for (std::size_t j = 0; j < joints; ++j) {
      const auto r = value_range({&cols[j * kCols + 2 * qt]});
      if (r.first <= r.second) widest = std::max(widest, r.second - r.first);
    }
    for (std::size_t j = 0; j < joints; ++j) {
      const auto* ref = &cols[j * kCols + 2 * qt];
      const auto r = qt < 2 ? value_range({ref, &cols[j * kCols + 2 * qt + 1]}) : value_range({ref});
      ranges[qt].push_back(padded_range(r, 1e-3 * widest));
    }
  }
  const auto dev = tool_deviation_mm(run);
  const double T = info.move_duration;
  const double band_mm = 1e3 * info.band;

  // time axes end where the recording does
  const std::string time_axis = "set xrange [" + num(run.time.front()) + ":" + num(run.time.back()) + "]\n";
  std::string script = std::string(kPreamble) + "set xlabel 't [s]'\n" + time_axis;
  // the recording, decimated, as one datablock
  script += "$run << EOD\n";
  for (std::size_t r : decimated(n, options.max_points)) {
    script += num(run.time[r]);
    for (const auto& c : cols) {
      script += ' ';
      script += num(c[r]);
    }
    script += "\n";
  }
  script += "EOD\n$hold << EOD\n";
  {
    std::vector<std::size_t> hold_rows;
    for (std::size_t r = 0; r < n; ++r) {
      if (run.time[r] >= T) hold_rows.push_back(r);
    }
    std::vector<std::size_t> picked = decimated(hold_rows.size(), options.max_points);
    for (std::size_t k : picked) {
      const std::size_t r = hold_rows[k];
      script += num(run.time[r] - T) + " " + num(dev[r]) + " " + num(std::max(dev[r], kLogFloorMm)) + "\n";
    }
    if (picked.empty()) script += "0 NaN NaN\n";
  }
  script += "EOD\n";
  // a compliant robot's springs: t, each deflection [mrad or mm], each joint's link side [rad or m]
  // (q + sign * deflection of the spring in series, NaN without one)
  const std::size_t springs = run.deflection.rows == n ? run.deflection.cols : 0;
  const auto series = [&](std::size_t j) -> std::pair<int, double> {
    if (springs == 0 || j >= info.series_spring.size()) return {-1, 0.0};
    const auto sp = info.series_spring[j];
    return sp.first >= 0 && static_cast<std::size_t>(sp.first) < springs ? sp : std::pair<int, double>{-1, 0.0};
  };
  if (springs > 0) {
    script += "$springs << EOD\n";
    for (std::size_t r : decimated(n, options.max_points)) {
      script += num(run.time[r]);
      for (std::size_t p = 0; p < springs; ++p) script += " " + num(1e3 * run.deflection(r, p));
      for (std::size_t j = 0; j < joints; ++j) {
        const auto [p, sign] = series(j);
        script += " " + (p < 0 ? std::string("NaN")
                               : num(run.q(r, j) + sign * run.deflection(r, static_cast<std::size_t>(p))));
      }
      script += "\n";
    }
    script += "EOD\n";
  }

  const int layout_cols = joints <= 3 ? 1 : 2;
  const int layout_rows = static_cast<int>((joints + layout_cols - 1) / layout_cols);
  std::vector<AtomicPath> outputs;
  std::vector<std::string> paths;
  const auto begin_plot = [&](const std::string& file, int rows, int cols_, const std::string& heading) {
    outputs.emplace_back((fs::path(dir) / file).string());
    paths.push_back(outputs.back().final_path());
    script += terminal(options, rows);
    script += "set output " + dq(outputs.back().temp_path()) + "\n";
    script += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols_) + " title " +
              dq(info.title + "\n" + heading) + "\n";
  };
  const auto end_plot = [&] { script += "unset multiplot\nset output\n"; };
  // the end of the move, on every time axis
  const std::string move_end = "set arrow 1 from " + num(T) + ", graph 0 to " + num(T) +
                               ", graph 1 nohead dt 3 lw 1 lc rgb '#777777'\n";

  // reference vs measured, one panel per joint
  struct Quantity {
    const char* file;
    const char* heading;
    const char* rad_unit;
    const char* m_unit;
    int col;  // offset of the reference column in a joint's block
    const std::vector<std::pair<double, double>>* range;
  };
  const Quantity quantities[] = {
      {"q.png",
       springs > 0 ? "joint position: reference vs measured, motor side and link side (dotted: end of the move)"
                   : "joint position: reference vs measured (dotted: end of the move)",
       "rad", "m", 0, &ranges[0]},
      {"qd.png", "joint velocity: reference vs measured", "rad/s", "m/s", 2, &ranges[1]},
      {"qdd.png", "joint acceleration: reference vs measured (finite differences of measured qd, clipped)", "rad/s^2",
       "m/s^2", 4, &ranges[2]},
      {"jerk.png", "joint jerk: reference vs measured (second differences of measured qd, clipped)", "rad/s^3", "m/s^3",
       6, &ranges[3]},
  };
  script += move_end;
  for (const auto& qt : quantities) {
    begin_plot(qt.file, layout_rows, layout_cols, qt.heading);
    for (std::size_t j = 0; j < joints; ++j) {
      const std::size_t ref_col = 2 + j * kCols + qt.col;  // gnuplot columns count from 1, t is 1
      script += "set title " + dq(name(j)) + "\nset ylabel " + dq(std::string(prismatic(j) ? qt.m_unit : qt.rad_unit)) +
                "\n";
      script += "set yrange [" + num((*qt.range)[j].first) + ":" + num((*qt.range)[j].second) + "]\n";
      const bool link_side = qt.col == 0 && series(j).first >= 0;
      script += "plot $run using 1:" + std::to_string(ref_col) + " with lines lw 2 lc rgb '" + kReferenceColour +
                "' title 'reference', '' using 1:" + std::to_string(ref_col + 1) + " with lines lw 1 lc rgb '" +
                kMeasuredColour + "' title " + (link_side ? "'motor side'" : "'measured'");
      if (link_side) {
        script += ", $springs using 1:" + std::to_string(2 + springs + j) +
                  " with lines lw 1 dt 2 lc rgb '#7570b3' title 'link side'";
      }
      script += "\n";
    }
    end_plot();
  }
  script += "set autoscale y\n";

  // tracking error
  begin_plot("error.png", layout_rows, layout_cols, "tracking error q_ref - q");
  for (std::size_t j = 0; j < joints; ++j) {
    script += "set title " + dq(name(j)) + "\nset ylabel " + dq(prismatic(j) ? "mm" : "mrad") + "\n";
    script += "plot $run using 1:" + std::to_string(2 + j * kCols + 8) + " with lines lw 1 lc rgb '" + kMeasuredColour +
              "' title 'error'\n";
  }
  end_plot();

  // torque and its limits
  begin_plot("torque.png", layout_rows, layout_cols, "applied torque (dashed: actuator limits)");
  for (std::size_t j = 0; j < joints; ++j) {
    const double limit = j < info.effort_limits.size() ? info.effort_limits[j] : INFINITY;
    script += "set title " + dq(name(j)) + "\nset ylabel " + dq(prismatic(j) ? "N" : "N m") + "\n";
    // the limits inside the frame (on it they were invisible): 12 % beyond the larger of the
    // limit and the peak
    if (std::isfinite(limit)) {
      const auto r = value_range({&cols[j * kCols + 9]});
      const double top = 1.12 * std::max({limit, std::abs(r.first), std::abs(r.second)});
      script += "set yrange [" + num(-top) + ":" + num(top) + "]\n";
    } else {
      script += "set autoscale y\n";
    }
    script += "plot $run using 1:" + std::to_string(2 + j * kCols + 9) +
              " with lines lw 1 lc rgb '#1f77b4' title 'torque'";
    if (std::isfinite(limit)) {
      script += ", " + num(limit) + " with lines dt 2 lw 1 lc rgb '#d62728' title 'limit', " + num(-limit) +
                " with lines dt 2 lw 1 lc rgb '#d62728' notitle";
    }
    script += "\n";
  }
  end_plot();

  // a compliant robot's springs
  if (springs > 0) {
    const int cols_ = springs <= 3 ? 1 : 2;
    const int rows_ = static_cast<int>((springs + cols_ - 1) / cols_);
    begin_plot("deflection.png", rows_, cols_, "spring deflection of the passive joints (dotted: end of the move)");
    script += "set autoscale y\n";
    for (std::size_t p = 0; p < springs; ++p) {
      const bool prism = p < info.passive_prismatic.size() && info.passive_prismatic[p];
      const std::string label = p < info.passive_names.size() ? info.passive_names[p] : "passive " + std::to_string(p);
      script += "set title " + dq(label) + "\nset ylabel " + dq(prism ? "mm" : "mrad") + "\n";
      script += "plot $springs using 1:" + std::to_string(2 + p) +
                " with lines lw 1 lc rgb '#7570b3' title 'deflection'\n";
    }
    end_plot();
  }
  script += "unset arrow 1\nset autoscale y\n";

  // tool deviation in the hold window: linear up to 4 bands, then log
  begin_plot("tool_deviation.png", 2, 1,
             "tool deviation |tool - target| after the move (dashed: settling band" +
                 std::string(info.settling_time ? ", dotted: settled" : ", never settled") + ")");
  script += "set xlabel 't - T [s]'\nset ylabel 'mm'\nset xrange [0:" + num(std::max(run.time.back() - T, 1e-9)) +
            "]\n";
  if (info.settling_time) {
    script += "set arrow 2 from " + num(*info.settling_time) + ", graph 0 to " + num(*info.settling_time) +
              ", graph 1 nohead dt 3 lw 2 lc rgb '#2ca02c'\n";
  }
  const std::string band_line = num(band_mm) + " with lines dt 2 lw 2 lc rgb '#d62728' title " +
                                dq("band " + num(band_mm) + " mm");
  script += "set title 'linear, 0 to 4 bands'\nset yrange [0:" + num(4 * band_mm) + "]\n";
  script += "plot $hold using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'deviation', " + band_line + "\n";
  script += "set title 'log scale'\nset autoscale y\nset logscale y\n";
  script += "plot $hold using 1:3 with lines lw 1.5 lc rgb '#1f77b4' title 'deviation', " + band_line + "\n";
  script += "unset logscale y\nunset arrow 2\n" + time_axis;
  end_plot();

  // the accelerometer over the run and the spectrum of its hold window
  if (run.tool_acc.rows == n) {
    script += "$acc << EOD\n";
    for (std::size_t r : decimated(n, options.max_points)) {
      script += num(run.time[r]);
      for (std::size_t c = 0; c < 3; ++c) script += " " + num(run.tool_acc(r, c));
      script += "\n";
    }
    script += "EOD\n$psd << EOD\n";
    // Welch over the hold window: the largest power-of-two segment it holds (resolution
    // 1 / (segment dt)), each axis's mean (gravity, in the tool frame) removed per segment
    std::vector<std::vector<double>> hold(3);
    for (std::size_t r = 0; r < n; ++r) {
      if (run.time[r] < T) continue;
      for (std::size_t c = 0; c < 3; ++c) hold[c].push_back(run.tool_acc(r, c));
    }
    const double dt = run.time[1] - run.time[0];
    std::size_t segment = 1;
    while (2 * segment <= hold[0].size()) segment *= 2;
    bool spectrum = segment >= 64 && dt > 0;
    if (spectrum) {
      const Spectrum sx = welch_psd(hold[0], dt, segment), sy = welch_psd(hold[1], dt, segment),
                     sz = welch_psd(hold[2], dt, segment);
      for (std::size_t k = 1; k < sx.frequency.size(); ++k) {
        script += num(sx.frequency[k]) + " " + num(std::max(sx.density[k], 1e-30)) + " " +
                  num(std::max(sy.density[k], 1e-30)) + " " + num(std::max(sz.density[k], 1e-30)) + "\n";
      }
    } else {
      script += "1 NaN NaN NaN\n";
    }
    script += "EOD\n";
    begin_plot("tool_acceleration.png", 2, 1,
               "the tool's accelerometer (tool frame, gravity included), and its spectrum after the move" +
                   std::string(info.mode_frequencies.empty() ? "" : " (dotted: closed-loop modes at the goal)"));
    script += "set xlabel 't [s]'\nset ylabel 'm/s^2'\nset title 'acceleration'\n" + move_end;
    script +=
        "plot $acc using 1:2 with lines lw 1 lc rgb '#1f77b4' title 'x', '' using 1:3 with lines lw 1 lc rgb "
        "'#ff7f0e' title 'y', '' using 1:4 with lines lw 1 lc rgb '#2ca02c' title 'z'\n";
    script += "unset arrow 1\n";
    const double nyquist = dt > 0 ? 0.5 / dt : 0;
    const double top = std::min(nyquist, 200.0);
    script += "set xlabel 'f [Hz]'\nset ylabel '(m/s^2)^2 / Hz'\nset logscale y\nset xrange [0:" + num(top) + "]\n";
    script += "set title " +
              dq(spectrum ? "power spectral density of t > T (Welch, " + std::to_string(segment) +
                                "-sample Hann segments, " + format_value("%.3g", 1 / (segment * dt)) + " Hz resolution)"
                          : "no spectrum: the hold window has fewer than 64 samples") +
              "\n";
    int arrow = 10;
    for (double f : info.mode_frequencies) {
      if (!(f > 0 && f < top)) continue;
      script += "set arrow " + std::to_string(arrow++) + " from " + num(f) + ", graph 0 to " + num(f) +
                ", graph 1 nohead dt 3 lw 1 lc rgb '#777777'\n";
    }
    script +=
        "plot $psd using 1:2 with lines lw 1 lc rgb '#1f77b4' title 'x', '' using 1:3 with lines lw 1 lc rgb "
        "'#ff7f0e' title 'y', '' using 1:4 with lines lw 1 lc rgb '#2ca02c' title 'z'\n";
    for (int a = 10; a < arrow; ++a) script += "unset arrow " + std::to_string(a) + "\n";
    script += "unset logscale y\nset autoscale x\n";
    end_plot();
  }

  // a path scenario's tool path: the intended curve, the reference's and the simulated tool, in
  // the XY plane (equal scales) and in 3-D [mm]; last, so no axis setting needs restoring
  if (!info.curve.empty() && run.tool.rows == n && run.tool_ref.rows == n) {
    script += "$curve << EOD\n";
    for (std::size_t k : decimated(info.curve.size(), options.max_points)) {
      const auto& p = info.curve[k];
      script += num(1e3 * p[0]) + " " + num(1e3 * p[1]) + " " + num(1e3 * p[2]) + "\n";
    }
    script += "EOD\n$toolpath << EOD\n";
    for (std::size_t r : decimated(n, options.max_points)) {
      for (std::size_t c = 0; c < 3; ++c) script += num(1e3 * run.tool_ref(r, c)) + " ";
      for (std::size_t c = 0; c < 3; ++c) script += num(1e3 * run.tool(r, c)) + (c < 2 ? " " : "\n");
    }
    script += "EOD\n";
    outputs.emplace_back((fs::path(dir) / "tool_path.png").string());
    paths.push_back(outputs.back().final_path());
    script += terminal(options, 3) + "set output " + dq(outputs.back().temp_path()) + "\n";
    script += "set multiplot layout 1,2 title " +
              dq(info.title + "\ntool path: the intended curve, the reference's tool and the simulated tool") + "\n";
    script += "unset arrow\nset autoscale xy\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset size ratio -1\n";
    // the three curves: the intended one, the reference's tool (columns 1-3), the simulated (4-6)
    // (appended piecewise: GCC 12 warns falsely on "x" + std::string)
    const auto curves = [](const char* intended, const char* reference, const char* simulated) {
      std::string c = " using ";
      c += intended;
      c += " with lines lw 4 lc rgb '#2ca02c' title 'intended curve', $toolpath using ";
      c += reference;
      c += " with lines lw 1.5 dt 2 lc rgb '#1f77b4' title 'reference', '' using ";
      c += simulated;
      c += " with lines lw 1 lc rgb '";
      c += kMeasuredColour;
      c += "' title 'simulated'\n";
      return c;
    };
    script += "set title 'XY plane (top view)'\nplot $curve" + curves("1:2", "1:2", "4:5") + "set size noratio\n";
    script +=
        "set title '3-D (equal scales)'\nset zlabel 'z [mm]'\nset view 60, 30\nset view equal xyz\n"
        "set ticslevel 0\n";
    script += "splot $curve" + curves("1:2:3", "1:2:3", "4:5:6");
    script += "unset multiplot\nset output\n";
  }

  if (auto e = run_gnuplot(script, outputs)) return Error{dir + ": " + e->message};
  return paths;
}

Result<std::string> write_pareto_plot(const std::string& pareto_csv, const std::string& title, const std::string& dir,
                                      const PlotOptions& options) {
  std::ifstream in(pareto_csv);
  if (!in) return Error{pareto_csv + ": cannot read"};
  // trajsim's own CSV: no quoted fields
  const auto split = [](const std::string& line) {
    std::vector<std::string> f;
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      f.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) return f;
      start = comma + 1;
    }
  };
  std::string header;
  std::getline(in, header);
  // the columns by their key (the header's fields are `key [unit]`)
  std::vector<std::string> names;
  for (const std::string& field : split(header)) names.push_back(field.substr(0, field.find(" [")));
  const auto column = [&](const char* key) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == key) return i;
    return std::nullopt;
  };
  const auto w = column("weight_jerk"), t = column("execution_time"), j = column("jerk_integral");
  if (!w || !t || !j) return Error{pareto_csv + ": no weight_jerk, execution_time and jerk_integral columns"};
  const auto dev = column("path_max_deviation");
  std::string data = "$pareto << EOD\n";
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    const std::vector<std::string> f = split(line);
    if (f.size() < names.size()) continue;
    const auto value = [&](std::size_t i) { return f[i].empty() ? std::string("NaN") : f[i]; };
    data += value(*t) + " " + value(*j) + " " + value(*w) + " " + (dev ? value(*dev) : "NaN") + "\n";
    ++rows;
  }
  data += "EOD\n";
  if (rows == 0) return Error{pareto_csv + ": no rows"};
  if (auto e = make_dir(dir)) return *e;
  std::vector<AtomicPath> outputs;
  outputs.emplace_back((fs::path(dir) / "pareto.png").string());
  std::string script = std::string(kPreamble) + data + terminal(options, dev ? 4 : 2) + "set output " +
                       dq(outputs.back().temp_path()) + "\n";
  script += "set multiplot layout " + std::string(dev ? "2" : "1") + ",1 title " +
            dq(title + "\nthe bspline5 optimum per jerk weight W_J (labels): execution time against jerk") + "\n";
  script += "set xlabel 'execution time [s]'\nset ylabel " +
            dq("sum over the joints of the integral of jerk^2 [rad^2/s^5]") +
            "\nset logscale y\nset offsets graph 0.05, graph 0.15, graph 0.1, graph 0.1\n";
  script +=
      "plot $pareto using 1:2 with linespoints pt 7 lw 1.5 lc rgb '#1f77b4' title 'optimum', '' using 1:2:(sprintf('W_J %g', $3)) "
      "with labels offset 1,0.6 left font ',8' notitle\n";
  if (dev) {
    script += "unset logscale y\nset ylabel 'path max deviation [mm]'\n";
    script +=
        "plot $pareto using 1:($4*1e3) with linespoints pt 7 lw 1.5 lc rgb '#d95f02' title 'simulated', '' "
        "using 1:($4*1e3):(sprintf('W_J %g', $3)) with labels offset 1,0.6 left font ',8' notitle\n";
  }
  script += "unset multiplot\nset output\n";
  if (auto e = run_gnuplot(script, outputs)) return Error{dir + ": " + e->message};
  return outputs.back().final_path();
}

Result<std::vector<std::string>> write_comparison_plots(std::span<const SettlingSeries> series, double band,
                                                        const std::string& title, const std::string& dir,
                                                        const PlotOptions& options) {
  if (series.empty()) return Error{dir + ": no runs to plot"};
  if (auto e = make_dir(dir)) return *e;
  const double band_mm = 1e3 * band;
  std::string script = kPreamble;

  // one datablock per profile: t - T, deviation, log-floored deviation, t
  double hold_max = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (!s.run || s.run->rows() == 0) return Error{dir + ": " + s.label + ": empty run"};
    const auto dev = tool_deviation_mm(*s.run);
    script += "$p" + std::to_string(k) + " << EOD\n";
    for (std::size_t r : decimated(s.run->rows(), options.max_points)) {
      const double t = s.run->time[r];
      script += num(t - s.move_duration) + " " + num(dev[r]) + " " + num(std::max(dev[r], kLogFloorMm)) + " " + num(t) +
                "\n";
    }
    script += "EOD\n";
    hold_max = std::max(hold_max, s.run->time.back() - s.move_duration);
  }
  const auto colour = [](std::size_t k) { return std::string(kColours[k % std::size(kColours)]); };
  const auto each = [&](const std::string& using_cols, bool with_band) {
    std::string p = "plot ";
    for (std::size_t k = 0; k < series.size(); ++k) {
      p += "$p" + std::to_string(k) + " using " + using_cols + " with lines lw 1.5 lc rgb '" + colour(k) + "' title " +
           dq(series[k].label) + ", ";
    }
    if (with_band) {
      p += num(band_mm) + " with lines dt 2 lw 2 lc rgb '#000000' title " + dq("band " + num(band_mm) + " mm");
    } else {
      p.resize(p.size() - 2);
    }
    return p + "\n";
  };

  std::vector<AtomicPath> outputs;
  std::vector<std::string> paths;
  const auto begin_plot = [&](const std::string& file, int rows, const std::string& heading) {
    outputs.emplace_back((fs::path(dir) / file).string());
    paths.push_back(outputs.back().final_path());
    script += terminal(options, rows);
    script += "set output " + dq(outputs.back().temp_path()) + "\n";
    script += "set multiplot layout " + std::to_string(rows) + ",1 title " + dq(title + "\n" + heading) + "\n";
  };

  // settling: aligned at each profile's end of move, markers where each settled
  begin_plot("settling.png", 2, "tool deviation after the move, per profile (dotted: settled)");
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (!series[k].settling_time) continue;
    const std::string ts = num(*series[k].settling_time);
    script += "set arrow " + std::to_string(k + 1) + " from " + ts + ", graph 0 to " + ts +
              ", graph 1 nohead dt 3 lw 2 lc rgb '" + colour(k) + "'\n";
  }
  script += "set xlabel 't - T [s]'\nset ylabel 'mm'\nset xrange [0:" + num(hold_max) + "]\n";
  script += "set title 'linear, 0 to 4 bands'\nset yrange [0:" + num(4 * band_mm) + "]\n" + each("1:2", true);
  script += "set title 'log scale'\nset autoscale y\nset logscale y\n" + each("1:3", true);
  script += "unset logscale y\nunset arrow\nset autoscale x\nunset multiplot\nset output\n";

  // the whole run on one clock
  begin_plot("tool_error.png", 2, "tool deviation from the reference over the whole run (dotted: end of each move)");
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::string T = num(series[k].move_duration);
    script += "set arrow " + std::to_string(k + 1) + " from " + T + ", graph 0 to " + T +
              ", graph 1 nohead dt 3 lw 2 lc rgb '" + colour(k) + "'\n";
  }
  script += "set xlabel 't [s]'\nset ylabel 'mm'\n";
  script += "set title 'linear'\n" + each("4:2", false);
  script += "set title 'log scale'\nset logscale y\n" + each("4:3", true);
  script += "unset logscale y\nunset arrow\nunset multiplot\nset output\n";

  if (auto e = run_gnuplot(script, outputs)) return Error{dir + ": " + e->message};
  return paths;
}

}  // namespace trajsim::sim
