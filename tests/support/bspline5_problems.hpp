// Random bspline5 optimizer problems for the lifted and reduced problems' tests: via points on a
// smooth curve with noise, random end derivatives (or rest), random limits (some unset).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "bspline5_lifted.hpp"

namespace trajsim::planners::detail::testing {

/// The sizes tried: one interval (the knots at its thirds), two, three (the end knots' special
/// cases overlap), and longer paths.
inline constexpr int kSizes[] = {1, 2, 3, 4, 7, 12};

/// n intervals, `joints` joints; end derivatives in [-end_scale, end_scale] unless at rest;
/// limits in [5, 25] (each unset with probability 1/4), scaled per order by `limit_scale`.
inline LiftedProblem random_problem(std::mt19937_64& rng, int n, int joints, bool at_rest, double jerk_weight,
                                    double end_scale = 1, const double (&limit_scale)[3] = {1, 1, 1}) {
  std::uniform_real_distribution<double> u(-1, 1);
  LiftedProblem p;
  p.points.resize(n + 1, joints);
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j < joints; ++j) p.points(k, j) = std::sin(0.4 * k + j) + 0.2 * u(rng);
  }
  p.start = Eigen::MatrixXd::Zero(3, joints);
  p.end = Eigen::MatrixXd::Zero(3, joints);
  if (!at_rest) {
    for (int r = 0; r < 3; ++r) {
      for (int j = 0; j < joints; ++j) {
        p.start(r, j) = end_scale * u(rng);
        p.end(r, j) = end_scale * u(rng);
      }
    }
  }
  for (int kind = 0; kind < 3; ++kind) {
    for (int j = 0; j < joints; ++j) {
      p.limit[static_cast<size_t>(kind)].push_back(u(rng) > -0.5 ? limit_scale[kind] * (5 + 10 * u(rng) + 10)
                                                                 : std::numeric_limits<double>::infinity());
    }
  }
  p.weights = {1.0, jerk_weight};
  p.lower.assign(static_cast<size_t>(n), 1e-3);
  return p;
}

/// n intervals in [0.2, 1.5] s.
inline std::vector<double> random_intervals(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> gap(0.2, 1.5);
  std::vector<double> h(static_cast<size_t>(n));
  for (double& x : h) x = gap(rng);
  return h;
}

}  // namespace trajsim::planners::detail::testing
