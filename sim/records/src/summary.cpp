#include "trajsim/records/summary.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace trajsim::sim {
namespace {

using nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- writing

// a number, or null when it is not finite (the documented policy)
ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json number(const std::optional<double>& v) { return v ? number(*v) : ordered_json(nullptr); }

ordered_json numbers(const std::vector<double>& v) {
  ordered_json a = ordered_json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}

// ---------------------------------------------------------------- reading

std::string join(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// the keys of an object, comma-separated, for "missing" messages
template <class J>
std::string key_list(const J& obj) {
  std::string s;
  for (auto it = obj.begin(); it != obj.end(); ++it) s += (s.empty() ? "" : ", ") + it.key();
  return s;
}

// reads fields and keeps the first error; readers return a default after an
// error, so parsing runs straight through and the caller checks once
template <class J>
class Reader {
 public:
  std::optional<Error> error;

  // the value of a required key, or nullptr (error set)
  const J* get(const J& obj, const std::string& parent, const char* key) {
    const J* v = nullptr;
    if (!obj.is_object()) {
      fail((parent.empty() ? "summary" : parent) + ": expected an object, got " + obj.type_name());
    } else if (auto it = obj.find(key); it == obj.end()) {
      fail(join(parent, key) + ": missing");
    } else {
      v = &*it;
    }
    return v;
  }

  std::string text(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    if (v == nullptr) return {};
    if (!v->is_string()) {
      mistyped(join(parent, key), "a string", *v);
      return std::string();
    }
    return v->template get<std::string>();
  }

  std::optional<std::string> optional_text(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    if (!v->is_string()) {
      mistyped(join(parent, key), "a string or null", *v);
      return std::nullopt;
    }
    return v->template get<std::string>();
  }

  bool boolean(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    if (v == nullptr) return false;
    if (!v->is_boolean()) {
      mistyped(join(parent, key), "a boolean", *v);
      return false;
    }
    return v->template get<bool>();
  }

  // a number; null reads as NaN (non-finite values are written as null)
  double number(const J& v, const std::string& path) {
    if (v.is_null()) return kNaN;
    if (!v.is_number()) {
      mistyped(path, "a number", v);
      return kNaN;
    }
    return v.template get<double>();
  }

  double number(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    return v == nullptr ? kNaN : number(*v, join(parent, key));
  }

  std::optional<double> optional_number(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    if (!v->is_number()) {
      mistyped(join(parent, key), "a number or null", *v);
      return std::nullopt;
    }
    return v->template get<double>();
  }

  std::vector<double> numbers(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    if (v == nullptr) return {};
    const std::string path = join(parent, key);
    if (!v->is_array()) {
      mistyped(path, "an array of numbers", *v);
      return std::vector<double>();
    }
    std::vector<double> out;
    out.reserve(v->size());
    for (std::size_t i = 0; i < v->size(); ++i) out.push_back(number((*v)[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }

  // a whole number >= 0 (counts, indices, a seed)
  std::uint64_t whole(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    if (v == nullptr) return 0;
    if (v->is_number_unsigned()) return v->template get<std::uint64_t>();
    if (v->is_number_integer() && v->template get<std::int64_t>() >= 0) return v->template get<std::uint64_t>();
    mistyped(join(parent, key), "a whole number >= 0", *v);
    return 0;
  }

  std::vector<std::string> strings(const J& obj, const std::string& parent, const char* key) {
    const J* v = get(obj, parent, key);
    if (v == nullptr) return {};
    const std::string path = join(parent, key);
    if (!v->is_array()) {
      mistyped(path, "an array of strings", *v);
      return std::vector<std::string>();
    }
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const J& e = (*v)[i];
      if (!e.is_string()) {
        mistyped(path + "[" + std::to_string(i) + "]", "a string", e);
        return std::vector<std::string>();
      }
      out.push_back(e.template get<std::string>());
    }
    return out;
  }

  // an object-valued key, or a null placeholder (error set) that reads as missing fields
  const J& group(const J& obj, const char* key) {
    static const J kNone = J::object();
    const J* v = get(obj, "", key);
    if (v == nullptr) return kNone;
    if (!v->is_object()) {
      mistyped(key, "an object", *v);
      return kNone;
    }
    return *v;
  }

  // arrays that must have one entry per joint
  void same_length(const std::vector<double>& v, const std::string& path, const std::vector<double>& ref,
                   const std::string& ref_path) {
    if (v.size() != ref.size()) {
      fail(path + ": " + std::to_string(v.size()) + " entries, expected " + std::to_string(ref.size()) + " (as " +
           ref_path + ")");
    }
  }

 private:
  void fail(std::string message) {
    if (!error) error = Error{std::move(message)};
  }
  void mistyped(const std::string& path, const char* expected, const J& v) {
    fail(path + ": expected " + expected + ", got " + v.type_name());
  }
};

template <class J>
Result<Summary> read_summary(const J& j) {
  Reader<J> r;
  Summary s;
  if (!j.is_object()) return Error{std::string("summary: expected an object, got ") + j.type_name()};

  // header
  s.scenario = r.text(j, "", "scenario");
  s.robot = r.text(j, "", "robot");
  s.profile = r.text(j, "", "profile");
  s.controller = r.text(j, "", "controller");
  s.duration = r.number(j, "", "duration");
  s.ok = r.boolean(j, "", "ok");
  s.error = r.optional_text(j, "", "error");

  // joints (optional: older summaries lack it)
  if (j.is_object() && j.contains("joints")) {
    const J& jn = r.group(j, "joints");
    s.joints = JointsSummary{r.strings(jn, "joints", "names"), r.strings(jn, "joints", "units")};
  }

  // tracking
  const J& tr = r.group(j, "tracking");
  s.tracking.joint_rms = r.numbers(tr, "tracking", "joint_rms");
  s.tracking.joint_max = r.numbers(tr, "tracking", "joint_max");
  s.tracking.tool_rms = r.number(tr, "tracking", "tool_rms");
  s.tracking.tool_max = r.number(tr, "tracking", "tool_max");

  // torque
  const J& tq = r.group(j, "torque");
  s.torque.peak = r.numbers(tq, "torque", "peak");
  s.torque.rms = r.numbers(tq, "torque", "rms");
  s.torque.peak_fraction = r.numbers(tq, "torque", "peak_fraction");
  s.torque.saturated_time = r.number(tq, "torque", "saturated_time");
  s.torque.energy = r.number(tq, "torque", "energy");

  // settling
  const J& st = r.group(j, "settling");
  s.settling.settled = r.boolean(st, "settling", "settled");
  s.settling.time = r.optional_number(st, "settling", "time");
  s.settling.band = r.number(st, "settling", "band");
  s.settling.overshoot = r.number(st, "settling", "overshoot");
  s.settling.residual_pp = r.number(st, "settling", "residual_pp");
  s.settling.frequency = r.optional_number(st, "settling", "frequency");
  if (st.is_object() && st.contains("peak_deviation")) {
    s.settling.arrival = r.optional_number(st, "settling", "arrival");
    s.settling.peak_deviation = r.number(st, "settling", "peak_deviation");
    s.settling.offset = r.number(st, "settling", "offset");
  } else {  // older summaries: their overshoot was the largest |d| over the hold window
    s.settling.peak_deviation = s.settling.overshoot;
  }

  // model (optional: summaries of rigid robots written before it existed lack it)
  if (j.is_object() && j.contains("model")) {
    const J& md = r.group(j, "model");
    ModelSummary m;
    m.passive_joints = r.strings(md, "model", "passive_joints");
    m.stiffness = r.numbers(md, "model", "stiffness");
    m.damping = r.numbers(md, "model", "damping");
    m.static_deflection = r.numbers(md, "model", "static_deflection");
    m.natural_frequencies = r.numbers(md, "model", "natural_frequencies");
    m.natural_frequencies_start = r.numbers(md, "model", "natural_frequencies_start");
    m.natural_frequencies_free = r.numbers(md, "model", "natural_frequencies_free");
    if (md.contains("closed_loop_modes")) {
      const J* cl = r.get(md, "model", "closed_loop_modes");
      ClosedLoopSummary c;
      auto table = [&](const char* key, ModeTable& t) {
        const J* v = cl != nullptr ? r.get(*cl, "model.closed_loop_modes", key) : nullptr;
        if (v == nullptr) return;
        const std::string at = std::string("model.closed_loop_modes.") + key;
        t.frequency = r.numbers(*v, at, "frequency");
        t.natural_frequency = r.numbers(*v, at, "natural_frequency");
        t.damping_ratio = r.numbers(*v, at, "damping_ratio");
        t.tool_gain = r.numbers(*v, at, "tool_gain");
      };
      table("goal", c.goal);
      table("start", c.start);
      const J* dom = cl != nullptr ? r.get(*cl, "model.closed_loop_modes", "dominant") : nullptr;
      if (dom != nullptr && dom->is_object()) {
        c.dominant_frequency = r.optional_number(*dom, "model.closed_loop_modes.dominant", "frequency");
        c.dominant_natural_frequency = r.optional_number(*dom, "model.closed_loop_modes.dominant", "natural_frequency");
        c.dominant_damping_ratio = r.optional_number(*dom, "model.closed_loop_modes.dominant", "damping_ratio");
      }
      m.closed_loop = std::move(c);
    }
    s.model = std::move(m);
  }

  // path and planner (path scenarios only)
  if (j.is_object() && j.contains("path")) {
    const J& pa = r.group(j, "path");
    PathMetrics m;
    m.via_points = static_cast<int>(r.number(pa, "path", "via_points"));
    m.max_deviation = r.number(pa, "path", "max_deviation");
    m.rms_deviation = r.number(pa, "path", "rms_deviation");
    m.reference_max_deviation = r.number(pa, "path", "reference_max_deviation");
    m.reference_rms_deviation = r.number(pa, "path", "reference_rms_deviation");
    s.path = m;
  }
  if (j.is_object() && j.contains("reference")) {
    const J& rf = r.group(j, "reference");
    ReferenceSummary x;
    x.peak_velocity = r.numbers(rf, "reference", "peak_velocity");
    x.peak_acceleration = r.numbers(rf, "reference", "peak_acceleration");
    x.peak_jerk = r.numbers(rf, "reference", "peak_jerk");
    x.samples_file = r.text(rf, "reference", "samples_file");
    x.samples = static_cast<int>(r.number(rf, "reference", "samples"));
    x.interpolation = r.text(rf, "reference", "interpolation");
    s.reference = std::move(x);
  }
  if (j.is_object() && j.contains("shaper")) {
    const J& sh = r.group(j, "shaper");
    ShaperSummary x;
    x.amplitude = r.numbers(sh, "shaper", "amplitude");
    x.time = r.numbers(sh, "shaper", "time");
    x.duration = r.number(sh, "shaper", "duration");
    r.same_length(x.time, "shaper.time", x.amplitude, "shaper.amplitude");
    s.shaper = std::move(x);
  }
  if (j.is_object() && j.contains("planner")) {
    const J& pl = r.group(j, "planner");
    PlannerSummary p;
    p.times = r.numbers(pl, "planner", "times");
    p.execution_time = r.number(pl, "planner", "execution_time");
    p.jerk_integral = r.numbers(pl, "planner", "jerk_integral");
    p.peak_velocity = r.numbers(pl, "planner", "peak_velocity");
    p.peak_acceleration = r.numbers(pl, "planner", "peak_acceleration");
    p.peak_jerk = r.numbers(pl, "planner", "peak_jerk");
    p.min_manipulability = r.number(pl, "planner", "min_manipulability");
    p.min_manipulability_time = r.number(pl, "planner", "min_manipulability_time");
    const J* op = r.get(pl, "planner", "optimizer");
    if (op != nullptr) {
      const std::string at = "planner.optimizer";
      p.optimizer.weight_time = r.number(*op, at, "weight_time");
      p.optimizer.weight_jerk = r.number(*op, at, "weight_jerk");
      if (op->contains("jerk_objective")) p.optimizer.jerk_objective = r.text(*op, at, "jerk_objective");
      p.optimizer.objective = r.number(*op, at, "objective");
      p.optimizer.iterations = static_cast<int>(r.number(*op, at, "iterations"));
      p.optimizer.spline_solves = static_cast<int>(r.number(*op, at, "spline_solves"));
      p.optimizer.solve_time = r.number(*op, at, "solve_time");
      p.optimizer.status = r.text(*op, at, "status");
    }
    s.planner = std::move(p);
  }

  if (j.is_object() && j.contains("measured_jerk")) {
    const J& mj = r.group(j, "measured_jerk");
    s.measured_jerk = MeasuredJerk{r.numbers(mj, "measured_jerk", "peak"), r.numbers(mj, "measured_jerk", "integral")};
  }

  if (j.is_object() && j.contains("disturbances")) {
    const J& di = r.group(j, "disturbances");
    DisturbanceSummary d;
    if (const J* sn = r.get(di, "disturbances", "sensor_noise"); sn != nullptr && !sn->is_null()) {
      const std::string at = "disturbances.sensor_noise";
      DisturbanceSummary::Noise noise;
      noise.position = r.numbers(*sn, at, "position");
      noise.velocity = r.numbers(*sn, at, "velocity");
      noise.seed = r.whole(*sn, at, "seed");
      d.sensor_noise = std::move(noise);
    }
    if (const J* ti = r.get(di, "disturbances", "torque_impulses"); ti != nullptr) {
      if (!ti->is_array()) r.error = Error{"disturbances.torque_impulses: expected an array"};
      for (std::size_t i = 0; ti->is_array() && i < ti->size(); ++i) {
        const std::string at = "disturbances.torque_impulses[" + std::to_string(i) + "]";
        const J& e = (*ti)[i];
        DisturbanceSummary::Impulse p;
        p.joint = static_cast<int>(r.whole(e, at, "joint"));
        p.name = r.text(e, at, "name");
        p.time = r.number(e, at, "time");
        p.duration = r.number(e, at, "duration");
        p.torque = r.number(e, at, "torque");
        p.steps = static_cast<long>(r.whole(e, at, "steps"));
        p.impulse = r.number(e, at, "impulse");
        d.torque_impulses.push_back(std::move(p));
      }
    }
    if (const J* pc = r.get(di, "disturbances", "payload_change"); pc != nullptr && !pc->is_null()) {
      const std::string at = "disturbances.payload_change";
      DisturbanceSummary::PayloadChange c;
      c.time = r.number(*pc, at, "time");
      c.mass = r.number(*pc, at, "mass");
      c.applied_at = r.optional_number(*pc, at, "applied_at");
      d.payload_change = c;
    }
    // (summaries before the stop disturbance have no "stop")
    if (const J* st = di.is_object() && di.contains("stop") ? r.get(di, "disturbances", "stop") : nullptr;
        st != nullptr && !st->is_null()) {
      const std::string at = "disturbances.stop";
      DisturbanceSummary::Stop c;
      c.time = r.number(*st, at, "time");
      c.brake = r.text(*st, at, "brake");
      c.planned_duration = r.number(*st, at, "planned_duration");
      c.stop_time = r.number(*st, at, "stop_time");
      c.joint_distance = r.numbers(*st, at, "joint_distance");
      c.tool_distance = r.number(*st, at, "tool_distance");
      d.stop = std::move(c);
    }
    s.disturbances = std::move(d);
  }

  // vibration (present when the hold window rang)
  if (j.is_object() && j.contains("vibration")) {
    const J& vb = r.group(j, "vibration");
    VibrationSummary v;
    v.frequency = r.number(vb, "vibration", "frequency");
    v.damping_ratio = r.number(vb, "vibration", "damping_ratio");
    v.amplitude = r.number(vb, "vibration", "amplitude");
    v.amplitude_end = r.number(vb, "vibration", "amplitude_end");
    v.decay_rate = r.number(vb, "vibration", "decay_rate");
    s.vibration = v;
  }
  // verdict (written by run_scenario; optional when reading)
  if (j.is_object() && j.contains("verdict")) {
    const J& vd = r.group(j, "verdict");
    Verdict v;
    v.torque_saturated = r.boolean(vd, "verdict", "torque_saturated");
    v.saturated_time = r.number(vd, "verdict", "saturated_time");
    v.saturated_fraction = r.number(vd, "verdict", "saturated_fraction");
    v.not_settled = r.boolean(vd, "verdict", "not_settled");
    v.tracking_error = r.boolean(vd, "verdict", "tracking_error");
    v.tool_error_bound = r.number(vd, "verdict", "tool_error_bound");
    v.model_mismatch = r.boolean(vd, "verdict", "model_mismatch");
    v.mismatch = r.text(vd, "verdict", "mismatch");
    if (vd.contains("reference_over_limits")) {
      v.reference_over_limits = r.boolean(vd, "verdict", "reference_over_limits");
      v.over_limits = r.text(vd, "verdict", "over_limits");
    }
    if (const J* fl = r.get(vd, "verdict", "flags"); fl != nullptr) {
      if (!fl->is_array()) r.error = Error{"verdict.flags: expected an array of names"};
      for (std::size_t i = 0; fl->is_array() && i < fl->size(); ++i) {
        if (!(*fl)[i].is_string()) {
          r.error = Error{"verdict.flags[" + std::to_string(i) + "]: expected a name"};
          break;
        }
        v.flags.push_back((*fl)[i].template get<std::string>());
      }
    }
    s.verdict = std::move(v);
  }
  // record (written by run_scenario; optional when reading)
  if (j.is_object() && j.contains("record")) {
    const J& rc = r.group(j, "record");
    RunRecord rec;
    const double bytes = r.number(rc, "record", "run_h5_bytes");
    if (!(bytes >= 0 && bytes < 9.0e15 && bytes == std::floor(bytes))) {
      r.error = Error{"record.run_h5_bytes: expected a whole number of bytes"};
    } else {
      rec.run_h5_bytes = static_cast<std::uintmax_t>(bytes);
    }
    rec.run_h5_sha256 = r.text(rc, "record", "run_h5_sha256");
    rec.inputs_sha256 = r.text(rc, "record", "inputs_sha256");
    s.record = rec;
  }

  // one entry per joint everywhere
  if (!r.error) {
    const auto& ref = s.tracking.joint_rms;
    r.same_length(s.tracking.joint_max, "tracking.joint_max", ref, "tracking.joint_rms");
    r.same_length(s.torque.peak, "torque.peak", ref, "tracking.joint_rms");
    r.same_length(s.torque.rms, "torque.rms", ref, "tracking.joint_rms");
    r.same_length(s.torque.peak_fraction, "torque.peak_fraction", ref, "tracking.joint_rms");
    if (s.planner) {
      r.same_length(s.planner->jerk_integral, "planner.jerk_integral", ref, "tracking.joint_rms");
      r.same_length(s.planner->peak_velocity, "planner.peak_velocity", ref, "tracking.joint_rms");
      r.same_length(s.planner->peak_acceleration, "planner.peak_acceleration", ref, "tracking.joint_rms");
      r.same_length(s.planner->peak_jerk, "planner.peak_jerk", ref, "tracking.joint_rms");
    }
    if (s.disturbances && s.disturbances->sensor_noise) {
      r.same_length(s.disturbances->sensor_noise->position, "disturbances.sensor_noise.position", ref,
                    "tracking.joint_rms");
      r.same_length(s.disturbances->sensor_noise->velocity, "disturbances.sensor_noise.velocity", ref,
                    "tracking.joint_rms");
    }
    if (s.measured_jerk) {
      r.same_length(s.measured_jerk->peak, "measured_jerk.peak", ref, "tracking.joint_rms");
      r.same_length(s.measured_jerk->integral, "measured_jerk.integral", ref, "tracking.joint_rms");
    }
    if (s.joints) {
      r.same_length(std::vector<double>(s.joints->names.size()), "joints.names", ref, "tracking.joint_rms");
      r.same_length(std::vector<double>(s.joints->units.size()), "joints.units", ref, "tracking.joint_rms");
      for (std::size_t i = 0; i < s.joints->units.size() && !r.error; ++i) {
        const std::string& u = s.joints->units[i];
        if (u != "rad" && u != "m")
          r.error = Error{"joints.units[" + std::to_string(i) + "]: '" + u + "', expected rad or m"};
      }
    }
  }
  // one entry per passive joint in "model"
  if (!r.error && s.model) {
    const std::vector<double> per_joint(s.model->passive_joints.size());
    const std::pair<const char*, const std::vector<double>*> fields[] = {
        {"model.stiffness", &s.model->stiffness},
        {"model.damping", &s.model->damping},
        {"model.static_deflection", &s.model->static_deflection},
        {"model.natural_frequencies", &s.model->natural_frequencies},
        {"model.natural_frequencies_start", &s.model->natural_frequencies_start},
        {"model.natural_frequencies_free", &s.model->natural_frequencies_free}};
    for (const auto& [path, v] : fields) r.same_length(*v, path, per_joint, "model.passive_joints");
  }
  if (r.error) return *r.error;
  return s;
}

// one segment of a dotted path: a key and an optional [index]
struct PathSegment {
  std::string key;
  std::optional<std::size_t> index;
};

Result<std::vector<PathSegment>> split_path(const std::string& path) {
  const Error bad{"metric path \"" + path + "\": expected key.key... with an optional [index] on the last key"};
  std::vector<PathSegment> segments;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    std::string part = path.substr(start, dot - start);
    PathSegment seg;
    if (const std::size_t open = part.find('['); open != std::string::npos) {
      // key[digits]
      const std::string digits = part.substr(open + 1, part.size() - open - 2);
      const bool all_digits = std::all_of(digits.begin(), digits.end(),
                                          [](unsigned char c) { return std::isdigit(c) != 0; });
      if (part.back() != ']' || digits.empty() || digits.size() > 9 || !all_digits) return bad;
      seg.index = std::stoul(digits);
      part.resize(open);
    }
    if (part.empty()) return bad;
    seg.key = std::move(part);
    segments.push_back(std::move(seg));
    start = dot + 1;
  }
  // an index only on the last segment
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    if (segments[i].index) return bad;
  }
  return segments;
}

template <class J>
Result<std::optional<double>> lookup(const J& summary, const std::string& dotted_path) {
  auto segments = split_path(dotted_path);
  if (!segments) return segments.error();

  // walk the keys
  const J* v = &summary;
  std::string path;
  for (const PathSegment& seg : *segments) {
    if (!v->is_object()) {
      return Error{(path.empty() ? "summary" : path) + ": is " + v->type_name() + ", has no key \"" + seg.key + "\""};
    }
    const std::string parent = path;
    path = join(path, seg.key);
    auto it = v->find(seg.key);
    if (it == v->end()) {
      return Error{path + ": missing (" + (parent.empty() ? "summary" : parent) + " has: " + key_list(*v) + ")"};
    }
    v = &*it;
    if (seg.index) {
      const std::string indexed = path + "[" + std::to_string(*seg.index) + "]";
      if (!v->is_array()) return Error{indexed + ": " + path + " is " + v->type_name() + ", not an array"};
      if (*seg.index >= v->size()) {
        return Error{indexed + ": index out of range (" + std::to_string(v->size()) + " entries)"};
      }
      v = &(*v)[*seg.index];
      path = indexed;
    }
  }

  // reduce the value to a number
  if (v->is_null()) return std::optional<double>();
  if (v->is_boolean()) return std::optional<double>(v->template get<bool>() ? 1.0 : 0.0);
  if (v->is_number()) return std::optional<double>(v->template get<double>());
  if (v->is_array()) {
    std::optional<double> max;
    for (std::size_t i = 0; i < v->size(); ++i) {
      const J& e = (*v)[i];
      if (e.is_null()) continue;
      if (!e.is_number()) return Error{path + "[" + std::to_string(i) + "]: is " + e.type_name() + ", not a number"};
      max = std::max(max.value_or(-std::numeric_limits<double>::infinity()), e.template get<double>());
    }
    return max;
  }
  if (v->is_object()) return Error{path + ": is an object, name one of its keys: " + key_list(*v)};
  return Error{path + ": is " + v->type_name() + ", not a number"};
}

}  // namespace

Summary make_summary(const SummaryHeader& header, const Metrics& metrics, std::optional<std::string> error) {
  Summary s;
  s.scenario = header.scenario;
  s.robot = header.robot;
  s.profile = header.profile;
  s.controller = header.controller;
  s.duration = header.duration;
  s.ok = !error.has_value();
  s.error = std::move(error);
  s.tracking = metrics.tracking;
  s.torque = metrics.torque;
  s.settling = metrics.settling;
  return s;
}

ordered_json to_json(const Summary& s) {
  ordered_json j;
  j["scenario"] = s.scenario;
  j["robot"] = s.robot;
  j["profile"] = s.profile;
  j["controller"] = s.controller;
  j["duration"] = number(s.duration);
  j["ok"] = s.ok;
  j["error"] = s.error ? ordered_json(*s.error) : ordered_json(nullptr);
  if (s.joints) {
    ordered_json& jn = j["joints"];
    jn["names"] = s.joints->names;
    jn["units"] = s.joints->units;
  }

  ordered_json& tr = j["tracking"];
  tr["joint_rms"] = numbers(s.tracking.joint_rms);
  tr["joint_max"] = numbers(s.tracking.joint_max);
  tr["tool_rms"] = number(s.tracking.tool_rms);
  tr["tool_max"] = number(s.tracking.tool_max);

  ordered_json& tq = j["torque"];
  tq["peak"] = numbers(s.torque.peak);
  tq["rms"] = numbers(s.torque.rms);
  tq["peak_fraction"] = numbers(s.torque.peak_fraction);
  tq["saturated_time"] = number(s.torque.saturated_time);
  tq["energy"] = number(s.torque.energy);

  ordered_json& st = j["settling"];
  st["settled"] = s.settling.settled;
  st["time"] = number(s.settling.time);
  st["band"] = number(s.settling.band);
  st["overshoot"] = number(s.settling.overshoot);
  st["residual_pp"] = number(s.settling.residual_pp);
  st["frequency"] = number(s.settling.frequency);
  st["arrival"] = number(s.settling.arrival);
  st["peak_deviation"] = number(s.settling.peak_deviation);
  st["offset"] = number(s.settling.offset);

  if (s.model) {
    ordered_json& md = j["model"];
    md["passive_joints"] = s.model->passive_joints;
    md["stiffness"] = numbers(s.model->stiffness);
    md["damping"] = numbers(s.model->damping);
    md["static_deflection"] = numbers(s.model->static_deflection);
    md["natural_frequencies"] = numbers(s.model->natural_frequencies);
    md["natural_frequencies_start"] = numbers(s.model->natural_frequencies_start);
    md["natural_frequencies_free"] = numbers(s.model->natural_frequencies_free);
    if (s.model->closed_loop) {
      const ClosedLoopSummary& c = *s.model->closed_loop;
      ordered_json& cl = md["closed_loop_modes"];
      auto table = [&](const ModeTable& t) {
        ordered_json o;
        o["frequency"] = numbers(t.frequency);
        o["natural_frequency"] = numbers(t.natural_frequency);
        o["damping_ratio"] = numbers(t.damping_ratio);
        o["tool_gain"] = numbers(t.tool_gain);
        return o;
      };
      cl["goal"] = table(c.goal);
      cl["start"] = table(c.start);
      if (c.dominant_frequency) {
        ordered_json& dom = cl["dominant"];
        dom["frequency"] = number(c.dominant_frequency);
        dom["natural_frequency"] = number(c.dominant_natural_frequency);
        dom["damping_ratio"] = number(c.dominant_damping_ratio);
      } else {
        cl["dominant"] = nullptr;
      }
    }
  }
  if (s.path) {
    ordered_json& pa = j["path"];
    pa["via_points"] = s.path->via_points;
    pa["max_deviation"] = number(s.path->max_deviation);
    pa["rms_deviation"] = number(s.path->rms_deviation);
    pa["reference_max_deviation"] = number(s.path->reference_max_deviation);
    pa["reference_rms_deviation"] = number(s.path->reference_rms_deviation);
  }
  if (s.planner) {
    const PlannerSummary& p = *s.planner;
    ordered_json& pl = j["planner"];
    pl["times"] = numbers(p.times);
    pl["execution_time"] = number(p.execution_time);
    pl["jerk_integral"] = numbers(p.jerk_integral);
    pl["peak_velocity"] = numbers(p.peak_velocity);
    pl["peak_acceleration"] = numbers(p.peak_acceleration);
    pl["peak_jerk"] = numbers(p.peak_jerk);
    pl["min_manipulability"] = number(p.min_manipulability);
    pl["min_manipulability_time"] = number(p.min_manipulability_time);
    ordered_json& op = pl["optimizer"];
    op["weight_time"] = number(p.optimizer.weight_time);
    op["weight_jerk"] = number(p.optimizer.weight_jerk);
    op["jerk_objective"] = p.optimizer.jerk_objective;
    op["objective"] = number(p.optimizer.objective);
    op["iterations"] = p.optimizer.iterations;
    op["spline_solves"] = p.optimizer.spline_solves;
    op["solve_time"] = number(p.optimizer.solve_time);
    op["status"] = p.optimizer.status;
  }
  if (s.shaper) {
    ordered_json& sh = j["shaper"];
    sh["amplitude"] = numbers(s.shaper->amplitude);
    sh["time"] = numbers(s.shaper->time);
    sh["duration"] = number(s.shaper->duration);
  }
  if (s.measured_jerk) {
    ordered_json& mj = j["measured_jerk"];
    mj["peak"] = numbers(s.measured_jerk->peak);
    mj["integral"] = numbers(s.measured_jerk->integral);
  }
  if (s.disturbances) {
    const DisturbanceSummary& d = *s.disturbances;
    ordered_json& di = j["disturbances"];
    di["sensor_noise"] = nullptr;
    if (d.sensor_noise) {
      ordered_json& sn = di["sensor_noise"];
      sn["position"] = numbers(d.sensor_noise->position);
      sn["velocity"] = numbers(d.sensor_noise->velocity);
      sn["seed"] = d.sensor_noise->seed;
    }
    ordered_json& ti = di["torque_impulses"] = ordered_json::array();
    for (const auto& p : d.torque_impulses) {
      ordered_json e;
      e["joint"] = p.joint;
      e["name"] = p.name;
      e["time"] = number(p.time);
      e["duration"] = number(p.duration);
      e["torque"] = number(p.torque);
      e["steps"] = p.steps;
      e["impulse"] = number(p.impulse);
      ti.push_back(std::move(e));
    }
    di["payload_change"] = nullptr;
    if (d.payload_change) {
      ordered_json& pc = di["payload_change"];
      pc["time"] = number(d.payload_change->time);
      pc["mass"] = number(d.payload_change->mass);
      pc["applied_at"] = number(d.payload_change->applied_at);
    }
    di["stop"] = nullptr;
    if (d.stop) {
      ordered_json& st = di["stop"];
      st["time"] = number(d.stop->time);
      st["brake"] = d.stop->brake;
      st["planned_duration"] = number(d.stop->planned_duration);
      st["stop_time"] = number(d.stop->stop_time);
      st["joint_distance"] = numbers(d.stop->joint_distance);
      st["tool_distance"] = number(d.stop->tool_distance);
    }
  }
  if (s.vibration) {
    ordered_json& vb = j["vibration"];
    vb["frequency"] = number(s.vibration->frequency);
    vb["damping_ratio"] = number(s.vibration->damping_ratio);
    vb["amplitude"] = number(s.vibration->amplitude);
    vb["amplitude_end"] = number(s.vibration->amplitude_end);
    vb["decay_rate"] = number(s.vibration->decay_rate);
  }
  if (s.reference) {
    ordered_json& rf = j["reference"];
    rf["peak_velocity"] = numbers(s.reference->peak_velocity);
    rf["peak_acceleration"] = numbers(s.reference->peak_acceleration);
    rf["peak_jerk"] = numbers(s.reference->peak_jerk);
    rf["samples_file"] = s.reference->samples_file;
    rf["samples"] = s.reference->samples;
    rf["interpolation"] = s.reference->interpolation;
  }
  if (s.verdict) {
    ordered_json& vd = j["verdict"];
    vd["torque_saturated"] = s.verdict->torque_saturated;
    vd["saturated_time"] = number(s.verdict->saturated_time);
    vd["saturated_fraction"] = number(s.verdict->saturated_fraction);
    vd["not_settled"] = s.verdict->not_settled;
    vd["tracking_error"] = s.verdict->tracking_error;
    vd["tool_error_bound"] = number(s.verdict->tool_error_bound);
    vd["model_mismatch"] = s.verdict->model_mismatch;
    vd["mismatch"] = s.verdict->mismatch;
    vd["reference_over_limits"] = s.verdict->reference_over_limits;
    vd["over_limits"] = s.verdict->over_limits;
    vd["flags"] = s.verdict->flags;
  }
  if (s.record) {
    ordered_json& rc = j["record"];
    rc["run_h5_bytes"] = s.record->run_h5_bytes;
    rc["run_h5_sha256"] = s.record->run_h5_sha256;
    rc["inputs_sha256"] = s.record->inputs_sha256;
  }
  return j;
}

std::string json_text(const nlohmann::ordered_json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string summary_text(const Summary& s) { return json_text(to_json(s)); }

Result<Summary> summary_from_json(const nlohmann::json& j) { return read_summary(j); }

Result<Summary> summary_from_json(const nlohmann::ordered_json& j) { return read_summary(j); }

Result<Summary> parse_summary(std::string_view text) {
  try {
    return read_summary(nlohmann::json::parse(text));
  } catch (const nlohmann::json::parse_error& e) {
    return Error{std::string("summary: ") + e.what()};
  }
}

Result<std::optional<double>> metric_value(const nlohmann::json& summary, const std::string& dotted_path) {
  return lookup(summary, dotted_path);
}

Result<std::optional<double>> metric_value(const nlohmann::ordered_json& summary, const std::string& dotted_path) {
  return lookup(summary, dotted_path);
}

}  // namespace trajsim::sim
