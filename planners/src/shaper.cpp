// Input shapers (the math is in shaper.hpp): the designs, convolution, the residual V(w, zeta)
// and the exact convolution of a piecewise-polynomial profile with the impulses.
#include "trajsim/planners/shaper.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace trajsim::planners {
namespace {

constexpr double pi = std::numbers::pi;

// impulses closer than this fraction of the shaper's length are one (convolving ZV with ZV
// puts two at T_d/2), and so are segment boundaries of the shaped profile
constexpr double kMergeFraction = 1e-12;

// binomial coefficients C(n, k) for n <= kMaxDegree
double binomial(int n, int k) {
  double c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// the coefficients of q(u + d) from those of q(tau): sum_k c_k (u + d)^k
std::array<double, kMaxDegree + 1> shifted(const std::array<double, kMaxDegree + 1>& c, double d) {
  std::array<double, kMaxDegree + 1> out{};
  for (int k = 0; k <= kMaxDegree; ++k) {
    if (c[k] == 0) continue;
    double dp = 1;  // d^(k - m), m from k down
    for (int m = k; m >= 0; --m) {
      out[m] += c[k] * binomial(k, m) * dp;
      dp *= d;
    }
  }
  return out;
}

Shaper normalized(std::vector<Impulse> imp) {
  double sum = 0;
  for (const auto& i : imp) sum += i.amplitude;
  for (auto& i : imp) i.amplitude /= sum;
  return Shaper{std::move(imp)};
}

}  // namespace

const char* shaper_name(ShaperType type) {
  switch (type) {
    case ShaperType::zv: return "zv";
    case ShaperType::zvd: return "zvd";
    case ShaperType::zvdd: return "zvdd";
    case ShaperType::mzv: return "mzv";
    case ShaperType::ei: return "ei";
    case ShaperType::two_hump_ei: return "2hump_ei";
  }
  return "?";
}

std::optional<ShaperType> shaper_from_name(std::string_view name) {
  for (ShaperType t : kShaperTypes) {
    if (name == shaper_name(t)) return t;
  }
  return std::nullopt;
}

std::string shaper_names(std::string_view separator) {
  std::string s;
  for (ShaperType t : kShaperTypes) {
    if (!s.empty()) s += separator;
    s += shaper_name(t);
  }
  return s;
}

Result<Shaper> design_shaper(ShaperType type, double frequency_hz, double zeta) {
  if (!std::isfinite(frequency_hz) || frequency_hz <= 0) {
    return invalid("frequency_hz", frequency_hz, "must be a finite frequency > 0 [Hz]");
  }
  if (!std::isfinite(zeta) || zeta < 0 || zeta >= 1) {
    return invalid("damping_ratio", zeta, "must be in [0, 1) (a vibrating mode)");
  }
  const double root = std::sqrt(1 - zeta * zeta);
  const double td = 1 / (frequency_hz * root);   // damped period [s]
  const double K = std::exp(-zeta * pi / root);  // decay over td / 2
  switch (type) {
    case ShaperType::zv: return normalized({{1, 0}, {K, td / 2}});
    case ShaperType::zvd: return normalized({{1, 0}, {2 * K, td / 2}, {K * K, td}});
    case ShaperType::zvdd: return normalized({{1, 0}, {3 * K, td / 2}, {3 * K * K, td}, {K * K * K, 1.5 * td}});
    case ShaperType::mzv: {
      const double a = 1 - 1 / std::sqrt(2.0), b = std::sqrt(2.0) - 1, k = std::pow(K, 0.75);
      return normalized({{a, 0}, {b * k, 0.375 * td}, {a * k * k, 0.75 * td}});
    }
    case ShaperType::ei: {
      const double v = kEiTolerance;
      return normalized({{(1 + v) / 4, 0}, {(1 - v) / 2 * K, td / 2}, {(1 + v) / 4 * K * K, td}});
    }
    case ShaperType::two_hump_ei: {
      const double v2 = kEiTolerance * kEiTolerance;
      const double x = std::cbrt(v2 * (std::sqrt(1 - v2) + 1));
      const double a1 = (3 * x * x + 2 * x + 3 * v2) / (16 * x), a2 = 0.5 - a1;
      return normalized({{a1, 0}, {a2 * K, td / 2}, {a2 * K * K, td}, {a1 * K * K * K, 1.5 * td}});
    }
  }
  return Error{"design_shaper: unknown shaper type"};
}

Shaper convolve(const Shaper& a, const Shaper& b) {
  std::vector<Impulse> all;
  for (const auto& x : a.impulses) {
    for (const auto& y : b.impulses) all.push_back({x.amplitude * y.amplitude, x.time + y.time});
  }
  std::sort(all.begin(), all.end(), [](const Impulse& p, const Impulse& q) { return p.time < q.time; });
  const double tol = kMergeFraction * std::max(1.0, a.duration() + b.duration());
  std::vector<Impulse> merged;
  for (const auto& i : all) {
    if (!merged.empty() && i.time - merged.back().time <= tol) {
      merged.back().amplitude += i.amplitude;
    } else {
      merged.push_back(i);
    }
  }
  return Shaper{std::move(merged)};
}

double shaper_residual(const Shaper& s, double frequency_hz, double zeta) {
  const double w = 2 * pi * frequency_hz, sigma = zeta * w, wd = w * std::sqrt(1 - zeta * zeta);
  const double t_last = s.duration();
  std::complex<double> sum = 0;
  // e^{-sigma t_last} e^{sigma t_i} folded into one exponent: no overflow for long shapers
  for (const auto& i : s.impulses)
    sum += i.amplitude * std::exp(std::complex<double>(sigma * (i.time - t_last), wd * i.time));
  return std::abs(sum);
}

Result<Profile> shape(const Profile& p, const Shaper& s) {
  if (s.impulses.empty()) return Error{"shaper: no impulses"};
  // at rest before and after: each copy holds q0 before its impulse and qf after its end
  // (an acceleration step at either end, the trapezoid's, is shifted like the rest)
  const State a = p.segments().front().eval(0), b = p.segments().back().eval(p.segments().back().duration);
  // zero up to the rounding of the family's own end conditions
  const double v_tol = 1e-9 * std::max(1.0, p.peaks().velocity);
  if (std::abs(a.v) > v_tol || std::abs(b.v) > v_tol) {
    return Error{"shaping needs a move that starts and ends at rest (start velocity " + format_number(a.v) +
                 ", end velocity " + format_number(b.v) + ")"};
  }
  const double T = p.duration();
  const auto& segs = p.segments();
  // the boundaries of every shifted copy's phases
  std::vector<double> cuts;
  for (const auto& i : s.impulses) {
    for (const auto& g : segs) cuts.push_back(i.time + g.start);
    cuts.push_back(i.time + T);
  }
  std::sort(cuts.begin(), cuts.end());
  const double end = T + s.duration(), tol = kMergeFraction * std::max(1.0, end);
  std::vector<double> at{0.0};
  for (double c : cuts) {
    if (c - at.back() > tol) at.push_back(c);
  }
  at.back() = end;  // the last cut is the end itself, up to the merge tolerance
  std::vector<Segment> out;
  out.reserve(at.size() - 1);
  for (std::size_t k = 0; k + 1 < at.size(); ++k) {
    Segment seg;
    seg.name = "shaped";
    seg.start = at[k];
    seg.duration = at[k + 1] - at[k];
    const double mid = 0.5 * (at[k] + at[k + 1]);
    for (const auto& i : s.impulses) {
      const double tau = mid - i.time;  // where in the profile this copy is, mid-segment
      if (tau <= 0) {
        seg.c[0] += i.amplitude * a.q;
      } else if (tau >= T) {
        seg.c[0] += i.amplitude * b.q;
      } else {
        // the copy's phase: the last one starting before tau
        auto it = std::upper_bound(segs.begin(), segs.end(), tau,
                                   [](double t, const Segment& g) { return t < g.start; });
        const Segment& g = *std::prev(it);
        const auto c = shifted(g.c, at[k] - i.time - g.start);
        for (int m = 0; m <= kMaxDegree; ++m) seg.c[m] += i.amplitude * c[m];
      }
    }
    out.push_back(seg);
  }
  return Profile(std::move(out), AfterEnd::rest);
}

Result<JointTrajectory> shape(const JointTrajectory& t, const Shaper& s) {
  std::vector<Profile> axes;
  axes.reserve(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    auto p = shape(t.axis(i), s);
    if (!p) return in_context("axis " + std::to_string(i), p.error());
    axes.push_back(std::move(p).value());
  }
  return JointTrajectory(std::move(axes));
}

}  // namespace trajsim::planners
