// render_run: the video, the frames and the plots of a finished run agree with the run
// (moved from video_test.cpp).
#include "trajsim/render/render_run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/files.hpp"
#include "support/media.hpp"
#include "support/run_command.hpp"
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/records/h5_recorder.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using trajsim::testing::source_dir;
using trajsim::testing::read;

using trajsim::testing::probe;
using trajsim::testing::Probe;
using trajsim::testing::run_command;

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_render_run_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

TEST(RenderRunTest, RenderRunWritesAVideoAndFramesOfTheWholeRun) {
  REQUIRE_PROGRAM("ffmpeg");
  REQUIRE_PROGRAM("ffprobe");
  REQUIRE_PROGRAM("gnuplot");
  auto s = load_scenario(source_dir() + "/scenarios/ur5_p2p.yaml").value();
  s.hold = 0.2;  // keep the test quick
  const std::string dir = temp_dir("run");
  auto report = run_scenario(s, "quintic", dir);
  ASSERT_TRUE(report) << report.error().message;
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.fps = 25;
  o.frames = true;
  o.preset = "ultrafast";
  o.quiet = true;
  auto out = render_run(s, dir, o);
  ASSERT_TRUE(out) << out.error().message;

  // frames cover [0, T + hold] at 25 fps: floor((T + hold) * 25) + 1 of them
  const auto run = read_run_h5(dir + "/run.h5").value();
  const long expected = static_cast<long>(std::floor(run.time.back() * 25 + 1e-6)) + 1;
  EXPECT_EQ(out->frames, expected);
  const Probe p = probe(out->video);
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 240);
  EXPECT_EQ(p.rate, "25/1");
  EXPECT_EQ(p.frames, expected);
  EXPECT_NEAR(p.duration, expected / 25.0, 1e-3);
  // duration x fps: the video spans the run to within one frame
  EXPECT_NEAR(p.duration, run.time.back(), 1.0 / 25);

  long pngs = 0;
  for (const auto& e : fs::directory_iterator(out->frames_dir)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, expected);
  EXPECT_EQ(out->plots.size(), 8u);  // q qd qdd jerk error torque tool_deviation tool_acceleration
  for (const auto& plot : out->plots) EXPECT_GT(fs::file_size(plot), 1000u) << plot;

  // the same run rendered again gives the same frames, byte for byte
  RenderOptions again = o;
  again.video = false;
  again.plots = false;
  const std::string first = read(out->frames_dir + "/frame_00010.png");
  ASSERT_TRUE(render_run(s, dir, again));
  EXPECT_EQ(read(out->frames_dir + "/frame_00010.png"), first);
  // nothing temporary left in the run directory
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

// a compliant robot: run.h5 records each spring's deflection, and the plots gain
// deflection.png (and q.png the link side). The SCARA's springs are hinges about the vertical,
// so gravity loads none of them: the run starts at rest with every deflection exactly 0, and
// the move then winds them up
TEST(RenderRunTest, ACompliantRunRecordsAndPlotsItsSpringDeflections) {
  REQUIRE_PROGRAM("gnuplot");
  auto s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  s.robot = source_dir() + "/models/scara/scara_flex.xml";
  s.hold = 0.2;
  const std::string dir = temp_dir("flex");
  auto report = run_scenario(s, "quintic", dir);
  ASSERT_TRUE(report) << report.error().message;
  const auto run = read_run_h5(dir + "/run.h5").value();
  EXPECT_EQ(run.attributes.passive_joint_names, (std::vector<std::string>{"shoulder_spring", "elbow_spring"}));
  EXPECT_EQ(run.attributes.passive_joint_units, (std::vector<std::string>{"rad", "rad"}));
  ASSERT_EQ(run.deflection.rows, run.rows());
  ASSERT_EQ(run.deflection.cols, 2u);
  double peak = 0;
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(run.deflection(0, p), 0.0) << p;
    for (std::size_t r = 0; r < run.rows(); ++r) peak = std::max(peak, std::abs(run.deflection(r, p)));
  }
  std::printf("SCARA flex, quintic: largest spring deflection %.3g rad\n", peak);
  EXPECT_GT(peak, 1e-6);
  RenderOptions o;
  o.video = false;
  o.quiet = true;
  auto out = render_run(s, dir, o);
  ASSERT_TRUE(out) << out.error().message;
  EXPECT_EQ(out->plots.size(), 9u);
  EXPECT_TRUE(fs::exists(dir + "/plots/deflection.png"));
}

}  // namespace
}  // namespace trajsim::sim
