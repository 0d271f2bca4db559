#include "trajsim/planners/planner.hpp"

#include "trajsim/planners/polynomial.hpp"
#include "trajsim/planners/scurve.hpp"
#include "trajsim/planners/trapezoidal.hpp"

namespace trajsim::planners {

const char* name(Family f) {
  switch (f) {
    case Family::cubic: return "cubic";
    case Family::quintic: return "quintic";
    case Family::septic: return "septic";
    case Family::trapezoidal: return "trapezoidal";
    case Family::scurve: return "scurve";
  }
  return "?";
}

std::optional<Family> family_from_name(std::string_view n) {
  for (Family f : kFamilies) {
    if (n == name(f)) return f;
  }
  return std::nullopt;
}

const char* name(PathFamily f) {
  switch (f) {
    case PathFamily::cubic_spline: return "cubic_spline";
    case PathFamily::lspb: return "lspb";
    case PathFamily::bspline5: return "bspline5";
    case PathFamily::scurve: return "scurve";
    case PathFamily::topp: return "topp";
  }
  return "?";
}

std::optional<PathFamily> path_family_from_name(std::string_view n) {
  for (PathFamily f : kPathFamilies) {
    if (n == name(f)) return f;
  }
  return std::nullopt;
}

namespace {

template <class Families>
std::string joined(const Families& families, std::string_view separator) {
  std::string out;
  for (auto f : families) {
    if (!out.empty()) out += separator;
    out += name(f);
  }
  return out;
}

}  // namespace

std::string family_names(std::string_view separator) { return joined(kFamilies, separator); }

std::string path_family_names(std::string_view separator) { return joined(kPathFamilies, separator); }

Result<Profile> plan(Family f, const AxisRequest& r) {
  switch (f) {
    case Family::cubic: return plan_polynomial(3, r);
    case Family::quintic: return plan_polynomial(5, r);
    case Family::septic: return plan_polynomial(7, r);
    case Family::trapezoidal: return plan_trapezoidal(r);
    case Family::scurve: return plan_scurve(r);
  }
  throw std::logic_error("plan: unknown family");
}

Result<double> min_duration(Family f, const AxisRequest& r) {
  switch (f) {
    case Family::cubic: return polynomial_min_duration(3, r);
    case Family::quintic: return polynomial_min_duration(5, r);
    case Family::septic: return polynomial_min_duration(7, r);
    case Family::trapezoidal: return trapezoidal_min_duration(r);
    case Family::scurve: return scurve_min_duration(r);
  }
  throw std::logic_error("min_duration: unknown family");
}

}  // namespace trajsim::planners
