#include "trajsim/scenario/glyph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "trajsim/io/text.hpp"
#include "trajsim/planners/bspline5_optimizer.hpp"

namespace trajsim::sim {
namespace {

using std::numbers::pi;

// a piece of the stroke in glyph coordinates: a point at parameter s in [0, length]
struct Piece {
  double length = 0;
  // line: from a along the unit direction d; arc: centre 0, radius r, from angle phi0 counter-clockwise
  bool arc = false;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), d = Eigen::Vector2d::Zero();
  double r = 0, phi0 = 0;

  Eigen::Vector2d at(double s) const {
    if (!arc) return a + s * d;
    const double phi = phi0 + s / r;
    return {r * std::cos(phi), r * std::sin(phi)};
  }
};

// equal steps no longer than `spacing` over the piece; the start included, the end
// only when `last` (the next piece starts there)
void sample(const Piece& p, double spacing, bool last, std::vector<Eigen::Vector2d>& out) {
  const int steps = std::max(1, static_cast<int>(std::ceil(p.length / spacing - 1e-9)));
  for (int k = 0; k < steps + (last ? 1 : 0); ++k) out.push_back(p.at(p.length * k / steps));
}

}  // namespace

Result<Glyph> omega_glyph(const OmegaSpec& spec) {
  for (auto [name, v] :
       {std::pair{"size", spec.size}, {"arc_spacing", spec.arc_spacing}, {"line_spacing", spec.line_spacing}}) {
    if (!(std::isfinite(v) && v > 0)) return invalid(name, v, "must be a positive finite number");
  }
  if (!spec.centre.allFinite()) return Error{"centre: must be three finite numbers"};
  // the plane's axes for u and v
  Eigen::Vector3d eu, ev;
  if (spec.plane == "xy") {
    eu = Eigen::Vector3d::UnitX(), ev = Eigen::Vector3d::UnitY();
  } else if (spec.plane == "xz") {
    eu = Eigen::Vector3d::UnitX(), ev = Eigen::Vector3d::UnitZ();
  } else if (spec.plane == "yz") {
    eu = Eigen::Vector3d::UnitY(), ev = Eigen::Vector3d::UnitZ();
  } else {
    return Error{"plane: '" + spec.plane + "' is not one of xy, xz, yz"};
  }

  // the three pieces in glyph coordinates
  const double g = kOmegaGapDeg * pi / 180;
  const double r = spec.size / (1 + std::cos(g));
  const double foot = kOmegaFootRatio * r;
  const Eigen::Vector2d right_end(r * std::sin(g), -r * std::cos(g)), left_end(-r * std::sin(g), -r * std::cos(g));
  Piece right_foot{foot, false, right_end + Eigen::Vector2d(foot, 0), Eigen::Vector2d(-1, 0)};
  Piece arc{r * (2 * pi - 2 * g), true, {}, {}, r, -pi / 2 + g};
  Piece left_foot{foot, false, left_end, Eigen::Vector2d(-1, 0)};

  // the counts first: a tiny spacing (or a huge size) must not sample for minutes, nor
  // overflow the step counts (#16 class 5)
  const double via_count = 2 * std::ceil(foot / spec.line_spacing) + std::ceil(arc.length / spec.arc_spacing) + 1;
  if (!(via_count <= static_cast<double>(planners::kMaxOptimizedViaPoints))) {
    return Error{"arc_spacing / line_spacing: " + format_number(spec.arc_spacing) + " m / " +
                 format_number(spec.line_spacing) + " m on a glyph of size " + format_number(spec.size) + " m give " +
                 format_value(via_count < 1e6 ? "%.0f" : "%.3g", via_count) + " via points; a path takes at most " +
                 std::to_string(planners::kMaxOptimizedViaPoints) +
                 " (the bspline5 optimizer times every path profile)"};
  }
  const double curve_count = (2 * foot + arc.length) / kCurveSpacing;
  if (!(curve_count <= kMaxCurvePoints)) {
    return Error{"size: " + format_number(spec.size) + " m gives an intended curve of " +
                 format_value("%.3g", curve_count) + " points at its 0.5 mm spacing; at most " +
                 format_number(kMaxCurvePoints) + " (a glyph of " +
                 format_number(kMaxCurvePoints * kCurveSpacing / (2 * pi)) + " m or so)"};
  }

  // via points at the two spacings, the dense curve at kCurveSpacing
  std::vector<Eigen::Vector2d> via, curve;
  sample(right_foot, spec.line_spacing, false, via);
  sample(arc, spec.arc_spacing, false, via);
  sample(left_foot, spec.line_spacing, true, via);
  sample(right_foot, kCurveSpacing, false, curve);
  sample(arc, kCurveSpacing, false, curve);
  sample(left_foot, kCurveSpacing, true, curve);

  Glyph out;
  out.radius = r;
  auto place = [&](const Eigen::Vector2d& uv) -> Eigen::Vector3d { return spec.centre + uv.x() * eu + uv.y() * ev; };
  for (const auto& p : via) out.via.push_back(place(p));
  for (const auto& p : curve) out.curve.push_back(place(p));
  return out;
}

Glyph polyline_glyph(std::vector<Eigen::Vector3d> points) {
  Glyph g;
  g.curve = points;
  g.via = std::move(points);
  return g;
}

}  // namespace trajsim::sim
