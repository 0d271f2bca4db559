// model_inspection: every unmet convention named at once, with the property that breaks it
// and the fix; a third-party arm description (tests/data/third_party/, a UR5e in the
// conventions of MuJoCo Menagerie's files) refused for exactly what it lacks, then driven
// once the fixes the report gives are applied.
#include "trajsim/model/model_inspection.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "trajsim/model/robot.hpp"

namespace trajsim::sim {
namespace {

using trajsim::testing::read;
using trajsim::testing::source_dir;

std::string third_party() { return source_dir() + "/tests/data/third_party/ur5e_menagerie_style.xml"; }

// one hinge "j" on body "b" with a site "tool", and the actuator given
ModelReport inspect_one(const std::string& actuator, const std::string& extra = "") {
  const std::string xml =
      "<mujoco model=\"one\"><worldbody><body name=\"b\"><joint name=\"j\" axis=\"0 0 1\"/>"
      "<inertial pos=\"0 0 0\" mass=\"2\" diaginertia=\"1 1 1\"/><site name=\"tool\"/>"
      "<body name=\"c\" pos=\"1 0 0\"><joint name=\"k\" axis=\"0 0 1\"/>"
      "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"1 1 1\"/></body></body>"
      "<body name=\"t\" pos=\"0 2 0\"><site name=\"s1\"/></body></worldbody>"
      "<tendon><fixed name=\"tn\"><joint joint=\"j\" coef=\"1\"/></fixed></tendon><actuator>" +
      actuator + "</actuator>" + extra + "</mujoco>";
  char error[1000] = "";
  mjVFS* vfs = new mjVFS;
  mj_defaultVFS(vfs);
  mj_makeEmptyFileVFS(vfs, "m.xml", static_cast<int>(xml.size()));
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs, "m.xml")]));
  mjModel* m = mj_loadXML("m.xml", vfs, error, sizeof error);
  mj_deleteVFS(vfs);
  delete vfs;
  EXPECT_NE(m, nullptr) << error;
  if (m == nullptr) return {};
  ModelReport r = inspect_model(m, "tool");
  mj_deleteModel(m);
  return r;
}

TEST(ModelInspectionTest, EachActuatorKindIsNamedWithTheAttributeThatMakesItSoAndTheFix) {
  struct Case {
    std::string actuator, kind, expected;
  };
  const std::vector<Case> cases = {
      {"<motor name=\"m\" joint=\"j\"/>", "torque motor", ""},
      {"<motor name=\"m\" joint=\"j\" gear=\"10\"/>", "scaled motor",
       "actuator 'm' (joint 'j'): gear 10 and gain 1 scale the command; trajsim commands the joint torque itself "
       "(gear 1, gain 1). Fix: <motor joint=\"j\" gear=\"1\"/> in its place"},
      {"<position name=\"m\" joint=\"j\" kp=\"30\" forcelimited=\"true\" forcerange=\"-5 5\"/>", "position servo",
       "actuator 'm' (joint 'j'): a position servo (biastype affine, biasprm [0, -30, 0], gainprm[0] 30: MJCF "
       "<position>, or a default class that makes it one): MuJoCo would close its own loop around trajsim's torque. "
       "Fix: <motor joint=\"j\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"-5 5\"/> in its place"},
      {"<velocity name=\"m\" joint=\"j\" kv=\"4\"/>", "velocity servo",
       "a velocity servo (biastype affine, biasprm [0, 0, -4]"},
      {"<general name=\"m\" joint=\"j\" dyntype=\"filter\" dynprm=\"0.1\"/>", "actuator with activation dynamics",
       "actuator 'm' (joint 'j'): has activation dynamics (dyntype 2): the torque would lag the command."},
      {"<general name=\"m\" tendon=\"tn\"/>", "torque motor",
       "actuator 'm': acts through a tendon transmission; trajsim drives joints. Fix: joint=\"J\""},
      {"<motor name=\"m\" joint=\"j\" ctrllimited=\"true\" ctrlrange=\"-1 3\"/>", "torque motor",
       "actuator 'm' (joint 'j'): ctrlrange [-1, 3] is not symmetric; trajsim reads [-effort, effort] as the "
       "effort limit. Fix: ctrlrange=\"-3 3\""},
      {"<motor name=\"m\" joint=\"j\"/><motor name=\"n\" joint=\"j\"/>", "torque motor",
       "actuator 'n' (joint 'j'): the joint has a second actuator, 'm'; trajsim drives each joint with one"},
      {"<motor joint=\"j\" gear=\"2\"/>", "scaled motor", "actuator 0 (joint 'j'): gear 2"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.actuator);
    const ModelReport r = inspect_one(c.actuator);
    ASSERT_FALSE(r.actuators.empty());
    EXPECT_EQ(r.actuators[0].kind, c.kind);
    if (c.expected.empty()) {
      EXPECT_TRUE(r.problems.empty()) << r.problems[0];
      continue;
    }
    ASSERT_EQ(r.problems.size(), 1u);
    EXPECT_NE(r.problems[0].find(c.expected), std::string::npos) << r.problems[0];
  }
}

TEST(ModelInspectionTest, JointsSitesMassesAndLimitsAreListed) {
  const ModelReport r = inspect_one(
      "<motor name=\"m\" joint=\"j\" ctrllimited=\"true\" ctrlrange=\"-4 4\"/>",
      "<custom><numeric name=\"velocity_limit:j\" data=\"2.5\"/><numeric name=\"velocity_limit:k\" "
      "data=\"1\"/></custom>");
  ASSERT_EQ(r.joints.size(), 2u);
  EXPECT_EQ(r.joints[0].name, "j");
  EXPECT_EQ(r.joints[0].actuator, "m");
  EXPECT_EQ(r.joints[0].velocity_limit, 2.5);
  EXPECT_EQ(r.joints[1].actuator, "");  // k is passive
  ASSERT_EQ(r.actuators.size(), 1u);
  EXPECT_EQ(r.actuators[0].effort_limit, 4.0);
  ASSERT_EQ(r.sites.size(), 2u);
  EXPECT_EQ(r.sites[1].name, "s1");
  EXPECT_EQ(r.sites[1].body, "t");
  EXPECT_TRUE(r.tool_found);
  EXPECT_EQ(r.total_mass, 3.0);
  // a velocity limit on the passive joint is a problem
  ASSERT_EQ(r.problems.size(), 1u);
  EXPECT_EQ(r.problems[0], "numeric 'velocity_limit:k': 'k' is not a controlled joint");
  const std::string text = report_text(r);
  EXPECT_NE(text.find("(passive: a spring)"), std::string::npos) << text;
  EXPECT_NE(text.find("  - numeric 'velocity_limit:k'"), std::string::npos) << text;
}

TEST(ModelInspectionTest, NoActuatorsAndNoToolAreBothNamed) {
  const ModelReport r = inspect_one("");
  ASSERT_EQ(r.problems.size(), 1u);  // the site "tool" is there
  EXPECT_EQ(r.problems[0].rfind("no actuators: trajsim drives each controlled joint with a torque motor", 0), 0u);
}

// the third-party arm: seven problems, all at once, each with its fix
TEST(ModelInspectionTest, TheThirdPartyArmIsRefusedForExactlyWhatItLacks) {
  auto r = Robot::inspect(third_party());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->name, "ur5e_menagerie_style");
  ASSERT_EQ(r->joints.size(), 6u);
  ASSERT_EQ(r->actuators.size(), 6u);
  for (const auto& a : r->actuators) EXPECT_EQ(a.kind, "position servo") << a.name;
  EXPECT_EQ(r->actuators[0].joint, "shoulder_pan_joint");
  EXPECT_EQ(r->actuators[0].force_limit, 150.0);
  EXPECT_EQ(r->actuators[5].force_limit, 28.0);
  EXPECT_NEAR(r->total_mass, 3.761 + 8.058 + 2.846 + 1.37 + 1.3 + 0.365 + r->bodies[0].mass, 1e-9);
  ASSERT_EQ(r->problems.size(), 7u);
  EXPECT_NE(r->problems[0].find("biasprm [0, -2000, -400]"), std::string::npos) << r->problems[0];
  EXPECT_NE(r->problems[3].find("biasprm [0, -500, -100]"), std::string::npos) << r->problems[3];
  EXPECT_NE(r->problems[6].find("(this model's sites: 'attachment_site')"), std::string::npos) << r->problems[6];
  // the tool named: the servos remain
  auto named = Robot::inspect(third_party(), "attachment_site");
  ASSERT_TRUE(named.ok());
  EXPECT_EQ(named->problems.size(), 6u);
  EXPECT_TRUE(named->tool_found);
  // loading refuses it with all of them in one line
  auto load = Robot::load(third_party());
  ASSERT_FALSE(load.ok());
  EXPECT_NE(load.error().message.find(": 7 problems (trajsim inspect lists the model): actuator 'shoulder_pan'"),
            std::string::npos)
      << load.error().message;
  EXPECT_EQ(load.error().message.find('\n'), std::string::npos);
}

// apply the fixes the report gives, word for word: the arm then loads, its joints found by
// their names, the effort limits from the servos' force ranges
TEST(ModelInspectionTest, TheReportsFixesMakeTheThirdPartyArmLoad) {
  const ModelReport r = Robot::inspect(third_party(), "attachment_site").value();
  std::string xml = read(third_party());
  for (std::size_t i = 0; i < r.actuators.size(); ++i) {
    const std::string& p = r.problems[i];
    const std::size_t from = p.find("Fix: ") + 5, to = p.find(" in its place");
    const std::string fix = p.substr(from, to - from);
    // the servo's line in the file
    const std::size_t at = xml.find("name=\"" + r.actuators[i].name + "\"");
    ASSERT_NE(at, std::string::npos);
    const std::size_t begin = xml.rfind("<general", at), end = xml.find("/>", at) + 2;
    xml.replace(begin, end - begin, fix);
  }
  const std::string fixed = ::testing::TempDir() + "ur5e_fixed.xml";
  std::ofstream(fixed) << xml;
  auto robot = Robot::load(fixed, "attachment_site");
  ASSERT_TRUE(robot.ok()) << robot.error().message;
  ASSERT_EQ(robot->dof(), 6);
  const std::vector<double> effort = {150, 150, 150, 28, 28, 28};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(robot->joints()[i].name, r.joints[i].name);
    EXPECT_EQ(robot->joints()[i].effort_limit, effort[i]);
  }
  EXPECT_EQ(robot->tool_site_name(), "attachment_site");
}

}  // namespace
}  // namespace trajsim::sim
