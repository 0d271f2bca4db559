#include "ik_command.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.hpp"
#include "trajsim/planners/ur5_ik.hpp"

namespace trajsim::cli {
namespace {

struct IkOptions {
  std::string robot;
  std::string pose;
  bool json = false;
};

// "x,y,z,rx,ry,rz": position [m] and rotation vector [rad] (axis times angle), base frame
Result<Eigen::Isometry3d> parse_pose(const std::string& text) {
  auto v = parse_list("--pose", text);
  if (!v) return v.error();
  if (v->size() != 6) {
    return Error{"--pose: expected 6 numbers x,y,z,rx,ry,rz (m, rad), got " + std::to_string(v->size())};
  }
  const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite((*v)[i])) return invalid(std::string("--pose ") + names[i], (*v)[i], "must be a finite number");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() << (*v)[0], (*v)[1], (*v)[2];
  const Eigen::Vector3d r((*v)[3], (*v)[4], (*v)[5]);
  const double angle = r.norm();
  if (angle > 0) pose.linear() = Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
  return pose;
}

int run_ik(const IkOptions& o) {
  const std::string cmd = "ik";
  if (o.robot != "ur5") return fail(cmd, Error{"--robot = '" + o.robot + "': unknown (available: ur5)"});
  auto pose = parse_pose(o.pose);
  if (!pose) return fail(cmd, pose.error());
  auto ik = planners::ur5_ik(*pose);
  if (!ik) return fail(cmd, ik.error());

  if (o.json) {
    nlohmann::ordered_json j;
    j["solutions"] = nlohmann::ordered_json::array();
    for (const auto& s : ik->solutions) {
      j["solutions"].push_back(std::vector<double>(s.q.data(), s.q.data() + 6));
    }
    j["singular"] = {{"wrist", ik->wrist_singular}, {"shoulder", ik->shoulder_singular}, {"elbow", ik->elbow_singular}};
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    return 0;
  }
  std::printf("ur5: %zu solution%s [rad], each joint in (-pi, pi]; tool = DH frame 6, pose in the base frame\n",
              ik->solutions.size(), ik->solutions.size() == 1 ? "" : "s");
  std::printf("  %-3s %12s %12s %12s %12s %12s %12s   %s\n", "#", "q1", "q2", "q3", "q4", "q5", "q6",
              "shoulder wrist elbow");
  for (size_t k = 0; k < ik->solutions.size(); ++k) {
    const auto& s = ik->solutions[k];
    std::printf("  %-3zu", k + 1);
    for (int i = 0; i < 6; ++i) std::printf(" %12.8f", s.q[i] + 0.0);  // + 0.0: no "-0.00000000"
    std::printf("   %+8d %+5d %+5d\n", s.shoulder, s.wrist, s.elbow);
  }
  if (ik->wrist_singular) {
    std::printf("wrist singular (q5 = 0 or pi): on that branch q6 = 0 is chosen from a family of solutions\n");
  }
  if (ik->shoulder_singular) std::printf("shoulder singular: the two shoulder branches coincide\n");
  if (ik->elbow_singular) std::printf("elbow singular (arm stretched or folded): the two elbow branches coincide\n");
  return 0;
}

}  // namespace

std::function<int()> add_ik_command(CLI::App& app) {
  auto o = std::make_shared<IkOptions>();
  CLI::App* ik = app.add_subcommand("ik", "Every inverse kinematics solution of a tool pose");
  ik->footer(
      "--pose x,y,z,rx,ry,rz: the tool (DH frame 6, the flange) in the robot's DH base frame,\n"
      "position in m and orientation as a rotation vector (axis times angle) in rad.\n"
      "Solutions are printed in rad, each joint wrapped into (-pi, pi].\n"
      "Exit status: 0 ok, 2 bad input or an unreachable pose (one line on stderr saying why).");
  ik->add_option("--robot", o->robot, "robot: ur5")->required();
  ik->add_option("--pose", o->pose, "x,y,z,rx,ry,rz (m, rad)")->required();
  ik->add_flag("--json", o->json, "print {\"solutions\": [[q1..q6], ...], \"singular\": {...}}");
  return [o] { return run_ik(*o); };
}

}  // namespace trajsim::cli
