// AxisRequest: what one axis is asked to do, the input of every point-to-point family.
#pragma once

#include <optional>

#include "trajsim/planners/result.hpp"

namespace trajsim::planners {

/// Kinematic limits of one axis (absolute values; unset means unlimited).
struct Limits {
  std::optional<double> vmax;  //!< velocity limit, per [s]
  std::optional<double> amax;  //!< acceleration limit, per [s^2]
  std::optional<double> jmax;  //!< jerk limit, per [s^3]
  /// lower limits, negative (vmin <= v, amin <= a); unset: -vmax and -amax. Asymmetric
  /// limits are taken by the scurve family; the others refuse them.
  std::optional<double> vmin = std::nullopt;
  std::optional<double> amin = std::nullopt;  //!< (see vmin)
};

/// One axis' move. Units are the axis' own ([m] or [rad]) per [s^k].
struct AxisRequest {
  double q0 = 0;                   //!< start position
  double qf = 0;                   //!< end position
  double v0 = 0;                   //!< start velocity
  double vf = 0;                   //!< end velocity
  double a0 = 0;                   //!< start acceleration (quintic, septic)
  double af = 0;                   //!< end acceleration (quintic, septic)
  double j0 = 0;                   //!< start jerk (septic)
  double jf = 0;                   //!< end jerk (septic)
  std::optional<double> duration;  //!< fixed duration [s]; unset: the family's minimum
  Limits limits;
};

/// Checks what every family needs: finite numbers, each 0 or between 1e-15 and
/// 1e15 in magnitude; limits and duration positive. The error names the field,
/// its value and the rule.
Result<AxisRequest> validate(const AxisRequest& r);

/// validate() without the copy: the error, or nothing when r is valid.
std::optional<Error> validation_error(const AxisRequest& r);

/// Whether a duration T [s] is one validation_error() accepts (between 1e-15 and 1e15).
bool supported_duration(double T);

}  // namespace trajsim::planners
