#include "trajsim/planners/bspline5.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "bspline5_internal.hpp"

namespace trajsim::planners {
namespace {

constexpr int kP = BSpline5::kDegree;
using Ders = std::array<std::array<double, kP + 1>, kP + 1>;

// the non-empty span s (u_s <= t < u_{s+1}) holding t; the end belongs to the last span
size_t find_span(const std::vector<double>& u, double t) {
  const size_t m = u.size() - kP - 1;  // control points
  if (t >= u[m]) return m - 1;
  if (t <= u[kP]) return kP;
  const auto it = std::upper_bound(u.begin() + kP, u.begin() + static_cast<long>(m) + 1, t);
  return static_cast<size_t>(it - u.begin()) - 1;
}

// the p + 1 basis functions N_{s-p..s, p}(t) that are non-zero on span s
template <int P>
std::array<double, P + 1> basis(const std::vector<double>& u, size_t s, double t) {
  return detail::basis_functions<P>([&u](int k) { return u[static_cast<size_t>(k)]; }, static_cast<int>(s), t);
}

// d[k][r] = d^k N_{s-5+r, 5} / dt^k at t, k = 0..order (Piegl & Tiller A2.3); on span s
// every denominator spans [u_s, u_{s+1}], so none is zero
Ders basis_derivatives(const std::vector<double>& u, size_t s, double t, int order) {
  std::array<std::array<double, kP + 1>, kP + 1> ndu{};
  std::array<double, kP + 1> left{}, right{};
  ndu[0][0] = 1;
  for (int j = 1; j <= kP; ++j) {
    left[j] = t - u[s + 1 - j];
    right[j] = u[s + j] - t;
    double saved = 0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];  // knot differences (lower triangle)
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;  // basis functions (upper triangle)
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  Ders d{};
  for (int j = 0; j <= kP; ++j) d[0][j] = ndu[j][kP];
  if (order == 0) return d;
  // derivatives, row by row, from the triangular table of coefficients a
  std::array<std::array<double, kP + 1>, 2> a{};
  for (int r = 0; r <= kP; ++r) {
    int s1 = 0, s2 = 1;
    a[0] = {};
    a[0][0] = 1;
    for (int k = 1; k <= order; ++k) {
      double dk = 0;
      const int rk = r - k, pk = kP - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        dk = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : kP - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        dk += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        dk += a[s2][k] * ndu[r][pk];
      }
      d[k][r] = dk;
      std::swap(s1, s2);
    }
  }
  double f = kP;
  for (int k = 1; k <= order; ++k) {
    for (int j = 0; j <= kP; ++j) d[k][j] *= f;
    f *= kP - k;
  }
  return d;
}

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A x = B for a banded A by Gaussian elimination with partial pivoting (as LAPACK's gbsv):
// O(m kl (kl + ku)) instead of the dense O(m^3). Row r stores columns r - kl .. r + kl + ku,
// the extra kl holding the fill-in that row swaps bring.
class BandedSystem {
 public:
  BandedSystem(Eigen::Index m, int kl, int ku) : m_(m), kl_(kl), ku_(ku), w_(2 * kl + ku + 1), a_(m * w_, 0.0) {}

  double& at(Eigen::Index r, Eigen::Index c) { return a_[static_cast<size_t>(r * w_ + (c - r + kl_))]; }

  // overwrites b with the solution
  void solve(RowMatrix& b) {
    const Eigen::Index reach = kl_ + ku_;
    for (Eigen::Index c = 0; c < m_; ++c) {
      // the largest pivot among the kl rows below
      const Eigen::Index last = std::min(m_ - 1, c + kl_), right = std::min(m_ - 1, c + reach);
      Eigen::Index p = c;
      for (Eigen::Index r = c + 1; r <= last; ++r) {
        if (std::abs(at(r, c)) > std::abs(at(p, c))) p = r;
      }
      if (at(p, c) == 0) throw std::logic_error("BandedSystem: singular matrix");
      if (p != c) {
        for (Eigen::Index j = c; j <= right; ++j) std::swap(at(p, j), at(c, j));
        b.row(p).swap(b.row(c));
      }
      // eliminate below the pivot
      for (Eigen::Index r = c + 1; r <= last; ++r) {
        const double f = at(r, c) / at(c, c);
        if (f == 0) continue;
        for (Eigen::Index j = c + 1; j <= right; ++j) at(r, j) -= f * at(c, j);
        b.row(r) -= f * b.row(c);
      }
    }
    // back substitution on the upper band
    for (Eigen::Index r = m_ - 1; r >= 0; --r) {
      const Eigen::Index right = std::min(m_ - 1, r + reach);
      for (Eigen::Index j = r + 1; j <= right; ++j) b.row(r) -= at(r, j) * b.row(j);
      b.row(r) /= at(r, r);
    }
  }

 private:
  Eigen::Index m_;
  Eigen::Index kl_, ku_, w_;
  std::vector<double> a_;
};

}  // namespace

BSpline5::BSpline5(std::vector<double> knots, Eigen::MatrixXd control)
    : knots_(std::move(knots)), control_(std::move(control)) {
  if (knots_.size() < 2 * (kP + 1) || static_cast<size_t>(control_.rows()) + kP + 1 != knots_.size() ||
      control_.cols() == 0) {
    throw std::logic_error("BSpline5: needs knots.size() = control points + 6 >= 12 and at least one joint");
  }
  if (knots_.front() != 0 || !std::is_sorted(knots_.begin(), knots_.end()) || knots_[kP] != 0 ||
      knots_[knots_.size() - 1 - kP] != knots_.back() || !(knots_.back() > 0)) {
    throw std::logic_error("BSpline5: knots must be sorted and clamped, from 0 to a positive duration");
  }
}

Eigen::MatrixXd BSpline5::derivative_control_points(int order) const {
  if (order < 0 || order > kP) throw std::logic_error("BSpline5::derivative_control_points: order must be 0..5");
  // P^(r)_i = (p - r + 1) (P^(r-1)_{i+1} - P^(r-1)_i) / (u_{i+p+1} - u_{i+r})
  Eigen::MatrixXd d = control_;
  for (int r = 1; r <= order; ++r) {
    Eigen::MatrixXd next(d.rows() - 1, d.cols());
    for (Eigen::Index i = 0; i + 1 < d.rows(); ++i) {
      next.row(i) = (kP - r + 1) * (d.row(i + 1) - d.row(i)) / (knots_[i + kP + 1] - knots_[i + r]);
    }
    d = std::move(next);
  }
  return d;
}

std::vector<ControlBounds> BSpline5::control_bounds() const {
  const Eigen::MatrixXd v = derivative_control_points(1);
  Eigen::MatrixXd a(v.rows() - 1, v.cols()), j(v.rows() - 2, v.cols());
  // the same recursion, continued from V (avoids recomputing it)
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    a.row(i) = 4 * (v.row(i + 1) - v.row(i)) / (knots_[i + 6] - knots_[i + 2]);
  for (Eigen::Index i = 0; i < j.rows(); ++i)
    j.row(i) = 3 * (a.row(i + 1) - a.row(i)) / (knots_[i + 6] - knots_[i + 3]);
  std::vector<ControlBounds> out(joints());
  for (size_t c = 0; c < joints(); ++c) {
    const auto col = static_cast<Eigen::Index>(c);
    out[c] = {v.col(col).cwiseAbs().maxCoeff(), a.col(col).cwiseAbs().maxCoeff(), j.col(col).cwiseAbs().maxCoeff()};
  }
  return out;
}

State BSpline5::eval(size_t joint, double t) const {
  t = std::clamp(t, 0.0, duration());
  const size_t s = find_span(knots_, t);
  const Ders d = basis_derivatives(knots_, s, t, 3);
  double x[4] = {0, 0, 0, 0};
  for (int k = 0; k <= 3; ++k) {
    for (int r = 0; r <= kP; ++r) x[k] += d[k][r] * control_(static_cast<Eigen::Index>(s) - kP + r, joint);
  }
  return {x[0], x[1], x[2], x[3]};
}

std::vector<double> BSpline5::jerk_squared_integral() const {
  const Eigen::MatrixXd jcp = derivative_control_points(3);
  // 3-point Gauss–Legendre on [-1, 1]: nodes 0, +-sqrt(3/5), weights 8/9, 5/9
  const double node[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double weight[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  std::vector<double> out(joints(), 0.0);
  const size_t m = static_cast<size_t>(control_.rows());
  for (size_t s = kP; s < m; ++s) {
    const double h = knots_[s + 1] - knots_[s];
    if (h <= 0) continue;
    const double mid = 0.5 * (knots_[s] + knots_[s + 1]);
    for (int g = 0; g < 3; ++g) {
      // jerk = sum_r N_{s-2+r, 2}(t) J_{s-5+r} (the derivative spline's basis is N_{i+3, 2})
      const auto n = basis<2>(knots_, s, mid + 0.5 * h * node[g]);
      for (size_t c = 0; c < joints(); ++c) {
        const auto col = static_cast<Eigen::Index>(c);
        const auto i = static_cast<Eigen::Index>(s) - 5;
        const double jerk = n[0] * jcp(i, col) + n[1] * jcp(i + 1, col) + n[2] * jcp(i + 2, col);
        out[c] += 0.5 * h * weight[g] * jerk * jerk;
      }
    }
  }
  return out;
}

JointTrajectory BSpline5::to_trajectory() const {
  std::vector<std::vector<Segment>> segs(joints());
  const size_t m = static_cast<size_t>(control_.rows());
  const double factorial[kP + 1] = {1, 1, 2, 6, 24, 120};
  for (size_t s = kP; s < m; ++s) {
    const double h = knots_[s + 1] - knots_[s];
    if (h <= 0) continue;
    // c_k = q^(k)(u_s) / k! from the derivatives of the span's basis at its start
    const Ders d = basis_derivatives(knots_, s, knots_[s], kP);
    for (size_t c = 0; c < joints(); ++c) {
      Segment seg;
      seg.name = "span";
      seg.start = knots_[s];
      seg.duration = h;
      for (int k = 0; k <= kP; ++k) {
        double x = 0;
        for (int r = 0; r <= kP; ++r) x += d[k][r] * control_(static_cast<Eigen::Index>(s) - kP + r, c);
        seg.c[k] = x / factorial[k];
      }
      segs[c].push_back(seg);
    }
  }
  std::vector<Profile> axes;
  for (auto& s : segs) axes.emplace_back(std::move(s));
  return JointTrajectory(std::move(axes));
}

std::vector<double> bspline5_knots(const std::vector<double>& times) {
  const size_t n = times.size() - 1;
  std::vector<double> u;
  u.reserve(n + 13);
  u.insert(u.end(), kP + 1, times.front());
  if (n == 1) {
    // one interval: the two extra knots at its thirds
    const double h = times[1] - times[0];
    u.push_back(times[0] + h / 3);
    u.push_back(times[0] + 2 * h / 3);
  } else {
    u.push_back(0.5 * (times[0] + times[1]));
    for (size_t k = 1; k < n; ++k) u.push_back(times[k]);
    u.push_back(0.5 * (times[n - 1] + times[n]));
  }
  u.insert(u.end(), kP + 1, times.back());
  return u;
}

namespace detail {

BSpline5 solve_bspline5(const std::vector<double>& times, const Eigen::MatrixXd& points, const Eigen::MatrixXd& start,
                        const Eigen::MatrixXd& end) {
  const size_t n = times.size() - 1;
  std::vector<double> u = bspline5_knots(times);
  const auto m = static_cast<Eigen::Index>(n + 7);
  // the conditions in row order: q, v, a, j at t_0; q at t_1..t_{n-1}; q, v, a, j at t_n.
  // Derivative rows are scaled by h^order (h the end interval) to keep every row O(1).
  struct Condition {
    double t;
    size_t span;
    int order;
    double scale;
  };
  std::vector<Condition> rows;
  rows.reserve(static_cast<size_t>(m));
  const double h0 = times[1] - times[0], hn = times[n] - times[n - 1];
  for (int k = 0; k <= 3; ++k) rows.push_back({times[0], kP, k, std::pow(h0, k)});
  // interior via points: t_k is the start of its own span
  for (size_t k = 1; k < n; ++k) rows.push_back({times[k], find_span(u, times[k]), 0, 1.0});
  // the end belongs to the last span
  for (int k = 0; k <= 3; ++k) rows.push_back({times[n], static_cast<size_t>(m) - 1, k, std::pow(hn, k)});

  // row r holds columns span - 5 .. span: the band below and above the diagonal
  int kl = 0, ku = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    const int first = static_cast<int>(rows[r].span) - kP, last = static_cast<int>(rows[r].span);
    kl = std::max(kl, static_cast<int>(r) - first);
    ku = std::max(ku, last - static_cast<int>(r));
  }
  BandedSystem a(m, kl, ku);
  RowMatrix b(m, points.cols());  // row operations in the elimination
  for (size_t r = 0; r < rows.size(); ++r) {
    const Condition& c = rows[r];
    const auto ri = static_cast<Eigen::Index>(r), col = static_cast<Eigen::Index>(c.span) - kP;
    if (c.order == 0) {
      const auto n0 = basis<kP>(u, c.span, c.t);
      for (int k = 0; k <= kP; ++k) a.at(ri, col + k) = n0[k];
    } else {
      const Ders d = basis_derivatives(u, c.span, c.t, c.order);
      for (int k = 0; k <= kP; ++k) a.at(ri, col + k) = d[c.order][k] * c.scale;
    }
  }
  b.row(0) = points.row(0);
  for (int k = 1; k <= 3; ++k) b.row(k) = start.row(k - 1) * rows[k].scale;
  for (size_t k = 1; k < n; ++k) b.row(static_cast<Eigen::Index>(3 + k)) = points.row(static_cast<Eigen::Index>(k));
  b.row(m - 4) = points.row(static_cast<Eigen::Index>(n));
  for (int k = 1; k <= 3; ++k) b.row(m - 4 + k) = end.row(k - 1) * rows[rows.size() - 4 + k].scale;
  a.solve(b);
  return BSpline5(std::move(u), Eigen::MatrixXd(b));
}

Result<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> end_matrices(const BSpline5Ends& ends, size_t joints) {
  std::pair<Eigen::MatrixXd, Eigen::MatrixXd> out{Eigen::MatrixXd::Zero(3, joints), Eigen::MatrixXd::Zero(3, joints)};
  const std::pair<const EndDerivatives*, const char*> sides[2] = {{&ends.start, "ends.start"}, {&ends.end, "ends.end"}};
  for (int side = 0; side < 2; ++side) {
    const EndDerivatives& e = *sides[side].first;
    const std::vector<double>* values[3] = {&e.v, &e.a, &e.j};
    const char* names[3] = {"v", "a", "j"};
    for (int k = 0; k < 3; ++k) {
      const std::string field = std::string(sides[side].second) + "." + names[k];
      if (values[k]->empty()) continue;
      if (values[k]->size() != joints) {
        return Error{field + ": " + std::to_string(values[k]->size()) + " values for " + std::to_string(joints) +
                     " joints (give none, or one per joint)"};
      }
      for (size_t i = 0; i < joints; ++i) {
        const double x = (*values[k])[i];
        if (!std::isfinite(x)) return invalid(field + " joint " + std::to_string(i), x, "must be finite");
        (side == 0 ? out.first : out.second)(k, static_cast<Eigen::Index>(i)) = x;
      }
    }
  }
  return out;
}

}  // namespace detail

Result<BSpline5> interpolate_bspline5(const ViaPoints& via, const BSpline5Ends& ends) {
  if (auto e = check_via_points(via)) return *e;
  const size_t n = via.times.size(), joints = via.points[0].size();
  auto em = detail::end_matrices(ends, joints);
  if (!em) return em.error();
  Eigen::MatrixXd points(n, joints);
  for (size_t k = 0; k < n; ++k) {
    for (size_t i = 0; i < joints; ++i)
      points(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) = via.points[k][i];
  }
  return detail::solve_bspline5(via.times, points, em->first, em->second);
}

Result<JointTrajectory> plan_bspline5(const ViaPoints& via, const BSpline5Ends& ends) {
  auto s = interpolate_bspline5(via, ends);
  if (!s) return s.error();
  return s->to_trajectory();
}

}  // namespace trajsim::planners
