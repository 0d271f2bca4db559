// libFuzzer target: the time-optimal path parameterization (planners::plan_topp) on a cubic
// spline through arbitrary via points (1-3 joints, 2-6 points: repeated points, 1e-300 steps,
// huge coordinates) within arbitrary limits (any double: NaN, inf, denormals, 1e300), on 2-300
// grid intervals, either discretization, without torque limits. The plan may refuse (an
// Error), but what it returns must be right:
//   - the duration is finite and > 0, the grid's x = sd^2 finite and >= 0, x_0 = x_N = 0,
//     x_i within its controllable set, and t non-decreasing (an interval may be shorter than
//     the rounding of a long time);
//   - every sampled state is finite, and the end is the path's end (to rounding of the last
//     segment's terms: 1e-12 of sum |c_k| h^k, and 1e-9 of the scale; the path's own end may
//     miss the via point on an ill-conditioned spline, which is the spline's matter);
//   - at every grid point s_i (i < N) the motion keeps the limits at both ends of its interval
//     (the interpolation scheme constrains both; collocation the start): |q'| sd <= vmax and
//     |q' u + q'' x| <= amax, to 1e-6 relative.
// A violation aborts with the case printed, so libFuzzer keeps the input.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz_bytes.hpp"
#include "trajsim/planners/topp.hpp"
#include "trajsim/planners/via_points.hpp"

namespace {

using namespace trajsim::planners;

using trajsim::fuzz::Bytes;

[[noreturn]] void violated(const char* what, double got, double want) {
  std::fprintf(stderr, "plan_topp: %s: got %.17g want %.17g\n", what, got, want);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  const std::size_t joints = 1 + in.byte() % 3, points = 2 + in.byte() % 5;
  ViaPoints via;
  double t = 0;
  for (std::size_t k = 0; k < points; ++k) {
    via.times.push_back(t);
    t += in.number();
    std::vector<double> p(joints);
    for (auto& q : p) q = in.number();
    via.points.push_back(p);
  }
  ToppLimits lim;
  for (std::size_t j = 0; j < joints; ++j) {
    lim.vmax.push_back(in.number());
    lim.amax.push_back(in.number());
  }
  const std::size_t grid = 2 + in.byte() % 299;
  const auto scheme = in.byte() % 2 ? ToppDiscretization::collocation : ToppDiscretization::interpolation;
  auto path = plan_cubic_spline(via);
  if (!path) return 0;
  auto plan = plan_topp(*path, lim, {grid, scheme, nullptr});
  if (!plan) return 0;
  const auto& p = *plan;
  const double T = p.trajectory.duration();
  if (!(std::isfinite(T) && T > 0)) violated("duration", T, 1);
  if (p.x.front() != 0 || p.x.back() != 0) violated("x at the ends", std::max(p.x.front(), p.x.back()), 0);
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    if (!(std::isfinite(p.x[i]) && p.x[i] >= 0)) violated("x", p.x[i], 0);
    if (p.x[i] > p.upper[i] || p.x[i] < p.lower[i]) violated("x outside its controllable set", p.x[i], p.upper[i]);
    if (i > 0 && !(p.t[i] >= p.t[i - 1])) violated("t non-decreasing", p.t[i], p.t[i - 1]);
  }
  double scale = 0;
  for (const auto& pt : via.points)
    for (double q : pt) scale = std::max(scale, std::abs(q));
  for (int k = 0; k <= 64; ++k) {
    for (const State& s : p.trajectory.at(T * k / 64)) {
      if (!(std::isfinite(s.q) && std::isfinite(s.v) && std::isfinite(s.a))) violated("a sampled state", s.q, 0);
    }
  }
  const auto end = p.trajectory.at(T);
  for (std::size_t j = 0; j < joints; ++j) {
    const Segment& last = path->axis(j).segments().back();
    double terms = 0, h = 1;
    for (double c : last.c) {
      terms += std::abs(c) * h;
      h *= last.duration;
    }
    const double want = path_state(path->axis(j), path->duration()).q;
    if (std::abs(end[j].q - want) > 1e-12 * terms + 1e-9 * std::max(1.0, scale)) {
      violated("the end position", end[j].q, want);
    }
  }
  for (std::size_t i = 0; i + 1 < p.x.size(); ++i) {
    for (int side = 0; side < (scheme == ToppDiscretization::interpolation ? 2 : 1); ++side) {
      const double s = p.s[i + side], x = p.x[i + side];
      for (std::size_t j = 0; j < joints; ++j) {
        const State st = path_state(path->axis(j), s);
        const double v = std::abs(st.v) * std::sqrt(x), a = std::abs(st.v * p.u[i] + st.a * x);
        // the limits, to 1e-6 relative, and to rounding of the terms summed
        if (v > lim.vmax[j] * (1 + 1e-6)) violated("vmax at a grid point", v, lim.vmax[j]);
        const double terms = std::abs(st.v * p.u[i]) + std::abs(st.a * x);
        if (a > lim.amax[j] * (1 + 1e-6) + 1e-9 * terms) violated("amax at a grid point", a, lim.amax[j]);
      }
    }
  }
  return 0;
}
