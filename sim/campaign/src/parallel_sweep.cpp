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
#include "trajsim/io/input_file.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/io/directory_lock.hpp"
#include "trajsim/records/sha256.hpp"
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

// the identity of a sweep (what merge and --resume compare) and the shard a directory holds;
// `robots`: robot_model_sha256 of the base scenario's robot, then of each grid.robot value's
ordered_json plan_json(const std::string& name, const Scenario& base, const std::vector<SweepAxis>& axes,
                       std::size_t runs, const Shard& shard, const std::vector<std::string>& robots) {
  ordered_json j;
  j["sweep"] = name;
  j["scenario"] = base.name;
  j["profile"] = base.profile.type;
  j["scenario_text"] = valid_utf8(base.text);  // as stored: a comment may hold any bytes
  j["grid"] = ordered_json::array();
  for (const auto& a : axes) j["grid"].push_back({{"key", a.key}, {"values", a.values}});
  j["runs"] = runs;
  j["robots_model_sha256"] = robots;
  j["shard"] = {{"index", shard.index}, {"count", shard.count}};
  return j;
}

// plan.json without its shard: equal for every shard of one sweep
ordered_json identity(ordered_json j) {
  j.erase("shard");
  return j;
}

// the digest of a sweep's identity: every run's record.inputs_sha256 derives from it
std::string plan_sha256(const ordered_json& plan) { return sha256_hex(json_text(identity(plan), -1)); }

// a run's record.inputs_sha256 in a sweep: its plan's digest and its id (the id fixes the
// profile and the grid values; the plan, the scenario text and the robots' models)
std::string sweep_run_inputs_sha256(const std::string& plan_sha, const SweepRun& run) {
  Sha256 h;
  h.field("trajsim sweep run 1");
  h.field(plan_sha);
  h.field(run.id);
  return h.hex();
}

// why a stored plan is not this sweep's, in words: what differs
std::string plan_difference(const ordered_json& stored, const ordered_json& now) {
  for (const char* key : {"sweep", "scenario", "profile", "scenario_text", "grid", "runs"}) {
    if (stored.value(key, ordered_json()) != now.value(key, ordered_json())) {
      return std::string("its ") + (std::string(key) == "scenario_text" ? "scenario text" : key) + " differs";
    }
  }
  if (stored.value("robots_model_sha256", ordered_json()) != now.value("robots_model_sha256", ordered_json())) {
    return "a robot's model changed since (its URDF, MJCF or meshes were edited)";
  }
  return "its plan.json differs";
}

Result<StoredPlan> read_plan(const std::string& dir) {
  const fs::path p = fs::path(dir) / kPlanFile;
  auto text = read_input_file(p.string(), kMaxTableBytes, "sweep plan");
  if (!text) return Error{text.error().message + " (not the output directory of a trajsim sweep?)"};
  return parse_stored_plan(*text, p.string());
}

}  // namespace

Result<StoredPlan> parse_stored_plan(const std::string& text, const std::string& source) {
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
    // the grid's size before it is expanded: a stored plan obeys the sweep's run limit too
    // (a forged or damaged plan.json must not expand 10^10 runs)
    double count = 1;
    for (const auto& a : out.axes) {
      if (a.values.empty())
        return Error{source + ": grid key '" + a.key + "' has no values (not a plan trajsim wrote)"};
      count *= static_cast<double>(a.values.size());
    }
    if (count > static_cast<double>(kMaxSweepRuns)) {
      return Error{source + ": its grid has " + format_value("%.3g", count) + " runs; a sweep has at most " +
                   std::to_string(kMaxSweepRuns) + " (not a plan trajsim wrote)"};
    }
    out.runs = expand_grid(out.axes, out.json.at("profile").get<std::string>());
    out.shard.index = out.json.at("shard").at("index").get<std::size_t>();
    out.shard.count = out.json.at("shard").at("count").get<std::size_t>();
    if (!out.json.contains("robots_model_sha256")) {
      return Error{source +
                   ": written by an older trajsim (no robots_model_sha256): its runs cannot be verified; "
                   "run the sweep again without --resume"};
    }
    out.json.at("robots_model_sha256").get<std::vector<std::string>>();  // a list of text
    if (out.runs.size() != out.json.at("runs").get<std::size_t>() || out.shard.count < 1 ||
        out.shard.index >= out.shard.count) {
      return Error{source + ": inconsistent (run count or shard)"};
    }
  } catch (const nlohmann::json::exception& e) {
    return Error{source + ": not a sweep plan (" + e.what() + ")"};
  }
  return out;
}

namespace {

fs::path run_dir(const std::string& out_dir, const SweepRun& run) { return fs::path(out_dir) / "runs" / run.id; }

// the run's row when its outputs in dir are complete and are this plan's run: summary.json
// (the pair's record, written last) parses, was made from `inputs` (the plan's digest for the
// run), and the run.h5 beside it has the bytes and the SHA-256 it records. Else why not.
Result<SweepRow> complete_row(const std::string& out_dir, const SweepRun& run, const std::string& inputs) {
  const fs::path dir = run_dir(out_dir, run);
  bool ok = false;
  const std::string text = read_text(dir / "summary.json", ok);
  if (!ok) return Error{"no summary.json"};
  auto parsed = parse_summary(text);
  if (!parsed) return Error{"summary.json unreadable (" + parsed.error().message + ")"};
  if (!parsed->record) return Error{"summary.json has no record (not written by this trajsim)"};
  if (parsed->record->inputs_sha256 != inputs) {
    return Error{"summary.json is of another run (its inputs digest is not this sweep's for " + run.id + ")"};
  }
  auto digest = file_sha256((dir / "run.h5").string());
  if (!digest) return Error{"run.h5 missing or unreadable"};
  if (digest->bytes != parsed->record->run_h5_bytes || digest->sha256 != parsed->record->run_h5_sha256) {
    return Error{"run.h5 is not the one its summary.json records (" + std::to_string(digest->bytes) + " bytes, " +
                 std::to_string(parsed->record->run_h5_bytes) + " recorded; truncated or replaced)"};
  }
  SweepRow row;
  row.run = run;
  row.summary = ordered_json::parse(text);
  row.parsed = std::move(parsed).value();
  return row;
}

// a run's files in `from` linked (copied across file systems) into `to`, as one unit
// (commit_with_record: summary.json last), so `to` holds a whole run, old or new, at any time
std::optional<Error> link_run(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to, ec);
  if (ec) return Error{to.string() + ": cannot create (" + ec.message() + ")"};
  std::vector<AtomicPath> targets;
  targets.reserve(std::size(kRunFiles));
  for (const char* f : kRunFiles) {
    // through a temporary name, so the final name only ever holds a whole file
    AtomicPath& target = targets.emplace_back((to / f).string());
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
  }
  return commit_with_record(targets[0], targets[1]);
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
  return json_text(j) + "\n";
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

  // one writer: a directory that exists is locked before anything in it is read
  std::error_code ec;
  DirectoryLock lock;
  if (auto e = lock.hold_once_it_exists(out)) return *e;

  // the robots, each loaded once and shared by every worker; their models' digests
  std::map<std::string, Robot> robots;
  std::vector<std::string> robot_digests;
  // the same file with another tool site is another robot
  const auto robot_key = [](const Scenario& s) { return s.robot + "\n" + s.tool; };
  auto robot_of = [&](const Scenario& s) -> Result<const Robot*> {
    const std::string key = robot_key(s);
    if (auto it = robots.find(key); it != robots.end()) return &it->second;
    auto r = Robot::load(s.robot, s.tool);
    if (!r) return Error{s.path + ": robot: " + r.error().message};
    return &robots.emplace(key, std::move(r).value()).first->second;
  };
  if (auto r = robot_of(plan.base); !r) {
    return r.error();
  } else {
    robot_digests.push_back(robot_model_sha256(**r));
  }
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
      } else {
        robot_digests.push_back(robot_model_sha256(**r));
      }
    }
  }

  // the output directory: a resumed one must hold this very sweep, its runs made from it
  const ordered_json plan_j = plan_json(plan.name, plan.base, plan.axes, plan.runs.size(), options.shard,
                                        robot_digests);
  const std::string plan_sha = plan_sha256(plan_j);
  if (options.resume) {
    if (fs::exists(fs::path(out) / kPlanFile, ec)) {
      auto stored = read_plan(out);
      if (!stored) return stored.error();
      if (identity(stored->json) != identity(plan_j)) {
        return Error{out + ": --resume: the directory holds another sweep than " + plan.path + " (" +
                     plan_difference(stored->json, plan_j) + "); use another --out, or run without --resume"};
      }
    } else if (fs::exists(fs::path(out) / "runs", ec) && !fs::is_empty(fs::path(out) / "runs", ec)) {
      return Error{out +
                   ": --resume: runs/ holds runs but there is no plan.json saying which sweep made them; "
                   "use another --out, or run without --resume"};
    }
  }

  // runs still to do (every run, without --resume)
  std::vector<std::size_t> todo;
  for (std::size_t i : selected) {
    if (options.resume && complete_row(out, plan.runs[i], sweep_run_inputs_sha256(plan_sha, plan.runs[i]))) {
      ++outcome.skipped;
    } else {
      todo.push_back(i);
    }
  }
  // the run's scenario and robot (robots is complete: only read from here on)
  auto prepare = [&](const SweepRun& run) -> Result<std::pair<Scenario, const Robot*>> {
    auto s = scenario_of(plan, run);
    if (!s) return s.error();
    const auto it = robots.find(robot_key(*s));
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
  if (auto e = lock.hold_once_it_exists(out)) return *e;
  for (const char* f : kTableFiles) fs::remove(fs::path(out) / f, ec);
  if (auto e = write_file_atomic((fs::path(out) / kPlanFile).string(), json_text(plan_j) + "\n")) return *e;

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
    ro.inputs_sha256 = sweep_run_inputs_sha256(plan_sha, run);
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
    auto row = complete_row(out, plan.runs[i], sweep_run_inputs_sha256(plan_sha, plan.runs[i]));
    if (!row)
      return Error{run_dir(out, plan.runs[i]).string() + ": the run's outputs are incomplete (" + row.error().message +
                   ")"};
    outcome.failed += !row->parsed.ok;
    rows.push_back(std::move(row).value());
  }
  if (auto e = write_tables(out, plan.name, plan.base.name, plan.axes, rows)) return *e;
  outcome.rows = std::move(rows);
  return outcome;
}

// ---------------------------------------------------------------- merge

Result<MergeOutcome> merge_sweeps(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                                  const std::atomic<bool>* cancel) {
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

  // every run in exactly one shard, complete there, made from this plan
  const StoredPlan& plan = plans.front();
  const std::string plan_sha = plan_sha256(plan.json);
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
    auto row = complete_row(shard_dirs[owner[i]], plan.runs[i], sweep_run_inputs_sha256(plan_sha, plan.runs[i]));
    if (!row) {
      return Error{run_dir(shard_dirs[owner[i]], plan.runs[i]).string() +
                   ": missing or incomplete: " + row.error().message + " (rerun that shard with --resume)"};
    }
    outcome.failed += !row->parsed.ok;
    rows.push_back(std::move(row).value());
  }

  // the runs, linked (copied across file systems) into out_dir/runs/, one writer at a time.
  // A directory holding this sweep already (a re-merge) keeps its table until the new one
  // replaces it (its runs are replaced one by one, each whole); another sweep's is refused.
  fs::create_directories(fs::path(out_dir) / "runs", ec);
  if (ec) return Error{out_dir + ": cannot create the output directory (" + ec.message() + ")"};
  auto lock = DirectoryLock::acquire(out_dir);
  if (!lock) return lock.error();
  if (fs::exists(fs::path(out_dir) / kPlanFile, ec)) {
    auto there = read_plan(out_dir);
    if (!there || identity(there->json) != identity(plan.json)) {
      return Error{out_dir + ": holds " +
                   (there ? "another sweep (" + plan_difference(there->json, plan.json) + ")" : there.error().message) +
                   "; merge into another directory, or remove it first"};
    }
  } else if (!fs::is_empty(fs::path(out_dir) / "runs", ec)) {
    return Error{out_dir + ": runs/ holds runs but there is no plan.json; merge into another directory"};
  }
  for (std::size_t i = 0; i < total; ++i) {
    if (interrupted(cancel)) return Error{kInterrupted};
    if (auto e = link_run(run_dir(shard_dirs[owner[i]], plan.runs[i]), run_dir(out_dir, plan.runs[i]))) return *e;
  }
  ordered_json merged = plan.json;
  merged["shard"] = {{"index", 0}, {"count", 1}};
  if (auto e = write_file_atomic((fs::path(out_dir) / kPlanFile).string(), json_text(merged) + "\n")) return *e;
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
