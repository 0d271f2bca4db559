// fxaa: what it may do to a pixel (a convex blend with one of its four neighbours, the same
// for the three channels), what it must not touch (flat regions), and what it is for: an
// aliased edge comes out closer to the edge's exact area coverage, and a rendered robot closer
// to llvmpipe's 4x multisampled picture of it.
#include "trajsim/render/fxaa.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "support/files.hpp"
#include "support/test_env.hpp"
#include "trajsim/model/robot.hpp"
#include "trajsim/render/renderer.hpp"

namespace trajsim::sim {
namespace {

// mean |a - b| over every channel of every pixel [0..255]
double mean_abs_difference(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

TEST(FxaaTest, FlatRegionsAndFaintGradientsAreCopiedBitForBit) {
  Image flat(64, 48, 90, 120, 200);
  Image out;
  fxaa(flat, out);
  EXPECT_TRUE(out == flat);
  // a ramp of one level per pixel: contrast 3/255 between neighbours, under both thresholds
  Image ramp(200, 20);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 200; ++x) {
      std::uint8_t* p = ramp.pixel(x, y);
      p[0] = p[1] = p[2] = static_cast<std::uint8_t>(20 + x);
    }
  }
  fxaa(ramp, out);
  EXPECT_TRUE(out == ramp);
}

// The flip writes the same pixels, rows in the opposite order (OpenGL's rows into an Image's)
TEST(FxaaTest, TheFlippedOutputIsTheSameRowsReversed) {
  std::mt19937 rng(7);
  Image in(50, 31);
  for (auto& v : in.rgb) v = static_cast<std::uint8_t>(rng() % 4 == 0 ? 255 : 30);
  Image straight(50, 31), flipped(50, 31);
  fxaa(in.rgb.data(), straight.rgb.data(), 50, 31, {}, false);
  fxaa(in.rgb.data(), flipped.rgb.data(), 50, 31, {}, true);
  EXPECT_FALSE(straight == in);  // it did something
  for (int y = 0; y < 31; ++y) {
    for (int x = 0; x < 50; ++x) {
      for (int c = 0; c < 3; ++c) ASSERT_EQ(straight.pixel(x, y)[c], flipped.pixel(x, 30 - y)[c]) << x << ", " << y;
    }
  }
}

// Over random images of random blocks (edges of every orientation and contrast): every output
// pixel is (1 - f) M + f Q for one of M's four neighbours Q (clamped at the border) and one f
// in [0, max(0.5, subpixel)], the same f for R, G and B, within the rounding (0.5 a channel).
TEST(FxaaProperty, EveryPixelIsABlendWithOneNeighbour) {
  std::mt19937 rng(static_cast<unsigned>(trajsim::testing::test_seed()));
  const int cases = std::max(1, trajsim::testing::test_cases() / 50);  // images of 8..47 x 8..37 px
  for (int c = 0; c < cases; ++c) {
    const int w = 8 + static_cast<int>(rng() % 40), h = 8 + static_cast<int>(rng() % 30);
    Image in(w, h);
    const int block = 1 + static_cast<int>(rng() % 4);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        std::mt19937 cell(static_cast<unsigned>(c * 7919 + (y / block) * 131 + x / block));
        std::uint8_t* p = in.pixel(x, y);
        for (int ch = 0; ch < 3; ++ch) p[ch] = static_cast<std::uint8_t>(cell() % 256);
      }
    }
    FxaaOptions o;
    o.subpixel = std::uniform_real_distribution<double>(0, 1)(rng);
    Image out;
    fxaa(in, out, o);
    const double fmax = std::max(0.5, o.subpixel) + 1e-6;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t* m = in.pixel(x, y);
        const std::uint8_t* r = out.pixel(x, y);
        bool explained = false;
        const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int k = 0; k < 4 && !explained; ++k) {
          const std::uint8_t* q = in.pixel(std::clamp(nx[k], 0, w - 1), std::clamp(ny[k], 0, h - 1));
          // the interval of f each channel allows, intersected
          double lo = 0, hi = fmax;
          for (int ch = 0; ch < 3; ++ch) {
            const double d = double(q[ch]) - m[ch], target = double(r[ch]) - m[ch];
            if (d == 0) {
              if (std::abs(target) > 0.5) lo = 1, hi = 0;
              continue;
            }
            double a = (target - 0.5) / d, b = (target + 0.5) / d;
            if (a > b) std::swap(a, b);
            lo = std::max(lo, a);
            hi = std::min(hi, b);
          }
          explained = lo <= hi + 1e-9;
        }
        ASSERT_TRUE(explained) << "case " << c << " pixel (" << x << ", " << y << ")";
      }
    }
  }
}

// A dark half-plane under a line of slope 1/7 on a light ground, drawn three ways: aliased (a
// pixel is dark when its centre is under the line), exactly (a pixel's grey is its area
// fraction under the line, integrated in closed form per pixel column: the line crosses the
// column's two edges at known heights) and the aliased one after fxaa.
TEST(FxaaTest, AnAliasedEdgeComesOutCloserToItsExactCoverage) {
  const int w = 160, h = 60;
  const double slope = 1.0 / 7, y0 = 17.3;  // the line y = y0 + slope x (y down, pixel units)
  Image aliased(w, h), exact(w, h);
  const auto grey = [](double dark) { return static_cast<std::uint8_t>(std::lround(230 - 200 * dark)); };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      const bool dark = cy > y0 + slope * cx;
      // area of [x, x+1] x [y, y+1] below the line (greater y): the line's height at the
      // column's edges, clamped to the pixel, integrated (it is linear in between, and the
      // clamp only bends it where it leaves the pixel, so split at those points)
      const double ya = y0 + slope * x, yb = y0 + slope * (x + 1);
      double area = 0;
      const int pieces = 64;
      for (int k = 0; k < pieces; ++k) {  // the clamped linear function, exactly per piece
        const double t0 = double(k) / pieces, t1 = double(k + 1) / pieces;
        const double l0 = std::clamp(ya + (yb - ya) * t0, double(y), double(y + 1));
        const double l1 = std::clamp(ya + (yb - ya) * t1, double(y), double(y + 1));
        area += (t1 - t0) * ((y + 1) - 0.5 * (l0 + l1));
      }
      for (int ch = 0; ch < 3; ++ch) {
        aliased.pixel(x, y)[ch] = grey(dark ? 1 : 0);
        exact.pixel(x, y)[ch] = grey(area);
      }
    }
  }
  Image smoothed;
  fxaa(aliased, smoothed);
  const double before = mean_abs_difference(aliased, exact), after = mean_abs_difference(smoothed, exact);
  std::cout << "edge of slope 1/7: mean |error| aliased " << before << ", after fxaa " << after << "\n";
  EXPECT_LT(after, 0.5 * before);
}

// The see-through UR5 at 320 x 240: without multisampling, and with fxaa, against the 4x
// multisampled picture (what the videos drew before). fxaa must bring its edges closer to it.
TEST(FxaaTest, ARenderedRobotComesOutCloserToTheMultisampledPicture) {
  auto robot = Robot::load(trajsim::testing::source_dir() + "/models/ur5/ur5.urdf");
  ASSERT_TRUE(robot) << robot.error().message;
  const mjModel* model = robot->model();
  std::vector<double> q(model->qpos0, model->qpos0 + model->nq);
  const double pose[6] = {0.3, -1.2, 1.0, -1.4, -1.57, 0.0};
  for (int j = 0; j < 6; ++j) q[robot->joints()[j].qpos_adr] = pose[j];
  View v;
  v.lookat = Eigen::Vector3d(-0.2, 0, 0.35);
  v.distance = 1.6;
  v.azimuth = 120;
  const auto draw = [&](int samples, bool smooth) {
    RendererOptions o;
    o.width = 320;
    o.height = 240;
    o.samples = samples;
    o.fxaa = smooth;
    o.robot_alpha = 0.35;
    auto r = Renderer::create(model, o);
    EXPECT_TRUE(r) << r.error().message;
    Decorations deco;
    deco.overlay_left = "time";
    deco.overlay_right = "1.234 s";
    return (*r)->render(q, v, deco);
  };
  const Image msaa = draw(4, false), none = draw(0, false), smoothed = draw(0, true);
  // on the pixels where aliasing shows (the picture without multisampling differs from the
  // multisampled one), and over the whole picture: fxaa also smooths what multisampling leaves
  // alone (shadow edges, which the shadow map draws aliased), so elsewhere it may differ
  double edge_none = 0, edge_fxaa = 0, all_none = 0, all_fxaa = 0;
  long aliased = 0;
  for (std::size_t i = 0; i < msaa.rgb.size(); i += 3) {
    int dn = 0, df = 0;
    for (int k = 0; k < 3; ++k) {
      dn += std::abs(none.rgb[i + k] - msaa.rgb[i + k]);
      df += std::abs(smoothed.rgb[i + k] - msaa.rgb[i + k]);
    }
    all_none += dn;
    all_fxaa += df;
    if (dn > 0) {
      ++aliased;
      edge_none += dn;
      edge_fxaa += df;
    }
  }
  ASSERT_GT(aliased, 500);
  std::cout << "UR5 at 320x240 against MSAA 4: " << aliased << " pixels aliased, mean |difference| there (sum of "
            << "R, G, B) none " << edge_none / aliased << ", fxaa " << edge_fxaa / aliased << "; over all pixels "
            << all_none / (msaa.rgb.size() / 3) << " and " << all_fxaa / (msaa.rgb.size() / 3) << "\n";
  // measured: 1505 pixels, 23.3 -> 12.3; over all 0.457 -> 0.503
  EXPECT_LT(edge_fxaa, 0.6 * edge_none);
  EXPECT_LT(all_fxaa, 1.25 * all_none);
}

}  // namespace
}  // namespace trajsim::sim
