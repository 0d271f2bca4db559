// The model area's text helpers (the URDF importer's urdf_overlay.cpp, mesh_import.cpp and
// mjcf_writer.cpp; robot.cpp and model_inspection.cpp): numbers as MJCF attributes and quoted
// names for messages.
#pragma once

#include <string>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim::detail {

/// A number as an MJCF attribute value (format_number: %.17g, shortest exact).
inline std::string num(double v) { return format_number(v); }

/// Three numbers separated by spaces, for pos, axis, size, ... attributes.
inline std::string vec3(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

/// A name or value in single quotes, for messages: 'elbow'.
inline std::string quote(const std::string& s) { return "'" + s + "'"; }

}  // namespace trajsim::sim::detail
