// Glyph: the "Ω" a tool path draws, as Cartesian via points and as the dense
// polyline of the intended curve, and the distance of a point from a polyline.
//
// Shape, in glyph coordinates (u horizontal, v vertical, origin at the arc's
// centre), for a glyph of height S (foot line to the top of the arc):
//   - an arc of radius R = S / (1 + cos g) about the origin, open at the bottom
//     by the gap half-angle g = 35 deg either side of straight down: from angle
//     -90 + g (bottom right) counter-clockwise over the top to 270 - g (bottom left);
//   - two horizontal feet on the line v = -R cos g, each F = 0.6 R long, leaving
//     the arc's ends outwards.
// The stroke runs: right foot (outer end inwards), arc, left foot (outwards).
// Width 2 (R sin g + F) = 2.35 R; height S = (1 + cos g) R = 1.82 R.
//
// Sampling. Each piece (foot, arc, foot) is cut into equal steps no longer
// than its spacing: the arc at `arc_spacing`, the feet at `line_spacing`, so
// the via points are denser on the curved part when arc_spacing <
// line_spacing; the three corners (piece ends) are always via points.
//
// The glyph lies in a plane of the base frame: u and v map to the two axes it
// names ("xy": u = x, v = y; "xz": u = x, v = z; "yz": u = y, v = z), about
// `centre`.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

/// The Ω generator's parameters (`path.omega` in a scenario).
struct OmegaSpec {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  //!< the arc's centre in the base frame [m]
  std::string plane = "xy";                          //!< "xy", "xz" or "yz": the axes of u and v
  double size = 0.2;                                 //!< height S, foot line to the arc's top [m], > 0
  double arc_spacing = 0.02;                         //!< longest step between via points on the arc [m], > 0
  double line_spacing = 0.05;                        //!< longest step between via points on the feet [m], > 0
};

/// Fixed proportions of the glyph (see the file comment).
inline constexpr double kOmegaGapDeg = 35.0;    //!< gap half-angle g [deg]
inline constexpr double kOmegaFootRatio = 0.6;  //!< foot length F / R

/// Spacing of the dense polyline of the intended curve [m]: on the arc its chords
/// stray by at most R (1 - cos(d / 2R)) ~ d^2 / 8R from the circle, 3e-7 m for R = 0.1 m.
inline constexpr double kCurveSpacing = 5e-4;
/// The most points of the intended curve (a glyph some 300 m across): a bound on memory.
inline constexpr double kMaxCurvePoints = 4e6;

/// A glyph: via points and the curve they sample.
struct Glyph {
  std::vector<Eigen::Vector3d> via;    //!< via points in stroke order [m]
  std::vector<Eigen::Vector3d> curve;  //!< the intended curve as a dense polyline [m]
  double radius = 0;                   //!< arc radius R [m]
};

/// The Ω of the spec. Errors name the field: a non-positive size or spacing, an
/// unknown plane.
Result<Glyph> omega_glyph(const OmegaSpec& spec);

/// The polyline through explicit points (the intended curve of a `path.points`
/// list): the points themselves. At least two points.
Glyph polyline_glyph(std::vector<Eigen::Vector3d> points);

}  // namespace trajsim::sim
