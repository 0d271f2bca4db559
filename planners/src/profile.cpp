#include "trajsim/planners/profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trajsim::planners {
namespace {

// coefficients of the order-th derivative of sum c[k] tau^k
std::array<double, kMaxDegree + 1> derivative(const std::array<double, kMaxDegree + 1>& c, int order) {
  std::array<double, kMaxDegree + 1> d{};
  for (int k = order; k <= kMaxDegree; ++k) {
    double f = 1;
    for (int m = 0; m < order; ++m) f *= k - m;
    d[k - order] = f * c[k];
  }
  return d;
}

double horner(const double* c, int degree, double x) {
  double r = 0;
  for (int k = degree; k >= 0; --k) r = r * x + c[k];
  return r;
}

int degree_of(const std::array<double, kMaxDegree + 1>& c) {
  int n = kMaxDegree;
  while (n > 0 && c[n] == 0) --n;
  return n;
}

// up to kMaxDegree roots, without heap allocation (peaks are on the planning path)
struct Roots {
  std::array<double, kMaxDegree + 2> x{};
  int n = 0;
  void push(double r) { x[n++] = r; }
};

// real roots of the polynomial p (ascending coefficients, given degree) in [lo, hi]:
// the roots of p' split [lo, hi] into monotone pieces, each holding at most one root,
// found by bisection. Exact up to rounding, no complex arithmetic.
void roots_in(const std::array<double, kMaxDegree + 1>& p, int degree, double lo, double hi, Roots& out) {
  if (degree <= 0) return;
  if (degree == 1) {
    const double r = -p[0] / p[1];
    if (r >= lo && r <= hi) out.push(r);
    return;
  }
  Roots knots;
  knots.push(lo);
  roots_in(derivative(p, 1), degree - 1, lo, hi, knots);
  knots.push(hi);
  std::sort(knots.x.begin(), knots.x.begin() + knots.n);
  for (int i = 0; i + 1 < knots.n; ++i) {
    double a = knots.x[i], b = knots.x[i + 1];
    double fa = horner(p.data(), degree, a), fb = horner(p.data(), degree, b);
    if (fa == 0) {
      out.push(a);
      continue;
    }
    if (fa * fb > 0) continue;
    // bisection until the bracket cannot shrink any further
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (a + b);
      if (m <= a || m >= b) break;
      const double fm = horner(p.data(), degree, m);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    out.push(0.5 * (a + b));
  }
}

}  // namespace

State Segment::eval_general(double tau) const {
  State s;
  // q, q', q'', q''' by Horner on the coefficients scaled by the power rule
  double q = 0, v = 0, a = 0, j = 0;
  for (int k = kMaxDegree; k >= 0; --k) {
    q = q * tau + c[k];
    if (k >= 1) v = v * tau + k * c[k];
    if (k >= 2) a = a * tau + k * (k - 1) * c[k];
    if (k >= 3) j = j * tau + k * (k - 1) * (k - 2) * c[k];
  }
  s.q = q;
  s.v = v;
  s.a = a;
  s.j = j;
  return s;
}

Segment Segment::from_state(const char* name, double start, double duration, const State& s) {
  Segment seg;
  seg.name = name;
  seg.start = start;
  seg.duration = duration;
  seg.c[0] = s.q;
  seg.c[1] = s.v;
  seg.c[2] = s.a / 2;
  seg.c[3] = s.j / 6;
  return seg;
}

void Profile::throw_no_segments() { throw std::logic_error("Profile: no segments"); }

Profile::Profile(std::vector<Segment> segments, AfterEnd after, CubicSegments)
    : segments_(std::move(segments)), after_(after), cubic_(true) {
  if (segments_.empty()) throw_no_segments();
  duration_ = segments_.back().start + segments_.back().duration;
}

Profile::Profile(std::vector<Segment> segments, AfterEnd after) : Profile(std::move(segments), after, CubicSegments{}) {
  // not taken on trust: looked for
  cubic_ = std::all_of(segments_.begin(), segments_.end(),
                       [](const Segment& s) { return s.c[4] == 0 && s.c[5] == 0 && s.c[6] == 0 && s.c[7] == 0; });
}

State Profile::start_state() const {
  State s = segments_.front().eval(0);
  s.j = 0;
  return s;
}

State Profile::end_state() const {
  const Segment& last = segments_.back();
  State s = last.eval(last.duration);
  s.j = 0;
  if (after_ == AfterEnd::rest) s.v = s.a = 0;
  return s;
}

double segment_peak(const Segment& s, int order) {
  if (order < 1 || order > 3) throw std::logic_error("segment_peak: order must be 1..3");
  // work in normalized time x = tau / duration on [0, 1] for conditioning
  std::array<double, kMaxDegree + 1> c = s.c;
  double scale = 1;
  for (int k = 0; k <= kMaxDegree; ++k) {
    c[k] *= scale;
    scale *= s.duration;
  }
  const auto p = derivative(c, order);  // d^order q / dx^order
  const int deg = degree_of(p);
  Roots candidates;
  candidates.push(0.0);
  candidates.push(1.0);
  if (s.duration > 0) roots_in(derivative(p, 1), deg - 1, 0.0, 1.0, candidates);
  double peak = 0;
  for (int i = 0; i < candidates.n; ++i) peak = std::max(peak, std::abs(horner(p.data(), deg, candidates.x[i])));
  // back from d/dx to d/dtau: divide by duration^order
  if (s.duration > 0) {
    peak /= std::pow(s.duration, order);
  } else {
    peak = std::abs(derivative(s.c, order)[0]);
  }
  return peak;
}

Peaks Profile::peaks() const {
  Peaks p;
  for (const Segment& s : segments_) {
    // a zero-length phase is never applied (its jerk least of all)
    if (s.duration == 0 && duration_ > 0) continue;
    p.velocity = std::max(p.velocity, segment_peak(s, 1));
    p.acceleration = std::max(p.acceleration, segment_peak(s, 2));
    p.jerk = std::max(p.jerk, segment_peak(s, 3));
  }
  return p;
}

}  // namespace trajsim::planners
