#include "trajsim/scenario/joint_limits_file.hpp"

#include <yaml-cpp/yaml.h>

#include "trajsim/io/input_file.hpp"
#include "trajsim/io/text.hpp"
#include "yaml_reader.hpp"

namespace trajsim::sim {
namespace {

Err read_limits(const YamlReader& r, const YAML::Node& root, std::map<std::string, FileJointLimits>& out) {
  if (!root.IsMap()) return r.error(root, "(top level)", "expected a mapping with joint_limits");
  const YAML::Node limits = root["joint_limits"];
  if (!limits) return r.error(root, "joint_limits", "missing (one entry per joint)");
  if (!limits.IsMap()) return r.error(limits, "joint_limits", "expected a mapping of joint names");
  for (const auto& kv : limits) {
    if (!kv.first.IsScalar()) return r.error(kv.first, "joint_limits", "a joint's name must be a plain name");
    const std::string name = kv.first.Scalar();
    const std::string path = "joint_limits." + name;
    const YAML::Node& e = kv.second;
    if (!e.IsMap()) return r.error(e, path, "expected a mapping (has_velocity_limits, max_velocity, ...)");
    FileJointLimits l;
    l.line = kv.first.Mark().line + 1;
    const std::tuple<const char*, const char*, std::optional<double>*> keys[] = {
        {"has_velocity_limits", "max_velocity", &l.vmax},
        {"has_acceleration_limits", "max_acceleration", &l.amax},
        {"has_jerk_limits", "max_jerk", &l.jmax}};
    for (const auto& [has, max, dst] : keys) {
      if (!e[has]) continue;
      bool on = false;
      try {
        on = e[has].as<bool>();
      } catch (const YAML::Exception&) {
        return r.error(e[has], path + "." + has, "expected true or false, got '" + e[has].Scalar() + "'");
      }
      if (!on) continue;
      if (!e[max]) return r.error(e, path + "." + max, std::string("missing (") + has + " is true)");
      double v = 0;
      if (auto err = r.positive(e[max], path + "." + max, v)) return err;
      *dst = v;
    }
    if (!out.emplace(name, l).second) return r.error(kv.first, path, "duplicate joint");
  }
  return std::nullopt;
}

}  // namespace

Result<std::map<std::string, FileJointLimits>> parse_moveit_joint_limits(const std::string& text,
                                                                         const std::string& source) {
  using Limits = std::map<std::string, FileJointLimits>;
  return parse_yaml<Limits>(text, source, "joint limits file",
                            [](const YamlReader& r, const YAML::Node& root) -> Result<Limits> {
                              Limits out;
                              if (auto e = read_limits(r, root, out)) return *e;
                              return out;
                            });
}

Result<std::map<std::string, FileJointLimits>> load_moveit_joint_limits(const std::string& path) {
  auto text = read_input_file(path, kMaxScenarioBytes, "joint limits file");
  if (!text) return text.error();
  return parse_moveit_joint_limits(*text, path);
}

}  // namespace trajsim::sim
