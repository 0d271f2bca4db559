#include "trajsim/planners/request.hpp"

#include <cmath>

namespace trajsim::planners {
namespace {

// Magnitudes the factories are exact for. With every nonzero number between
// 1e-15 and 1e15 in magnitude, the derived quantities (t = sqrt(dq/a), t^3 =
// dq/j, dq/T^5, a^2/j, ...) stay far from overflow and from the denormals that
// lose relative precision. Found by fuzz/fuzz_planners.cpp: an amax of 3e-322
// gave a trapezoid 1.6% over it; a quintic move of 5e-308 overflowed to NaN.
constexpr double kSmallest = 1e-15, kLargest = 1e15;

bool supported(double x) { return x == 0 || (std::abs(x) >= kSmallest && std::abs(x) <= kLargest); }

// unset, or positive, finite and supported
bool supported_positive(const std::optional<double>& x) { return !x || supported_duration(*x); }

}  // namespace

bool supported_duration(double T) { return T >= kSmallest && T <= kLargest; }

std::optional<Error> validation_error(const AxisRequest& r) {
  // a valid request in one pass of comparisons (supported() fails NaN and infinity too); the
  // loops below find and name the bad field
  if (supported(r.q0) && supported(r.qf) && supported(r.v0) && supported(r.vf) && supported(r.a0) && supported(r.af) &&
      supported(r.j0) && supported(r.jf) && supported_positive(r.duration) && supported_positive(r.limits.vmax) &&
      supported_positive(r.limits.amax) && supported_positive(r.limits.jmax) && !r.limits.vmin && !r.limits.amin) {
    return std::nullopt;
  }
  const std::pair<const char*, double> values[] = {{"q0", r.q0}, {"qf", r.qf}, {"v0", r.v0}, {"vf", r.vf},
                                                   {"a0", r.a0}, {"af", r.af}, {"j0", r.j0}, {"jf", r.jf}};
  for (const auto& [name, x] : values) {
    if (!std::isfinite(x)) return invalid(name, x, "must be a finite number");
    if (!supported(x)) return invalid(name, x, "must be 0 or between 1e-15 and 1e15 in magnitude");
  }
  const std::pair<const char*, const std::optional<double>*> positives[] = {
      {"duration", &r.duration}, {"vmax", &r.limits.vmax}, {"amax", &r.limits.amax}, {"jmax", &r.limits.jmax}};
  for (const auto& [name, x] : positives) {
    if (x->has_value() && !(std::isfinite(**x) && **x > 0)) {
      return invalid(name, **x, "must be a positive finite number");
    }
    if (x->has_value() && !supported(**x)) return invalid(name, **x, "must be between 1e-15 and 1e15");
  }
  const std::pair<const char*, const std::optional<double>*> minima[] = {{"vmin", &r.limits.vmin},
                                                                         {"amin", &r.limits.amin}};
  for (const auto& [name, x] : minima) {
    if (x->has_value() && !(std::isfinite(**x) && **x < 0))
      return invalid(name, **x, "must be a negative finite number");
    if (x->has_value() && !supported(**x)) return invalid(name, **x, "must be between -1e15 and -1e-15");
  }
  if (r.limits.vmin && !r.limits.vmax) return invalid("vmin", *r.limits.vmin, "needs vmax (the upper limit) too");
  if (r.limits.amin && !r.limits.amax) return invalid("amin", *r.limits.amin, "needs amax (the upper limit) too");
  return std::nullopt;
}

Result<AxisRequest> validate(const AxisRequest& r) {
  if (auto e = validation_error(r)) return *e;
  return r;
}

}  // namespace trajsim::planners
