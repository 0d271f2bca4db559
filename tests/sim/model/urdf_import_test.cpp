// The URDF importer's entry points: the document's checks (well-formed XML, a <robot>
// root), urdfdom's errors captured rather than printed, the file read and its directory
// used for meshes, and every error prefixed with the source. What the overlay, the meshes
// and the MJCF writer do is tested beside their sources (urdf_overlay_test.cpp,
// mesh_import_test.cpp, mjcf_writer_test.cpp).
#include "trajsim/model/urdf_import.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/urdf.hpp"
#include "trajsim/model/robot.hpp"

namespace trajsim::sim {
namespace {

using testing::kRevolute;
using testing::urdf;

class UrdfImportTest : public testing::UrdfFilesTest {};

TEST_F(UrdfImportTest, UrdfMistakesAreErrors) {
  struct Case {
    std::string urdf, expected;
  };
  const std::vector<Case> cases = {
      {"<robot name=\"x\"><link name=\"a\"></robot>", "malformed XML at line 1"},
      {"<mujoco/>", "root element is <mujoco>, expected <robot>"},
      {R"(<robot name="x"><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>)",
       "invalid URDF"},
      {R"(<robot name="x"><link name="a"><inertial><mass value="abc"/></inertial></link></robot>)",
       "invalid URDF: Inertial: mass [abc] is not a float"},
  };
  for (const Case& c : cases) {
    auto r = import_urdf_string(c.urdf, dir_.string(), "bad.urdf");
    ASSERT_FALSE(r.ok()) << c.urdf;
    EXPECT_EQ(r.error().message.rfind("bad.urdf: ", 0), 0u) << r.error().message;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
  }

  // a file that is not there
  auto missing = import_urdf_file((dir_ / "absent.urdf").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, (dir_ / "absent.urdf").string() + ": no such file (the URDF file)");

  // a moving link without mass: MuJoCo's compiler refuses it, and the message names the file
  auto massless = load(
      "<robot name=\"m\"><link name=\"base\"/>" + std::string(kRevolute) + "<link name=\"arm\"/></robot>",
      "massless.urdf");
  ASSERT_FALSE(massless.ok());
  EXPECT_EQ(massless.error().message.rfind((dir_ / "massless.urdf").string() + ": ", 0), 0u)
      << massless.error().message;
}

TEST_F(UrdfImportTest, UrdfdomErrorsAreCapturedNotPrinted) {
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  auto r = import_urdf_string(
      R"(<robot name="x"><link name="a"><inertial><mass value="abc"/></inertial></link></robot>)", dir_.string(),
      "bad.urdf");
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "bad.urdf: invalid URDF: Inertial: mass [abc] is not a float");
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST_F(UrdfImportTest, AFileIsImportedAsItsTextWithItsDirectoryForMeshes) {
  // a relative mesh name resolves against the file's directory: the same MJCF and the same
  // converted bytes as the text imported with that directory as the base
  write("robots/meshes/box.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string text = urdf(testing::mesh_visual("meshes/box.obj", "0.1 0.1 0.1"));
  const auto path = write("robots/arm.urdf", text);
  auto from_file = import_urdf_file(path.string());
  ASSERT_TRUE(from_file.ok()) << from_file.error().message;
  auto from_text = import_urdf_string(text, (dir_ / "robots").string(), "arm.urdf");
  ASSERT_TRUE(from_text.ok()) << from_text.error().message;
  EXPECT_EQ(from_file->xml, from_text->xml);
  ASSERT_EQ(from_file->assets.size(), 1u);
  ASSERT_EQ(from_text->assets.size(), 1u);
  EXPECT_EQ(from_file->assets[0].name, "mesh0_box.stl");
  EXPECT_EQ(from_file->assets[0].data, from_text->assets[0].data);
  EXPECT_EQ(from_file->assets[0].data.size(), 84u + 50u * 4u);
  // the file's errors carry its path
  auto other_base = import_urdf_string(text, dir_.string(), "arm.urdf");
  ASSERT_FALSE(other_base.ok());
  EXPECT_EQ(other_base.error().message.rfind("arm.urdf: link 'arm': mesh 'meshes/box.obj' not found", 0), 0u)
      << other_base.error().message;
}

}  // namespace
}  // namespace trajsim::sim
