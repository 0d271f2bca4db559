#include "trajsim/campaign/parallel_sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "trajsim/campaign/compare.hpp"
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/records/results_table.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

constexpr const char* kPlanFile = "plan.json";
constexpr const char* kTableFiles[] = {"sweep.csv", "sweep.json", "sweep.md"};
constexpr const char* kRunFiles[] = {"run.h5", "summary.json"};  // what run_scenario writes, summary.json last

std::string read_text(const fs::path& p, bool& ok) {
  std::ifstream in(p);
  ok = static_cast<bool>(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "profile.jmax=50 payload.mass=1" (every axis but the profile, which is named apart)
std::string values_label(const std::vector<SweepAxis>& axes, const SweepRun& run) {
  std::string s;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].key == "profile") continue;
    s += (s.empty() ? "" : " ") + axes[a].key + "=" + run.values[a];
  }
  return s;
}

// the identity of a sweep (what merge and --resume compare) and the shard a directory holds
ordered_json plan_json(const std::string& name, const Scenario& base, const std::vector<SweepAxis>& axes,
                       std::size_t runs, const Shard& shard) {
  ordered_json j;
  j["sweep"] = name;
  j["scenario"] = base.name;
  j["profile"] = base.profile.type;
  j["scenario_text"] = base.text;
  j["grid"] = ordered_json::array();
  for (const auto& a : axes) j["grid"].push_back({{"key", a.key}, {"values", a.values}});
  j["runs"] = runs;
  j["shard"] = {{"index", shard.index}, {"count", shard.count}};
  return j;
}

// plan.json without its shard: equal for every shard of one sweep
ordered_json identity(ordered_json j) {
  j.erase("shard");
  return j;
}

// a plan.json read back
struct StoredPlan {
  ordered_json json;
  std::string name, scenario;
  std::vector<SweepAxis> axes;
  std::vector<SweepRun> runs;
  Shard shard;
};

Result<StoredPlan> read_plan(const std::string& dir) {
  const fs::path p = fs::path(dir) / kPlanFile;
  bool ok = false;
  const std::string text = read_text(p, ok);
  if (!ok) return Error{p.string() + ": cannot read (not the output directory of a trajsim sweep?)"};
  StoredPlan out;
  try {
    out.json = ordered_json::parse(text);
    out.name = out.json.at("sweep").get<std::string>();
    out.scenario = out.json.at("scenario").get<std::string>();
    for (const auto& a : out.json.at("grid")) {
      SweepAxis axis;
      axis.key = a.at("key").get<std::string>();
      axis.values = a.at("values").get<std::vector<std::string>>();
      out.axes.push_back(std::move(axis));
    }
    out.runs = expand_grid(out.axes, out.json.at("profile").get<std::string>());
    out.shard.index = out.json.at("shard").at("index").get<std::size_t>();
    out.shard.count = out.json.at("shard").at("count").get<std::size_t>();
    if (out.runs.size() != out.json.at("runs").get<std::size_t>() || out.shard.count < 1 ||
        out.shard.index >= out.shard.count) {
      return Error{p.string() + ": inconsistent (run count or shard)"};
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{p.string() + ": not a sweep plan (" + e.what() + ")"};
  }
  return out;
}

fs::path run_dir(const std::string& out_dir, const SweepRun& run) { return fs::path(out_dir) / "runs" / run.id; }

// the run's row when its outputs are complete in dir: summary.json (written last) parses, run.h5 exists
std::optional<SweepRow> complete_row(const std::string& out_dir, const SweepRun& run) {
  const fs::path dir = run_dir(out_dir, run);
  std::error_code ec;
  if (!fs::is_regular_file(dir / "run.h5", ec)) return std::nullopt;
  bool ok = false;
  const std::string text = read_text(dir / "summary.json", ok);
  if (!ok) return std::nullopt;
  auto parsed = parse_summary(text);
  if (!parsed) return std::nullopt;
  SweepRow row;
  row.run = run;
  row.summary = ordered_json::parse(text);
  row.parsed = std::move(parsed).value();
  return row;
}

// a run's files in `from` linked (copied across file systems) into `to`, which holds only them after
std::optional<Error> link_run(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::remove_all(to, ec);
  fs::create_directories(to, ec);
  for (const char* f : kRunFiles) {
    // through a temporary name, so the final name only ever holds a whole file
    AtomicPath target((to / f).string());
    // a hard link never follows what is at its name; across file systems a copy, into a file
    // created exclusively (copy_file would follow a link planted at the name)
    fs::create_hard_link(from / f, target.temp_path(), ec);
    if (ec) {
      ec.clear();
      const int fd = create_exclusive(target.temp_path());
      if (fd < 0) {
        ec = std::error_code(errno, std::generic_category());
      } else {
        ::close(fd);
        fs::copy_file(from / f, target.temp_path(), fs::copy_options::overwrite_existing, ec);
      }
    }
    if (ec)
      return Error{(to / f).string() + ": cannot link or copy from " + (from / f).string() + " (" + ec.message() + ")"};
    if (auto e = target.commit()) return *e;
  }
  return std::nullopt;
}

// the three table files, atomically
std::optional<Error> write_tables(const std::string& out_dir, const std::string& name, const std::string& scenario,
                                  const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows) {
  const std::pair<const char*, std::string> files[] = {{"sweep.csv", sweep_csv(axes, rows)},
                                                       {"sweep.json", sweep_json(name, scenario, axes, rows)},
                                                       {"sweep.md", sweep_table_markdown(name, scenario, axes, rows)}};
  for (const auto& [file, text] : files) {
    if (auto e = write_file_atomic((fs::path(out_dir) / file).string(), text)) return e;
  }
  return std::nullopt;
}

// a CSV field: quoted when it holds a comma, a quote or a line break
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// a YAML value as JSON: a number when it reads as one, else its text
ordered_json value_json(const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && std::isfinite(x)) return x;
  return text;
}

}  // namespace

// ---------------------------------------------------------------- tables

std::string sweep_csv(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows) {
  std::ostringstream os;
  os << "run";
  for (const auto& a : axes) {
    if (a.key != "profile") os << ',' << csv_field(a.key);
  }
  os << ",profile,ok" << csv_header(result_tables::csv) << ",error\n";
  for (const auto& r : rows) {
    const Summary& s = r.parsed;
    os << r.run.id;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      if (axes[a].key != "profile") os << ',' << csv_field(r.run.values[a]);
    }
    os << ',' << s.profile << ',' << (s.ok ? "true" : "false") << csv_fields(result_tables::csv, s) << ','
       << csv_field(s.error.value_or("")) << '\n';
  }
  return os.str();
}

std::string sweep_json(const std::string& name, const std::string& scenario, const std::vector<SweepAxis>& axes,
                       const std::vector<SweepRow>& rows) {
  ordered_json j;
  j["sweep"] = name;
  j["scenario"] = scenario;
  j["grid"] = ordered_json::array();
  for (const auto& a : axes) j["grid"].push_back({{"key", a.key}, {"values", a.values}});
  j["runs"] = ordered_json::array();
  for (const auto& r : rows) {
    ordered_json run;
    run["run"] = r.run.id;
    run["index"] = r.run.index;
    run["parameters"] = ordered_json::object();
    for (std::size_t a = 0; a < axes.size(); ++a) run["parameters"][axes[a].key] = value_json(r.run.values[a]);
    run["profile"] = r.parsed.profile;
    run["ok"] = r.parsed.ok;
    run["move_time"] = r.parsed.duration;
    const auto cycle = cycle_time(r.parsed);
    run["cycle_time"] = cycle ? ordered_json(*cycle) : ordered_json(nullptr);
    run["summary"] = r.summary;
    j["runs"].push_back(std::move(run));
  }
  return j.dump(2) + "\n";
}

std::string sweep_table_markdown(const std::string& name, const std::string& scenario,
                                 const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows) {
  // the best cycle time of the table, marked
  std::optional<double> best;
  for (const auto& r : rows) {
    const auto c = cycle_time(r.parsed);
    if (r.parsed.ok && c && (!best || *c < *best)) best = c;
  }
  std::ostringstream os;
  os << "# " << name << " (" << scenario << "): " << rows.size() << " runs\n\n| run |";
  for (const auto& a : axes) {
    if (a.key != "profile") os << ' ' << a.key << " |";
  }
  os << " profile | ok |" << markdown_header(result_tables::sweep_markdown) << "\n|---|";
  for (const auto& a : axes) {
    if (a.key != "profile") os << "---|";
  }
  os << "---|---|" << markdown_rule(result_tables::sweep_markdown) << "\n";
  for (const auto& r : rows) {
    const Summary& s = r.parsed;
    const auto c = cycle_time(s);
    os << "| " << r.run.id << " |";
    for (std::size_t a = 0; a < axes.size(); ++a) {
      if (axes[a].key != "profile") os << ' ' << r.run.values[a] << " |";
    }
    os << ' ' << s.profile << (s.ok && c && best && *c == *best ? " **(best)**" : "") << " | "
       << (s.ok ? "yes" : "FAILED") << " |" << markdown_fields(result_tables::sweep_markdown, s) << "\n";
  }
  for (const auto& r : rows) {
    if (!r.parsed.ok) os << "\n" << r.run.id << " failed: " << r.parsed.error.value_or("") << "\n";
  }
  return os.str();
}

// ---------------------------------------------------------------- sweep

Result<SweepOutcome> run_sweep(const SweepPlan& plan, const SweepOptions& options) {
  const std::string& out = options.out_dir;
  const auto selected = shard_runs(plan.runs.size(), options.shard);
  SweepOutcome outcome;
  outcome.selected = selected.size();

  // the output directory: a resumed one must hold this very sweep
  const ordered_json plan_j = plan_json(plan.name, plan.base, plan.axes, plan.runs.size(), options.shard);
  std::error_code ec;
  if (options.resume && fs::exists(fs::path(out) / kPlanFile, ec)) {
    auto stored = read_plan(out);
    if (!stored) return stored.error();
    if (identity(stored->json) != identity(plan_j)) {
      return Error{out + ": --resume: the directory holds another sweep (its plan.json differs from " + plan.path +
                   "); use another --out, or run without --resume"};
    }
  }

  // runs still to do (every run, without --resume)
  std::vector<std::size_t> todo;
  for (std::size_t i : selected) {
    if (options.resume && complete_row(out, plan.runs[i])) {
      ++outcome.skipped;
    } else {
      todo.push_back(i);
    }
  }

  // the robots, each loaded once and shared by every worker
  std::map<std::string, Robot> robots;
  auto robot_of = [&](const Scenario& s) -> Result<const Robot*> {
    if (auto it = robots.find(s.robot); it != robots.end()) return &it->second;
    auto r = Robot::load(s.robot);
    if (!r) return Error{s.path + ": robot: " + r.error().message};
    return &robots.emplace(s.robot, std::move(r).value()).first->second;
  };
  if (auto r = robot_of(plan.base); !r) return r.error();
  std::size_t robot_axis = plan.axes.size();
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    if (plan.axes[a].key == "robot") robot_axis = a;
  }
  if (robot_axis < plan.axes.size()) {
    for (const auto& v : plan.axes[robot_axis].values) {
      auto s = with_overrides(plan.base, {{"robot", v}});
      if (!s)
        return Error{plan.path + ":" + std::to_string(plan.axes[robot_axis].line) + ": grid.robot = " + v + ": " +
                     s.error().message};
      if (auto r = robot_of(*s); !r) {
        return Error{plan.path + ":" + std::to_string(plan.axes[robot_axis].line) + ": grid.robot = " + v + ": " +
                     r.error().message};
      }
    }
  }
  // the run's scenario and robot (robots is complete: only read from here on)
  auto prepare = [&](const SweepRun& run) -> Result<std::pair<Scenario, const Robot*>> {
    auto s = scenario_of(plan, run);
    if (!s) return s.error();
    const auto it = robots.find(s->robot);
    if (it == robots.end()) return Error{s->robot + ": robot not loaded"};
    return std::pair<Scenario, const Robot*>(std::move(s).value(), &it->second);
  };
  auto run_error = [&](const SweepRun& run, const Error& e) {
    std::string values = values_label(plan.axes, run);
    return Error{plan.path + ": run " + run.id + " (" + run.profile + (values.empty() ? "" : " " + values) +
                 "): " + e.message};
  };

  // the pool: workers take the next run index until none is left, the sweep is
  // cancelled or a run failed to be written
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(options.jobs, todo.size()));
  auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };
  auto pool = [&](const std::function<std::optional<Error>(const SweepRun&)>& job) -> std::optional<Error> {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    std::optional<Error> first;  // the error of the lowest run index: the same whatever the timing
    std::size_t first_index = 0;
    auto work = [&] {
      while (!stop.load() && !cancelled()) {
        const std::size_t k = next.fetch_add(1);
        if (k >= todo.size()) return;
        const SweepRun& run = plan.runs[todo[k]];
        if (auto e = job(run)) {
          std::lock_guard lock(mutex);
          if (!first || run.index < first_index) {
            first = e;
            first_index = run.index;
          }
          stop = true;
        }
      }
    };
    std::vector<std::thread> threads;
    for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(work);
    work();
    for (auto& t : threads) t.join();
    return first;
  };

  // every run is checked before the first one starts (nothing is written)
  if (auto e = pool([&](const SweepRun& run) -> std::optional<Error> {
        auto p = prepare(run);
        if (!p) return run_error(run, p.error());
        RunOptions ro;
        ro.robot = p->second;
        ro.validate_only = true;
        auto r = run_scenario(p->first, run.profile, run_dir(out, run).string(), ro);
        if (!r) return run_error(run, r.error());
        return std::nullopt;
      })) {
    return *e;
  }
  if (cancelled()) {
    outcome.interrupted = true;
    return outcome;
  }

  // the directory: its plan first, no table until every run is complete
  fs::create_directories(fs::path(out) / "runs", ec);
  if (ec) return Error{out + ": cannot create the output directory (" + ec.message() + ")"};
  for (const char* f : kTableFiles) fs::remove(fs::path(out) / f, ec);
  if (auto e = write_file_atomic((fs::path(out) / kPlanFile).string(), plan_j.dump(2) + "\n")) return *e;

  // the runs
  std::mutex progress_mutex;
  SweepProgress progress;
  progress.pending = todo.size();
  progress.skipped = outcome.skipped;
  std::atomic<std::size_t> executed{0}, failed{0};
  const auto t0 = std::chrono::steady_clock::now();
  auto failure = pool([&](const SweepRun& run) -> std::optional<Error> {
    auto p = prepare(run);
    if (!p) return run_error(run, p.error());
    const fs::path dir = run_dir(out, run);
    std::error_code rm;
    fs::remove_all(dir, rm);  // a run's directory holds only what this run writes
    RunOptions ro;
    ro.robot = p->second;
    ro.cancel = options.cancel;
    auto r = run_scenario(p->first, run.profile, dir.string(), ro);
    if (!r) return run_error(run, r.error());
    if (r->cancelled) return std::nullopt;
    ++executed;
    if (!r->summary.ok) ++failed;
    if (options.progress) {
      std::lock_guard lock(progress_mutex);
      ++progress.done;
      progress.failed = failed;
      progress.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::string values = values_label(plan.axes, run);
      progress.last = run.id + " " + run.profile + (values.empty() ? "" : " " + values);
      options.progress(progress);
    }
    return std::nullopt;
  });
  outcome.executed = executed;
  if (failure) return *failure;
  if (cancelled()) {
    outcome.interrupted = true;
    return outcome;
  }

  // the table, from the runs on disk
  std::vector<SweepRow> rows;
  for (std::size_t i : selected) {
    auto row = complete_row(out, plan.runs[i]);
    if (!row) return Error{run_dir(out, plan.runs[i]).string() + ": the run's outputs are incomplete"};
    outcome.failed += !row->parsed.ok;
    rows.push_back(std::move(row).value());
  }
  if (auto e = write_tables(out, plan.name, plan.base.name, plan.axes, rows)) return *e;
  outcome.rows = std::move(rows);
  return outcome;
}

// ---------------------------------------------------------------- merge

Result<MergeOutcome> merge_sweeps(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) return Error{"merge: no shard directory given"};
  std::error_code ec;
  std::vector<StoredPlan> plans;
  for (const auto& d : shard_dirs) {
    if (fs::exists(out_dir, ec) && fs::exists(d, ec) && fs::equivalent(d, out_dir, ec)) {
      return Error{d + ": the output directory cannot be one of the shards"};
    }
    auto p = read_plan(d);
    if (!p) return p.error();
    if (!plans.empty() && identity(p->json) != identity(plans.front().json)) {
      return Error{d + ": a shard of another sweep than " + shard_dirs.front() + " (plan.json differs)"};
    }
    plans.push_back(std::move(p).value());
  }

  // every run in exactly one shard, complete there
  const StoredPlan& plan = plans.front();
  const std::size_t total = plan.runs.size();
  std::vector<int> owner(total, -1);
  for (std::size_t k = 0; k < plans.size(); ++k) {
    for (std::size_t i : shard_runs(total, plans[k].shard)) {
      if (owner[i] >= 0) {
        return Error{shard_dirs[k] + ": run " + plan.runs[i].id + " is also in " + shard_dirs[owner[i]] + " (shard " +
                     std::to_string(plans[k].shard.index) + "/" + std::to_string(plans[k].shard.count) +
                     " overlaps shard " + std::to_string(plans[owner[i]].shard.index) + "/" +
                     std::to_string(plans[owner[i]].shard.count) + ")"};
      }
      owner[i] = static_cast<int>(k);
    }
  }
  std::vector<SweepRow> rows;
  MergeOutcome outcome;
  for (std::size_t i = 0; i < total; ++i) {
    if (owner[i] < 0) {
      return Error{"merge: run " + plan.runs[i].id + " of " + std::to_string(total) +
                   " is in none of the shards given (a shard directory missing?)"};
    }
    auto row = complete_row(shard_dirs[owner[i]], plan.runs[i]);
    if (!row) {
      return Error{run_dir(shard_dirs[owner[i]], plan.runs[i]).string() +
                   ": missing or incomplete (rerun that shard with --resume)"};
    }
    outcome.failed += !row->parsed.ok;
    rows.push_back(std::move(row).value());
  }

  // the runs, linked (copied across file systems) into out_dir/runs/
  fs::create_directories(fs::path(out_dir) / "runs", ec);
  if (ec) return Error{out_dir + ": cannot create the output directory (" + ec.message() + ")"};
  for (const char* f : kTableFiles) fs::remove(fs::path(out_dir) / f, ec);
  for (std::size_t i = 0; i < total; ++i) {
    if (auto e = link_run(run_dir(shard_dirs[owner[i]], plan.runs[i]), run_dir(out_dir, plan.runs[i]))) return *e;
  }
  ordered_json merged = plan.json;
  merged["shard"] = {{"index", 0}, {"count", 1}};
  if (auto e = write_file_atomic((fs::path(out_dir) / kPlanFile).string(), merged.dump(2) + "\n")) return *e;
  if (auto e = write_tables(out_dir, plan.name, plan.scenario, plan.axes, rows)) return *e;
  outcome.runs = rows.size();
  return outcome;
}

// ---------------------------------------------------------------- compare --sweep

Result<CompareSweepOutcome> compare_sweep(const Scenario& s, const SweepSpec& spec,
                                          const std::vector<std::string>& profiles, const SweepOptions& options) {
  auto plan = sweep_plan_of(s, spec, profiles);
  if (!plan) return plan.error();
  // every run, fresh: the comparisons below need all of them
  SweepOptions whole = options;
  whole.shard = Shard{};
  whole.resume = false;
  auto ran = run_sweep(*plan, whole);
  if (!ran) return ran.error();
  CompareSweepOutcome outcome;
  outcome.plan = std::move(plan).value();
  outcome.sweep = std::move(ran).value();
  if (outcome.sweep.interrupted) return outcome;

  // one comparison per value: value i's runs are i * count ... i * count + count - 1 (the key's axis is the slower)
  const std::size_t count = profiles.size();
  for (std::size_t i = 0; i < spec.values.size(); ++i) {
    const fs::path dir = fs::path(options.out_dir) / (spec.key + "=" + spec.values[i]);
    Comparison c;
    c.scenario = s.name;
    for (std::size_t j = 0; j < count; ++j) {
      const SweepRow& row = outcome.sweep.rows[i * count + j];
      const fs::path to = dir / row.run.profile;
      if (auto e = link_run(run_dir(options.out_dir, row.run), to)) return *e;
      c.rows.push_back(comparison_row(row.parsed, to.string()));
    }
    if (auto e = write_comparison(c, dir.string())) return *e;
    outcome.comparisons.push_back(std::move(c));
  }
  return outcome;
}

}  // namespace trajsim::sim
