// The registry of profile families, and one entry point per point-to-point family:
// plan(family, request). A family is an enum value with one name; name() is a switch
// without a default, so a family added to an enum and missed there is a compiler warning
// (-Wswitch), and every list of names (messages, default comparisons) comes from the
// k*Families arrays.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "trajsim/planners/profile.hpp"
#include "trajsim/planners/request.hpp"

namespace trajsim::planners {

/// Point-to-point profile families.
enum class Family { cubic, quintic, septic, trapezoidal, scurve };

/// Every point-to-point family, in the order tables and messages list them.
inline constexpr Family kFamilies[] = {Family::cubic, Family::quintic, Family::septic, Family::trapezoidal,
                                       Family::scurve};

/// Via-point (path) profile families: through interior points (planners/via_points.hpp, bspline5.hpp).
/// `scurve` names both a point-to-point and a via-point family: which one a name means is the
/// caller's context (a path scenario, or `plan --via`).
enum class PathFamily { cubic_spline, lspb, bspline5, scurve, topp };

/// Every via-point family, in the order tables and messages list them.
inline constexpr PathFamily kPathFamilies[] = {PathFamily::cubic_spline, PathFamily::lspb, PathFamily::bspline5,
                                               PathFamily::scurve, PathFamily::topp};

/// "cubic", "quintic", "septic", "trapezoidal", "scurve".
const char* name(Family f);
std::optional<Family> family_from_name(std::string_view name);

/// "cubic_spline", "lspb", "bspline5", "scurve" (jerk-limited segments through the via points),
/// "topp" (the cubic spline's path, time-optimal along it: plan_topp).
const char* name(PathFamily f);
std::optional<PathFamily> path_family_from_name(std::string_view name);

/// The registry's names joined by `separator`, for messages: "cubic quintic septic trapezoidal scurve".
std::string family_names(std::string_view separator = " ");
std::string path_family_names(std::string_view separator = " ");

/// The family's profile for the request: fitted to r.duration if set, else time-optimal.
Result<Profile> plan(Family f, const AxisRequest& r);

/// The family's shortest duration [s] under the request's limits.
Result<double> min_duration(Family f, const AxisRequest& r);

}  // namespace trajsim::planners
