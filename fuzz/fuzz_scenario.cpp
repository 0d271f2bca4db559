// libFuzzer target: the scenario parser fed arbitrary text, and the files a scenario names
// (a samples profile's trajectory, CSV or ROS JointTrajectory YAML; a MoveIt joint_limits.yaml)
// fed the same text. Each must return its value or an error, never crash, hang or throw; an
// error is one line that starts with the source name (the file the user would look at).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "trajsim/scenario/joint_limits_file.hpp"
#include "trajsim/scenario/samples_file.hpp"
#include "trajsim/scenario/scenario.hpp"

namespace {

template <class R>
void check(const R& r, const char* source) {
  if (r) return;
  const std::string& m = r.error().message;
  if (m.rfind(source, 0) != 0 || m.find('\n') != std::string::npos) {
    std::fprintf(stderr, "error does not name %s in one line: %s\n", source, m.c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check(trajsim::sim::parse_scenario(text, "fuzz.yaml", "/nonexistent"), "fuzz.yaml");
  check(trajsim::sim::parse_samples_csv(text, "traj.csv"), "traj.csv");
  check(trajsim::sim::parse_joint_trajectory_yaml(text, "traj.yaml"), "traj.yaml");
  check(trajsim::sim::parse_moveit_joint_limits(text, "joint_limits.yaml"), "joint_limits.yaml");
  return 0;
}
