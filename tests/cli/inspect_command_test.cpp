// `trajsim inspect`: the report, its exit status, and a third-party arm (tests/data/third_party)
// driven through a scenario once the report's fixes are applied, its tool chosen by `tool:`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/files.hpp"
#include "support/run_command.hpp"

namespace {

namespace fs = std::filesystem;
using trajsim::testing::read;
using trajsim::testing::run_command;
using trajsim::testing::source_dir;

std::string bin() { return TRAJSIM_BIN; }
std::string third_party() { return source_dir() + "/tests/data/third_party/ur5e_menagerie_style.xml"; }

TEST(InspectCommandTest, AShippedRobotIsReadyAndItsSpringsModesAreListed) {
  const auto rigid = run_command(bin() + " inspect " + source_dir() + "/models/ur5/ur5.urdf");
  EXPECT_EQ(rigid.status, 0) << rigid.err;
  EXPECT_NE(rigid.out.find("  ready: every actuator a torque motor on its own joint, the tool site 'tool'"),
            std::string::npos)
      << rigid.out;
  EXPECT_NE(rigid.out.find("rigid: no passive joint"), std::string::npos) << rigid.out;
  const auto flex = run_command(bin() + " inspect " + source_dir() + "/models/scara/scara_flex.xml");
  EXPECT_EQ(flex.status, 0) << flex.err;
  EXPECT_NE(flex.out.find("natural frequencies [Hz], motors locked, at qpos0: "), std::string::npos) << flex.out;
  EXPECT_NE(flex.out.find("(passive: a spring)"), std::string::npos) << flex.out;
}

TEST(InspectCommandTest, AThirdPartyArmGetsEveryProblemAndExitOne) {
  const auto r = run_command(bin() + " inspect " + third_party());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("\n7 problems: trajsim cannot drive this model as it is\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("attachment_site (body wrist_3_link)"), std::string::npos) << r.out;
  const auto named = run_command(bin() + " inspect " + third_party() + " --tool attachment_site");
  EXPECT_EQ(named.status, 1);
  EXPECT_NE(named.out.find("\n6 problems"), std::string::npos) << named.out;
  EXPECT_NE(named.out.find("attachment_site (body wrist_3_link)  <- tool"), std::string::npos) << named.out;
  // a file it cannot read: bad input
  const auto missing = run_command(bin() + " inspect /nonexistent/arm.xml");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("trajsim inspect: /nonexistent/arm.xml: no such file"), std::string::npos) << missing.err;
}

// the report's fixes applied, the arm runs a move under computed torque with its own tool site
TEST(InspectCommandTest, TheFixedThirdPartyArmRunsAScenario) {
  const fs::path dir = fs::path(::testing::TempDir()) / "trajsim_third_party";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string xml = read(third_party());
  const std::string motors[] = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
  for (int i = 0; i < 6; ++i) {
    const std::size_t at = xml.find("name=\"" + motors[i] + "\"");
    const std::size_t begin = xml.rfind("<general", at), end = xml.find("/>", at) + 2;
    const std::string effort = i < 3 ? "150" : "28";
    xml.replace(begin, end - begin,
                "<motor name=\"" + motors[i] + "\" joint=\"" + motors[i] +
                    "_joint\" gear=\"1\" ctrllimited=\"true\" "
                    "ctrlrange=\"-" +
                    effort + " " + effort + "\"/>");
  }
  std::ofstream(dir / "ur5e.xml") << xml;
  EXPECT_EQ(run_command(bin() + " inspect " + (dir / "ur5e.xml").string() + " --tool attachment_site").status, 0);
  std::ofstream(dir / "move.yaml") << "name: ur5e_move\nrobot: ur5e.xml\ntool: attachment_site\n"
                                      "start: [0, -1.2, 1.0, -1.4, -1.57, 0]\ngoal: [0.8, -0.8, 0.6, -1.2, -1.2, 0.5]\n"
                                      "profile: {type: quintic, vmax: 1.0, amax: 3.0}\n"
                                      "controller: {type: computed_torque, kp: 2500, kd: 100}\n"
                                      "timestep: 0.001\ncontrol_period: 0.001\nhold: 0.5\nband: 0.0001\n";
  const auto run = run_command(bin() + " run " + (dir / "move.yaml").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(run.status, 0) << run.err << run.out;
  const auto s = nlohmann::json::parse(read(dir / "out" / "summary.json"));
  EXPECT_TRUE(s["ok"].get<bool>());
  // a rigid arm under an exact computed-torque model tracks to well under the band and settles at once
  EXPECT_TRUE(s["settling"]["settled"].get<bool>()) << s["settling"].dump();
  EXPECT_LT(s["tracking"]["tool_max"].get<double>(), 1e-4);
  EXPECT_EQ(s["joints"]["names"][0], "shoulder_pan_joint");
  EXPECT_EQ(s["verdict"]["flags"].size(), 0u) << s["verdict"].dump();
  // the tool is the named site: a wrong name is refused with the sites there are
  std::string bad = read(dir / "move.yaml");
  bad.replace(bad.find("tool: attachment_site"), 21, "tool: flange");
  std::ofstream(dir / "bad.yaml") << bad;
  const auto refused = run_command(bin() + " run " + (dir / "bad.yaml").string() + " --out " + (dir / "bad").string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("no site named 'flange' for the tool"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("'attachment_site'"), std::string::npos) << refused.err;
  fs::remove_all(dir);
}

}  // namespace
