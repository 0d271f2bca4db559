#include "trajsim/records/results_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trajsim/io/text.hpp"

namespace trajsim::sim {
namespace {

using Opt = std::optional<double>;

// the value of an optional group's member, unset without the group
template <class Group, class F>
Opt of(const std::optional<Group>& g, F f) {
  return g ? Opt(f(*g)) : std::nullopt;
}

// of the closed-loop modes at the goal, the member of the one nearest the ring's frequency
Opt nearest_mode(const Summary& s, std::vector<double> ModeTable::*member) {
  if (!s.vibration || !s.model || !s.model->closed_loop) return std::nullopt;
  const ModeTable& goal = s.model->closed_loop->goal;
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < goal.frequency.size() && i < (goal.*member).size(); ++i) {
    if (!best || std::abs(goal.frequency[i] - s.vibration->frequency) <
                     std::abs(goal.frequency[*best] - s.vibration->frequency)) {
      best = i;
    }
  }
  return best ? Opt((goal.*member)[*best]) : std::nullopt;
}

// the largest of per-joint values over the revolute joints (all of them in summaries that
// do not name their joints' units); unset when there is none
Opt max_over_revolute(const Summary& s, const std::vector<double>& v) {
  Opt best;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (s.joints && i < s.joints->units.size() && s.joints->units[i] != "rad") continue;
    best = best ? std::max(*best, v[i]) : v[i];
  }
  return best;
}

using Stop = DisturbanceSummary::Stop;

// a member of the stop group, unset without one
Opt stop_of(const Summary& s, double Stop::*member) {
  if (!s.disturbances || !s.disturbances->stop) return std::nullopt;
  return (*s.disturbances->stop).*member;
}

}  // namespace

std::optional<double> cycle_time(const Summary& s) {
  if (!s.settling.time) return std::nullopt;
  return s.duration + *s.settling.time;
}

const std::vector<ResultColumn>& result_columns() {
  // key, heading, SI unit, value, Markdown/HTML format, scale, missing, flag
  static const std::vector<ResultColumn> columns = {
      // the move and its settling (docs/ARCHITECTURE.md "Metrics")
      {"move_time", "move [s]", "s",
       "The move's duration T: the reference reaches the goal at T and holds it for the hold window [T, T + hold].",
       [](const Summary& s) -> Opt { return s.duration; }, "%.4f"},
      {"settling_time", "settling [s]", "s",
       "Time from T after which the tool stays within the band of the target to the end of the hold window, at one sample period's resolution (at most one period late); unset (not settled) when the last hold sample is outside the band.",
       [](const Summary& s) -> Opt { return s.settling.time; }, "%.4f", 1, "not settled"},
      {"cycle_time", "cycle [s]", "s", "move_time + settling_time; unset when not settled.",
       [](const Summary& s) { return cycle_time(s); }, "%.4f"},
      {"settled", "settled", "", "Whether the last hold sample is within the band of the target.",
       [](const Summary& s) -> Opt { return s.settling.settled ? 1 : 0; }, "%.0f", 1, "—", true},
      {"overshoot", "overshoot [mm]", "m",
       "How far the tool passes its final position along the approach direction in the hold window: max of (d - d_f) . u, at least 0, with d the tool's deviation from the target, d_f its mean over the last quarter of the hold window and u the unit vector from the deviation at T to d_f (the step-response overshoot, the lag at T excluded).",
       [](const Summary& s) -> Opt { return s.settling.overshoot; }, "%.4g", 1e3},
      {"residual_pp", "residual p-p [mm]", "m",
       "Peak-to-peak residual vibration: max - min of the tool deviation projected on its principal axis, over the hold window from the arrival on (the end-of-move transient excluded).",
       [](const Summary& s) -> Opt { return s.settling.residual_pp; }, "%.4g", 1e3},
      {"arrival", "arrival [s]", "s",
       "Time from T to the end of the end-of-move transient: the first hold sample within the band of the tool's final position, or past it along the approach direction (the final position d_f is the mean deviation over the last quarter of the hold window; the approach runs from the deviation at T to d_f).",
       [](const Summary& s) -> Opt { return s.settling.arrival; }, "%.4f"},
      {"peak_deviation", "peak dev. [mm]", "m",
       "Largest distance of the tool from the target over the hold window, the lag at T included.",
       [](const Summary& s) -> Opt { return s.settling.peak_deviation; }, "%.4g", 1e3},
      {"offset", "offset [mm]", "m",
       "The tool's final distance from the target: the length of its mean deviation over the last quarter of the hold window (a static offset the controller leaves).",
       [](const Summary& s) -> Opt { return s.settling.offset; }, "%.4g", 1e3},
      {"frequency", "freq [Hz]", "Hz",
       "Dominant frequency of the tool deviation over the hold window: the peak of its Hann-windowed, detrended spectrum, refined between FFT bins; unset with fewer than two periods in the window or a still tool.",
       [](const Summary& s) -> Opt { return s.settling.frequency; }, "%.3g"},
      // tracking and torque
      {"tool_rms", "tool RMS err [mm]", "m",
       "RMS over the move [0, T] of the distance between the reference's tool position and the simulated tool's.",
       [](const Summary& s) -> Opt { return s.tracking.tool_rms; }, "%.4g", 1e3},
      {"tool_max", "tool max err [mm]", "m",
       "Largest distance between the reference's tool position and the simulated tool's over the move [0, T].",
       [](const Summary& s) -> Opt { return s.tracking.tool_max; }, "%.4g", 1e3},
      {"joint_max", "joint max err [mrad]", "rad",
       "Largest |q_ref - q| over the move [0, T] and the revolute joints (each joint's in summary.json tracking.joint_max, named by joints.names).",
       [](const Summary& s) { return max_over_revolute(s, s.tracking.joint_max); }, "%.4g", 1e3},
      {"peak_torque", "peak torque [N·m]", "N·m",
       "Largest |torque| over the run [0, T + hold] and the actuators of revolute joints.",
       [](const Summary& s) { return max_over_revolute(s, s.torque.peak); }, "%.4g"},
      {"peak_fraction_max", "peak torque / limit", "1",
       "Largest peak |torque| / effort limit over the run and the actuators (0 for an unlimited actuator).",
       [](const Summary& s) -> Opt { return max_of(s.torque.peak_fraction); }, "%.2f"},
      {"saturated_time", "saturated [s]", "s",
       "Time in the run [0, T + hold] during which at least one actuator was at its effort limit.",
       [](const Summary& s) -> Opt { return s.torque.saturated_time; }, "%.4g"},
      {"energy", "energy [J]", "J",
       "Integral over the run of |sum over the joints of torque x measured velocity|: the net mechanical power of drives that share one DC bus.",
       [](const Summary& s) -> Opt { return s.torque.energy; }, "%.4g"},
      // along a path (path scenarios: the planner, measured jerk and path groups)
      {"execution_time", "execution [s]", "s",
       "The planned execution time along the path: the time of the last via point.",
       [](const Summary& s) { return of(s.planner, [](const auto& p) { return p.execution_time; }); }, "%.4f"},
      {"max_jerk", "max \\|jerk\\| planned [rad/s³]", "rad/s^3",
       "Largest |jerk| of the planned trajectory over the joints.",
       [](const Summary& s) { return of(s.planner, [](const auto& p) { return max_of(p.peak_jerk); }); }},
      {"jerk_integral", "Σ∫jerk² planned [rad²/s⁵]", "rad^2/s^5",
       "Sum over the joints of the integral of the planned jerk squared over the move.",
       [](const Summary& s) { return of(s.planner, [](const auto& p) { return sum_of(p.jerk_integral); }); }},
      {"measured_max_jerk", "max \\|jerk\\| simulated [rad/s³]", "rad/s^3",
       "Largest |jerk| of the simulated joints over the move: second differences of the measured velocities at the sample period.",
       [](const Summary& s) { return of(s.measured_jerk, [](const auto& m) { return max_of(m.peak); }); }},
      {"measured_jerk_integral", "Σ∫jerk² simulated [rad²/s⁵]", "rad^2/s^5",
       "Sum over the joints of the measured jerk squared times the sample period, over the move.",
       [](const Summary& s) { return of(s.measured_jerk, [](const auto& m) { return sum_of(m.integral); }); }},
      {"peak_velocity", "max \\|v\\| [rad/s]", "rad/s", "Largest |velocity| of the planned trajectory over the joints.",
       [](const Summary& s) { return of(s.planner, [](const auto& p) { return max_of(p.peak_velocity); }); }},
      {"peak_acceleration", "max \\|a\\| [rad/s²]", "rad/s^2",
       "Largest |acceleration| of the planned trajectory over the joints.",
       [](const Summary& s) { return of(s.planner, [](const auto& p) { return max_of(p.peak_acceleration); }); }},
      {"path_max_deviation", "path max dev [mm]", "m",
       "Largest distance of the simulated tool from the intended curve over the move.",
       [](const Summary& s) { return of(s.path, [](const auto& p) { return p.max_deviation; }); }, "%.4g", 1e3},
      {"path_rms_deviation", "path RMS dev [mm]", "m",
       "RMS over the move of the simulated tool's distance from the intended curve.",
       [](const Summary& s) { return of(s.path, [](const auto& p) { return p.rms_deviation; }); }, "%.4g", 1e3},
      {"reference_max_deviation", "reference max dev [mm]", "m",
       "Largest distance of the reference's tool from the intended curve over the move: the planner's own share of the deviation.",
       [](const Summary& s) { return of(s.path, [](const auto& p) { return p.reference_max_deviation; }); }, "%.4g",
       1e3},
      // the hold window's ring-down (summary.json "vibration": compliant robots that ring)
      {"ring_frequency", "ring frequency [Hz]", "Hz",
       "Frequency of the damped sine fitted to the hold window's tool deviation (matrix pencil); compliant robots that ring.",
       [](const Summary& s) { return of(s.vibration, [](const auto& v) { return v.frequency; }); }},
      {"ring_damping_ratio", "ring zeta", "1", "Damping ratio of that fitted damped sine.",
       [](const Summary& s) { return of(s.vibration, [](const auto& v) { return v.damping_ratio; }); }, "%.3g"},
      {"ring_amplitude", "envelope at T [mm]", "m", "Envelope of that fitted damped sine at T.",
       [](const Summary& s) { return of(s.vibration, [](const auto& v) { return v.amplitude; }); }, "%.4g", 1e3},
      {"ring_amplitude_end", "envelope at T + hold [mm]", "m", "Envelope of that fitted damped sine at T + hold.",
       [](const Summary& s) { return of(s.vibration, [](const auto& v) { return v.amplitude_end; }); }, "%.3g", 1e3},
      // the closed-loop mode (predicted at rest at the goal) nearest the measured ring: the check
      // that the robot rings where the model says
      {"ring_mode_frequency", "predicted mode nearest the ring [Hz]", "Hz",
       "Frequency of the closed-loop mode predicted at rest at the goal (model.closed_loop_modes) nearest the fitted ring: the check that the robot rings where the model says.",
       [](const Summary& s) -> Opt { return nearest_mode(s, &ModeTable::frequency); }},
      {"ring_mode_damping_ratio", "its zeta", "1", "Damping ratio of that predicted mode.",
       [](const Summary& s) -> Opt { return nearest_mode(s, &ModeTable::damping_ratio); }, "%.3g"},
      // a stop part-way (summary.json disturbances.stop)
      {"stop_time", "stop [s]", "s", "Time from the stop command until every joint is at rest (disturbances.stop).",
       [](const Summary& s) -> Opt { return stop_of(s, &Stop::stop_time); }, "%.4f"},
      {"stop_distance", "tool stopping distance [mm]", "m",
       "Straight-line distance of the reference's tool from the stop command to rest.",
       [](const Summary& s) -> Opt { return stop_of(s, &Stop::tool_distance); }, "%.4g", 1e3},
  };
  return columns;
}

const ResultColumn& result_column(std::string_view key) {
  for (const auto& c : result_columns()) {
    if (key == c.key) return c;
  }
  throw std::logic_error("result_column: no column '" + std::string(key) + "'");
}

namespace result_tables {
const std::vector<const char*> csv = {"move_time", "settling_time",     "cycle_time",     "settled",
                                      "overshoot", "residual_pp",       "frequency",      "tool_rms",
                                      "tool_max",  "peak_fraction_max", "saturated_time", "energy",
                                      "arrival",   "peak_deviation",    "offset"};
const std::vector<const char*> csv_path = {
    "max_jerk",           "jerk_integral",      "measured_max_jerk",      "measured_jerk_integral",
    "path_max_deviation", "path_rms_deviation", "reference_max_deviation"};
const std::vector<const char*> comparison_markdown = {"move_time", "settling_time",     "cycle_time",
                                                      "overshoot", "residual_pp",       "frequency",
                                                      "tool_max",  "peak_fraction_max", "energy"};
const std::vector<const char*> path_markdown = {"execution_time",
                                                "max_jerk",
                                                "jerk_integral",
                                                "measured_max_jerk",
                                                "measured_jerk_integral",
                                                "peak_velocity",
                                                "peak_acceleration",
                                                "joint_max",
                                                "tool_max",
                                                "path_max_deviation",
                                                "path_rms_deviation",
                                                "reference_max_deviation",
                                                "peak_torque",
                                                "peak_fraction_max"};
const std::vector<const char*> csv_stop = {
    "stop_time",          "stop_distance",       "ring_amplitude",         "ring_frequency",
    "ring_damping_ratio", "ring_mode_frequency", "ring_mode_damping_ratio"};
const std::vector<const char*> stop_markdown = {"stop_time",          "stop_distance",       "settling_time",
                                                "residual_pp",        "ring_amplitude",      "ring_frequency",
                                                "ring_damping_ratio", "ring_mode_frequency", "ring_mode_damping_ratio"};
const std::vector<const char*> vibration_markdown = {"ring_frequency", "ring_damping_ratio", "ring_amplitude",
                                                     "ring_amplitude_end"};
const std::vector<const char*> sweep_markdown = {"move_time",   "settling_time", "cycle_time",
                                                 "residual_pp", "tool_max",      "peak_fraction_max"};
const std::vector<const char*> report_html = {
    "move_time", "settling_time",  "cycle_time", "arrival",  "overshoot",         "residual_pp",    "frequency",
    "offset",    "peak_deviation", "tool_rms",   "tool_max", "peak_fraction_max", "saturated_time", "energy"};
const std::vector<const char*> hold_window = {"settling_time", "arrival", "overshoot",     "residual_pp",
                                              "frequency",     "offset",  "peak_deviation"};
const std::vector<const char*> bound = {"move_time",         "cycle_time",     "residual_pp",
                                        "peak_fraction_max", "saturated_time", "max_jerk"};
}  // namespace result_tables

const ComparisonRow* time_optimal_row(const Comparison& c) {
  for (const auto& r : c.rows)
    if (r.summary.profile == kTimeOptimalProfile && r.summary.ok) return &r;
  return nullptr;
}

std::string ratio_cell(std::optional<double> value, std::optional<double> bound) {
  if (!value || !bound || !(*bound > 0)) return "—";
  return format_value("%.4g", *value / *bound) + "x";
}

std::string csv_cell(const ResultColumn& c, const Summary& s) {
  const auto v = c.value(s);
  if (!v) return "";
  if (c.flag) return *v != 0 ? "true" : "false";
  return format_value("%.9g", *v);
}

std::string markdown_cell(const ResultColumn& c, const Summary& s) {
  const auto v = c.value(s);
  if (!v) return c.missing;
  if (c.flag) return *v != 0 ? "yes" : "no";
  return format_value(c.format, *v * c.scale);
}

std::string html_cell(const ResultColumn& c, const Summary& s) {
  const auto v = c.value(s);
  const std::string dash = "&ndash;";
  if (!v) return std::string_view(c.missing) == "—" ? dash : std::string(c.missing);
  if (!std::isfinite(*v)) return dash;
  return markdown_cell(c, s);
}

std::string plain_heading(const ResultColumn& c) {
  std::string out;
  for (const char* h = c.heading; *h; ++h)
    if (*h != '\\') out += *h;
  return out;
}

std::string csv_name(const ResultColumn& c) {
  // appended piecewise: GCC 12 warns falsely (-Wstringop-overflow) on "x" + std::string
  std::string out = c.key;
  if (*c.unit != '\0') {
    out += " [";
    out += c.unit;
    out += ']';
  }
  return out;
}

std::string definitions_text(const std::vector<const char*>& keys, std::size_t width) {
  std::vector<const ResultColumn*> chosen;
  if (keys.empty()) {
    for (const auto& c : result_columns()) chosen.push_back(&c);
  } else {
    for (const char* k : keys) chosen.push_back(&result_column(k));
  }
  std::string out;
  for (const ResultColumn* c : chosen) {
    out += csv_name(*c);
    out += "   (tables: ";
    out += plain_heading(*c);
    out += ")\n";
    // the definition, wrapped at word boundaries
    std::string line = "   ";
    std::string_view rest = c->definition;
    while (!rest.empty()) {
      const std::size_t space = rest.find(' ');
      const std::string_view word = rest.substr(0, space);
      if (line.size() > 3 && line.size() + 1 + word.size() > width) {
        out += line;
        out += '\n';
        line = "   ";
      }
      line += ' ';
      line += word;
      rest = space == std::string_view::npos ? std::string_view() : rest.substr(space + 1);
    }
    out += line;
    out += '\n';
  }
  return out;
}

std::string definitions_markdown() {
  std::string out = "| key | table heading | unit | definition |\n|---|---|---|---|\n";
  for (const auto& c : result_columns()) {
    out += "| `";
    out += c.key;
    out += "` | ";
    out += c.heading;
    out += " | ";
    out += *c.unit ? c.unit : "—";
    out += " | ";
    // a literal | would end the cell
    for (const char* p = c.definition; *p; ++p) {
      if (*p == '|') out += "\\";
      out += *p;
    }
    out += " |\n";
  }
  return out;
}

std::string csv_header(const std::vector<const char*>& keys) {
  std::string out;
  for (const char* k : keys) {
    out += ',';
    out += csv_name(result_column(k));
  }
  return out;
}

std::string csv_fields(const std::vector<const char*>& keys, const Summary& s) {
  std::string out;
  for (const char* k : keys) {
    out += ',';
    out += csv_cell(result_column(k), s);
  }
  return out;
}

std::string markdown_header(const std::vector<const char*>& keys) {
  std::string out;
  for (const char* k : keys) out += std::string(" ") + result_column(k).heading + " |";
  return out;
}

std::string markdown_rule(const std::vector<const char*>& keys) {
  std::string out;
  for (std::size_t i = 0; i < keys.size(); ++i) out += "---:|";
  return out;
}

std::string markdown_fields(const std::vector<const char*>& keys, const Summary& s) {
  std::string out;
  for (const char* k : keys) {
    out += ' ';
    out += markdown_cell(result_column(k), s);
    out += " |";
  }
  return out;
}

}  // namespace trajsim::sim
