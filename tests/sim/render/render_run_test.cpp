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
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "support/files.hpp"
#include "support/media.hpp"
#include "support/run_command.hpp"
#include "trajsim/campaign/compare.hpp"
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/model/robot.hpp"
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

  // the same run rendered again gives the same frames, byte for byte, by one worker process or
  // three (each frame is drawn whole by one of them; llvmpipe's pictures do not depend on
  // which, nor on its rasterizer threads)
  std::vector<std::string> first;
  for (long k = 0; k < expected; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05ld.png", k);
    first.push_back(read(out->frames_dir + name));
  }
  for (int workers : {1, 3}) {
    RenderOptions again = o;
    again.video = false;
    again.plots = false;
    again.workers = workers;
    auto redone = render_run(s, dir, again);
    ASSERT_TRUE(redone) << redone.error().message;
    EXPECT_EQ(redone->frames, expected);
    for (long k = 0; k < expected; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%05ld.png", k);
      ASSERT_EQ(read(out->frames_dir + name), first[static_cast<std::size_t>(k)])
          << name << ", " << workers << " workers";
    }
  }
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

TEST(RenderRunTest, TileGridLeavesTheFewestTilesFree) {
  EXPECT_EQ(tile_grid(1), std::pair(1, 1));
  EXPECT_EQ(tile_grid(3), std::pair(3, 1));
  EXPECT_EQ(tile_grid(4), std::pair(2, 2));
  EXPECT_EQ(tile_grid(5), std::pair(3, 2));
  EXPECT_EQ(tile_grid(7), std::pair(4, 2));
  EXPECT_EQ(tile_grid(10), std::pair(5, 2));
  for (int n = 4; n <= 60; ++n) {
    const auto [cols, rows] = tile_grid(n);
    const int a = static_cast<int>(std::ceil(std::sqrt(n)));
    EXPECT_GE(cols * rows, n) << n;
    EXPECT_LT(cols * rows - n, cols) << n << ": a whole row free";
    EXPECT_GE(cols, rows) << n;
    // no better choice among the two widths
    for (int c : {a, a + 1}) EXPECT_LE(cols * rows - n, c * ((n + c - 1) / c) - n) << n;
  }
}

// the automatic camera holds the whole robot: rendered against a plain background, every
// pixel the UR5 covers lies inside the picture inset by the margin, and the robot fills it
// (its box corners are on the inset edge, the robot itself within them)
TEST(RenderRunTest, TheFittedCameraFramesTheWholeRobot) {
  const Robot robot = Robot::load(source_dir() + "/models/ur5/ur5.urdf").value();
  const mjModel* m = robot.model();
  DataPtr d = robot.make_data();
  const double q[6] = {0.3, -1.2, 1.0, -1.4, -1.57, 0.0};
  for (int j = 0; j < robot.dof(); ++j) d->qpos[robot.joints()[j].qpos_adr] = q[j];
  mj_kinematics(m, d.get());
  const std::vector<Sphere> corners = geom_corners(m, d.get());
  EXPECT_EQ(corners.size() % 8, 0u);
  RendererOptions ro;
  ro.width = 320;
  ro.height = 180;
  ro.samples = 0;
  ro.floor = false;
  ro.shadows = false;
  ro.background_top = ro.background_bottom = {0.1f, 0.2f, 0.6f, 1};
  auto r = Renderer::create(m, ro);
  ASSERT_TRUE(r) << r.error().message;
  std::vector<double> qpos(d->qpos, d->qpos + m->nq);
  for (const auto& [az, el] : {std::pair{150.0, -25.0}, std::pair{90.0, -70.0}, std::pair{-30.0, 10.0}}) {
    const double margin = 0.1;
    const View v = fit_view_to_spheres(corners, az, el, m->vis.global.fovy, 320.0 / 180.0, margin);
    const Image& im = (*r)->render(qpos, v);
    int x0 = ro.width, x1 = -1, y0 = ro.height, y1 = -1;
    for (int y = 0; y < im.height; ++y) {
      for (int x = 0; x < im.width; ++x) {
        const unsigned char* p = im.pixel(x, y);
        if (std::abs(p[0] - 26) + std::abs(p[1] - 51) + std::abs(p[2] - 153) <= 3) continue;  // background
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
    ASSERT_GE(x1, 0) << "no robot in the picture";
    const double ix = 0.5 * margin * ro.width, iy = 0.5 * margin * ro.height;
    EXPECT_GE(x0, ix - 1) << az;
    EXPECT_LE(x1, ro.width - ix) << az;
    EXPECT_GE(y0, iy - 1) << az;
    EXPECT_LE(y1, ro.height - iy) << az;
    // filling: along one axis the robot spans at least 60 % of the inset picture
    const double fill = std::max((x1 - x0 + 1) / (ro.width - 2 * ix), (y1 - y0 + 1) / (ro.height - 2 * iy));
    EXPECT_GT(fill, 0.6) << az;
    std::cout << "[ measured ] azimuth " << az << ", elevation " << el << ": the robot spans " << 100 * fill
              << " % of the inset picture\n";
  }
}

// five runs in 3 x 2 tiles: the sixth shows the results, the same in every frame
TEST(RenderRunTest, TheFreeTileOfTheSideBySideShowsTheResults) {
  REQUIRE_PROGRAM("ffmpeg");
  auto s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  s.hold = 0.1;
  const std::string dir = temp_dir("five");
  auto c = compare_scenario(s, {"cubic", "quintic", "septic", "trapezoidal", "scurve"}, dir);
  ASSERT_TRUE(c) << c.error().message;
  RenderOptions o;
  o.tile_width = 160;
  o.tile_height = 90;
  o.fps = 10;
  o.preset = "ultrafast";
  o.quiet = true;
  o.run_videos = false;
  o.plots = false;
  auto out = render_comparison(s, *c, dir, o);
  ASSERT_TRUE(out) << out.error().message;
  const Probe p = probe(out->side_by_side);
  EXPECT_EQ(p.width, 3 * 160);
  EXPECT_EQ(p.height, 2 * 90);
  // the free tile (column 2, row 1) of the first and the last frame, grey levels
  auto tile = [&](const std::string& select) {
    const auto r = run_command("ffmpeg -v error -i '" + out->side_by_side + "' -vf \"" + select +
                               ",crop=160:90:320:90\" -frames:v 1 -f rawvideo -pix_fmt gray -");
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out;
  };
  const std::string first = tile("select=eq(n\\,0)");
  const std::string last = tile("select=eq(n\\," + std::to_string(p.frames - 1) + ")");
  ASSERT_EQ(first.size(), 160u * 90u);
  ASSERT_EQ(last.size(), first.size());
  // text on a plain panel: many pixels far from the panel's own grey
  long text = 0, differ = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    text += std::abs(static_cast<unsigned char>(first[i]) - static_cast<unsigned char>(first[0])) > 40;
    differ += std::abs(static_cast<unsigned char>(first[i]) - static_cast<unsigned char>(last[i])) > 24;
  }
  EXPECT_GT(text, 300) << "the free tile is blank";
  EXPECT_LT(differ, 50) << "the panel changed between the first and the last frame";
}

}  // namespace
}  // namespace trajsim::sim
