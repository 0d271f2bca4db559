// Unchecked pieces of the quintic B-spline shared with its optimizer (not installed).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "trajsim/planners/bspline5.hpp"

namespace trajsim::planners::detail {

/// The p + 1 B-spline basis functions of degree P non-zero on span s (u_s <= t < u_{s+1}) at
/// t (Piegl & Tiller, The NURBS Book, A2.2), for any number type T with + - * / (double, or
/// the optimizer's dual numbers); u(k) gives knot k as a T (any origin: the basis is
/// translation-invariant).
template <int P, class T, class Knot>
std::array<T, P + 1> basis_functions(const Knot& u, int s, const T& t) {
  std::array<T, P + 1> n{}, left{}, right{};
  n[0] = T(1);
  for (int j = 1; j <= P; ++j) {
    left[j] = t - u(s + 1 - j);
    right[j] = u(s + j) - t;
    T saved(0);
    for (int r = 0; r < j; ++r) {
      const T temp = n[r] / (right[r + 1] + left[j - r]);
      n[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n[j] = saved;
  }
  return n;
}

/// The via times of intervals h: 0, h_0, h_0 + h_1, ... (n + 1 of them).
inline std::vector<double> times_of(const std::vector<double>& h) {
  std::vector<double> t(h.size() + 1, 0.0);
  for (size_t i = 0; i < h.size(); ++i) t[i + 1] = t[i] + h[i];
  return t;
}

/// The interpolating spline, unchecked: times increasing from 0 (n + 1 of them),
/// points (n + 1) x joints, start / end 3 x joints (rows v, a, j).
BSpline5 solve_bspline5(const std::vector<double>& times, const Eigen::MatrixXd& points, const Eigen::MatrixXd& start,
                        const Eigen::MatrixXd& end);

/// Ends as 3 x joints matrices (rows v, a, j), or the error naming the field.
Result<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> end_matrices(const BSpline5Ends& ends, size_t joints);

}  // namespace trajsim::planners::detail
