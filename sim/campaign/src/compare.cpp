#include "trajsim/campaign/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <atomic>
#include <filesystem>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "trajsim/io/directory_lock.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/planners/planner.hpp"
#include "trajsim/records/results_table.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// the runs are a path scenario's (some row has the path metrics)
bool has_path(const Comparison& c) {
  return std::any_of(c.rows.begin(), c.rows.end(), [](const ComparisonRow& r) { return r.summary.path.has_value(); });
}

// the row's run was stopped part-way (disturbances.stop)
bool stopped(const ComparisonRow& r) { return r.summary.disturbances && r.summary.disturbances->stop; }

bool has_stop(const Comparison& c) { return std::any_of(c.rows.begin(), c.rows.end(), stopped); }

const ComparisonRow* row_of(const Comparison& c, const std::string& profile) {
  for (const auto& r : c.rows) {
    if (r.summary.profile == profile) return &r;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> default_profiles() {
  std::vector<std::string> out;
  for (auto f : planners::kFamilies) out.push_back(planners::name(f));
  return out;
}

std::vector<std::string> default_profiles(const Scenario& s) {
  if (s.cartesian) return path_profiles();
  auto out = default_profiles();
  // a trajectory made elsewhere, beside every family between the same start and goal
  if (s.profile.samples) out.insert(out.begin(), kSamplesProfile);
  return out;
}

Result<Comparison> compare_scenario(const Scenario& s, const std::vector<std::string>& profiles,
                                    const std::string& out_dir,
                                    const std::function<void(size_t, size_t, const std::string&)>& progress,
                                    const std::atomic<bool>* cancel, unsigned jobs) {
  Comparison c;
  c.scenario = s.name;
  // one writer: the directory locked as soon as it exists (the first run creates it)
  DirectoryLock lock;
  if (auto e = lock.hold_once_it_exists(out_dir)) return *e;
  RunOptions ro;
  ro.cancel = cancel;
  // the robot loaded once and shared (a load that fails is left to the first run, whose
  // error names the scenario's line)
  auto robot = Robot::load(s.robot, s.tool);
  if (robot) ro.robot = &*robot;
  // the runs, each profile taken by the next free worker; reports kept in profile order
  const size_t n = profiles.size();
  std::vector<std::optional<Result<RunReport>>> reports(n);
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // the progress callback and the lock
  size_t done = 0;
  std::optional<Error> lock_error;
  auto work = [&] {
    while (!stop.load() && !interrupted(cancel)) {
      const size_t i = next.fetch_add(1);
      if (i >= n) return;
      auto report = run_scenario(s, profiles[i], (fs::path(out_dir) / profiles[i]).string(), ro);
      const bool bad = !report || report->cancelled;
      reports[i] = std::move(report);
      std::lock_guard guard(mutex);
      if (bad) {
        stop = true;
        return;
      }
      if (auto e = lock.hold_once_it_exists(out_dir)) {
        lock_error = e;
        stop = true;
        return;
      }
      if (progress) progress(++done, n, profiles[i]);
    }
  };
  const size_t workers = std::max<size_t>(1, std::min<size_t>(jobs, n));
  std::vector<std::thread> threads;
  for (size_t w = 1; w < workers; ++w) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  // the directory held by another writer stopped the runs
  if (lock_error) return *lock_error;
  // in profile order: the first error (every profile before it ran: they are taken in order)
  for (size_t i = 0; i < n; ++i) {
    if (!reports[i]) return Error{kInterrupted};  // not started: a later one failed first, or cancel
    const Result<RunReport>& report = *reports[i];
    if (!report) return report.error();
    if (report->cancelled) return Error{kInterrupted};
    c.rows.push_back(comparison_row(report->summary, report->out_dir));
  }
  if (auto e = write_comparison(c, out_dir)) return *e;
  return c;
}

ComparisonRow comparison_row(const Summary& summary, const std::string& out_dir) {
  ComparisonRow row;
  row.summary = summary;
  row.move_time = row.summary.duration;
  row.settling_time = row.summary.settling.time;
  if (row.settling_time) row.cycle_time = row.move_time + *row.settling_time;
  row.out_dir = out_dir;
  return row;
}

std::optional<Error> write_comparison(const Comparison& c, const std::string& out_dir) {
  const std::pair<const char*, std::string> files[] = {{"comparison.json", json_text(comparison_json(c)) + "\n"},
                                                       {"comparison.csv", comparison_csv(c)},
                                                       {"comparison.md", comparison_markdown(c)}};
  for (const auto& [name, text] : files) {
    if (auto e = write_file_atomic((fs::path(out_dir) / name).string(), text)) return e;
  }
  return std::nullopt;
}

nlohmann::ordered_json comparison_json(const Comparison& c) {
  nlohmann::ordered_json j;
  j["scenario"] = c.scenario;
  j["runs"] = nlohmann::ordered_json::array();
  for (const auto& r : c.rows) {
    nlohmann::ordered_json run = to_json(r.summary);
    run["move_time"] = r.move_time;
    run["cycle_time"] = r.cycle_time ? nlohmann::ordered_json(*r.cycle_time) : nlohmann::ordered_json(nullptr);
    j["runs"].push_back(run);
  }
  return j;
}

std::string comparison_csv(const Comparison& c) {
  std::ostringstream os;
  const bool stop = has_stop(c);
  os << "profile,ok" << csv_header(result_tables::csv) << (has_path(c) ? csv_header(result_tables::csv_path) : "")
     << (stop ? ",brake" + csv_header(result_tables::csv_stop) : "") << "\n";
  for (const auto& r : c.rows) {
    const auto& s = r.summary;
    os << s.profile << ',' << (s.ok ? "true" : "false") << csv_fields(result_tables::csv, s)
       << (has_path(c) ? csv_fields(result_tables::csv_path, s) : "");
    if (stop) {
      os << ',' << (stopped(r) ? s.disturbances->stop->brake : "") << csv_fields(result_tables::csv_stop, s);
    }
    os << '\n';
  }
  return os.str();
}

// compliant robots: the closed-loop modes predicted at the goal, and each profile's ring-down
static void append_vibration_markdown(std::ostringstream& os, const Comparison& c) {
  const ModelSummary* model = nullptr;
  const std::string* of = nullptr;
  for (const auto& r : c.rows) {
    if (r.summary.model && r.summary.model->closed_loop) {
      model = &*r.summary.model;
      of = &r.summary.profile;
    }
  }
  if (model == nullptr) return;
  const ClosedLoopSummary& cl = *model->closed_loop;
  // stopped runs come to rest where each stopped, and their modes are there
  const std::string where = has_stop(c) ? "where " + *of + " stopped (each profile's own: the Stop table)"
                                        : "at the goal";
  os << "\n## Vibration\n\nClosed-loop modes at rest " << where << " (robot + controller linearized, sampled loop):";
  for (size_t i = 0; i < cl.goal.frequency.size(); ++i) {
    os << (i == 0 ? " " : ", ") << format_value("%.4g", cl.goal.frequency[i]) << " Hz (zeta "
       << format_value("%.3g", cl.goal.damping_ratio[i]) << ", tool gain " << format_value("%.2g", cl.goal.tool_gain[i])
       << " m/rad)";
  }
  os << ".\n";
  if (cl.dominant_frequency) {
    os << "The tool's mode: " << format_value("%.4g", *cl.dominant_frequency) << " Hz, zeta "
       << format_value("%.3g", cl.dominant_damping_ratio.value_or(0)) << ".\n";
  }
  const auto& columns = result_tables::vibration_markdown;
  os << "\n| profile |" << markdown_header(columns) << "\n"
     << "|---|" << markdown_rule(columns) << "\n";
  for (const auto& r : c.rows) os << "| " << r.summary.profile << " |" << markdown_fields(columns, r.summary) << "\n";
  os << "\nRing-down: the largest damped sinusoid of the hold window's tool deviation (matrix pencil fit).\n";
}

// a stop part-way: how each profile's reference braked and how the robot rang after it
static void append_stop_markdown(std::ostringstream& os, const Comparison& c) {
  if (!has_stop(c)) return;
  const auto& columns = result_tables::stop_markdown;
  const DisturbanceSummary::Stop& first =
      *std::find_if(c.rows.begin(), c.rows.end(), stopped)->summary.disturbances->stop;
  os << "\n## Stop\n\nAt t = " << format_value("%.4g", first.time)
     << " s every joint's reference brakes to rest from its state then, time-optimally within amax: jerk_limited "
        "also within jmax, acceleration_limited with the acceleration stepped (an unbounded jerk). The move ends "
        "when the last joint is at rest; settling and the ring-down are measured from there, against the rest "
        "pose, and the predicted modes are the closed loop's at that pose.\n\n"
     << "| profile | brake |" << markdown_header(columns) << "\n"
     << "|---|---|" << markdown_rule(columns) << "\n";
  for (const auto& r : c.rows) {
    const auto& s = r.summary;
    os << "| " << s.profile << (s.ok ? "" : " (FAILED)") << " | " << (stopped(r) ? s.disturbances->stop->brake : "—")
       << " |" << markdown_fields(columns, s) << "\n";
  }
  os << "\nTool stopping distance: the reference tool's straight line from the stop's start to rest.\n";
}

std::string comparison_markdown(const Comparison& c) {
  std::ostringstream os;
  const auto& columns = result_tables::comparison_markdown;
  os << "# " << c.scenario << "\n\n"
     << "| profile |" << markdown_header(columns) << "\n"
     << "|---|" << markdown_rule(columns) << "\n";
  for (const auto& r : c.rows) {
    const auto& s = r.summary;
    os << "| " << s.profile << (s.ok ? "" : " (FAILED)") << " |" << markdown_fields(columns, s) << "\n";
  }
  const double band = c.rows.empty() ? 0 : c.rows.front().summary.settling.band;
  os << "\nSettling: from the end of the move until the tool stays within " << format_value("%.3g", band * 1e3)
     << " mm of its target for the rest of the hold window.\n";
  append_vibration_markdown(os, c);
  append_stop_markdown(os, c);
  if (has_path(c)) {
    const auto& path_columns = result_tables::path_markdown;
    os << "\n## Along the path\n\n"
       << "| profile |" << markdown_header(path_columns) << "\n"
       << "|---|" << markdown_rule(path_columns) << "\n";
    for (const auto& r : c.rows) {
      const auto& s = r.summary;
      if (!s.planner || !s.path || !s.measured_jerk) continue;
      os << "| " << s.profile << (s.ok ? "" : " (FAILED)") << " |" << markdown_fields(path_columns, s) << "\n";
    }
    os << "\nEqual execution time: cubic_spline and lspb pass the via points at the times of the bspline5 optimum.\n"
          "Planned jerk: the reference's, exact; LSPB's acceleration steps are jerk impulses, not counted there.\n"
          "Simulated jerk: second differences of the measured joint velocities at the control period (an\n"
          "acceleration step shows as step / period).\n"
          "Path deviation: distance from the tool to the intended curve over the move, simulated; the reference's\n"
          "is the planner's own share (between via points a spline does not follow the glyph).\n";
  }
  if (const ComparisonRow* bound = time_optimal_row(c)) {
    const auto& columns = result_tables::bound;
    os << "\n## Against the time-optimal bound\n\n"
       << kTimeOptimalProfile
       << " is the fastest motion along the cubic spline's path within the limits (vmax, amax and the torque\n"
          "limits; bang-bang acceleration, no jerk limit): each profile's move and cycle as multiples of its, and\n"
          "what the time buys.\n\n"
       << "| profile | move / " << kTimeOptimalProfile << " | cycle / " << kTimeOptimalProfile << " |"
       << markdown_header(columns) << "\n"
       << "|---|---:|---:|" << markdown_rule(columns) << "\n";
    for (const auto& r : c.rows) {
      if (!r.summary.ok) continue;
      os << "| " << r.summary.profile << " | " << ratio_cell(r.move_time, bound->move_time) << " | "
         << ratio_cell(r.cycle_time, bound->cycle_time) << " |" << markdown_fields(columns, r.summary) << "\n";
    }
  }
  for (const auto& r : c.rows) {
    if (!r.summary.ok) os << "\n" << r.summary.profile << " failed: " << r.summary.error.value_or("") << "\n";
  }
  return os.str();
}

std::vector<std::string> profiles_in_checks(const Scenario& s) {
  std::vector<std::string> out;
  auto add = [&](const std::string& p) {
    if (!p.empty() && std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  for (const auto& c : s.checks) {
    add(c.profile);
    add(c.lower);
    add(c.than);
  }
  return out;
}

std::optional<Error> check_metric_paths(const Scenario& s) {
  // every group present: the keys any run may write
  Summary all;
  all.model = ModelSummary{};
  all.model->closed_loop = ClosedLoopSummary{};
  all.path = PathMetrics{};
  all.planner = PlannerSummary{};
  all.shaper = ShaperSummary{};
  all.measured_jerk = MeasuredJerk{};
  all.disturbances = DisturbanceSummary{};
  all.disturbances->stop = DisturbanceSummary::Stop{};
  all.vibration = VibrationSummary{};
  all.verdict = Verdict{};
  const nlohmann::ordered_json root = to_json(all);
  const std::string src = s.path.empty() ? s.name : s.path;
  auto check = [&](const std::string& path, int line) -> std::optional<Error> {
    if (path == "move_time" || path == "cycle_time") return std::nullopt;
    const nlohmann::ordered_json* node = &root;
    std::string walked;
    std::stringstream ss(path);
    for (std::string part; std::getline(ss, part, '.');) {
      const std::string key = part.substr(0, part.find('['));
      if (node->is_null()) return std::nullopt;  // an optional group: its keys are not known here
      if (!node->is_object() || !node->contains(key)) {
        std::string m = src + ":" + std::to_string(line) + ": " + path + ": '" + key + "' is not a key of ";
        m += walked.empty() ? "summary.json" : walked;
        if (node->is_object()) {
          m += " (it has:";
          for (const auto& item : node->items()) m += " " + item.key();
          m += ")";
        }
        if (walked.empty()) m += "; the comparison's own columns are move_time, cycle_time";
        return Error{m};
      }
      node = &(*node)[key];
      walked += (walked.empty() ? "" : ".") + key;
    }
    if (node->is_string() || node->is_object()) {
      std::string m = src + ":" + std::to_string(line) + ": " + path + ": not a number (";
      m += node->is_string() ? "text)" : "a group)";
      return Error{m};
    }
    return std::nullopt;
  };
  for (const auto& c : s.checks) {
    if (!c.metric.empty()) {
      if (auto e = check(c.metric, c.line)) return e;
    }
    if (!c.compare.empty()) {
      if (auto e = check(c.compare, c.line)) return e;
    }
  }
  return std::nullopt;
}

std::optional<Error> check_check_profiles(const Scenario& s) {
  const std::string src = s.path.empty() ? s.name : s.path;
  auto check = [&](const std::string& key, const std::string& profile, int line) -> std::optional<Error> {
    if (profile.empty()) return std::nullopt;
    auto name = parse_profile_name(profile);
    if (!name) return Error{src + ":" + std::to_string(line) + ": checks: " + key + ": " + name.error().message};
    const bool known = s.cartesian ? planners::path_family_from_name(name->family).has_value()
                                   : planners::family_from_name(name->family).has_value();
    if (known) return std::nullopt;
    std::string m = src + ":" + std::to_string(line) + ": checks: " + key + ": '" + profile + "' is not a ";
    m += s.cartesian ? "via-point profile (" + planners::path_family_names(", ")
                     : "point-to-point profile (" + planners::family_names(", ");
    m += ")";
    return Error{m};
  };
  for (const auto& c : s.checks) {
    for (const auto& [key, profile] :
         {std::pair<const char*, const std::string*>{"profile", &c.profile}, {"lower", &c.lower}, {"than", &c.than}}) {
      if (auto e = check(key, *profile, c.line)) return e;
    }
  }
  return std::nullopt;
}

std::vector<CheckResult> evaluate_checks(const Scenario& s, const Comparison& c) {
  std::vector<CheckResult> out;
  auto value = [&](const std::string& profile, const std::string& path) -> Result<std::optional<double>> {
    const ComparisonRow* r = row_of(c, profile);
    if (!r) return Error{"profile '" + profile + "' was not run"};
    if (!r->summary.ok) return Error{profile + " run failed: " + r->summary.error.value_or("")};
    // the comparison's own columns, then any dotted path into summary.json
    if (path == "move_time") return std::optional<double>(r->move_time);
    if (path == "cycle_time") return r->cycle_time;
    return metric_value(to_json(r->summary), path);
  };
  const std::string src = s.path.empty() ? s.name : s.path;
  for (const auto& chk : s.checks) {
    CheckResult res;
    const std::string where = src + ":" + std::to_string(chk.line);
    if (!chk.metric.empty()) {
      res.name = chk.metric + "[" + chk.profile + "]";
      if (chk.min) res.name += " >= " + format_number(*chk.min);
      if (chk.max) res.name += std::string(chk.min ? " and" : "") + " <= " + format_number(*chk.max);
      auto v = value(chk.profile, chk.metric);
      if (!v) {
        res.message = where + ": " + v.error().message;
      } else if (!*v) {
        res.message = where + ": " + chk.metric + " of " + chk.profile + " is null (e.g. never settled)";
      } else {
        const double x = **v;
        res.passed = (!chk.min || x >= *chk.min) && (!chk.max || x <= *chk.max);
        res.message = chk.metric + " of " + chk.profile + " = " + format_value("%.6g", x) +
                      (res.passed ? " (ok)" : " (outside the bound)");
      }
    } else {
      res.name = chk.compare + ": " + chk.lower + " < " + chk.than;
      if (chk.by) res.name += " by >= " + format_value("%.4g", *chk.by * 100) + "%";
      auto a = value(chk.lower, chk.compare), b = value(chk.than, chk.compare);
      if (!a || !b) {
        res.message = where + ": " + (!a ? a.error().message : b.error().message);
      } else if (!*a || !*b) {
        res.message = where + ": " + chk.compare + " is null for " + (!*a ? chk.lower : chk.than);
      } else {
        const double x = **a, y = **b;
        const double needed = y * (1 - chk.by.value_or(0));
        res.passed = chk.by ? x <= needed : x < y;
        const double gain = y != 0 ? (y - x) / std::abs(y) : 0;
        res.message = chk.lower + " " + format_value("%.6g", x) + " vs " + chk.than + " " + format_value("%.6g", y) +
                      " (" + format_value("%.1f", gain * 100) + "% lower" +
                      (chk.by ? ", needed " + format_value("%.1f", *chk.by * 100) + "%" : "") + ")";
      }
    }
    out.push_back(res);
  }
  return out;
}

}  // namespace trajsim::sim
