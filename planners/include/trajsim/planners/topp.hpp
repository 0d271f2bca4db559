// Time-optimal path parameterization (TOPP) by reachability analysis (TOPP-RA): the fastest
// motion along a given joint-space path within joint velocity, acceleration and torque limits.
#pragma once

#include <cstddef>
#include <vector>

#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/result.hpp"

namespace trajsim::planners {

/// A robot's joint torques along a path, in the form TOPP needs. At a path point with joint
/// positions q, tangent q' = dq/ds and curvature q'' = d2q/ds2, moving with path speed sd and
/// path acceleration sdd (joint velocity q' sd, acceleration q' sdd + q'' sd^2), the inverse
/// dynamics M(q) qdd + C(q, qd) qd + g(q) is
///     tau = a sdd + b sd^2 + c,   a = M(q) q',  b = M(q) q'' + C(q, q') q',  c = g(q)
/// (the Coriolis and centrifugal term is quadratic in the velocity). Velocity-proportional
/// terms (viscous friction) have no place in this form: an implementation leaves them out and
/// says so.
class PathDynamics {
 public:
  virtual ~PathDynamics() = default;
  /// Number of joints.
  virtual std::size_t size() const = 0;
  /// Writes a, b, c (size() entries each) at the point (q, q', q'') (size() entries each).
  virtual void coefficients(const double* q, const double* dq, const double* ddq, double* a, double* b, double* c) = 0;
};

/// Where the constraints of one grid interval [s_i, s_i+1] hold (its path acceleration u_i is
/// constant; x = sd^2 moves linearly from x_i to x_i + 2 (s_i+1 - s_i) u_i):
enum class ToppDiscretization {
  /// at s_i only (u_i, x_i): TOPP-RA's first-order scheme;
  collocation,
  /// at s_i with (u_i, x_i) and at s_i+1 with (u_i, x_i+1): the interval's own acceleration
  /// checked at both ends, which leaves a smaller excess between grid points.
  interpolation,
};

/// Joint limits of a TOPP plan, one entry per joint.
struct ToppLimits {
  std::vector<double> vmax;    //!< |qd_j| <= vmax_j, > 0 (+inf: none)
  std::vector<double> amax;    //!< |qdd_j| <= amax_j, > 0 (+inf: none)
  std::vector<double> torque;  //!< |tau_j| <= torque_j, > 0 (+inf: none); empty: no torque constraint
};

/// The most grid intervals a plan takes (memory grows linearly: a few hundred bytes each).
inline constexpr std::size_t kMaxToppGrid = 1000000;

/// The grid a plan takes unless told otherwise (scenarios' topp profile, `trajsim plan`). The
/// error is of first order in the grid step: on the Omega path the duration is 0.37 % above the
/// limit of ever finer grids (2.40990 s at 1000, 2.40327 s at 4000, 2.4011 s extrapolated;
/// tests/data/toppra/), and 0.27 % where the torque limits bind.
inline constexpr std::size_t kDefaultToppGrid = 1000;

struct ToppOptions {
  std::size_t grid = kDefaultToppGrid;  //!< N intervals of equal length over the path, 2..kMaxToppGrid
  ToppDiscretization discretization = ToppDiscretization::interpolation;
  PathDynamics* dynamics = nullptr;  //!< required when limits.torque is set
};

/// A path parameterized in time.
struct ToppPlan {
  /// q(s(t)) per joint: on each piece of a grid interval within one path segment, the path's
  /// polynomial of s composed with s(t) = s_i + sd_i t + u_i t^2 / 2 (exact, degree <= 6 for a
  /// cubic path); starts and ends at rest.
  JointTrajectory trajectory;
  std::vector<double> s;      //!< grid s_0..s_N (N + 1 points), s_0 = 0, s_N = the path's duration()
  std::vector<double> x;      //!< sd^2 at each grid point; x_0 = x_N = 0
  std::vector<double> u;      //!< sdd on each interval (N entries)
  std::vector<double> t;      //!< time at each grid point [s]; t_N = trajectory.duration()
  std::vector<double> lower;  //!< the controllable sets K_i = [lower_i, upper_i] of x at each grid point
  std::vector<double> upper;

  /// The time [s] at which the motion passes the path point s (clamped to [0, s_N]).
  double time_at(double s) const;
};

/// One joint of a path at its parameter s: q, q' = dq/ds (in .v), q'' (in .a), from the
/// segment holding s, the last one also at its end (where Profile::at gives the held state).
State path_state(const Profile& axis, double s);

/// The time-optimal parameterization of `path` (a joint trajectory whose time is the path
/// parameter s: e.g. a cubic spline through via points) within `limits`, starting and ending
/// at rest. TOPP-RA (Pham & Pham, IEEE T-RO 34(3), 2018): backward, the controllable set of each
/// grid point (the x from which the end can still be reached within the constraints), each an
/// exact two-variable linear program; forward, the greatest path acceleration that stays in
/// the next controllable set. Errors name the field, or the path point where no motion is
/// feasible (e.g. a torque limit below the gravity load at rest); a path segment shorter than
/// 1e-12 of the path (via points too close in time to mean anything in doubles) is refused.
Result<ToppPlan> plan_topp(const JointTrajectory& path, const ToppLimits& limits, const ToppOptions& options = {});

}  // namespace trajsim::planners
