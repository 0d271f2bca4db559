#include "trajsim/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>

#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/io/input_file.hpp"
#include "trajsim/io/text.hpp"
#include "yaml_reader.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// one entry of profile.shaper at `path`
Err read_shaper(const YamlReader& r, const YAML::Node& n, const std::string& path, ShaperSpec& out) {
  if (!n.IsMap()) return r.error(n, path, "expected a mapping {type, frequency_hz, damping_ratio} or {type, mode}");
  if (auto e = r.known_keys(n, path, {"type", "frequency_hz", "damping_ratio", "mode"})) return e;
  if (present(n["type"])) {
    std::string name;
    if (auto e = r.text(n["type"], path + ".type", name)) return e;
    out.type = planners::shaper_from_name(name);
    if (!out.type) {
      return r.error(n["type"], path + ".type",
                     "'" + name + "' is not a shaper (" + planners::shaper_names(", ") + ")");
    }
  }
  const bool freq = present(n["frequency_hz"]), mode = present(n["mode"]);
  if (freq == mode) {
    return r.error(n, path,
                   freq ? "give either frequency_hz or mode, not both"
                        : "missing the mode to shape for: frequency_hz (with damping_ratio) or mode (1, 2, ... or "
                          "dominant)");
  }
  if (freq) {
    double f;
    if (auto e = r.positive(n["frequency_hz"], path + ".frequency_hz", f)) return e;
    out.frequency_hz = f;
    if (present(n["damping_ratio"])) {
      if (auto e = r.number(n["damping_ratio"], path + ".damping_ratio", out.damping_ratio)) return e;
      if (!(out.damping_ratio >= 0 && out.damping_ratio < 1)) {
        return r.error(n["damping_ratio"], path + ".damping_ratio",
                       format_number(out.damping_ratio) + " must be in [0, 1)");
      }
    }
    return std::nullopt;
  }
  if (present(n["damping_ratio"])) {
    return r.error(n["damping_ratio"], path + ".damping_ratio",
                   "comes from the model's mode: give it with frequency_hz only");
  }
  std::string m;
  if (auto e = r.text(n["mode"], path + ".mode", m)) return e;
  if (m == "dominant") {
    out.mode = 0;
    return std::nullopt;
  }
  int k = 0;
  const auto [end, ec] = std::from_chars(m.data(), m.data() + m.size(), k);
  if (ec != std::errc() || end != m.data() + m.size() || k < 1) {
    return r.error(n["mode"], path + ".mode", "'" + m + "' is not a mode number (1, 2, ...) or dominant");
  }
  out.mode = k;
  return std::nullopt;
}

// profile.file: the samples profile's trajectory, loaded; start and goal from its first and last
// samples, or checked against them
Err read_samples(const YamlReader& r, const YAML::Node& root, const std::string& base_dir, Scenario& s) {
  const YAML::Node& n = root["profile"];
  if (!present(n["file"])) {
    if (s.profile.type == "samples") {
      return r.error(n, "profile.file", "missing (the samples profile's trajectory: a CSV of t,q:JOINT,...)");
    }
    return std::nullopt;
  }
  if (s.cartesian) return r.error(n["file"], "profile.file", "not used with `path:` (the path sets the move)");
  if (s.profile.type != "samples") {
    return r.error(n["file"], "profile.file",
                   "the samples profile's trajectory, but profile.type is '" + s.profile.type + "'");
  }
  std::string file;
  if (auto e = r.text(n["file"], "profile.file", file)) return e;
  const fs::path f(file);
  s.profile.file = (f.is_absolute() ? f : fs::path(base_dir) / f).lexically_normal().string();
  auto loaded = load_samples_file(s.profile.file);
  if (!loaded) return r.error(n["file"], "profile.file", loaded.error().message);
  const auto& q = loaded->samples.states.q;
  for (auto [key, ends, row] : {std::tuple{"start", &s.start, &q.front()}, {"goal", &s.goal, &q.back()}}) {
    if (ends->empty()) {
      *ends = *row;
      continue;
    }
    if (ends->size() != row->size()) {
      return r.error(root[key], key,
                     std::to_string(ends->size()) + " joints, the trajectory file " + std::to_string(row->size()));
    }
    for (std::size_t j = 0; j < row->size(); ++j) {
      if (std::abs((*ends)[j] - (*row)[j]) > 1e-9 * (1 + std::abs((*row)[j]))) {
        return r.error(root[key], key,
                       "joint " + std::to_string(j) + " is " + format_number((*ends)[j]) + ", the trajectory file's " +
                           (std::string_view(key) == "start" ? "first" : "last") + " sample " +
                           format_number((*row)[j]) + " (leave " + key + " out to take the file's)");
      }
    }
  }
  s.profile.samples = std::move(loaded).value();
  return std::nullopt;
}

Err read_profile(const YamlReader& r, const YAML::Node& n, ProfileSpec& p) {
  if (auto e = r.known_keys(n, "profile",
                            {"type", "duration", "vmax", "amax", "jmax", "weight_time", "weight_jerk", "jerk_objective",
                             "torque_fraction", "file", "limits_file", "shaper"})) {
    return e;
  }
  if (present(n["shaper"])) {
    const YAML::Node& sh = n["shaper"];
    if (sh.IsSequence()) {
      if (sh.size() == 0) return r.error(sh, "profile.shaper", "an empty list: give one shaper or leave the key out");
      for (std::size_t i = 0; i < sh.size(); ++i) {
        ShaperSpec spec;
        if (auto e = read_shaper(r, sh[i], "profile.shaper[" + std::to_string(i) + "]", spec)) return e;
        p.shaper.push_back(spec);
      }
    } else {
      ShaperSpec spec;
      if (auto e = read_shaper(r, sh, "profile.shaper", spec)) return e;
      p.shaper.push_back(spec);
    }
    for (const auto& spec : p.shaper) {
      if (spec.type.has_value() != p.shaper.front().type.has_value()) {
        return r.error(sh, "profile.shaper", "either every entry names its type or none does");
      }
    }
  }
  if (present(n["type"])) {
    if (auto e = r.text(n["type"], "profile.type", p.type)) return e;
  }
  if (present(n["duration"])) {
    double d;
    if (auto e = r.positive(n["duration"], "profile.duration", d)) return e;
    p.duration = d;
  }
  if (present(n["weight_time"])) {
    if (auto e = r.positive(n["weight_time"], "profile.weight_time", p.weight_time)) return e;
  }
  if (present(n["weight_jerk"])) {
    if (auto e = r.number(n["weight_jerk"], "profile.weight_jerk", p.weight_jerk)) return e;
    if (p.weight_jerk < 0) {
      return r.error(n["weight_jerk"], "profile.weight_jerk", format_number(p.weight_jerk) + " must not be negative");
    }
  }
  if (present(n["jerk_objective"])) {
    if (auto e = r.text(n["jerk_objective"], "profile.jerk_objective", p.jerk_objective)) return e;
    if (p.jerk_objective != "integral" && p.jerk_objective != "max") {
      return r.error(n["jerk_objective"], "profile.jerk_objective",
                     "'" + p.jerk_objective + "' is not an objective (integral, max)");
    }
  }
  if (present(n["torque_fraction"])) {
    if (auto e = r.positive(n["torque_fraction"], "profile.torque_fraction", p.torque_fraction)) return e;
    if (p.torque_fraction > 1) {
      return r.error(n["torque_fraction"], "profile.torque_fraction",
                     format_number(p.torque_fraction) + " is above 1 (a fraction of the effort limits)");
    }
  }
  const std::pair<const char*, std::vector<double>*> limits[] = {
      {"vmax", &p.vmax}, {"amax", &p.amax}, {"jmax", &p.jmax}};
  for (const auto& [key, out] : limits) {
    if (!present(n[key])) continue;
    const std::string path = std::string("profile.") + key;
    if (auto e = r.numbers(n[key], path, *out)) return e;
    for (double x : *out) {
      if (!(x > 0)) return r.error(n[key], path, format_number(x) + " must be positive");
    }
  }
  return std::nullopt;
}

Err read_controller(const YamlReader& r, const YAML::Node& n, ControllerSpec& c) {
  if (auto e = r.known_keys(
          n, "controller",
          {"type", "kp", "kd", "position_bandwidth", "velocity_bandwidth", "integral_bandwidth", "payload_mass"})) {
    return e;
  }
  if (present(n["type"])) {
    std::string name;
    if (auto e = r.text(n["type"], "controller.type", name)) return e;
    const auto type = controller_from_name(name);
    if (!type) {
      return r.error(n["type"], "controller.type", "'" + name + "' is not a controller (" + controller_names() + ")");
    }
    c.type = *type;
  }
  // the servo takes bandwidths, the others gains: each refuses the other's keys
  const bool servo = c.type == ControllerType::servo;
  for (const char* key : {"kp", "kd", "position_bandwidth", "velocity_bandwidth", "integral_bandwidth"}) {
    const bool gain = key[0] == 'k';
    if (present(n[key]) && gain == servo) {
      return r.error(
          n[key], std::string("controller.") + key,
          servo ? "not a servo setting (it takes position_bandwidth, velocity_bandwidth, integral_bandwidth [Hz])"
                : std::string("a servo setting; controller.type '") + controller_name(c.type) + "' takes kp and kd");
    }
  }
  if (servo) {
    const std::pair<const char*, double*> bands[] = {{"position_bandwidth", &c.position_bandwidth},
                                                     {"velocity_bandwidth", &c.velocity_bandwidth},
                                                     {"integral_bandwidth", &c.integral_bandwidth}};
    for (const auto& [key, out] : bands) {
      const std::string path = std::string("controller.") + key;
      if (!present(n[key])) return r.error(n, path, "missing (a bandwidth [Hz])");
      if (auto e = r.number(n[key], path, *out)) return e;
      if (!(*out > 0)) return r.error(n[key], path, format_number(*out) + " must be positive");
    }
    // a cascade's inner loop is the fastest; with it, the rigid joint's loop is stable (Routh:
    // w_v (w_p + w_i) > w_p w_i)
    for (const auto& [key, out] : {bands[0], bands[2]}) {
      if (!(c.velocity_bandwidth > *out)) {
        return r.error(n["velocity_bandwidth"], "controller.velocity_bandwidth",
                       format_number(c.velocity_bandwidth) + " Hz must be above controller." + key + " (" +
                           format_number(*out) + " Hz): the velocity loop is the cascade's inner, fastest loop");
      }
    }
  } else {
    const std::pair<const char*, std::vector<double>*> gains[] = {{"kp", &c.kp}, {"kd", &c.kd}};
    for (const auto& [key, out] : gains) {
      const std::string path = std::string("controller.") + key;
      if (!present(n[key])) return r.error(n, path, "missing (a gain, or one per joint)");
      if (auto e = r.numbers(n[key], path, *out)) return e;
      for (double x : *out) {
        if (x < 0) return r.error(n[key], path, format_number(x) + " must not be negative");
      }
    }
  }
  if (present(n["payload_mass"])) {
    if (auto e = r.number(n["payload_mass"], "controller.payload_mass", c.payload_mass)) return e;
    if (c.payload_mass < 0) return r.error(n["payload_mass"], "controller.payload_mass", "must not be negative");
  }
  return std::nullopt;
}

Err read_compliance(const YamlReader& r, const YAML::Node& n, ComplianceSpec& c) {
  if (auto e = r.known_keys(n, "compliance", {"stiffness", "damping", "frequency_hz", "damping_ratio", "joints"})) {
    return e;
  }
  c.present = true;
  c.line = n.Mark().line + 1;
  // a value or a list, each checked against its rule
  auto values = [&](const char* key, std::vector<double>& out, int& line, bool zero_ok) -> Err {
    if (!present(n[key])) return std::nullopt;
    const std::string path = std::string("compliance.") + key;
    if (auto e = r.numbers(n[key], path, out)) return e;
    line = n[key].Mark().line + 1;
    for (double x : out) {
      if (zero_ok ? x < 0 : !(x > 0)) {
        return r.error(n[key], path, format_number(x) + (zero_ok ? " must not be negative" : " must be positive"));
      }
    }
    return std::nullopt;
  };
  if (auto e = values("stiffness", c.stiffness, c.stiffness_line, false)) return e;
  if (auto e = values("damping", c.damping, c.damping_line, true)) return e;
  if (present(n["frequency_hz"])) {
    double f;
    if (auto e = r.positive(n["frequency_hz"], "compliance.frequency_hz", f)) return e;
    if (!c.stiffness.empty()) {
      return r.error(n["frequency_hz"], "compliance.frequency_hz", "sets the stiffness: give either it or `stiffness`");
    }
    c.frequency_hz = f;
  }
  if (present(n["damping_ratio"])) {
    double z;
    if (auto e = r.number(n["damping_ratio"], "compliance.damping_ratio", z)) return e;
    if (!(z >= 0 && z < 1)) {
      return r.error(n["damping_ratio"], "compliance.damping_ratio", format_number(z) + " must be in [0, 1)");
    }
    if (!c.damping.empty()) {
      return r.error(n["damping_ratio"], "compliance.damping_ratio", "sets the damping: give either it or `damping`");
    }
    c.damping_ratio = z;
  }
  if (present(n["joints"])) {
    const YAML::Node js = n["joints"];
    // any joint name goes here (the robot checks them); the shape and duplicates are checked now
    if (!js.IsMap()) return r.error(js, "compliance.joints", "expected a mapping of passive joint names");
    std::set<std::string> seen;
    for (const auto& kv : js) {
      JointComplianceSpec j;
      j.name = kv.first.as<std::string>();
      j.line = kv.first.Mark().line + 1;
      const std::string path = "compliance.joints." + j.name;
      if (!seen.insert(j.name).second) return r.error(kv.first, path, "duplicate key");
      if (auto e = r.known_keys(kv.second, path, {"stiffness", "damping"})) return e;
      if (present(kv.second["stiffness"])) {
        double k;
        if (auto e = r.positive(kv.second["stiffness"], path + ".stiffness", k)) return e;
        j.stiffness = k;
      }
      if (present(kv.second["damping"])) {
        double d;
        if (auto e = r.number(kv.second["damping"], path + ".damping", d)) return e;
        if (d < 0) return r.error(kv.second["damping"], path + ".damping", format_number(d) + " must not be negative");
        j.damping = d;
      }
      c.joints.push_back(j);
    }
  }
  return std::nullopt;
}

Err read_render(const YamlReader& r, const YAML::Node& n, RenderSpec& v) {
  if (auto e = r.known_keys(
          n, "render",
          {"camera", "lookat", "distance", "azimuth", "elevation", "width", "height", "fps", "robot_alpha"})) {
    return e;
  }
  if (present(n["camera"])) {
    if (auto e = r.text(n["camera"], "render.camera", v.camera)) return e;
    if (v.camera != "auto" && v.camera != "fixed" && v.camera != "track_tool") {
      return r.error(n["camera"], "render.camera", "'" + v.camera + "' is not a camera (auto, fixed, track_tool)");
    }
  }
  if (present(n["lookat"])) {
    if (auto e = r.numbers(n["lookat"], "render.lookat", v.lookat)) return e;
    if (v.lookat.size() != 3) return r.error(n["lookat"], "render.lookat", "expected 3 coordinates [m]");
  }
  if (v.camera == "fixed" && v.lookat.empty()) {
    return r.error(n, "render.lookat", "missing: a fixed camera needs the point it looks at");
  }
  if (v.camera != "fixed" && !v.lookat.empty()) {
    return r.error(n["lookat"], "render.lookat", "only a fixed camera has a lookat point (camera: fixed)");
  }
  if (present(n["distance"])) {
    if (auto e = r.positive(n["distance"], "render.distance", v.distance)) return e;
  }
  if (present(n["azimuth"])) {
    double a;
    if (auto e = r.number(n["azimuth"], "render.azimuth", a)) return e;
    v.azimuth = a;
  }
  if (present(n["elevation"])) {
    if (auto e = r.number(n["elevation"], "render.elevation", v.elevation)) return e;
    if (!(v.elevation > -90 && v.elevation < 90)) {
      return r.error(n["elevation"], "render.elevation", format_number(v.elevation) + " must be in (-90, 90) degrees");
    }
  }
  for (auto [key, dst] : {std::pair{"width", &v.width}, {"height", &v.height}}) {
    if (!present(n[key])) continue;
    const std::string path = std::string("render.") + key;
    double x;
    if (auto e = r.number(n[key], path, x)) return e;
    if (x != std::floor(x) || x < 16 || x > 8192 || static_cast<long>(x) % 2 != 0) {
      return r.error(n[key], path, format_number(x) + " must be an even number of pixels in [16, 8192]");
    }
    *dst = static_cast<int>(x);
  }
  if (present(n["fps"])) {
    if (auto e = r.positive(n["fps"], "render.fps", v.fps)) return e;
    if (v.fps > 1000) return r.error(n["fps"], "render.fps", format_number(v.fps) + " must be at most 1000");
  }
  if (present(n["robot_alpha"])) {
    if (auto e = r.positive(n["robot_alpha"], "render.robot_alpha", v.robot_alpha)) return e;
    if (v.robot_alpha > 1) {
      return r.error(n["robot_alpha"], "render.robot_alpha", format_number(v.robot_alpha) + " must be in (0, 1]");
    }
  }
  return std::nullopt;
}

// sensor noise, torque pulses, a payload change: each checked against its rule
Err read_disturbances(const YamlReader& r, const YAML::Node& n, DisturbanceSpec& d) {
  if (auto e = r.known_keys(n, "disturbances", {"sensor_noise", "torque_impulses", "payload_change", "stop"})) {
    return e;
  }
  d.present = true;
  auto non_negative = [&](const YAML::Node& v, const std::string& path, double& out) -> Err {
    if (auto e = r.number(v, path, out)) return e;
    if (out < 0) return r.error(v, path, format_number(out) + " must not be negative");
    return std::nullopt;
  };
  if (present(n["sensor_noise"])) {
    const YAML::Node sn = n["sensor_noise"];
    if (auto e = r.known_keys(sn, "disturbances.sensor_noise", {"position", "velocity", "seed"})) return e;
    SensorNoiseSpec noise;
    noise.line = sn.Mark().line + 1;
    for (auto [key, dst] : {std::pair{"position", &noise.position}, {"velocity", &noise.velocity}}) {
      if (!present(sn[key])) continue;
      const std::string path = std::string("disturbances.sensor_noise.") + key;
      if (auto e = r.numbers(sn[key], path, *dst)) return e;
      for (double x : *dst) {
        if (x < 0) return r.error(sn[key], path, format_number(x) + " must not be negative (a standard deviation)");
      }
    }
    if (present(sn["seed"])) {
      // digits only (from_chars takes no sign): yaml-cpp would wrap "-1" around into an unsigned
      const YAML::Node seed = sn["seed"];
      const std::string path = "disturbances.sensor_noise.seed";
      const std::string digits = seed.IsScalar() ? seed.Scalar() : "";
      const char* end = digits.data() + digits.size();
      const auto [stop, ec] = std::from_chars(digits.data(), end, noise.seed);
      if (digits.empty() || ec != std::errc() || stop != end) {
        return r.error(seed, path, "'" + digits + "' must be a whole number in [0, 2^64)");
      }
    }
    d.sensor_noise = noise;
  }
  if (present(n["torque_impulses"])) {
    const YAML::Node list = n["torque_impulses"];
    if (!list.IsSequence()) return r.error(list, "disturbances.torque_impulses", "expected a list of pulses");
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node p = list[i];
      const std::string path = "disturbances.torque_impulses[" + std::to_string(i) + "]";
      if (auto e = r.known_keys(p, path, {"joint", "time", "duration", "torque"})) return e;
      TorqueImpulseSpec pulse;
      pulse.line = p.Mark().line + 1;
      for (const char* key : {"joint", "time", "duration", "torque"}) {
        if (!present(p[key])) return r.error(p, path + "." + key, "missing");
      }
      // the joint: an index, or a name resolved when the robot is loaded
      const YAML::Node j = p["joint"];
      if (!j.IsScalar()) return r.error(j, path + ".joint", "expected a joint index (0-based) or a joint name");
      const std::string jt = j.Scalar();
      if (!jt.empty() && std::all_of(jt.begin(), jt.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
        if (jt.size() > 4) return r.error(j, path + ".joint", jt + " is not a joint index");
        pulse.joint = std::stoi(jt);
      } else {
        double x;
        if (!r.number(j, path + ".joint", x)) {
          return r.error(j, path + ".joint", jt + " is not a joint index (a whole number >= 0) or name");
        }
        pulse.joint_name = jt;
      }
      if (auto e = non_negative(p["time"], path + ".time", pulse.time)) return e;
      if (auto e = r.positive(p["duration"], path + ".duration", pulse.duration)) return e;
      if (auto e = r.number(p["torque"], path + ".torque", pulse.torque)) return e;
      d.torque_impulses.push_back(pulse);
    }
  }
  if (present(n["payload_change"])) {
    const YAML::Node pc = n["payload_change"];
    const std::string path = "disturbances.payload_change";
    if (auto e = r.known_keys(pc, path, {"time", "mass"})) return e;
    PayloadChangeSpec change;
    change.line = pc.Mark().line + 1;
    for (const char* key : {"time", "mass"}) {
      if (!present(pc[key])) return r.error(pc, path + "." + key, "missing");
    }
    if (auto e = non_negative(pc["time"], path + ".time", change.time)) return e;
    if (auto e = non_negative(pc["mass"], path + ".mass", change.mass)) return e;
    d.payload_change = change;
  }
  if (present(n["stop"])) {
    const YAML::Node st = n["stop"];
    const std::string path = "disturbances.stop";
    if (auto e = r.known_keys(st, path, {"time", "brake"})) return e;
    StopSpec stop;
    stop.line = st.Mark().line + 1;
    if (!present(st["time"])) return r.error(st, path + ".time", "missing");
    if (auto e = r.positive(st["time"], path + ".time", stop.time)) return e;
    if (present(st["brake"])) {
      const YAML::Node b = st["brake"];
      const std::string name = b.IsScalar() ? b.Scalar() : "";
      stop.brake = planners::brake_from_name(name);
      if (!stop.brake) {
        return r.error(b, path + ".brake", "'" + name + "' is not a brake (jerk_limited, acceleration_limited)");
      }
    }
    d.stop = stop;
  }
  return std::nullopt;
}

// three numbers [x, y, z]
Err vector3(const YamlReader& r, const YAML::Node& n, const std::string& path, Eigen::Vector3d& out) {
  std::vector<double> v;
  if (!n.IsSequence()) return r.error(n, path, "expected a list of three numbers");
  if (auto e = r.numbers(n, path, v)) return e;
  if (v.size() != 3) return r.error(n, path, std::to_string(v.size()) + " numbers, expected three");
  out = Eigen::Vector3d(v[0], v[1], v[2]);
  return std::nullopt;
}

Err read_omega(const YamlReader& r, const YAML::Node& n, OmegaSpec& o) {
  if (auto e = r.known_keys(n, "path.omega", {"centre", "plane", "size", "arc_spacing", "line_spacing"})) return e;
  if (!present(n["centre"])) return r.error(n, "path.omega.centre", "missing (the arc's centre [x, y, z] in m)");
  if (auto e = vector3(r, n["centre"], "path.omega.centre", o.centre)) return e;
  if (present(n["plane"])) {
    if (auto e = r.text(n["plane"], "path.omega.plane", o.plane)) return e;
    if (o.plane != "xy" && o.plane != "xz" && o.plane != "yz") {
      return r.error(n["plane"], "path.omega.plane", "'" + o.plane + "' is not a plane (xy, xz, yz)");
    }
  }
  for (auto [key, dst] :
       {std::pair{"size", &o.size}, {"arc_spacing", &o.arc_spacing}, {"line_spacing", &o.line_spacing}}) {
    if (present(n[key])) {
      if (auto e = r.positive(n[key], std::string("path.omega.") + key, *dst)) return e;
    }
  }
  return std::nullopt;
}

Err read_path(const YamlReader& r, const YAML::Node& n, PathSpec& p) {
  if (auto e = r.known_keys(n, "path",
                            {"omega", "points", "orientation", "start_near", "max_joint_step", "min_manipulability"})) {
    return e;
  }
  p.present = true;
  p.line = n.Mark().line + 1;
  // exactly one source of via points
  if (present(n["omega"]) == present(n["points"])) {
    return r.error(n, "path", "give either `omega` (the glyph generator) or `points` (a list of [x, y, z])");
  }
  if (present(n["omega"])) {
    OmegaSpec o;
    if (auto e = read_omega(r, n["omega"], o)) return e;
    p.omega = o;
    p.omega_line = n["omega"].Mark().line + 1;
  } else {
    const YAML::Node pts = n["points"];
    if (!pts.IsSequence() || pts.size() < 2)
      return r.error(pts, "path.points", "expected a list of at least two [x, y, z]");
    if (pts.size() > planners::kMaxOptimizedViaPoints) {
      return r.error(pts, "path.points",
                     std::to_string(pts.size()) + " points; a path takes at most " +
                         std::to_string(planners::kMaxOptimizedViaPoints) +
                         " (the bspline5 optimizer times every path profile)");
    }
    for (size_t i = 0; i < pts.size(); ++i) {
      Eigen::Vector3d x;
      if (auto e = vector3(r, pts[i], "path.points[" + std::to_string(i) + "]", x)) return e;
      p.points.push_back(x);
      p.point_lines.push_back(pts[i].Mark().line + 1);
    }
  }
  if (present(n["orientation"])) {
    if (auto e = vector3(r, n["orientation"], "path.orientation", p.orientation)) return e;
  }
  if (!present(n["start_near"])) {
    return r.error(n, "path.start_near", "missing (the joint configuration [rad] that picks the IK branch)");
  }
  if (!n["start_near"].IsSequence())
    return r.error(n["start_near"], "path.start_near", "expected a list of six joint angles");
  if (auto e = r.numbers(n["start_near"], "path.start_near", p.start_near)) return e;
  if (p.start_near.size() != 6) {
    return r.error(n["start_near"], "path.start_near",
                   std::to_string(p.start_near.size()) + " joint angles, the UR5 IK needs six");
  }
  if (present(n["max_joint_step"])) {
    if (auto e = r.positive(n["max_joint_step"], "path.max_joint_step", p.max_joint_step)) return e;
  }
  if (present(n["min_manipulability"])) {
    if (auto e = r.number(n["min_manipulability"], "path.min_manipulability", p.min_manipulability)) return e;
    if (p.min_manipulability < 0) {
      return r.error(n["min_manipulability"], "path.min_manipulability", "must not be negative");
    }
  }
  return std::nullopt;
}

Err read_checks(const YamlReader& r, const YAML::Node& n, std::vector<CheckSpec>& out) {
  if (!n.IsSequence()) return r.error(n, "checks", "expected a list of checks");
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node c = n[i];
    const std::string path = "checks[" + std::to_string(i) + "]";
    if (auto e = r.known_keys(c, path, {"metric", "profile", "min", "max", "compare", "lower", "than", "by"})) return e;
    CheckSpec s;
    s.line = c.Mark().line + 1;
    auto opt_number = [&](const char* key, std::optional<double>& dst) -> Err {
      if (!present(c[key])) return std::nullopt;
      double x;
      if (auto e = r.number(c[key], path + "." + key, x)) return e;
      dst = x;
      return std::nullopt;
    };
    auto opt_text = [&](const char* key, std::string& dst) -> Err {
      return present(c[key]) ? r.text(c[key], path + "." + key, dst) : std::nullopt;
    };
    for (auto [key, dst] : {std::pair{"metric", &s.metric},
                            {"profile", &s.profile},
                            {"compare", &s.compare},
                            {"lower", &s.lower},
                            {"than", &s.than}}) {
      if (auto e = opt_text(key, *dst)) return e;
    }
    for (auto [key, dst] : {std::pair{"min", &s.min}, {"max", &s.max}, {"by", &s.by}}) {
      if (auto e = opt_number(key, *dst)) return e;
    }
    // exactly one of the two forms, complete
    if (s.metric.empty() == s.compare.empty()) {
      return r.error(c, path,
                     "a check has either `metric` (with profile and min/max) or `compare` (with lower and than)");
    }
    if (!s.metric.empty() && (s.profile.empty() || (!s.min && !s.max))) {
      return r.error(c, path, "a metric check needs `profile` and at least one of `min`, `max`");
    }
    if (!s.compare.empty() && (s.lower.empty() || s.than.empty())) {
      return r.error(c, path, "a compare check needs `lower` and `than`");
    }
    if (s.by && !(*s.by >= 0 && *s.by < 1)) {
      return r.error(c["by"], path + ".by", format_number(*s.by) + " must be a fraction in [0, 1)");
    }
    out.push_back(s);
  }
  return std::nullopt;
}

}  // namespace

namespace {

Result<Scenario> read_scenario(const YamlReader& r, const YAML::Node& root, const std::string& text,
                               const std::string& source, const std::string& base_dir) {
  if (auto e = r.known_keys(root, "",
                            {"name", "robot", "tool", "start", "goal", "path", "profile", "controller", "payload",
                             "compliance", "disturbances", "render", "timestep", "control_period", "hold", "band",
                             "contacts", "tool_error_bound", "checks"})) {
    return *e;
  }
  Scenario s;
  s.text = text;
  s.name = fs::path(source).stem().string();
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    s.lines[key] = kv.first.Mark().line + 1;
    if (kv.second.IsMap()) {
      for (const auto& sub : kv.second) {
        if (sub.first.IsScalar()) s.lines[key + "." + sub.first.Scalar()] = sub.first.Mark().line + 1;
      }
    }
  }
  if (present(root["name"])) {
    if (auto e = r.text(root["name"], "name", s.name)) return *e;
    if (auto e = check_output_name("name", s.name)) return r.error(root["name"], "name", e->message.substr(7));
  }

  // the robot, the move
  if (!present(root["robot"])) return r.error(root, "robot", "missing (a .urdf or MJCF .xml file)");
  if (auto e = r.text(root["robot"], "robot", s.robot)) return *e;
  const fs::path robot(s.robot);
  s.robot = (robot.is_absolute() ? robot : fs::path(base_dir) / robot).lexically_normal().string();
  if (present(root["tool"])) {
    if (auto e = r.text(root["tool"], "tool", s.tool)) return *e;
    if (s.tool.empty()) return r.error(root["tool"], "tool", "empty (the name of the robot's tool site)");
  }
  if (present(root["path"])) {
    // a path sets the move: its first and last joint via points are the start and the goal
    for (const char* key : {"start", "goal"}) {
      if (present(root[key])) {
        return r.error(root[key], key,
                       "not used with `path:` (the path's via points set the move; "
                       "path.start_near picks the IK branch)");
      }
    }
    if (auto e = read_path(r, root["path"], s.path_spec)) return *e;
    auto resolved = resolve_path(s.path_spec, source);
    if (!resolved) return resolved.error();
    s.start = resolved->joints.front();
    s.goal = resolved->joints.back();
    s.cartesian = std::move(resolved).value();
  } else {
    // a trajectory file (the samples profile) sets the move when start and goal are left out
    const bool from_file = present(root["profile"]) && root["profile"].IsMap() && present(root["profile"]["file"]);
    for (auto [key, dst] : {std::pair{"start", &s.start}, {"goal", &s.goal}}) {
      if (!present(root[key]) && from_file) continue;
      if (!present(root[key])) return r.error(root, key, "missing (a list of joint positions)");
      if (!root[key].IsSequence()) return r.error(root[key], key, "expected a list of joint positions");
      if (auto e = r.numbers(root[key], key, *dst)) return *e;
    }
  }
  if (s.start.size() != s.goal.size() && !s.start.empty() && !s.goal.empty()) {
    return r.error(root["goal"], "goal",
                   std::to_string(s.goal.size()) + " joints, but start has " + std::to_string(s.start.size()));
  }

  // groups
  if (!present(root["profile"])) return r.error(root, "profile", "missing (at least `type:`)");
  if (auto e = read_profile(r, root["profile"], s.profile)) return *e;
  if (auto e = read_samples(r, root, base_dir, s)) return *e;
  if (present(root["profile"]["limits_file"])) {
    const YAML::Node& lf = root["profile"]["limits_file"];
    std::string file;
    if (auto e = r.text(lf, "profile.limits_file", file)) return *e;
    const fs::path f(file);
    s.profile.limits_file = (f.is_absolute() ? f : fs::path(base_dir) / f).lexically_normal().string();
    auto limits = load_moveit_joint_limits(s.profile.limits_file);
    if (!limits) return r.error(lf, "profile.limits_file", limits.error().message);
    s.profile.file_limits = std::move(limits).value();
  }
  if (s.cartesian && s.profile.duration) {
    return r.error(root["profile"]["duration"], "profile.duration",
                   "not used with `path:` (the bspline5 optimizer sets the via point times)");
  }
  if (!present(root["controller"])) return r.error(root, "controller", "missing (type, kp, kd)");
  if (auto e = read_controller(r, root["controller"], s.controller)) return *e;
  if (present(root["payload"])) {
    if (auto e = r.known_keys(root["payload"], "payload", {"mass"})) return *e;
    if (present(root["payload"]["mass"])) {
      if (auto e = r.number(root["payload"]["mass"], "payload.mass", s.payload.mass)) return *e;
      if (s.payload.mass < 0) return r.error(root["payload"]["mass"], "payload.mass", "must not be negative");
    }
  }

  if (present(root["compliance"])) {
    if (auto e = read_compliance(r, root["compliance"], s.compliance)) return *e;
  }

  if (present(root["disturbances"])) {
    if (auto e = read_disturbances(r, root["disturbances"], s.disturbances)) return *e;
  }

  if (present(root["render"])) {
    if (auto e = read_render(r, root["render"], s.render)) return *e;
  }

  // simulation settings
  for (auto [key, dst] :
       {std::pair{"timestep", &s.timestep}, {"control_period", &s.control_period}, {"band", &s.band}}) {
    if (present(root[key])) {
      if (auto e = r.positive(root[key], key, *dst)) return *e;
    }
  }
  if (present(root["tool_error_bound"])) {
    if (auto e = r.positive(root["tool_error_bound"], "tool_error_bound", s.tool_error_bound)) return *e;
  }
  if (present(root["contacts"])) {
    const YAML::Node c = root["contacts"];
    const std::string v = c.IsScalar() ? c.Scalar() : "";
    if (v == "auto") {
      s.contacts = ContactMode::automatic;
    } else if (v == "on") {
      s.contacts = ContactMode::on;
    } else if (v == "off") {
      s.contacts = ContactMode::off;
    } else if (v == "self") {
      s.contacts = ContactMode::self;
    } else {
      return r.error(c, "contacts", "'" + v + "' is not auto, on, off or self");
    }
  }
  if (present(root["hold"])) {
    if (auto e = r.number(root["hold"], "hold", s.hold)) return *e;
    if (s.hold < 0) return r.error(root["hold"], "hold", format_number(s.hold) + " must not be negative");
  }
  const double ratio = s.control_period / s.timestep;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1) {
    return r.error(
        present(root["control_period"]) ? root["control_period"] : root, "control_period",
        format_number(s.control_period) + " s is not a whole multiple of timestep " + format_number(s.timestep) + " s");
  }
  // the servo's velocity loop, sampled: the hold's delay h / 2 costs w_v h / 2 of phase at
  // the loop's crossover; 0.25 rad (14 degrees) of a PI's typical ~60 degree margin at most
  if (s.controller.type == ControllerType::servo &&
      2 * std::numbers::pi * s.controller.velocity_bandwidth * s.control_period > 0.5) {
    return r.error(
        root["controller"]["velocity_bandwidth"], "controller.velocity_bandwidth",
        format_number(s.controller.velocity_bandwidth) + " Hz at control_period " + format_number(s.control_period) +
            " s: 2 pi f h = " +
            format_value("%.3g", 2 * std::numbers::pi * s.controller.velocity_bandwidth * s.control_period) +
            " is above 0.5 (the sampled loop loses its phase margin); raise the drive rate or lower the bandwidth");
  }
  if (s.timestep > 0.01) {
    return r.error(root["timestep"], "timestep",
                   format_number(s.timestep) + " s is above 0.01 s, too coarse for the arm models");
  }
  if (present(root["checks"])) {
    if (auto e = read_checks(r, root["checks"], s.checks)) return *e;
  }
  return s;
}

}  // namespace

std::optional<Error> check_output_name(const std::string& what, const std::string& name) {
  // the name as it can be printed in the message: control and non-ASCII bytes escaped
  std::string shown;
  for (unsigned char c : name.substr(0, kMaxNameLength + 20)) {
    if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      shown += buf;
    } else {
      shown += static_cast<char>(c);
    }
  }
  auto bad = [&](const std::string& why) { return Error{what + " = '" + shown + "': " + why}; };
  const std::string rule = " (the name is a directory under the output root)";
  if (name.empty()) return bad("empty" + rule);
  if (name == "." || name == "..") return bad("not a directory name of its own" + rule);
  if (name.size() > kMaxNameLength) return bad("longer than " + std::to_string(kMaxNameLength) + " bytes" + rule);
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c == '/' || c == '\\') return bad("holds a path separator" + rule);
    if (c < 0x20 || c == 0x7f) return bad("holds a control byte" + rule);
    if (c < 0x80) continue;
    // UTF-8 (what the JSON writer needs): a lead byte, then its continuation bytes 10xxxxxx
    const int extra = (c & 0xe0) == 0xc0 && c >= 0xc2   ? 1
                      : (c & 0xf0) == 0xe0              ? 2
                      : (c & 0xf8) == 0xf0 && c <= 0xf4 ? 3
                                                        : -1;
    if (extra < 0 || i + static_cast<std::size_t>(extra) >= name.size()) return bad("is not valid UTF-8" + rule);
    for (int k = 1; k <= extra; ++k) {
      if ((static_cast<unsigned char>(name[i + k]) & 0xc0) != 0x80) return bad("is not valid UTF-8" + rule);
    }
    i += extra;
  }
  return std::nullopt;
}

Result<ProfileName> parse_profile_name(std::string_view name) {
  const auto plus = name.find('+');
  if (plus == std::string_view::npos) return ProfileName{std::string(name), std::nullopt};
  const std::string_view shaper = name.substr(plus + 1);
  const auto type = planners::shaper_from_name(shaper);
  if (!type) {
    return Error{"profile '" + std::string(name) + "': '" + std::string(shaper) + "' after the + is not a shaper (" +
                 planners::shaper_names(", ") + ")"};
  }
  return ProfileName{std::string(name.substr(0, plus)), type};
}

const char* controller_name(ControllerType type) {
  switch (type) {
    case ControllerType::computed_torque: return "computed_torque";
    case ControllerType::pd: return "pd";
    case ControllerType::servo: return "servo";
  }
  return "?";
}

std::optional<ControllerType> controller_from_name(std::string_view name) {
  for (ControllerType c : kControllers) {
    if (name == controller_name(c)) return c;
  }
  return std::nullopt;
}

std::string controller_names(std::string_view separator) {
  std::string out;
  for (ControllerType c : kControllers) {
    if (!out.empty()) out += separator;
    out += controller_name(c);
  }
  return out;
}

Result<Scenario> parse_scenario(const std::string& text, const std::string& source, const std::string& base_dir) {
  return parse_yaml<Scenario>(text, source, "scenario", [&](const YamlReader& r, const YAML::Node& root) {
    return read_scenario(r, root, text, source, base_dir);
  });
}

Result<Scenario> load_scenario(const std::string& path) {
  auto text = read_input_file(path, kMaxScenarioBytes, "scenario file");
  if (!text) return text.error();
  auto s = parse_scenario(*text, path, fs::path(path).parent_path().string());
  if (!s) return s.error();
  // a name from the file's stem ("..yaml": ".") is checked as a given one is
  if (auto e = check_output_name("name", s->name)) return Error{path + ": " + e->message + "; give `name:`"};
  Scenario out = std::move(s).value();
  out.path = path;
  return out;
}

std::string where(const Scenario& s, const std::string& key) {
  const std::string src = s.path.empty() ? s.name : s.path;
  if (auto it = s.lines.find(key); it != s.lines.end()) return src + ":" + std::to_string(it->second);
  if (auto it = s.lines.find(key.substr(0, key.find('.'))); it != s.lines.end()) {
    return src + ":" + std::to_string(it->second);
  }
  return src;
}

std::optional<Error> check_against_robot(const Scenario& s, int joints, const std::vector<double>& lower,
                                         const std::vector<double>& upper) {
  const std::string src = s.path.empty() ? s.name : s.path;
  auto count = [&](const char* key, size_t n, bool allow_scalar) -> std::optional<Error> {
    if (n == static_cast<size_t>(joints) || (allow_scalar && n <= 1)) return std::nullopt;
    return Error{where(s, key) + ": " + key + ": " + std::to_string(n) + " values for a robot with " +
                 std::to_string(joints) + " joints"};
  };
  if (auto e = count("start", s.start.size(), false)) return e;
  if (auto e = count("goal", s.goal.size(), false)) return e;
  if (auto e = count("profile.vmax", s.profile.vmax.size(), true)) return e;
  if (auto e = count("profile.amax", s.profile.amax.size(), true)) return e;
  if (auto e = count("profile.jmax", s.profile.jmax.size(), true)) return e;
  if (auto e = count("controller.kp", s.controller.kp.size(), true)) return e;
  if (auto e = count("controller.kd", s.controller.kd.size(), true)) return e;
  // the disturbances: per joint lists, joint indices (names are resolved with the robot)
  const std::string at = src + ":";
  if (const auto& noise = s.disturbances.sensor_noise) {
    for (auto [key, v] : {std::pair{"position", &noise->position}, {"velocity", &noise->velocity}}) {
      if (v->size() > 1 && v->size() != static_cast<size_t>(joints)) {
        return Error{at + std::to_string(noise->line) + ": disturbances.sensor_noise." + key + ": " +
                     std::to_string(v->size()) + " values for a robot with " + std::to_string(joints) + " joints"};
      }
    }
  }
  for (size_t i = 0; i < s.disturbances.torque_impulses.size(); ++i) {
    const auto& p = s.disturbances.torque_impulses[i];
    if (p.joint_name.empty() && p.joint >= joints) {
      return Error{at + std::to_string(p.line) + ": disturbances.torque_impulses[" + std::to_string(i) +
                   "].joint: " + std::to_string(p.joint) + " is out of range: the robot has " + std::to_string(joints) +
                   " controlled joints (0 to " + std::to_string(joints - 1) + ")"};
    }
  }
  for (int i = 0; i < joints; ++i) {
    for (auto [key, v] : {std::pair{"start", s.start[i]}, {"goal", s.goal[i]}}) {
      if (v < lower[i] || v > upper[i]) {
        return Error{where(s, key) + ": " + key + "[" + std::to_string(i) + "] = " + format_number(v) +
                     ": outside the joint's limits [" + format_number(lower[i]) + ", " + format_number(upper[i]) + "]"};
      }
    }
  }
  return std::nullopt;
}

}  // namespace trajsim::sim
