// Renderer: a known scene has the robot where it projects, a marker where
// project() says, renders are bit-identical, and kinematics alone give the
// poses mjv_updateScene reads.
#include "trajsim/render/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <utility>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "trajsim/model/robot.hpp"

namespace trajsim::sim {
namespace {

std::string source_dir() {
  const char* env = std::getenv("TRAJSIM_SOURCE_DIR");
  return env != nullptr && *env != '\0' ? env : TRAJSIM_DEFAULT_SOURCE_DIR;
}

// TRAJSIM_TEST_IMAGES=DIR keeps the test images there, to look at
void keep(const Image& im, const std::string& name) {
  const char* dir = std::getenv("TRAJSIM_TEST_IMAGES");
  if (dir != nullptr && *dir != '\0') {
    EXPECT_FALSE(write_png(std::string(dir) + "/" + name + ".png", im));
  }
}

Robot ur5() { return Robot::load(source_dir() + "/models/ur5/ur5.urdf").value(); }

// a UR5 pose with the arm raised and bent (not the stretched zero pose)
std::vector<double> ur5_pose(const Robot& robot, double base = 0.3) {
  const mjModel* m = robot.model();
  std::vector<double> qpos(m->qpos0, m->qpos0 + m->nq);
  const double q[6] = {base, -1.2, 1.0, -1.4, -1.57, 0.0};
  for (int j = 0; j < robot.dof(); ++j) qpos[robot.joints()[j].qpos_adr] = q[j];
  return qpos;
}

// a plain scene: one background colour, no floor, no shadows, no anti-aliasing,
// so every pixel the robot does not cover is exactly the background
RendererOptions plain(int w = 320, int h = 240) {
  RendererOptions o;
  o.width = w;
  o.height = h;
  o.samples = 0;
  o.floor = false;
  o.shadows = false;
  o.background_top = o.background_bottom = {0.1f, 0.2f, 0.6f, 1};
  return o;
}

// the background colour as 8-bit RGB: what the float colour becomes in the framebuffer
std::array<int, 3> background_rgb(const RendererOptions& o) {
  return {static_cast<int>(o.background_top[0] * 255 + 0.5f), static_cast<int>(o.background_top[1] * 255 + 0.5f),
          static_cast<int>(o.background_top[2] * 255 + 0.5f)};
}

// a pixel differs from the background by more than rounding
bool differs(const Image& im, int x, int y, const std::array<int, 3>& bg) {
  const std::uint8_t* p = im.pixel(x, y);
  return std::abs(p[0] - bg[0]) > 1 || std::abs(p[1] - bg[1]) > 1 || std::abs(p[2] - bg[2]) > 1;
}

View front_view() {
  View v;
  v.lookat = Eigen::Vector3d(-0.3, 0.0, 0.35);
  v.distance = 2.0;
  v.azimuth = 90;
  v.elevation = -15;
  return v;
}

Eigen::Vector3d tool_of(const Renderer& r, const Robot& robot) {
  const double* p = r.data()->site_xpos + 3 * robot.tool_site_id();
  return {p[0], p[1], p[2]};
}

TEST(RendererTest, KnownSceneShowsTheRobotAroundItsProjectedTool) {
  const Robot robot = ur5();
  const RendererOptions o = plain();
  auto r = Renderer::create(robot.model(), o);
  ASSERT_TRUE(r) << r.error().message;
  const Image& im = (*r)->render(ur5_pose(robot), front_view());
  keep(im, "renderer_known_scene");
  ASSERT_EQ(im.width, 320);
  ASSERT_EQ(im.height, 240);
  const auto bg = background_rgb(o);

  // the robot covers part of the picture: not blank, not everything. The UR5
  // (0.85 m of reach, links ~0.1 m thick) seen from 2 m with a 45 degree field of
  // view spans roughly a third of the width and a tenth of it in thickness: a
  // few percent of the pixels; 1% .. 40% rejects blank, black and wrong-camera images
  long covered = 0, lit = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      if (!differs(im, x, y, bg)) continue;
      ++covered;
      const std::uint8_t* p = im.pixel(x, y);
      if (p[0] + p[1] + p[2] > 3 * 40) ++lit;
    }
  }
  const double fraction = static_cast<double>(covered) / (im.width * im.height);
  RecordProperty("covered_fraction", std::to_string(fraction));
  EXPECT_GT(fraction, 0.01);
  EXPECT_LT(fraction, 0.40);
  // lit, not black: most robot pixels are well above black
  EXPECT_GT(lit, covered * 8 / 10);

  // the corners are background
  const std::pair<int, int> corners[] = {{0, 0}, {319, 0}, {0, 239}, {319, 239}};
  for (auto [x, y] : corners) EXPECT_FALSE(differs(im, x, y, bg)) << x << "," << y;

  // the tool flange is drawn where the tool site projects: within 4 px of it
  const auto px = (*r)->project(tool_of(**r, robot));
  ASSERT_TRUE(px);
  const int cx = static_cast<int>((*px)[0]), cy = static_cast<int>((*px)[1]);
  ASSERT_TRUE(cx >= 4 && cx < im.width - 4 && cy >= 4 && cy < im.height - 4) << cx << "," << cy;
  int near_tool = 0;
  for (int y = cy - 4; y <= cy + 4; ++y) {
    for (int x = cx - 4; x <= cx + 4; ++x) near_tool += differs(im, x, y, bg);
  }
  EXPECT_GT(near_tool, 9) << "tool at pixel " << cx << "," << cy;
}

TEST(RendererTest, MarkerAppearsWhereProjectSays) {
  // a red capsule away from the robot; its pixels' centroid is where project() puts its centre
  const Robot robot = ur5();
  auto r = Renderer::create(robot.model(), plain()).value();
  const std::vector<Eigen::Vector3d> marker = {{0.4, -0.3, 0.6}, {0.4, -0.3 + 1e-3, 0.6}};
  Decorations deco;
  Trace capsule{marker, {1, 0, 0, 1}};
  capsule.style = TraceStyle::capsule;
  capsule.radius = 0.03;
  deco.traces.push_back(capsule);
  const Image& im = r->render(ur5_pose(robot), front_view(), deco);
  keep(im, "renderer_marker");
  double sx = 0, sy = 0;
  long n = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const std::uint8_t* p = im.pixel(x, y);
      if (p[0] > 100 && p[1] < 40 && p[2] < 40) {
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 20) << "no red marker drawn";
  const auto px = r->project(Eigen::Vector3d(0.4, -0.3 + 0.5e-3, 0.6));
  ASSERT_TRUE(px);
  // a sphere's image centroid lies within a pixel or two of its projected centre
  // (perspective shifts it slightly outwards); 2 px
  RecordProperty("marker_offset_px", std::to_string(sx / n - (*px)[0]) + "," + std::to_string(sy / n - (*px)[1]));
  EXPECT_NEAR(sx / n, (*px)[0], 2.0);
  EXPECT_NEAR(sy / n, (*px)[1], 2.0);
}

TEST(RendererTest, LineTraceRunsBetweenItsProjectedPoints) {
  const Robot robot = ur5();
  auto r = Renderer::create(robot.model(), plain()).value();
  const std::vector<Eigen::Vector3d> line = {{0.3, -0.3, 0.2}, {0.5, -0.3, 0.8}};
  Trace trace{line, {0, 1, 0, 1}};
  trace.line_width = 3;
  Decorations deco;
  deco.traces.push_back(trace);
  const Image& im = r->render(ur5_pose(robot), front_view(), deco);
  keep(im, "renderer_line");
  const auto green = [&](int x, int y) {
    const std::uint8_t* p = im.pixel(x, y);
    return p[1] > 150 && p[0] < 100 && p[2] < 100;
  };
  // a green pixel within 2 px of the projection at 1/4, 1/2 and 3/4 along the line
  for (double f : {0.25, 0.5, 0.75}) {
    const auto px = r->project(line[0] + f * (line[1] - line[0]));
    ASSERT_TRUE(px);
    bool found = false;
    for (int dy = -2; dy <= 2 && !found; ++dy) {
      for (int dx = -2; dx <= 2 && !found; ++dx)
        found = green(static_cast<int>((*px)[0]) + dx, static_cast<int>((*px)[1]) + dy);
    }
    EXPECT_TRUE(found) << "no line at " << f << " of its length, pixel " << (*px)[0] << "," << (*px)[1];
  }
}

// fit_view_to_spheres against the renderer's own camera: after the fit, every sphere's
// extreme points along the picture's axes project inside the picture, and the framing is
// tight (some sphere comes within 3 % of the inset edge); over random clouds and angles
TEST(RendererTest, FittedViewsHoldEverySphereTightly) {
  const Robot robot = ur5();
  const std::vector<double> qpos = ur5_pose(robot);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& [w, h] : {std::pair{320, 240}, std::pair{640, 360}, std::pair{240, 320}}) {
    auto r = Renderer::create(robot.model(), plain(w, h));
    ASSERT_TRUE(r.ok()) << r.error().message;
    for (int c = 0; c < 40; ++c) {
      std::vector<Sphere> spheres(1 + c % 12);
      const Eigen::Vector3d offset(u(rng), u(rng), u(rng));
      for (auto& s : spheres) s = {offset + 0.5 * Eigen::Vector3d(u(rng), u(rng), u(rng)), 0.1 * (1 + u(rng))};
      const double azimuth = 180 * u(rng), elevation = 80 * u(rng), margin = 0.06;
      const View v = fit_view_to_spheres(spheres, azimuth, elevation, (*r)->model()->vis.global.fovy,
                                         static_cast<double>(w) / h, margin);
      (*r)->render(qpos, v);
      const double az = azimuth * M_PI / 180, el = elevation * M_PI / 180;
      const Eigen::Vector3d up(-std::cos(az) * std::sin(el), -std::sin(az) * std::sin(el), std::cos(el));
      const Eigen::Vector3d fwd(std::cos(az) * std::cos(el), std::sin(az) * std::cos(el), std::sin(el));
      const Eigen::Vector3d right = fwd.cross(up);
      double slack = 1e9;  // the least distance of an extreme point to the inset edge [px]
      for (const auto& s : spheres) {
        for (const Eigen::Vector3d& dir : {right, Eigen::Vector3d(-right), up, Eigen::Vector3d(-up)}) {
          const auto px = (*r)->project(s.centre + s.radius * dir);
          ASSERT_TRUE(px.has_value()) << "behind the camera";
          const double inset_x = 0.5 * w * margin, inset_y = 0.5 * h * margin;
          EXPECT_GE(px->x(), inset_x - 0.5) << "case " << c;
          EXPECT_LE(px->x(), w - inset_x + 0.5) << "case " << c;
          EXPECT_GE(px->y(), inset_y - 0.5) << "case " << c;
          EXPECT_LE(px->y(), h - inset_y + 0.5) << "case " << c;
          slack = std::min({slack, px->x() - inset_x, w - inset_x - px->x(), px->y() - inset_y, h - inset_y - px->y()});
        }
      }
      // the least distance: some extreme point on the inset edge (to the projection's rounding)
      EXPECT_LT(slack, 1e-6 * std::min(w, h)) << "case " << c << ": the framing is loose";
    }
  }
}

TEST(RendererTest, SameStateGivesTheSameBits) {
  const Robot robot = ur5();
  RendererOptions o;  // the full default look: floor, shadows, MSAA, overlay
  o.width = 320;
  o.height = 240;
  Decorations deco;
  deco.overlay_left = "profile\ntime";
  deco.overlay_right = "scurve\n0.500 s";
  auto a = Renderer::create(robot.model(), o).value();
  auto b = Renderer::create(robot.model(), o).value();
  const Image first = a->render(ur5_pose(robot), front_view(), deco);
  keep(first, "renderer_default_look");
  // another state in between leaves nothing behind
  const Image other = a->render(ur5_pose(robot, 1.2), front_view(), deco);
  const Image again = a->render(ur5_pose(robot), front_view(), deco);
  const Image fresh = b->render(ur5_pose(robot), front_view(), deco);
  EXPECT_TRUE(first == again);
  EXPECT_TRUE(first == fresh);
  EXPECT_FALSE(first == other);
}

// The background is left out only where the floor hides it: over a sweep of views from above
// to nearly level (elevation -89 to -3 degrees, three distances, two azimuths, the Omega's look
// with fxaa and the overlay), the frames with skip_hidden_background are the bits of those that
// always draw it, in a magenta that would show wherever the background does. The sweep has views
// of both kinds (the floor filling the view from above, the horizon in it from the side), and
// the Omega's view (elevation -70, from 2 m) leaves the background out. A floor wider than the
// far plane reaches is cut by it, and there the background shows again.
TEST(RendererTest, TheBackgroundIsLeftOutOnlyWhereTheFloorHidesIt) {
  const Robot robot = ur5();
  RendererOptions o;
  o.width = 192;
  o.height = 108;
  o.samples = 0;
  o.fxaa = true;
  o.robot_alpha = 0.35;
  o.background_top = o.background_bottom = {1, 0, 1, 1};
  RendererOptions always = o;
  always.skip_hidden_background = false;
  auto skip = Renderer::create(robot.model(), o).value();
  auto draw = Renderer::create(robot.model(), always).value();
  Decorations deco;
  deco.overlay_left = "time";
  deco.overlay_right = "1.234 s";
  int left_out = 0, drawn = 0;
  for (double elevation = -89; elevation <= -3; elevation += 4) {
    for (double distance : {1.0, 2.0, 4.0}) {
      for (double azimuth : {90.0, 200.0}) {
        View v = front_view();
        v.elevation = elevation;
        v.distance = distance;
        v.azimuth = azimuth;
        const Image& a = skip->render(ur5_pose(robot), v, deco);
        const Image& b = draw->render(ur5_pose(robot), v, deco);
        ASSERT_TRUE(a == b) << "elevation " << elevation << ", distance " << distance << ", azimuth " << azimuth;
        ASSERT_TRUE(draw->drew_background());
        (skip->drew_background() ? drawn : left_out)++;
      }
    }
  }
  EXPECT_GT(left_out, 10);
  EXPECT_GT(drawn, 10);
  // a floor 500 m wide reaches past the far plane (50 extents): there the far plane decides,
  // seen from just above the angle at which the image's top edge meets the floor 50 m away
  o.floor_size = always.floor_size = 500;
  auto skip_wide = Renderer::create(robot.model(), o).value();
  auto draw_wide = Renderer::create(robot.model(), always).value();
  int wide_drawn = 0;
  for (double elevation = -21; elevation >= -28; elevation -= 0.25) {
    View v = front_view();
    v.elevation = elevation;
    const Image& a = skip_wide->render(ur5_pose(robot), v, deco);
    const Image& b = draw_wide->render(ur5_pose(robot), v, deco);
    ASSERT_TRUE(a == b) << "a 500 m floor, elevation " << elevation;
    wide_drawn += skip_wide->drew_background();
  }
  EXPECT_GT(wide_drawn, 0);
  EXPECT_LT(wide_drawn, 29);
  View omega = front_view();
  omega.elevation = -70;
  skip->render(ur5_pose(robot), omega, deco);
  EXPECT_FALSE(skip->drew_background());
  std::printf("background left out in %d of %d views\n", left_out, left_out + drawn);
}

TEST(RendererTest, KinematicsAloneGiveThePosesTheSceneReads) {
  // mjv_updateScene reads geom, site, camera and light poses (and subtree COMs for
  // tracking cameras): render() computes them with mj_kinematics, mj_comPos and
  // mj_camlight; mj_forward (which also runs dynamics) must give the same bits
  const Robot robot = ur5();
  auto r = Renderer::create(robot.model(), plain()).value();
  const auto qpos = ur5_pose(robot);
  r->render(qpos, front_view());
  const mjModel* m = r->model();
  DataPtr d(mj_makeData(m));
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  mj_forward(m, d.get());
  const mjData* k = r->data();
  const auto same = [](const mjtNum* a, const mjtNum* b, int n) { return std::equal(a, a + n, b); };
  EXPECT_TRUE(same(k->geom_xpos, d->geom_xpos, 3 * m->ngeom));
  EXPECT_TRUE(same(k->geom_xmat, d->geom_xmat, 9 * m->ngeom));
  EXPECT_TRUE(same(k->site_xpos, d->site_xpos, 3 * m->nsite));
  EXPECT_TRUE(same(k->xpos, d->xpos, 3 * m->nbody));
  EXPECT_TRUE(same(k->subtree_com, d->subtree_com, 3 * m->nbody));
  EXPECT_TRUE(same(k->cam_xpos, d->cam_xpos, 3 * m->ncam));
  EXPECT_TRUE(same(k->light_xpos, d->light_xpos, 3 * m->nlight));
}

TEST(RendererTest, OffscreenBufferHasTheRequestedSize) {
  // the model's vis.global.offwidth/offheight size the buffer; the caller's model is untouched
  const Robot robot = ur5();
  const int before = robot.model()->vis.global.offwidth;
  auto r = Renderer::create(robot.model(), plain(642, 362)).value();
  EXPECT_EQ(r->model()->vis.global.offwidth, 642);
  EXPECT_EQ(r->model()->vis.global.offheight, 362);
  EXPECT_EQ(robot.model()->vis.global.offwidth, before);
  const Image& im = r->render(ur5_pose(robot), front_view());
  EXPECT_EQ(im.width, 642);
  EXPECT_EQ(im.height, 362);
}

TEST(RendererTest, BadOptionsAreErrorsAndBadStatesProgrammerErrors) {
  const Robot robot = ur5();
  RendererOptions o = plain();
  o.width = 0;
  auto r = Renderer::create(robot.model(), o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("width"), std::string::npos) << r.error().message;
  o = plain();
  o.samples = 99;
  EXPECT_FALSE(Renderer::create(robot.model(), o));
  auto ok = Renderer::create(robot.model(), plain()).value();
  const std::vector<double> short_qpos(2, 0.0);
  EXPECT_THROW(ok->render(short_qpos, front_view()), std::invalid_argument);
}

TEST(RendererTest, PrintsThroughputAtTheDefaultSize) {
  // measured, never asserted: bench/render_bench compares with a bare mjr loop
  const Robot robot = ur5();
  auto r = Renderer::create(robot.model(), RendererOptions{}).value();
  const auto qpos = ur5_pose(robot);
  r->render(qpos, front_view());
  const int frames = 5;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) r->render(qpos, front_view());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ measure  ] Renderer %dx%d (MSAA %d, shadows, floor): %.1f frames/s\n", r->width(), r->height(),
              RendererOptions{}.samples, frames / s);
}

}  // namespace
}  // namespace trajsim::sim
