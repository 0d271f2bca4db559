// The Ω glyph: its stated size and plane, unequal spacing (denser on the arc), the dense
// curve through the via points, and the point-to-polyline distance.
#include "trajsim/scenario/glyph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "trajsim/metrics/path_deviation.hpp"  // point_polyline_distance

namespace trajsim::sim {
namespace {

using std::numbers::pi;

// coordinates are sums of a few products of O(1) numbers: rounding only
constexpr double kGeomTol = 1e-12;

OmegaSpec scenario_spec() {
  // the numbers of scenarios/omega_ur5.yaml
  OmegaSpec o;
  o.centre = {-0.45, -0.11, 0.30};
  o.plane = "xy";
  o.size = 0.20;
  o.arc_spacing = 0.02;
  o.line_spacing = 0.05;
  return o;
}

TEST(GlyphTest, SizeShapeAndPlane) {
  const OmegaSpec o = scenario_spec();
  const Glyph g = omega_glyph(o).value();
  // R = S / (1 + cos 35 deg) = 0.2 / 1.8191520 = 0.1099413
  const double g35 = 35 * pi / 180, r = 0.2 / (1 + std::cos(g35));
  EXPECT_NEAR(g.radius, r, kGeomTol);
  EXPECT_NEAR(r, 0.1099413, 1e-7);
  // every point on the plane z = 0.30, within the stated height and width
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  for (const auto& p : g.curve) {
    EXPECT_NEAR(p.z(), 0.30, kGeomTol);
    umin = std::min(umin, p.x()), umax = std::max(umax, p.x());
    vmin = std::min(vmin, p.y()), vmax = std::max(vmax, p.y());
  }
  for (const auto& p : g.via) EXPECT_NEAR(p.z(), 0.30, kGeomTol);
  // height S (foot line -R cos g to the top R; the top lies on the dense curve to its
  // sagitta, d^2 / 8R = (5e-4)^2 / 0.88 = 2.9e-7 m); width 2 (R sin g + 0.6 R) = 2.347 R
  EXPECT_NEAR(vmax - vmin, 0.20, 3e-7);
  EXPECT_NEAR(umax - umin, 2 * (r * std::sin(g35) + 0.6 * r), kGeomTol);
  EXPECT_NEAR(vmin, -0.11 - r * std::cos(g35), kGeomTol);
  // the stroke: right foot's outer end first, left foot's outer end last
  EXPECT_NEAR(g.via.front().x(), -0.45 + r * std::sin(g35) + 0.6 * r, kGeomTol);
  EXPECT_NEAR(g.via.back().x(), -0.45 - r * std::sin(g35) - 0.6 * r, kGeomTol);
  EXPECT_NEAR(g.via.front().y(), vmin, kGeomTol);
  EXPECT_NEAR(g.via.back().y(), vmin, kGeomTol);
}

TEST(GlyphTest, ViaPointsDenserOnTheArc) {
  const Glyph g = omega_glyph(scenario_spec()).value();
  // counts: arc length R (2 pi - 70 deg) = 0.55646 m / 0.02 -> 28 steps; a foot 0.6 R =
  // 0.065965 m / 0.05 -> 2 steps; 2 + 28 + 2 steps, 33 points
  ASSERT_EQ(g.via.size(), 33u);
  const double r = g.radius, foot_step = 0.6 * r / 2;
  const double arc_step = 2 * r * std::sin((2 * pi - 70 * pi / 180) / 28 / 2);  // the chord of one step
  for (size_t k = 0; k + 1 < g.via.size(); ++k) {
    const double step = (g.via[k + 1] - g.via[k]).norm();
    const bool on_foot = k < 2 || k >= 30;
    EXPECT_NEAR(step, on_foot ? foot_step : arc_step, kGeomTol) << "step " << k;
    EXPECT_LE(step, on_foot ? 0.05 : 0.02) << "step " << k;
  }
  // unequal: the arc's steps (19.9 mm) are shorter than the feet's (33.0 mm)
  EXPECT_LT(arc_step, 0.7 * foot_step);
  // points 2..30 lie on the circle of radius R about the centre
  for (size_t k = 2; k <= 30; ++k) {
    EXPECT_NEAR((g.via[k] - Eigen::Vector3d(-0.45, -0.11, 0.30)).norm(), r, kGeomTol) << "point " << k;
  }
}

TEST(GlyphTest, DenseCurvePassesThroughTheViaPoints) {
  const Glyph g = omega_glyph(scenario_spec()).value();
  EXPECT_GT(g.curve.size(), 1300u);  // 0.688 m at <= 0.5 mm
  for (size_t k = 1; k < g.curve.size(); ++k) EXPECT_LE((g.curve[k] - g.curve[k - 1]).norm(), kCurveSpacing + 1e-12);
  // a via point on the arc is off the chords by at most the sagitta (5e-4)^2 / (8 R) = 2.9e-7 m
  for (const auto& p : g.via) EXPECT_LT(point_polyline_distance(p, g.curve), 3e-7);
}

TEST(GlyphTest, OtherPlanes) {
  OmegaSpec o = scenario_spec();
  o.plane = "yz";
  const Glyph g = omega_glyph(o).value();
  for (const auto& p : g.curve) EXPECT_NEAR(p.x(), -0.45, kGeomTol);
  o.plane = "xz";
  const Glyph xz = omega_glyph(o).value();
  for (const auto& p : xz.curve) EXPECT_NEAR(p.y(), -0.11, kGeomTol);
}

TEST(GlyphTest, BadSpecsNameTheField) {
  OmegaSpec o = scenario_spec();
  o.size = -1;
  EXPECT_EQ(omega_glyph(o).error().message, "size = -1: must be a positive finite number");
  o = scenario_spec();
  o.arc_spacing = 0;
  EXPECT_EQ(omega_glyph(o).error().message, "arc_spacing = 0: must be a positive finite number");
  o = scenario_spec();
  o.plane = "xx";
  EXPECT_EQ(omega_glyph(o).error().message, "plane: 'xx' is not one of xy, xz, yz");
}

// #16 class 5: the via-point count is known before sampling. The arc of the scenario's glyph
// is r (2 pi - 2 g) with r = size / (1 + cos g), g = 35 deg: 0.5565 m; each foot (0.6 r =
// 0.066 m) takes 2 steps of line_spacing 0.05. At arc_spacing 0.56 mm the arc takes
// ceil(0.5565 / 0.00056) = 994 steps: 999 via points, accepted; at 0.557 mm 1000 steps, 1005
// points, refused (at most 1000). A spacing of 1e-12 m (which overflowed the step count before)
// is refused at once with its count.
TEST(GlyphTest, ViaPointCountIsBoundedBeforeSampling) {
  const double g = 35.0 * std::numbers::pi / 180, r = 0.20 / (1 + std::cos(g)),
               arc = r * (2 * std::numbers::pi - 2 * g);
  OmegaSpec o = scenario_spec();
  o.arc_spacing = 0.00056;
  auto ok = omega_glyph(o);
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->via.size(), static_cast<size_t>(2 * 2 + std::ceil(arc / 0.00056) + 1));
  EXPECT_EQ(ok->via.size(), 999u);
  o.arc_spacing = 0.000557;
  auto refused = omega_glyph(o);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().message,
            "arc_spacing / line_spacing: 0.000557 m / 0.05 m on a glyph of size 0.2 m give 1005 via points; a path "
            "takes at most 1000 (the bspline5 optimizer times every path profile)");
  o.arc_spacing = 1e-12;
  auto tiny = omega_glyph(o);
  ASSERT_FALSE(tiny);
  EXPECT_NE(tiny.error().message.find("give 5.56e+11 via points"), std::string::npos) << tiny.error().message;
  // a glyph a kilometre across: its dense curve would take 10^7 points
  o = scenario_spec();
  o.size = 1000;
  o.arc_spacing = o.line_spacing = 500;
  auto huge = omega_glyph(o);
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().message.rfind("size: 1000 m gives an intended curve of ", 0), 0u) << huge.error().message;
}

}  // namespace
}  // namespace trajsim::sim
