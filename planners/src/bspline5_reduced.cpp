#include "bspline5_reduced.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <map>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "bspline5_internal.hpp"

namespace trajsim::planners::detail {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// the last h asked about: its spline and lifted point, and once asked for, the derivatives
struct ReducedNlp::State {
  std::vector<double> h;
  std::vector<double> x;  // the lifted point
  double objective = 0;
  bool derivatives = false;
  Eigen::SparseMatrix<double> cy;  // the lifted constraints' Jacobian in the free y
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool analyzed = false;
  RowMatrix z;                  // dx/dh: identity on h, Y on the free y, zero on the fixed
  Eigen::MatrixXd y;            // c_h, then Y (permuted), each joint's block of columns
  RowMatrix b;                  // the Hessian's W_yy Z
  Eigen::VectorXd lifted_grad;  // grad_x F
  Eigen::VectorXd grad;         // grad f
};

ReducedNlp::ReducedNlp(const LiftedProblem& p) : p_(p), lifted_(p), n_(lifted_.intervals()) {
  std::vector<double> lo, hi;
  lifted_.bounds(lo, hi);
  const int nv = lifted_.variables();
  free_of_.assign(static_cast<size_t>(nv), -1);
  constexpr double kNone = 1e19;  // the lifted bounds' infinity is 2e19
  for (int i = n_; i < nv; ++i) {
    const auto k = static_cast<size_t>(i);
    if (lo[k] == hi[k]) continue;
    free_of_[k] = static_cast<int>(free_.size());
    free_.push_back(i);
    if (lo[k] > -kNone || hi[k] < kNone) {
      bounded_.push_back(i);
      lower_.push_back(lo[k]);
      upper_.push_back(hi[k]);
    }
  }
  // the equalities determine the free y: as many of them as free y (the spline solve, lifted)
  if (static_cast<int>(free_.size()) != lifted_.constraints())
    throw std::logic_error("ReducedNlp: the lifted equalities do not determine the control points");
  // every joint's block of c_y is the same matrix (its coefficients are functions of h alone):
  // one factorization serves all joints
  joints_ = static_cast<int>(p_.points.cols());
  block_ = static_cast<int>(free_.size()) / joints_;
  {
    const std::vector<double> h(static_cast<size_t>(n_), 1.0);
    const Triplets jac = lifted_.jacobian(lifted_.lift(h).data());
    std::vector<std::map<std::pair<int, int>, double>> blocks(static_cast<size_t>(joints_));
    for (size_t t = 0; t < jac.row.size(); ++t) {
      const int f = jac.col[t] < n_ ? -1 : free_of_[static_cast<size_t>(jac.col[t])];
      if (f < 0) continue;
      const int j = jac.row[t] / block_;
      if (f / block_ != j) throw std::logic_error("ReducedNlp: a constraint couples two joints' control points");
      blocks[static_cast<size_t>(j)][{jac.row[t] % block_, f % block_}] += jac.value[t];
    }
    for (const auto& b : blocks) {
      if (b != blocks[0]) throw std::logic_error("ReducedNlp: the joints' spline systems differ");
    }
  }
  hessian_pattern_ = lifted_.hessian_pattern();
  state_ = std::make_unique<State>();
}

ReducedNlp::~ReducedNlp() = default;

void ReducedNlp::constraint_bounds(std::vector<double>& lower, std::vector<double>& upper) const {
  lower = lower_;
  upper = upper_;
}

void ReducedNlp::scaling(const double* h, double* h_scaling, double* g_scaling) const {
  for (int i = 0; i < n_; ++i) h_scaling[i] = 1 / h[i];
  // the lifted scaling of a control point of order r is 1 / its limit
  std::vector<double> x(h, h + n_), xs(static_cast<size_t>(lifted_.variables())),
      gs(static_cast<size_t>(lifted_.constraints()));
  x.resize(xs.size(), 0.0);
  lifted_.scaling(x.data(), xs.data(), gs.data());
  for (size_t k = 0; k < bounded_.size(); ++k) g_scaling[k] = xs[static_cast<size_t>(bounded_[k])];
}

ReducedNlp::State& ReducedNlp::values_at(const double* h) const {
  State& s = *state_;
  if (s.h.size() == static_cast<size_t>(n_) && std::equal(s.h.begin(), s.h.end(), h)) return s;
  s.h.assign(h, h + n_);
  const BSpline5 spline = solve_bspline5(times_of(s.h), p_.points, p_.start, p_.end);
  s.x = lifted_.lift(s.h, spline);
  s.objective = 0;
  for (double v : s.h) s.objective += p_.weights.time * v;
  for (double v : spline.jerk_squared_integral()) s.objective += p_.weights.jerk * v;
  s.derivatives = false;
  return s;
}

ReducedNlp::State& ReducedNlp::derivatives_at(const double* h) const {
  values_at(h);
  State& s = *state_;
  if (s.derivatives) return s;
  const int nv = lifted_.variables();
  // the lifted Jacobian, split into joint 0's block of c_y (sparse, square) and c_h (dense),
  // each joint's rows of c_h one block of columns of the right-hand side
  const Triplets jac = lifted_.jacobian(s.x.data());
  std::vector<Eigen::Triplet<double>> cy;
  cy.reserve(jac.row.size() / static_cast<size_t>(joints_));
  for (size_t t = 0; t < jac.row.size(); ++t) {
    const int c = jac.col[t];
    if (jac.row[t] < block_ && c >= n_ && free_of_[static_cast<size_t>(c)] >= 0)
      cy.emplace_back(jac.row[t], free_of_[static_cast<size_t>(c)], jac.value[t]);
  }
  s.cy.resize(block_, block_);
  s.cy.setFromTriplets(cy.begin(), cy.end());
  if (!s.analyzed) {
    s.lu.analyzePattern(s.cy);
    s.analyzed = true;
  }
  s.lu.factorize(s.cy);
  if (s.lu.info() != Eigen::Success) throw std::runtime_error("ReducedNlp: the spline's lifted system is singular");
  // Y = -c_y^{-1} c_h as SparseLU solves, P_r c_y P_c = L U, but with its row permutation applied
  // while c_h is filled in and its column permutation while Y is read out (Eigen's solve applies
  // both in place, column by column: 14 % of an iteration). The buffers are kept: above glibc's
  // mmap threshold, fresh ones cost page faults.
  const auto& pr = s.lu.rowsPermutation().indices();
  const auto& pc = s.lu.colsPermutation().indices();
  s.y.setZero(block_, joints_ * n_);
  for (size_t t = 0; t < jac.row.size(); ++t) {
    const int c = jac.col[t];
    if (c < n_) s.y(pr[jac.row[t] % block_], jac.row[t] / block_ * n_ + c) += jac.value[t];
  }
  s.lu.matrixL().solveInPlace(s.y);
  s.lu.matrixU().solveInPlace(s.y);
  if (s.z.rows() != nv) {
    s.z = RowMatrix::Zero(nv, n_);
    for (int i = 0; i < n_; ++i) s.z(i, i) = 1;
  }
  for (size_t k = 0; k < free_.size(); ++k) {
    const auto j = static_cast<Eigen::Index>(k) / block_, r = static_cast<Eigen::Index>(k) % block_;
    s.z.row(free_[k]) = -s.y.block(pc[r], j * n_, 1, n_);
  }
  s.lifted_grad.resize(nv);
  lifted_.objective_gradient(s.x.data(), s.lifted_grad.data());
  s.grad = s.z.transpose() * s.lifted_grad;
  s.derivatives = true;
  return s;
}

double ReducedNlp::objective(const double* h) const { return values_at(h).objective; }

void ReducedNlp::constraint_values(const double* h, double* g) const {
  const State& s = values_at(h);
  for (size_t k = 0; k < bounded_.size(); ++k) g[k] = s.x[static_cast<size_t>(bounded_[k])];
}

void ReducedNlp::objective_gradient(const double* h, double* grad) const {
  const State& s = derivatives_at(h);
  std::copy(s.grad.data(), s.grad.data() + n_, grad);
}

void ReducedNlp::jacobian(const double* h, double* values) const {
  const State& s = derivatives_at(h);
  for (size_t k = 0; k < bounded_.size(); ++k) {
    for (int i = 0; i < n_; ++i) values[k * static_cast<size_t>(n_) + static_cast<size_t>(i)] = s.z(bounded_[k], i);
  }
}

void ReducedNlp::hessian(const double* h, double sigma, const double* mu, double* lower_triangle) const {
  State& s = derivatives_at(h);
  const int nv = lifted_.variables();
  // the adjoint: c_yᵀ λ = -(σ F_y + μ) over the free y
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(free_.size()));
  for (size_t k = 0; k < free_.size(); ++k) rhs[static_cast<Eigen::Index>(k)] = sigma * s.lifted_grad[free_[k]];
  for (size_t k = 0; k < bounded_.size(); ++k) rhs[free_of_[static_cast<size_t>(bounded_[k])]] += mu[k];
  // joint by joint: c_y's blocks are the same matrix
  Eigen::MatrixXd rhs_blocks(block_, joints_);
  for (size_t k = 0; k < free_.size(); ++k)
    rhs_blocks(static_cast<Eigen::Index>(k) % block_,
               static_cast<Eigen::Index>(k) / block_) = rhs[static_cast<Eigen::Index>(k)];
  const Eigen::MatrixXd lambda_blocks = -s.lu.transpose().solve(rhs_blocks);
  const Eigen::VectorXd lambda = lambda_blocks.reshaped();
  std::vector<double> w(hessian_pattern_.row.size());
  lifted_.hessian_values(s.x.data(), sigma, lambda.data(), hessian_pattern_, w.data());
  // Zᵀ W Z with Z = [I; Y], W from its lower triangle: W_hh + (W_hy Y + its transpose) +
  // Yᵀ W_yy Y, where W_yy is the jerk integral's (J control points only)
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n_, n_), a = Eigen::MatrixXd::Zero(n_, n_);
  s.b.setZero(nv, n_);
  RowMatrix& b = s.b;
  std::vector<char> in_b(static_cast<size_t>(nv), 0);
  for (size_t t = 0; t < w.size(); ++t) {
    const int r = hessian_pattern_.row[t], c = hessian_pattern_.col[t];
    if (r < n_) {  // then c < n too
      hess(r, c) += w[t];
      if (r != c) hess(c, r) += w[t];
    } else if (c < n_) {
      if (free_of_[static_cast<size_t>(r)] >= 0) a.row(c) += w[t] * s.z.row(r);
    } else if (free_of_[static_cast<size_t>(r)] >= 0 && free_of_[static_cast<size_t>(c)] >= 0) {
      b.row(r) += w[t] * s.z.row(c);
      in_b[static_cast<size_t>(r)] = 1;
      if (r != c) {
        b.row(c) += w[t] * s.z.row(r);
        in_b[static_cast<size_t>(c)] = 1;
      }
    }
  }
  hess += a + a.transpose();
  for (int r = 0; r < nv; ++r) {
    if (in_b[static_cast<size_t>(r)]) hess.noalias() += s.z.row(r).transpose() * b.row(r);
  }
  size_t k = 0;
  for (int r = 0; r < n_; ++r) {
    for (int c = 0; c <= r; ++c) lower_triangle[k++] = 0.5 * (hess(r, c) + hess(c, r));
  }
}

namespace {

// The interior point's constants (IPOPT's defaults where it has one: Wächter & Biegler 2006)
constexpr double kMuStart = 0.1;   // the first barrier parameter, relative (below)
constexpr double kMuFactor = 0.2;  // mu <- min(kMuFactor mu, mu^kMuPower)
constexpr double kMuPower = 1.5;
constexpr double kBarrierTol = 10;  // a barrier problem is solved when its error <= kBarrierTol mu
constexpr double kTauMin = 0.99;    // fraction to the boundary, max(kTauMin, 1 - mu)
constexpr double kArmijo = 1e-4;
constexpr int kMaxBacktracks = 40;       // step halvings before the line search gives up
constexpr double kKappaSigma = 1e10;     // each z within [mu / (k s), k mu / s] of its central value
constexpr double kScaleMax = 100;        // the dual residual's scaling threshold (s_max)
constexpr double kInteriorSlack = 1e-2;  // the start's least relative slack
constexpr double kAcceptable = 1e3;      // IPOPT's acceptable_tol (1e-6) relative to tol (1e-9)
constexpr int kAcceptableIterations = 3;

using Vec = Eigen::VectorXd;

// largest a in (0, 1] with v + a dv >= (1 - tau) v, v > 0
double to_boundary(const Vec& v, const Vec& dv, double tau) {
  double a = 1;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (dv[i] < 0) a = std::min(a, -tau * v[i] / dv[i]);
  }
  return a;
}

// A primal-dual interior point for  min f(x)  s.t.  l <= g(x) <= u,  x >= lo,  in the scaled
// variables x = h / h_start and constraints ĝ = g / limit. Each iteration solves the condensed
// Newton system (n x n, dense: Cholesky, the Hessian shifted by delta I until positive
// definite, as IPOPT's inertia correction), steps to the boundary fraction, and backtracks on
// the barrier function (Armijo); every trial point is a spline solve, so the iterates stay
// strictly inside the limits. The barrier parameter falls monotonically (Fiacco–McCormick, with
// IPOPT's superlinear rule) once its problem is solved to kBarrierTol mu.
LiftedSolution interior_point(const LiftedProblem& p, const std::vector<double>& h_start, double tolerance,
                              int max_iterations) {
  const ReducedNlp nlp(p);
  const int n = nlp.variables(), m = nlp.constraints();
  std::vector<double> glo, ghi, hs(static_cast<size_t>(n)), gs(static_cast<size_t>(m));
  nlp.constraint_bounds(glo, ghi);
  nlp.scaling(h_start.data(), hs.data(), gs.data());
  const Vec d = Eigen::Map<const Vec>(h_start.data(), n);
  const Vec scale = Eigen::Map<const Vec>(gs.data(), m);
  const Vec upper = scale.cwiseProduct(Eigen::Map<const Vec>(ghi.data(), m));
  const Vec lower = scale.cwiseProduct(Eigen::Map<const Vec>(glo.data(), m));
  const Vec x_lower = Eigen::Map<const Vec>(p.lower.data(), n).cwiseQuotient(d);

  LiftedSolution out;
  std::vector<double> h(static_cast<size_t>(n));
  Vec g(m);
  // f and the slacks at x; false where a slack is not positive
  const auto evaluate = [&](const Vec& x, double& f, Vec& su, Vec& sl, Vec& sh) {
    for (int i = 0; i < n; ++i) h[static_cast<size_t>(i)] = d[i] * x[i];
    f = nlp.objective(h.data());
    nlp.constraint_values(h.data(), g.data());
    g = g.cwiseProduct(scale);
    su = upper - g;
    sl = g - lower;
    sh = x - x_lower;
    return (m == 0 || std::min(su.minCoeff(), sl.minCoeff()) > 0) && sh.minCoeff() > 0;
  };

  // a strictly interior start: longer intervals slow every control point down (exactly so,
  // 1 / s per order, for a move from and to rest)
  Vec x = Vec::Ones(n), su, sl, sh;
  double f = 0;
  bool interior = false;
  for (int tries = 0; tries < 60 && !interior; ++tries) {
    interior = evaluate(x, f, su, sl, sh) &&
               (m == 0 || std::min(su.minCoeff(), sl.minCoeff()) >= kInteriorSlack * (upper - lower).minCoeff()) &&
               (sh.array() >= kInteriorSlack * x.array()).all();
    if (!interior) x *= 1.02;
  }
  if (!interior) {
    out.status = "no strictly feasible start";
    out.h = h_start;
    return out;
  }

  // the first barrier parameter: a fraction of the objective's gradient per inequality, so the
  // barrier's pull starts about kMuStart of the objective's (IPOPT's fixed 0.1 is the Omega's
  // analytic centre first: 29 iterations against 16)
  Vec grad(n), w(m), mu_h(m);
  for (int i = 0; i < n; ++i) h[static_cast<size_t>(i)] = d[i] * x[i];
  nlp.objective_gradient(h.data(), grad.data());
  double mu = std::clamp(kMuStart * grad.cwiseProduct(d).lpNorm<1>() / (2 * m + n), 1e-8, 0.1), delta_last = 0;
  Vec zu = mu * su.cwiseInverse(), zl = mu * sl.cwiseInverse(), zh = mu * sh.cwiseInverse();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(m, n), scaled_jac(m, n);
  std::vector<double> hess_lower(static_cast<size_t>(n * (n + 1) / 2));
  Eigen::MatrixXd hess(n, n);
  out.status = "max_iterations reached";
  int acceptable = 0;  // iterations in a row at an acceptable error
  for (int it = 0; it < max_iterations; ++it) {
    for (int i = 0; i < n; ++i) h[static_cast<size_t>(i)] = d[i] * x[i];
    nlp.objective_gradient(h.data(), grad.data());
    grad = grad.cwiseProduct(d);
    if (m > 0) nlp.jacobian(h.data(), jac.data());
    for (int k = 0; k < m; ++k) jac.row(k) = scale[k] * jac.row(k).cwiseProduct(d.transpose());
    w = zu - zl;
    const Vec residual = grad + jac.transpose() * w - zh;
    const double z_norm = zu.lpNorm<1>() + zl.lpNorm<1>() + zh.lpNorm<1>();
    const double sd = std::max(kScaleMax, z_norm / (2 * m + n)) / kScaleMax;
    const auto error = [&](double target) {
      double c = 0;
      for (int k = 0; k < m; ++k) c = std::max({c, std::abs(zu[k] * su[k] - target), std::abs(zl[k] * sl[k] - target)});
      for (int i = 0; i < n; ++i) c = std::max(c, std::abs(zh[i] * sh[i] - target));
      return std::max(residual.lpNorm<Eigen::Infinity>(), c) / sd;
    };
    const double e0 = error(0);
    if (e0 <= tolerance) {
      out.status = "solved";
      out.solved = true;
      break;
    }
    // rounding can hold the error a little above a tight tolerance once mu is at its floor
    // (the 100-point Omega: 1e-8 against 1e-9, the objective settled to 11 digits)
    acceptable = mu <= tolerance / 10 && e0 <= kAcceptable * tolerance ? acceptable + 1 : 0;
    if (acceptable >= kAcceptableIterations) {
      out.status = "solved to acceptable level";
      out.solved = true;
      break;
    }
    while (mu > tolerance / 10 && error(mu) <= kBarrierTol * mu)
      mu = std::max(tolerance / 10, std::min(kMuFactor * mu, std::pow(mu, kMuPower)));
    const double tau = std::max(kTauMin, 1 - mu);

    // the condensed Newton system
    mu_h = w.cwiseProduct(scale);
    nlp.hessian(h.data(), 1.0, mu_h.data(), hess_lower.data());
    for (int r = 0, k = 0; r < n; ++r) {
      for (int c = 0; c <= r; ++c, ++k) hess(r, c) = hess(c, r) = hess_lower[static_cast<size_t>(k)] * d[r] * d[c];
    }
    const Vec sigma = zu.cwiseQuotient(su) + zl.cwiseQuotient(sl);
    // H + Jᵀ Σ J: a rank update of the lower triangle from the rows of Σ^½ J (kept: a fresh
    // m x n temporary each iteration costs page faults)
    scaled_jac = sigma.cwiseSqrt().asDiagonal() * jac;
    Eigen::MatrixXd kkt = hess;
    kkt.selfadjointView<Eigen::Lower>().rankUpdate(scaled_jac.transpose());
    kkt.diagonal() += zh.cwiseQuotient(sh);
    kkt.triangularView<Eigen::StrictlyUpper>() = kkt.transpose();
    const Vec rhs = -(grad + jac.transpose() * (mu * su.cwiseInverse() - mu * sl.cwiseInverse()) -
                      mu * sh.cwiseInverse());
    Eigen::LLT<Eigen::MatrixXd> llt(kkt);
    double delta = 0;
    while (llt.info() != Eigen::Success) {
      delta = delta == 0 ? (delta_last == 0 ? 1e-4 : std::max(1e-20, delta_last / 3))
                         : delta * (delta_last == 0 ? 100 : 8);
      if (delta > 1e40) break;
      Eigen::MatrixXd shifted = kkt;
      shifted.diagonal().array() += delta;
      llt.compute(shifted);
    }
    if (llt.info() != Eigen::Success) {
      out.status = "no positive definite Newton system";
      break;
    }
    if (delta > 0) delta_last = delta;
    const Vec dx = llt.solve(rhs);
    const Vec dsu = -jac * dx, dsl = jac * dx;
    const Vec dzu = mu * su.cwiseInverse() - zu - zu.cwiseQuotient(su).cwiseProduct(dsu);
    const Vec dzl = mu * sl.cwiseInverse() - zl - zl.cwiseQuotient(sl).cwiseProduct(dsl);
    const Vec dzh = mu * sh.cwiseInverse() - zh - zh.cwiseQuotient(sh).cwiseProduct(dx);
    double alpha = std::min({to_boundary(su, dsu, tau), to_boundary(sl, dsl, tau), to_boundary(sh, dx, tau)});
    const double alpha_z = std::min({to_boundary(zu, dzu, tau), to_boundary(zl, dzl, tau), to_boundary(zh, dzh, tau)});

    // backtracking on the barrier function; a step at rounding level is taken as it is
    const auto barrier = [&](double fx, const Vec& a, const Vec& b, const Vec& c) {
      return fx - mu * (a.array().log().sum() + b.array().log().sum() + c.array().log().sum());
    };
    const double phi = barrier(f, su, sl, sh), slope = -rhs.dot(dx);
    const bool tiny = dx.lpNorm<Eigen::Infinity>() <= 1e-14 * (1 + x.lpNorm<Eigen::Infinity>());
    bool accepted = false;
    Vec xt, sut, slt, sht;
    double ft = 0;
    for (int ls = 0; ls < kMaxBacktracks && !accepted; ++ls) {
      xt = x + alpha * dx;
      accepted = evaluate(xt, ft, sut, slt, sht) &&
                 (tiny || barrier(ft, sut, slt, sht) <= phi + kArmijo * alpha * slope + 1e-14 * std::abs(phi));
      if (!accepted) alpha *= 0.5;
    }
    if (!accepted) {
      out.status = "line search failed";
      break;
    }
    x = xt;
    f = ft;
    su = sut;
    sl = slt;
    sh = sht;
    zu += alpha_z * dzu;
    zl += alpha_z * dzl;
    zh += alpha_z * dzh;
    // each z kept near its central value mu / s
    const auto clamp = [&](Vec& z, const Vec& sv) {
      for (Eigen::Index i = 0; i < z.size(); ++i)
        z[i] = std::clamp(z[i], mu / (kKappaSigma * sv[i]), kKappaSigma * mu / sv[i]);
    };
    clamp(zu, su);
    clamp(zl, sl);
    clamp(zh, sh);
    out.iterations = it + 1;
  }
  out.h.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) out.h[static_cast<size_t>(i)] = d[i] * x[i];
  return out;
}

}  // namespace

LiftedSolution solve_reduced(const LiftedProblem& p, const std::vector<double>& h_start, double tolerance,
                             int max_iterations) {
  try {
    return interior_point(p, h_start, tolerance, max_iterations);
  } catch (const std::runtime_error& e) {  // a singular spline system: the caller falls back
    LiftedSolution out;
    out.status = e.what();
    out.h = h_start;
    return out;
  }
}

}  // namespace trajsim::planners::detail
