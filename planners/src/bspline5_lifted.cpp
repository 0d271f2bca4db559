#include "bspline5_lifted.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "bspline5_internal.hpp"

namespace trajsim::planners::detail {
namespace {

// the most intervals one constraint depends on (a via point's basis values: nine)
constexpr int kLocal = 9;

// A second-order forward-mode dual number over up to K local variables: the value, its
// gradient and its Hessian (the lower triangle, packed row by row), carried exactly through
// + - * /. Only the first k variables are in use (the rest are zero), so the work is O(k^2)
// per operation; K is the capacity (a span's Gram matrix needs 4, a constraint row 12), and
// copies cost O(K^2).
constexpr int packed(int i, int j) { return i * (i + 1) / 2 + j; }  // j <= i

template <int K>
struct HyperT {
  static constexpr int kCapacity = K;
  double v = 0;
  int k = 0;
  std::array<double, K> g{};
  std::array<double, K*(K + 1) / 2> H{};

  HyperT() = default;
  explicit HyperT(double x) : v(x) {}
  double hess(int i, int j) const { return H[static_cast<size_t>(i >= j ? packed(i, j) : packed(j, i))]; }
  int used() const { return k * (k + 1) / 2; }
};

template <int K>
HyperT<K> operator+(HyperT<K> a, const HyperT<K>& b) {
  a.v += b.v;
  a.k = std::max(a.k, b.k);
  for (int i = 0; i < b.k; ++i) a.g[i] += b.g[i];
  for (int t = 0; t < b.used(); ++t) a.H[t] += b.H[t];
  return a;
}
template <int K>
HyperT<K> operator*(double s, HyperT<K> a) {
  a.v *= s;
  for (int i = 0; i < a.k; ++i) a.g[i] *= s;
  for (int t = 0; t < a.used(); ++t) a.H[t] *= s;
  return a;
}
template <int K>
HyperT<K> operator-(const HyperT<K>& a, const HyperT<K>& b) {
  return a + (-1.0) * b;
}
template <int K>
HyperT<K> operator*(const HyperT<K>& a, const HyperT<K>& b) {
  HyperT<K> c;
  c.v = a.v * b.v;
  c.k = std::max(a.k, b.k);
  for (int i = 0; i < c.k; ++i) c.g[i] = a.v * b.g[i] + b.v * a.g[i];
  for (int i = 0, t = 0; i < c.k; ++i) {
    for (int j = 0; j <= i; ++j, ++t) c.H[t] = a.v * b.H[t] + b.v * a.H[t] + a.g[i] * b.g[j] + b.g[i] * a.g[j];
  }
  return c;
}
// 1 / b: d(1/b) = -db / b^2, d2(1/b) = -d2b / b^2 + 2 db dbᵀ / b^3
template <int K>
HyperT<K> reciprocal(const HyperT<K>& b) {
  HyperT<K> r;
  const double inv = 1 / b.v, inv2 = inv * inv, inv3 = inv2 * inv;
  r.v = inv;
  r.k = b.k;
  for (int i = 0; i < b.k; ++i) r.g[i] = -b.g[i] * inv2;
  for (int i = 0, t = 0; i < b.k; ++i) {
    for (int j = 0; j <= i; ++j, ++t) r.H[t] = -b.H[t] * inv2 + 2 * b.g[i] * b.g[j] * inv3;
  }
  return r;
}
template <int K>
HyperT<K> operator/(const HyperT<K>& a, const HyperT<K>& b) {
  return a * reciprocal(b);
}

// a constraint row's coefficients; a span's Gram matrix (its four knots reach at most four
// intervals: three inside, four at the clamped ends' special knots)
using Hyper = HyperT<kLocal>;
using SpanHyper = HyperT<4>;

// 3-point Gauss–Legendre on [-1, 1] (exact for the jerk's square, degree 4 on a span)
constexpr double kGaussNode[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr double kGaussWeight[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};

// the weight of h_i in knot u_k (bspline5_knots: six at 0, the middle of the first interval,
// t_1 .. t_{n-1}, the middle of the last, six at t_n; one interval: its thirds)
struct KnotWeights {
  int n = 0;  // intervals
  double operator()(int k, int i) const {
    if (k <= 5) return 0;
    if (n == 1) return k == 6 ? 1.0 / 3 : k == 7 ? 2.0 / 3 : 1.0;
    if (k == 6) return i == 0 ? 0.5 : 0;
    if (k <= n + 5) return i < k - 6 ? 1 : 0;
    if (k == n + 6) return i < n - 1 ? 1 : i == n - 1 ? 0.5 : 0;
    return 1;
  }
};

// The local frame of one constraint or span: knot differences from an origin knot as Hypers
// over the intervals they involve.
template <int K>
class LocalKnots {
 public:
  LocalKnots(const KnotWeights& coef, int intervals, int origin, int first, int last, const double* h)
      : coef_(coef), origin_(origin), h_(h) {
    // knot k's weight on interval i changes only near i = k - 7 .. k - 6: scan a safe window
    const int lo = std::max(0, std::min(first, origin) - 9), hi = std::min(intervals, std::max(last, origin) - 3);
    for (int i = lo; i < hi; ++i) {
      for (int k = first; k <= last; ++k) {
        if (coef_(k, i) != coef_(origin_, i)) {
          local_.push_back(i);
          break;
        }
      }
    }
    if (local_.size() > static_cast<size_t>(K)) throw std::logic_error("LiftedNlp: too many local intervals");
  }
  const std::vector<int>& intervals() const { return local_; }
  // u_k - u_origin
  HyperT<K> operator()(int k) const {
    HyperT<K> x;
    x.k = static_cast<int>(local_.size());
    for (size_t a = 0; a < local_.size(); ++a) {
      const double w = coef_(k, local_[a]) - coef_(origin_, local_[a]);
      x.g[a] = w;
      if (h_ != nullptr) x.v += w * h_[local_[a]];
    }
    return x;
  }

 private:
  KnotWeights coef_;
  int origin_;
  const double* h_;
  std::vector<int> local_;
};

}  // namespace

LiftedNlp::LiftedNlp(LiftedProblem p) : p_(std::move(p)) {
  n_ = static_cast<int>(p_.points.rows()) - 1;
  joints_ = static_cast<int>(p_.points.cols());
  m_ = n_ + 7;
  block_ = 4 * m_ - 6;
  // interior via points, then the V, A, J definitions
  for (int k = 1; k < n_; ++k) {
    Row r{0, k, {}, {}};
    const int s = 6 + k;
    for (int i = 0; i <= 4; ++i) r.y.emplace_back(0, s - 5 + i);
    rows_.push_back(r);
  }
  for (int order = 1; order <= 3; ++order) {
    for (int i = 0; i + order < m_; ++i)
      rows_.push_back({order, i, {{order, i}, {order - 1, i}, {order - 1, i + 1}}, {}});
  }
  rows_per_joint_ = static_cast<int>(rows_.size());
  const KnotWeights coef{n_};
  for (Row& r : rows_) {
    r.h = r.kind == 0
              ? LocalKnots<kLocal>(coef, n_, 6 + r.index, 2 + r.index, 11 + r.index, nullptr).intervals()
              : LocalKnots<kLocal>(coef, n_, r.index + r.kind, r.index + r.kind, r.index + 6, nullptr).intervals();
  }
  for (int s = 5; s < m_; ++s) spans_.push_back(s);
}

int LiftedNlp::y_index(int joint, int order, int i) const {
  // P (m), V (m - 1), A (m - 2), J (m - 3) one after the other
  const int offset[4] = {0, m_, 2 * m_ - 1, 3 * m_ - 3};
  return n_ + joint * block_ + offset[order] + i;
}

namespace {

// the coefficients c_r(h) of a row's terms (5 for a via point, 3 for a definition, the rest unused),
// with their derivatives in the row's local intervals
std::array<Hyper, 5> row_coefficients(int kind, int index, int n, const KnotWeights& coef, const double* h) {
  if (kind == 0) {
    const int s = 6 + index;
    const LocalKnots<kLocal> u(coef, n, s, s - 4, s + 5, h);
    const auto b = basis_functions<5>(u, s, Hyper(0));
    return {b[0], b[1], b[2], b[3], b[4]};
  }
  const LocalKnots<kLocal> u(coef, n, index + kind, index + kind, index + 6, h);
  // D^r_i - (6 - r) (D^{r-1}_{i+1} - D^{r-1}_i) / (u_{i+6} - u_{i+r})
  const Hyper f = (6.0 - kind) * reciprocal(u(index + 6));
  Hyper one(1);
  return {one, f, (-1.0) * f};
}

}  // namespace

std::vector<double> LiftedNlp::lift(const std::vector<double>& h) const {
  return lift(h, solve_bspline5(times_of(h), p_.points, p_.start, p_.end));
}

std::vector<double> LiftedNlp::lift(const std::vector<double>& h, const BSpline5& s) const {
  std::vector<double> x(static_cast<size_t>(variables()), 0.0);
  std::copy(h.begin(), h.end(), x.begin());
  for (int order = 0; order <= 3; ++order) {
    const Eigen::MatrixXd d = s.derivative_control_points(order);
    for (int j = 0; j < joints_; ++j) {
      for (int i = 0; i < m_ - order; ++i) x[static_cast<size_t>(y_index(j, order, i))] = d(i, j);
    }
  }
  return x;
}

void LiftedNlp::bounds(std::vector<double>& lower, std::vector<double>& upper) const {
  constexpr double kNone = 2e19;  // IPOPT's infinity is 1e19
  lower.assign(static_cast<size_t>(variables()), -kNone);
  upper.assign(static_cast<size_t>(variables()), kNone);
  for (int i = 0; i < n_; ++i) lower[static_cast<size_t>(i)] = p_.lower[static_cast<size_t>(i)];
  for (int j = 0; j < joints_; ++j) {
    const auto fix = [&](int order, int i, double value) {
      const auto k = static_cast<size_t>(y_index(j, order, i));
      lower[k] = upper[k] = value;
    };
    fix(0, 0, p_.points(0, j));
    fix(0, m_ - 1, p_.points(n_, j));
    for (int order = 1; order <= 3; ++order) {
      fix(order, 0, p_.start(order - 1, j));
      fix(order, m_ - 1 - order, p_.end(order - 1, j));
      const double lim = p_.limit[static_cast<size_t>(order - 1)][static_cast<size_t>(j)];
      if (!std::isfinite(lim)) continue;
      for (int i = 1; i < m_ - 1 - order; ++i) {
        const auto k = static_cast<size_t>(y_index(j, order, i));
        lower[k] = -lim;
        upper[k] = lim;
      }
    }
  }
}

void LiftedNlp::scaling(const double* x, double* x_scaling, double* g_scaling) const {
  std::fill(x_scaling, x_scaling + variables(), 1.0);
  for (int i = 0; i < n_; ++i) x_scaling[i] = 1 / x[i];
  const auto unit = [this](int order, int j) {
    if (order == 0) return 1.0;
    const double lim = p_.limit[static_cast<size_t>(order - 1)][static_cast<size_t>(j)];
    return std::isfinite(lim) ? 1 / lim : 1.0;
  };
  for (int j = 0; j < joints_; ++j) {
    for (int order = 0; order <= 3; ++order) {
      for (int i = 0; i < m_ - order; ++i) x_scaling[y_index(j, order, i)] = unit(order, j);
    }
    for (size_t r = 0; r < rows_.size(); ++r)
      g_scaling[j * rows_per_joint_ + static_cast<int>(r)] = unit(rows_[r].kind, j);
  }
}

namespace {

// the span's Gram matrix of the quadratic basis, G_rr' = int N_r N_r' dt over [u_s, u_s+1]
std::array<SpanHyper, 9> gram(int s, int n, const KnotWeights& coef, const double* h, std::vector<int>* local) {
  const LocalKnots<SpanHyper::kCapacity> u(coef, n, s, s - 1, s + 2, h);
  if (local != nullptr) *local = u.intervals();
  const SpanHyper width = u(s + 1);
  std::array<SpanHyper, 9> G{};
  for (int g = 0; g < 3; ++g) {
    const SpanHyper t = (0.5 * (1 + kGaussNode[g])) * width;
    const auto b = basis_functions<2>(u, s, t);
    const SpanHyper w = (0.5 * kGaussWeight[g]) * width;
    for (int r = 0; r < 3; ++r) {
      const SpanHyper wb = w * b[static_cast<size_t>(r)];
      for (int c = 0; c <= r; ++c)
        G[static_cast<size_t>(r * 3 + c)] = G[static_cast<size_t>(r * 3 + c)] + wb * b[static_cast<size_t>(c)];
    }
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = r + 1; c < 3; ++c) G[static_cast<size_t>(r * 3 + c)] = G[static_cast<size_t>(c * 3 + r)];
  }
  return G;
}

}  // namespace

struct LiftedNlp::Cache {
  std::vector<double> h;
  std::vector<std::array<Hyper, 5>> rows;      // per structural row: its terms' coefficients (5 or 3)
  std::vector<std::array<SpanHyper, 9>> gram;  // per span of spans_
  std::vector<std::vector<int>> span_local;
};

const LiftedNlp::Cache& LiftedNlp::at(const double* x) const {
  if (!cache_) cache_ = std::make_shared<Cache>();
  Cache& c = *cache_;
  if (c.h.size() == static_cast<size_t>(n_) && std::equal(c.h.begin(), c.h.end(), x)) return c;
  const KnotWeights coef{n_};
  c.h.assign(x, x + n_);
  c.rows.resize(rows_.size());
  for (size_t r = 0; r < rows_.size(); ++r) c.rows[r] = row_coefficients(rows_[r].kind, rows_[r].index, n_, coef, x);
  c.gram.resize(spans_.size());
  c.span_local.resize(spans_.size());
  for (size_t k = 0; k < spans_.size(); ++k) c.gram[k] = gram(spans_[k], n_, coef, x, &c.span_local[k]);
  return c;
}

double LiftedNlp::objective(const double* x) const {
  double f = 0;
  for (int i = 0; i < n_; ++i) f += p_.weights.time * x[i];
  if (p_.weights.jerk == 0) return f;
  const Cache& cache = at(x);
  for (size_t k = 0; k < spans_.size(); ++k) {
    const int s = spans_[k];
    const auto& G = cache.gram[k];
    for (int j = 0; j < joints_; ++j) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          f += p_.weights.jerk * G[static_cast<size_t>(r * 3 + c)].v * x[y_index(j, 3, s - 5 + r)] *
               x[y_index(j, 3, s - 5 + c)];
        }
      }
    }
  }
  return f;
}

void LiftedNlp::objective_gradient(const double* x, double* grad) const {
  std::fill(grad, grad + variables(), 0.0);
  for (int i = 0; i < n_; ++i) grad[i] = p_.weights.time;
  if (p_.weights.jerk == 0) return;
  const Cache& cache = at(x);
  for (size_t k = 0; k < spans_.size(); ++k) {
    const int s = spans_[k];
    const auto& G = cache.gram[k];
    const auto& local = cache.span_local[k];
    for (int j = 0; j < joints_; ++j) {
      for (int r = 0; r < 3; ++r) {
        const double yr = x[y_index(j, 3, s - 5 + r)];
        for (int c = 0; c < 3; ++c) {
          const SpanHyper& g = G[static_cast<size_t>(r * 3 + c)];
          const double yc = x[y_index(j, 3, s - 5 + c)];
          grad[y_index(j, 3, s - 5 + r)] += 2 * p_.weights.jerk * g.v * yc;
          for (size_t a = 0; a < local.size(); ++a) grad[local[a]] += p_.weights.jerk * g.g[a] * yr * yc;
        }
      }
    }
  }
}

void LiftedNlp::constraint_values(const double* x, double* g) const {
  const Cache& cache = at(x);
  for (size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    const auto& c = cache.rows[r];
    for (int j = 0; j < joints_; ++j) {
      double v = row.kind == 0 ? -p_.points(row.index, j) : 0.0;
      for (size_t t = 0; t < row.y.size(); ++t) v += c[t].v * x[y_index(j, row.y[t].first, row.y[t].second)];
      g[j * rows_per_joint_ + static_cast<int>(r)] = v;
    }
  }
}

Triplets LiftedNlp::jacobian(const double* x) const {
  Triplets out;
  const Cache& cache = at(x);
  for (size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    const auto& c = cache.rows[r];
    for (int j = 0; j < joints_; ++j) {
      const int g = j * rows_per_joint_ + static_cast<int>(r);
      for (size_t t = 0; t < row.y.size(); ++t) {
        out.row.push_back(g);
        out.col.push_back(y_index(j, row.y[t].first, row.y[t].second));
        out.value.push_back(c[t].v);
      }
      for (size_t a = 0; a < row.h.size(); ++a) {
        double d = 0;
        for (size_t t = 0; t < row.y.size(); ++t) d += c[t].g[a] * x[y_index(j, row.y[t].first, row.y[t].second)];
        out.row.push_back(g);
        out.col.push_back(row.h[a]);
        out.value.push_back(d);
      }
    }
  }
  return out;
}

template <class Fn>
void LiftedNlp::for_each_hessian_term(const double* x, double sigma, const double* lambda, Fn&& emit) const {
  const Cache& cache = at(x);
  const auto lower = [&emit](int a, int b, double v) {
    if (a >= b) emit(a, b, v);
    else emit(b, a, v);
  };
  // constraints: sum_r c_r(h) y_r is bilinear in (c, y): h-h from c's Hessian, y-h from its gradient
  for (size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    const auto& c = cache.rows[r];
    const size_t k = row.h.size();
    std::vector<double> w(row.y.size(), 0.0);
    for (int j = 0; j < joints_; ++j) {
      const double l = lambda[j * rows_per_joint_ + static_cast<int>(r)];
      for (size_t t = 0; t < row.y.size(); ++t) w[t] += l * x[y_index(j, row.y[t].first, row.y[t].second)];
    }
    for (size_t a = 0; a < k; ++a) {
      for (size_t b = 0; b <= a; ++b) {
        double v = 0;
        for (size_t t = 0; t < row.y.size(); ++t) v += w[t] * c[t].hess(static_cast<int>(a), static_cast<int>(b));
        lower(row.h[a], row.h[b], v);
      }
    }
    for (int j = 0; j < joints_; ++j) {
      const double l = lambda[j * rows_per_joint_ + static_cast<int>(r)];
      for (size_t t = 0; t < row.y.size(); ++t) {
        const int yi = y_index(j, row.y[t].first, row.y[t].second);
        for (size_t a = 0; a < k; ++a) lower(yi, row.h[a], l * c[t].g[a]);
      }
    }
  }
  // the jerk integral: W_J sum yᵀ G(h) y per span and joint
  if (p_.weights.jerk == 0) return;
  const double wj = sigma * p_.weights.jerk;
  for (size_t q = 0; q < spans_.size(); ++q) {
    const int s = spans_[q];
    const auto& G = cache.gram[q];
    const auto& local = cache.span_local[q];
    const size_t k = local.size();
    // h-h: sum_j yᵀ G'' y
    for (size_t a = 0; a < k; ++a) {
      for (size_t b = 0; b <= a; ++b) {
        double v = 0;
        for (int j = 0; j < joints_; ++j) {
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
              v += G[static_cast<size_t>(r * 3 + c)].hess(static_cast<int>(a), static_cast<int>(b)) *
                   x[y_index(j, 3, s - 5 + r)] * x[y_index(j, 3, s - 5 + c)];
            }
          }
        }
        lower(local[a], local[b], wj * v);
      }
    }
    for (int j = 0; j < joints_; ++j) {
      for (int r = 0; r < 3; ++r) {
        const int yr = y_index(j, 3, s - 5 + r);
        // y-h: 2 sum_c G'_rc y_c
        for (size_t a = 0; a < k; ++a) {
          double v = 0;
          for (int c = 0; c < 3; ++c) v += G[static_cast<size_t>(r * 3 + c)].g[a] * x[y_index(j, 3, s - 5 + c)];
          lower(yr, local[a], 2 * wj * v);
        }
        // y-y: 2 G_rc
        for (int c = 0; c <= r; ++c) lower(yr, y_index(j, 3, s - 5 + c), 2 * wj * G[static_cast<size_t>(r * 3 + c)].v);
      }
    }
  }
}

LiftedNlp::HessianPattern LiftedNlp::hessian_pattern() const {
  // any x in the domain will do (the emit order does not depend on it): the lifted lower bounds
  std::vector<double> lo, hi;
  bounds(lo, hi);
  std::vector<double> x(lo.size(), 1.0);
  for (int i = 0; i < n_; ++i) x[static_cast<size_t>(i)] = std::max(lo[static_cast<size_t>(i)], 1e-3);
  const std::vector<double> lambda(static_cast<size_t>(constraints()), 0.0);
  HessianPattern p;
  std::unordered_map<long long, int> seen;
  const long long width = variables();
  for_each_hessian_term(x.data(), 1.0, lambda.data(), [&](int r, int c, double) {
    auto [it, fresh] = seen.emplace(r * width + c, static_cast<int>(p.row.size()));
    if (fresh) {
      p.row.push_back(r);
      p.col.push_back(c);
    }
    p.slot.push_back(it->second);
  });
  return p;
}

void LiftedNlp::hessian_values(const double* x, double sigma, const double* lambda, const HessianPattern& pattern,
                               double* values) const {
  std::fill(values, values + pattern.row.size(), 0.0);
  size_t k = 0;
  for_each_hessian_term(x, sigma, lambda, [&](int, int, double v) { values[pattern.slot[k++]] += v; });
}

Triplets LiftedNlp::hessian(const double* x, double sigma, const double* lambda) const {
  const HessianPattern pattern = hessian_pattern();
  Triplets out{pattern.row, pattern.col, std::vector<double>(pattern.row.size())};
  hessian_values(x, sigma, lambda, pattern, out.value.data());
  return out;
}

namespace {

// IPOPT's view of a LiftedNlp. The Hessian's emit order is fixed, so its slots are found once.
class IpoptAdapter : public Ipopt::TNLP {
 public:
  IpoptAdapter(const LiftedNlp& nlp, std::vector<double> start)
      : nlp_(nlp), start_(std::move(start)), jac_(nlp.jacobian(start_.data())), hess_(nlp.hessian_pattern()) {}
  std::vector<double> solution;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.variables();
    m = nlp_.constraints();
    nnz_jac = static_cast<Ipopt::Index>(jac_.row.size());
    nnz_h = static_cast<Ipopt::Index>(hess_.row.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    std::vector<double> lo, hi;
    nlp_.bounds(lo, hi);
    std::copy(lo.begin(), lo.end(), xl);
    std::copy(hi.begin(), hi.end(), xu);
    (void)n;
    std::fill(gl, gl + m, 0.0);
    std::fill(gu, gu + m, 0.0);
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*, Ipopt::Number*, Ipopt::Index,
                          bool, Ipopt::Number*) override {
    std::copy(start_.begin(), start_.end(), x);
    return true;
  }
  // the intervals relative to the start's, the control points relative to their limits (the
  // constraints in the same units as the variable they define)
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n, Ipopt::Number* x_scaling,
                              bool& use_g_scaling, Ipopt::Index m, Ipopt::Number* g_scaling) override {
    obj_scaling = 1;
    use_x_scaling = true;
    use_g_scaling = true;
    nlp_.scaling(start_.data(), x_scaling, g_scaling);
    (void)n;
    (void)m;
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = nlp_.objective(x);
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    nlp_.objective_gradient(x, grad);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    nlp_.constraint_values(x, g);
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* row,
                  Ipopt::Index* col, Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(jac_.row.begin(), jac_.row.end(), row);
      std::copy(jac_.col.begin(), jac_.col.end(), col);
      return true;
    }
    const Triplets t = nlp_.jacobian(x);
    std::copy(t.value.begin(), t.value.end(), values);
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele, Ipopt::Index* row, Ipopt::Index* col,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      std::copy(hess_.row.begin(), hess_.row.end(), row);
      std::copy(hess_.col.begin(), hess_.col.end(), col);
      return true;
    }
    (void)nele;
    nlp_.hessian_values(x, sigma, lambda, hess_, values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution.assign(x, x + n);
  }

 private:
  const LiftedNlp& nlp_;
  std::vector<double> start_;
  Triplets jac_;
  LiftedNlp::HessianPattern hess_;
};

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solved";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Maximum_Iterations_Exceeded: return "max_iterations reached";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction too small";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    default: return "stopped";
  }
}

// MUMPS as IPOPT 3.11 drives it keeps global state: one solve at a time in the process
std::mutex ipopt_mutex;

// IPOPT on a problem: how it ended (status, solved, iterations; h is left to the caller)
LiftedSolution run_ipopt(Ipopt::TNLP* problem, double tolerance, int max_iterations) {
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = problem;  // the caller's SmartPtr keeps it alive
  std::lock_guard<std::mutex> lock(ipopt_mutex);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");  // no banner
  // get_scaling_parameters: unscaled, the 98-point Omega took 159 iterations (monotone) or 445
  app->Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetNumericValue("tol", tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", max_iterations);
  // the adaptive barrier update: 13 iterations on the 98- and 287-point Omegas, 19 monotone
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // MUMPS's ordering: AMD. Side by side on the resampled Omega (33 / 100 / 300 / 900 points):
  // 60 / 155 / 721 / 11,400 ms, against 72 / 225 / 1,080 / 26,100 with the automatic choice
  // (AMF here) and 48 / 213 / 815 / 12,400 with QAMD
  app->Options()->SetIntegerValue("mumps_pivot_order", 0);
  LiftedSolution out;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    out.status = "IPOPT failed to initialize";
    return out;
  }
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(tnlp);
  out.status = status_name(s);
  out.solved = s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  return out;
}

}  // namespace

LiftedSolution solve_lifted(const LiftedProblem& p, const std::vector<double>& h_start, double tolerance,
                            int max_iterations) {
  const LiftedNlp nlp(p);
  Ipopt::SmartPtr<IpoptAdapter> adapter = new IpoptAdapter(nlp, nlp.lift(h_start));
  LiftedSolution out = run_ipopt(Ipopt::GetRawPtr(adapter), tolerance, max_iterations);
  if (adapter->solution.size() == static_cast<size_t>(nlp.variables())) {
    out.h.assign(adapter->solution.begin(), adapter->solution.begin() + nlp.intervals());
  } else {
    out.h = h_start;
  }
  return out;
}

}  // namespace trajsim::planners::detail
