#include "trajsim/scenario/samples_file.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "trajsim/io/input_file.hpp"
#include "trajsim/io/text.hpp"
#include "yaml_reader.hpp"

namespace trajsim::sim {
namespace {

// the fields of one CSV line (no quoting: names and numbers only), spaces around them trimmed
std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view f = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    out.push_back(f);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

Result<SamplesFile> parse_samples_csv(std::string_view text, const std::string& source) {
  SamplesFile out;
  std::vector<std::string> header;
  std::size_t n = 0;  // joints
  int groups = 0;     // 1: q; 2: q, qd; 3: q, qd, qdd
  std::size_t line_no = 0;
  std::size_t pos = 0;
  double t0 = 0;
  auto& st = out.samples.states;
  while (pos <= text.size()) {
    const std::size_t end = text.find('\n', pos);
    std::string_view line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() + 1 : end + 1;
    ++line_no;
    const std::string at = source + ":" + std::to_string(line_no) + ": ";
    std::string_view trimmed = line;
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) trimmed.remove_prefix(1);
    if (trimmed.empty() || trimmed == "\r" || trimmed.front() == '#') continue;
    const auto f = fields(line);
    if (header.empty()) {
      // t, then q:NAME..., then the same names as qd: and qdd:
      if (f[0] != "t") return Error{at + "column 1: '" + std::string(f[0]) + "': the first column is t (time [s])"};
      std::size_t k = 1;
      while (k < f.size() && f[k].substr(0, 2) == "q:") {
        if (f[k].size() == 2) return Error{at + "column " + std::to_string(k + 1) + ": 'q:' names no joint"};
        out.joints.emplace_back(f[k].substr(2));
        ++k;
      }
      n = out.joints.size();
      if (n == 0) return Error{at + "no position column (q:JOINT after t)"};
      groups = 1;
      for (const char* prefix : {"qd:", "qdd:"}) {
        if (k == f.size()) break;
        for (std::size_t j = 0; j < n; ++j, ++k) {
          const std::string want = prefix + out.joints[j];
          if (k >= f.size() || f[k] != want) {
            return Error{at + "column " + std::to_string(k + 1) + ": " +
                         (k < f.size() ? "'" + std::string(f[k]) + "'" : std::string("missing")) + ": expected '" +
                         want + "' (the " + (groups == 1 ? "velocity" : "acceleration") +
                         " columns name the position columns' joints in their order)"};
          }
        }
        ++groups;
      }
      if (k != f.size()) {
        return Error{at + "column " + std::to_string(k + 1) + ": '" + std::string(f[k]) +
                     "': unexpected (after t: q:JOINT columns, then optionally qd:JOINT, then qdd:JOINT)"};
      }
      header.assign(f.begin(), f.end());
      continue;
    }
    if (f.size() != header.size()) {
      return Error{at + std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size())};
    }
    if (out.samples.times.size() == kMaxSamples) {
      return Error{at + "more than " + std::to_string(kMaxSamples) + " samples"};
    }
    std::vector<double> row(f.size());
    for (std::size_t k = 0; k < f.size(); ++k) {
      const auto [ptr, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), row[k]);
      if (ec != std::errc() || ptr != f[k].data() + f[k].size() || f[k].empty() || !std::isfinite(row[k])) {
        return Error{at + "column " + std::to_string(k + 1) + " (" + header[k] + "): '" + std::string(f[k]) +
                     "' is not a finite number"};
      }
    }
    if (out.samples.times.empty()) {
      t0 = row[0];
    } else if (!(row[0] - t0 > out.samples.times.back())) {
      return Error{at + "column 1 (t): " + format_number(row[0]) + " s: times must increase strictly"};
    }
    out.samples.times.push_back(row[0] - t0);
    st.q.emplace_back(row.begin() + 1, row.begin() + 1 + n);
    if (groups >= 2) st.v.emplace_back(row.begin() + 1 + n, row.begin() + 1 + 2 * n);
    if (groups == 3) st.a.emplace_back(row.begin() + 1 + 2 * n, row.end());
  }
  if (header.empty()) return Error{source + ": no header (t,q:JOINT,...)"};
  if (out.samples.times.size() < 2) {
    return Error{source + ": " + std::to_string(out.samples.times.size()) + " samples; a trajectory needs at least 2"};
  }
  return out;
}

namespace {

// time_from_start: {sec, nanosec} (ROS 2), {secs, nsecs} (ROS 1) or a number of seconds
Err read_time(const YamlReader& r, const YAML::Node& n, const std::string& path, double& out) {
  if (n.IsScalar()) return r.number(n, path, out);
  const bool ros2 = n.IsMap() && n["sec"];
  if (auto e = r.known_keys(n, path,
                            ros2 ? std::initializer_list<const char*>{"sec", "nanosec"}
                                 : std::initializer_list<const char*>{"secs", "nsecs"})) {
    return e;
  }
  double sec = 0, nsec = 0;
  const char* s = ros2 ? "sec" : "secs";
  const char* ns = ros2 ? "nanosec" : "nsecs";
  if (!n[s]) return r.error(n, path, std::string("missing ") + s);
  if (auto e = r.number(n[s], path + "." + s, sec)) return e;
  if (n[ns]) {
    if (auto e = r.number(n[ns], path + "." + ns, nsec)) return e;
  }
  out = sec + nsec * 1e-9;
  return std::nullopt;
}

Err read_joint_trajectory(const YamlReader& r, const YAML::Node& root, SamplesFile& out) {
  if (auto e = r.known_keys(root, "", {"header", "joint_names", "points"})) return e;
  if (!root["joint_names"]) return r.error(root, "joint_names", "missing (the joints, in the points' order)");
  const YAML::Node names = root["joint_names"];
  if (!names.IsSequence() || names.size() == 0) return r.error(names, "joint_names", "expected a list of names");
  for (std::size_t j = 0; j < names.size(); ++j) {
    std::string name;
    if (auto e = r.text(names[j], "joint_names[" + std::to_string(j) + "]", name)) return e;
    out.joints.push_back(name);
  }
  const std::size_t n = out.joints.size();
  if (!root["points"]) return r.error(root, "points", "missing (the trajectory's points)");
  const YAML::Node points = root["points"];
  if (!points.IsSequence()) return r.error(points, "points", "expected a list of points");
  if (points.size() > kMaxSamples) {
    return r.error(points, "points", std::to_string(points.size()) + " points; at most " + std::to_string(kMaxSamples));
  }
  auto& st = out.samples.states;
  double t0 = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string at = "points[" + std::to_string(k) + "]";
    const YAML::Node p = points[k];
    if (auto e = r.known_keys(p, at, {"positions", "velocities", "accelerations", "effort", "time_from_start"})) {
      return e;
    }
    std::vector<double> row[3];
    const char* keys[3] = {"positions", "velocities", "accelerations"};
    for (int g = 0; g < 3; ++g) {
      const YAML::Node v = p[keys[g]];
      if (!v) {
        if (g == 0) return r.error(p, at + ".positions", "missing");
        continue;
      }
      if (!v.IsSequence()) return r.error(v, at + "." + keys[g], "expected a list of numbers");
      for (std::size_t j = 0; j < v.size(); ++j) {
        double x;
        if (auto e = r.number(v[j], at + "." + keys[g] + "[" + std::to_string(j) + "]", x)) return e;
        row[g].push_back(x);
      }
      if (!row[g].empty() && row[g].size() != n) {
        return r.error(v, at + "." + keys[g],
                       std::to_string(row[g].size()) + " values for " + std::to_string(n) + " joint_names");
      }
    }
    if (row[0].empty()) return r.error(p, at + ".positions", "empty (one value per joint)");
    for (int g = 1; g < 3; ++g) {
      // given at every point or at none
      const auto& rows = g == 1 ? st.v : st.a;
      const bool before = k == 0 ? !row[g].empty() : !rows.empty();
      if (row[g].empty() == before) {
        return r.error(p, at + "." + keys[g],
                       row[g].empty() ? "missing here, given at earlier points (give them at every point or none)"
                                      : "given here, not at earlier points (give them at every point or none)");
      }
    }
    if (!p["time_from_start"]) return r.error(p, at + ".time_from_start", "missing");
    double t = 0;
    if (auto e = read_time(r, p["time_from_start"], at + ".time_from_start", t)) return e;
    if (k == 0) {
      t0 = t;
    } else if (!(t - t0 > out.samples.times.back())) {
      return r.error(p["time_from_start"], at + ".time_from_start",
                     format_number(t) + " s: times must increase strictly");
    }
    out.samples.times.push_back(t - t0);
    st.q.push_back(row[0]);
    if (!row[1].empty()) st.v.push_back(row[1]);
    if (!row[2].empty()) st.a.push_back(row[2]);
  }
  if (out.samples.times.size() < 2) {
    return r.error(points, "points",
                   std::to_string(out.samples.times.size()) + " points; a trajectory needs at least 2");
  }
  if (!st.a.empty() && st.v.empty()) {
    return r.error(points, "points", "accelerations without velocities (give both, or velocities alone)");
  }
  return std::nullopt;
}

}  // namespace

Result<SamplesFile> parse_joint_trajectory_yaml(const std::string& text, const std::string& source) {
  return parse_yaml<SamplesFile>(text, source, "trajectory",
                                 [](const YamlReader& r, const YAML::Node& root) -> Result<SamplesFile> {
                                   SamplesFile out;
                                   if (auto e = read_joint_trajectory(r, root, out)) return *e;
                                   return out;
                                 });
}

Result<SamplesFile> load_samples_file(const std::string& path) {
  auto text = read_input_file(path, kMaxTableBytes, "trajectory file");
  if (!text) return text.error();
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml") return parse_joint_trajectory_yaml(*text, path);
  return parse_samples_csv(*text, path);
}

}  // namespace trajsim::sim
