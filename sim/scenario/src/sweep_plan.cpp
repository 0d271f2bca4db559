#include "trajsim/scenario/sweep_plan.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "trajsim/io/input_file.hpp"
#include "trajsim/planners/planner.hpp"
#include "yaml_reader.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// a range step count that is surely not a typo, checked before expanding
constexpr double kRangeTol = 1e-9;  // relative slack on (to - from) / step, for decimal steps

// YAML text of a node, on one line (flow style)
std::string yaml_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

// the values of a range {from, to, step}: from + k step for k = 0, 1, ... while <= to
Result<std::vector<std::string>> range_values(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  if (auto e = r.known_keys(n, path, {"from", "to", "step"})) return *e;
  for (const char* k : {"from", "to", "step"}) {
    if (!n[k]) return r.error(n, path + "." + k, "missing (a range needs from, to and step)");
  }
  double from = 0, to = 0, step = 0;
  if (auto e = r.number(n["from"], path + ".from", from)) return *e;
  if (auto e = r.number(n["to"], path + ".to", to)) return *e;
  if (auto e = r.number(n["step"], path + ".step", step)) return *e;
  if (!(step > 0)) return r.error(n["step"], path + ".step", format_number(step) + " must be positive");
  if (to < from) {
    return r.error(n["to"], path + ".to", format_number(to) + " is below from = " + format_number(from));
  }
  const double steps = std::floor((to - from) / step * (1 + kRangeTol) + kRangeTol);
  if (steps + 1 > static_cast<double>(kMaxSweepRuns)) {
    return r.error(
        n, path,
        "the range has " + format_number(steps + 1) + " values (at most " + std::to_string(kMaxSweepRuns) + ")");
  }
  std::vector<std::string> out;
  for (long k = 0; k <= static_cast<long>(steps); ++k) {
    // each value from its own product (no accumulated rounding), printed to 12 digits
    // so that 0.1 steps read 0.3, not 0.30000000000000004
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", from + static_cast<double>(k) * step);
    out.emplace_back(buf);
  }
  return out;
}

std::string id_of(std::size_t index, std::size_t total) {
  std::size_t width = 4;
  for (std::size_t n = total > 0 ? total - 1 : 0, digits = 1; n >= 10; n /= 10) width = std::max(width, ++digits);
  const std::string digits = std::to_string(index);
  // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "x" + std::string
  std::string id(1, 'r');
  id.append(width > digits.size() ? width - digits.size() : 0, '0');
  id += digits;
  return id;
}

}  // namespace

Result<Scenario> with_overrides(const Scenario& s, const std::vector<std::pair<std::string, std::string>>& overrides) {
  YAML::Node root = YAML::Load(s.text);
  std::string label;
  for (const auto& [key, value] : overrides) {
    label += (label.empty() ? "" : ", ") + key + " = " + value;
    YAML::Node parsed;
    try {
      parsed = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      return Error{one_line(key + " = " + value + ": not a YAML value (" + e.msg + ")")};
    }
    // walk the dotted path, creating mappings where missing (the parser rejects unknown keys)
    std::vector<std::string> parts;
    std::stringstream ss(key);
    for (std::string p; std::getline(ss, p, '.');) {
      if (p.empty()) return Error{key + ": empty component in the key path"};
      parts.push_back(p);
    }
    if (parts.empty()) return Error{"sweep: empty key"};
    std::vector<YAML::Node> chain{root};
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      YAML::Node next = chain.back()[parts[i]];
      if (next.IsDefined() && !next.IsNull() && !next.IsMap()) {
        return Error{key + ": " + parts[i] + " is not a mapping in " + s.name};
      }
      chain.push_back(next);
    }
    chain.back()[parts.back()] = parsed;
  }
  YAML::Emitter out;
  out << root;
  const std::string base = s.path.empty() ? "." : fs::path(s.path).parent_path().string();
  auto result = parse_scenario(out.c_str(), (s.path.empty() ? s.name : s.path) + " [" + label + "]", base);
  if (!result) return result.error();
  Scenario r = std::move(result).value();
  r.name = s.name;
  r.path = s.path;
  r.lines = s.lines;  // the emitted text's lines are not the file's: the base's, where it has the key
  return r;
}

Result<Scenario> with_override(const Scenario& s, const std::string& key, const std::string& value) {
  return with_overrides(s, {{key, value}});
}

Result<SweepSpec> parse_sweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    return Error{"--sweep = '" + text + "': expected KEY=V1,V2,... (e.g. profile.jmax=20,40,80)"};
  }
  SweepSpec spec;
  spec.key = text.substr(0, eq);
  // split on commas outside brackets
  std::string current;
  int depth = 0;
  for (char c : text.substr(eq + 1)) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      spec.values.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  spec.values.push_back(current);
  for (const auto& v : spec.values) {
    if (v.empty()) return Error{"--sweep = '" + text + "': an empty value"};
  }
  return spec;
}

Result<SweepPlan> sweep_plan_of(const Scenario& base, const SweepSpec& spec, const std::vector<std::string>& profiles) {
  if (spec.key == "profile") {
    return Error{
        "--sweep = 'profile=...': the profiles are chosen with --profiles (sweep a key inside it: profile.jmax)"};
  }
  if (profiles.empty()) return Error{"--profiles: no profile named"};
  // every value is validated before anything runs
  for (const auto& v : spec.values) {
    if (auto s = with_override(base, spec.key, v); !s) return s.error();
  }
  SweepPlan plan;
  plan.name = "compare --sweep " + spec.key;
  plan.path = base.path.empty() ? base.name : base.path;
  plan.base = base;
  plan.axes = {SweepAxis{spec.key, 0, spec.values}, SweepAxis{"profile", 0, profiles}};
  plan.runs = expand_grid(plan.axes, base.profile.type);
  return plan;
}

Result<SweepPlan> parse_sweep_plan(const std::string& text, const std::string& source, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    return Error{source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML (" + one_line(e.msg) + ")"};
  }
  const YamlReader r(source);
  if (!root.IsMap()) return r.error(root, "(top level)", "expected a mapping with scenario: and grid:");
  if (auto e = r.known_keys(root, "", {"name", "scenario", "grid"})) return *e;

  SweepPlan plan;
  plan.path = source;
  plan.name = fs::path(source).stem().string();
  if (root["name"]) {
    if (!root["name"].IsScalar() || root["name"].Scalar().empty()) {
      return r.error(root["name"], "name", "expected a non-empty string");
    }
    plan.name = root["name"].Scalar();
    if (auto e = check_output_name("name", plan.name)) return r.error(root["name"], "name", e->message.substr(7));
  } else if (auto e = check_output_name("name", plan.name)) {
    return Error{source + ": " + e->message + "; give `name:`"};
  }

  // the base scenario, relative to the sweep file
  const YAML::Node sc = root["scenario"];
  if (!sc) return r.error(root, "scenario", "missing (the base scenario file, relative to this file)");
  if (!sc.IsScalar() || sc.Scalar().empty()) return r.error(sc, "scenario", "expected a file name");
  const fs::path scenario_path = fs::path(sc.Scalar()).is_absolute() ? fs::path(sc.Scalar())
                                                                     : fs::path(base_dir) / sc.Scalar();
  if (!fs::is_regular_file(scenario_path)) {
    return r.error(sc, "scenario", "'" + sc.Scalar() + "': no such file (" + scenario_path.string() + ")");
  }
  auto base = load_scenario(scenario_path.lexically_normal().string());
  if (!base) return r.error(sc, "scenario", base.error().message);
  plan.base = std::move(base).value();

  // the grid, each value checked against the base scenario
  const YAML::Node grid = root["grid"];
  if (!grid) return r.error(root, "grid", "missing (a mapping from scenario keys to lists or ranges)");
  if (!grid.IsMap() || grid.size() == 0) {
    return r.error(grid, "grid", "expected a mapping from scenario keys to lists or ranges");
  }
  std::set<std::string> keys;
  double total = 1;
  for (const auto& kv : grid) {
    SweepAxis axis;
    if (!kv.first.IsScalar()) return r.error(kv.first, "grid", "a key must be a plain name");
    axis.key = kv.first.Scalar();
    axis.line = kv.first.Mark().line + 1;
    const std::string path = "grid." + axis.key;
    if (!keys.insert(axis.key).second) return r.error(kv.first, path, "duplicate key");
    const YAML::Node& v = kv.second;
    if (v.IsSequence()) {
      if (v.size() == 0) return r.error(v, path, "an empty list (give at least one value)");
      for (const auto& item : v) axis.values.push_back(yaml_text(item));
    } else if (v.IsMap()) {
      auto values = range_values(r, v, path);
      if (!values) return values.error();
      axis.values = std::move(values).value();
    } else {
      return r.error(v, path, "expected a list [a, b, ...] or a range {from, to, step}");
    }
    std::set<std::string> distinct;
    for (const auto& value : axis.values) {
      if (!distinct.insert(value).second) return r.error(v, path, "the value " + value + " appears twice");
      if (axis.key == "profile") {
        const auto name = parse_profile_name(value);
        if (!name) return r.error(v, path, name.error().message);
        if (!planners::family_from_name(name->family)) {
          return r.error(v, path, "'" + value + "' is not a point-to-point profile (" + planners::family_names() + ")");
        }
        continue;
      }
      if (auto s = with_overrides(plan.base, {{axis.key, value}}); !s) {
        return r.error(v, path + " = " + value, s.error().message);
      }
    }
    total *= static_cast<double>(axis.values.size());
    if (total > static_cast<double>(kMaxSweepRuns)) {
      return r.error(v, path, "the grid expands to more than " + std::to_string(kMaxSweepRuns) + " runs");
    }
    plan.axes.push_back(std::move(axis));
  }

  plan.runs = expand_grid(plan.axes, plan.base.profile.type);
  return plan;
}

std::vector<SweepRun> expand_grid(const std::vector<SweepAxis>& axes, const std::string& default_profile) {
  // the Cartesian product, first key slowest
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  std::vector<SweepRun> runs(n);
  for (std::size_t i = 0; i < n; ++i) {
    SweepRun& run = runs[i];
    run.index = i;
    run.id = id_of(i, n);
    run.values.resize(axes.size());
    run.profile = default_profile;
    std::size_t rest = i;
    for (std::size_t a = axes.size(); a-- > 0;) {
      const auto& values = axes[a].values;
      run.values[a] = values[rest % values.size()];
      rest /= values.size();
    }
    for (std::size_t a = 0; a < axes.size(); ++a) {
      if (axes[a].key == "profile" || axes[a].key == "profile.type") run.profile = run.values[a];
    }
  }
  return runs;
}

Result<SweepPlan> load_sweep(const std::string& path) {
  auto text = read_input_file(path, kMaxScenarioBytes, "sweep file");
  if (!text) return text.error();
  return parse_sweep_plan(*text, path, fs::path(path).parent_path().string());
}

Result<Scenario> scenario_of(const SweepPlan& plan, const SweepRun& run) {
  std::vector<std::pair<std::string, std::string>> overrides;
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    if (plan.axes[a].key != "profile") overrides.emplace_back(plan.axes[a].key, run.values[a]);
  }
  if (overrides.empty()) return plan.base;
  return with_overrides(plan.base, overrides);
}

Result<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto whole = [](const std::string& s, std::size_t& out) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9) return false;
    out = std::stoul(s);
    return true;
  };
  Shard shard;
  if (slash == std::string::npos || !whole(text.substr(0, slash), shard.index) ||
      !whole(text.substr(slash + 1), shard.count)) {
    return Error{"--shard = '" + text + "': expected I/N with whole numbers, e.g. 0/4"};
  }
  if (shard.count < 1) return Error{"--shard = '" + text + "': N must be at least 1"};
  if (shard.index >= shard.count) {
    return Error{"--shard = '" + text + "': I must be in 0.." + std::to_string(shard.count - 1) +
                 " (shards count from 0)"};
  }
  return shard;
}

Result<std::optional<Shard>> shard_from_environment(const std::function<const char*(const char*)>& getenv) {
  const char* id = getenv("SLURM_ARRAY_TASK_ID");
  if (id == nullptr || *id == '\0') return std::optional<Shard>();
  auto integer = [&](const char* name, long fallback, long& out) -> std::optional<Error> {
    const char* v = getenv(name);
    if (v == nullptr || *v == '\0') {
      if (fallback < 0) return Error{std::string(name) + ": not set (SLURM_ARRAY_TASK_ID is)"};
      out = fallback;
      return std::nullopt;
    }
    char* end = nullptr;
    errno = 0;
    out = std::strtol(v, &end, 10);
    if (*end != '\0' || errno != 0 || out < 0) return Error{std::string(name) + " = '" + v + "': not a whole number"};
    return std::nullopt;
  };
  long task = 0, count = 0, min = 0, step = 1;
  if (auto e = integer("SLURM_ARRAY_TASK_ID", -1, task)) return *e;
  if (auto e = integer("SLURM_ARRAY_TASK_COUNT", -1, count)) return *e;
  if (auto e = integer("SLURM_ARRAY_TASK_MIN", 0, min)) return *e;
  if (auto e = integer("SLURM_ARRAY_TASK_STEP", 1, step)) return *e;
  const std::string vars = "SLURM_ARRAY_TASK_ID = " + std::to_string(task) + ", _MIN = " + std::to_string(min) +
                           ", _STEP = " + std::to_string(step) + ", _COUNT = " + std::to_string(count);
  if (count < 1 || step < 1 || task < min || (task - min) % step != 0 || (task - min) / step >= count) {
    return Error{vars + ": not the tasks of an evenly spaced array (use --array=0-(N-1), or --shard I/N)"};
  }
  return std::optional<Shard>(Shard{static_cast<std::size_t>((task - min) / step), static_cast<std::size_t>(count)});
}

std::vector<std::size_t> shard_runs(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = shard.index; i < total; i += shard.count) out.push_back(i);
  return out;
}

}  // namespace trajsim::sim
