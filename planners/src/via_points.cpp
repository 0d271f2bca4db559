#include "trajsim/planners/via_points.hpp"

#include <cmath>
#include <string>

namespace trajsim::planners {
namespace {

std::string point_name(size_t k) { return "via point " + std::to_string(k); }

// plan_scurve_via: via velocities and accelerations up to this fraction of the limit are zero
constexpr double kQuietFraction = 1e-9;

// velocities at the knots of a clamped cubic spline: the tridiagonal system
//   h_k v_{k-1} + 2 (h_{k-1} + h_k) v_k + h_{k-1} v_{k+1}
//     = 3 [h_{k-1} (q_{k+1} - q_k) / h_k + h_k (q_k - q_{k-1}) / h_{k-1}]
// (acceleration continuity at knot k), solved by the Thomas algorithm.
std::vector<double> knot_velocities(const std::vector<double>& t, const std::vector<double>& q, double v0, double vf) {
  const size_t n = t.size();
  std::vector<double> v(n, 0.0);
  v[0] = v0;
  v[n - 1] = vf;
  if (n == 2) return v;
  const size_t m = n - 2;  // unknowns v_1..v_{n-2}
  std::vector<double> lower(m), diag(m), upper(m), rhs(m);
  for (size_t k = 1; k + 1 < n; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    const size_t r = k - 1;
    lower[r] = h1;
    diag[r] = 2 * (h0 + h1);
    upper[r] = h0;
    rhs[r] = 3 * (h0 * (q[k + 1] - q[k]) / h1 + h1 * (q[k] - q[k - 1]) / h0);
  }
  rhs[0] -= lower[0] * v0;
  rhs[m - 1] -= upper[m - 1] * vf;
  // forward sweep, back substitution (diagonally dominant: stable without pivoting)
  for (size_t r = 1; r < m; ++r) {
    const double w = lower[r] / diag[r - 1];
    diag[r] -= w * upper[r - 1];
    rhs[r] -= w * rhs[r - 1];
  }
  v[m] = rhs[m - 1] / diag[m - 1];
  for (size_t r = m - 1; r-- > 0;) v[r + 1] = (rhs[r] - upper[r] * v[r + 2]) / diag[r];
  return v;
}

// the cubic Hermite segment from (q0, v0) to (q1, v1) over h
Segment hermite(double start, double h, double q0, double v0, double q1, double v1) {
  Segment s;
  s.name = "spline";
  s.start = start;
  s.duration = h;
  const double dq = q1 - q0;
  s.c[0] = q0;
  s.c[1] = v0;
  s.c[2] = (3 * dq / h - 2 * v0 - v1) / h;
  s.c[3] = (v0 + v1 - 2 * dq / h) / (h * h);
  return s;
}

}  // namespace

std::optional<Error> check_via_points(const ViaPoints& via) {
  const size_t n = via.times.size();
  if (n < 2) return Error{"times: at least two via points (start and end) are required"};
  if (n > kMaxViaPoints) {
    return Error{"points: " + std::to_string(n) + " via points; a plan takes at most " + std::to_string(kMaxViaPoints)};
  }
  if (via.points.size() != n) {
    return Error{"points: " + std::to_string(via.points.size()) + " via points for " + std::to_string(n) + " times"};
  }
  if (via.times[0] != 0) return invalid("times[0]", via.times[0], "the first via point is at t = 0");
  const size_t joints = via.points[0].size();
  if (joints == 0) return Error{"points: via points have no joints"};
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(via.times[k]))
      return invalid("times[" + std::to_string(k) + "]", via.times[k], "must be finite");
    if (k > 0 && !(via.times[k] > via.times[k - 1])) {
      return invalid("times[" + std::to_string(k) + "]", via.times[k], "times must increase strictly");
    }
    if (via.points[k].size() != joints) {
      return Error{point_name(k) + ": " + std::to_string(via.points[k].size()) + " joints, expected " +
                   std::to_string(joints)};
    }
    for (size_t i = 0; i < joints; ++i) {
      if (!std::isfinite(via.points[k][i])) {
        return invalid(point_name(k) + " joint " + std::to_string(i), via.points[k][i], "must be finite");
      }
    }
  }
  return std::nullopt;
}

Result<JointTrajectory> plan_cubic_spline(const ViaPoints& via, std::vector<double> v0, std::vector<double> vf) {
  if (auto e = check_via_points(via)) return *e;
  const size_t n = via.times.size(), joints = via.points[0].size();
  if (v0.empty()) v0.assign(joints, 0.0);
  if (vf.empty()) vf.assign(joints, 0.0);
  if (v0.size() != joints || vf.size() != joints) {
    return Error{"v0/vf: one end velocity per joint (" + std::to_string(joints) + ") is required"};
  }
  std::vector<Profile> axes;
  for (size_t i = 0; i < joints; ++i) {
    if (!std::isfinite(v0[i])) return invalid("v0 joint " + std::to_string(i), v0[i], "must be finite");
    if (!std::isfinite(vf[i])) return invalid("vf joint " + std::to_string(i), vf[i], "must be finite");
    std::vector<double> q(n);
    for (size_t k = 0; k < n; ++k) q[k] = via.points[k][i];
    const auto v = knot_velocities(via.times, q, v0[i], vf[i]);
    std::vector<Segment> segs;
    for (size_t k = 0; k + 1 < n; ++k) {
      segs.push_back(hermite(via.times[k], via.times[k + 1] - via.times[k], q[k], v[k], q[k + 1], v[k + 1]));
    }
    axes.emplace_back(std::move(segs), vf[i] == 0 ? AfterEnd::rest : AfterEnd::frozen);
  }
  return JointTrajectory(std::move(axes));
}

Result<JointTrajectory> plan_samples(const Samples& samples) {
  const ViaPoints via{samples.times, samples.states.q};
  if (auto e = check_via_points(via)) return *e;
  const auto& st = samples.states;
  const size_t n = via.times.size(), joints = via.points[0].size();
  const bool with_v = !st.v.empty(), with_a = !st.a.empty();
  if (with_a && !with_v) return Error{"accelerations: given without velocities (give both, or velocities alone)"};
  if (!with_v) return plan_cubic_spline(via);
  for (const auto* rows : {&st.v, &st.a}) {
    if (rows->empty()) continue;
    const char* what = rows == &st.v ? "velocities" : "accelerations";
    if (rows->size() != n) {
      return Error{std::string(what) + ": " + std::to_string(rows->size()) + " samples for " + std::to_string(n) +
                   " positions"};
    }
    for (size_t k = 0; k < n; ++k) {
      if ((*rows)[k].size() != joints) {
        return Error{std::string(what) + ": sample " + std::to_string(k) + ": " + std::to_string((*rows)[k].size()) +
                     " joints, expected " + std::to_string(joints)};
      }
      for (size_t i = 0; i < joints; ++i) {
        if (!std::isfinite((*rows)[k][i])) {
          return invalid(std::string(what) + ": sample " + std::to_string(k) + " joint " + std::to_string(i),
                         (*rows)[k][i], "must be finite");
        }
      }
    }
  }
  std::vector<Profile> axes;
  for (size_t i = 0; i < joints; ++i) {
    std::vector<Segment> segs;
    for (size_t k = 0; k + 1 < n; ++k) {
      const double t0 = via.times[k], h = via.times[k + 1] - t0;
      const double p0 = st.q[k][i], p1 = st.q[k + 1][i], v0 = st.v[k][i], v1 = st.v[k + 1][i];
      Segment s = hermite(t0, h, p0, v0, p1, v1);
      if (with_a) {
        // the quintic with p, v, a at 0 and h: c0..c2 from the start, c3..c5 from the end's three
        // conditions (the standard quintic Hermite basis, solved in closed form)
        const double a0 = st.a[k][i], a1 = st.a[k + 1][i], dp = p1 - p0;
        s.c[2] = a0 / 2;
        s.c[3] = (20 * dp - (8 * v1 + 12 * v0) * h - (3 * a0 - a1) * h * h) / (2 * h * h * h);
        s.c[4] = (-30 * dp + (14 * v1 + 16 * v0) * h + (3 * a0 - 2 * a1) * h * h) / (2 * h * h * h * h);
        s.c[5] = (12 * dp - 6 * (v1 + v0) * h + (a1 - a0) * h * h) / (2 * h * h * h * h * h);
      }
      s.name = "samples";
      segs.push_back(s);
    }
    const bool at_rest = st.v.back()[i] == 0 && (!with_a || st.a.back()[i] == 0);
    axes.emplace_back(std::move(segs), at_rest ? AfterEnd::rest : AfterEnd::frozen);
  }
  return JointTrajectory(std::move(axes));
}

Result<JointTrajectory> plan_lspb(const ViaPoints& via, std::vector<double> blends) {
  if (auto e = check_via_points(via)) return *e;
  const size_t n = via.times.size(), joints = via.points[0].size();
  const auto& t = via.times;
  if (blends.size() == 1) blends.assign(n, blends[0]);
  if (blends.size() != n) {
    return Error{"blends: one blend time, or one per via point (" + std::to_string(n) + "), is required"};
  }
  for (size_t k = 0; k < n; ++k) {
    if (!(std::isfinite(blends[k]) && blends[k] > 0)) {
      return invalid("blends[" + std::to_string(k) + "]", blends[k], "must be a positive finite number");
    }
  }
  // blends must not overlap: the end blends lie inside the first and last intervals
  for (size_t k = 0; k + 1 < n; ++k) {
    const double need = (k == 0 ? blends[0] : blends[k] / 2) + (k + 2 == n ? blends[k + 1] : blends[k + 1] / 2);
    if (need > t[k + 1] - t[k]) {
      return invalid("blends[" + std::to_string(k + 1) + "]", blends[k + 1],
                     "the blends around " + point_name(k) + " and " + point_name(k + 1) + " overlap (they need " +
                         format_number(need) + " s of the " + format_number(t[k + 1] - t[k]) + " s between them)");
    }
  }

  std::vector<Profile> axes;
  for (size_t i = 0; i < joints; ++i) {
    std::vector<double> q(n);
    for (size_t k = 0; k < n; ++k) q[k] = via.points[k][i];
    // linear-segment velocities: interior lines pass through both via points; the first
    // line passes through q1 at t1 after the rest-start blend (likewise the last)
    std::vector<double> vel(n - 1);
    for (size_t k = 0; k + 1 < n; ++k) {
      double span = t[k + 1] - t[k];
      if (k == 0) span -= blends[0] / 2;
      if (k + 2 == n) span -= blends[n - 1] / 2;
      vel[k] = (q[k + 1] - q[k]) / span;
    }
    // phases: blend at each via point, linear between; the state is propagated exactly
    std::vector<Segment> segs;
    State s{q[0], 0, 0, 0};
    double now = 0;
    auto push = [&](const char* name, double length, double accel) {
      s.a = accel;
      segs.push_back(Segment::from_state(name, now, length, s));
      s.q += s.v * length + 0.5 * accel * length * length;
      s.v += accel * length;
      now += length;
    };
    for (size_t k = 0; k < n; ++k) {
      const double v_in = k == 0 ? 0 : vel[k - 1], v_out = k + 1 == n ? 0 : vel[k];
      push("blend", blends[k], (v_out - v_in) / blends[k]);
      s.v = v_out;  // exact velocity after the blend
      if (k + 1 < n) {
        const double end = t[k + 1] - (k + 2 == n ? blends[k + 1] : blends[k + 1] / 2);
        push("linear", end - now, 0);
      }
    }
    axes.emplace_back(std::move(segs), AfterEnd::rest);  // LSPB ends at rest
  }
  return JointTrajectory(std::move(axes));
}

ViaStates via_states(const JointTrajectory& traj, const std::vector<double>& times) {
  ViaStates out;
  std::vector<State> at;
  for (double t : times) {
    traj.at(t, at);
    auto &q = out.q.emplace_back(), &v = out.v.emplace_back(), &a = out.a.emplace_back();
    // a zero evaluated by rounding (e.g. 3e-16 rad/s at a spline's resting end) is written as
    // 0: requests take 0 or magnitudes from 1e-15 on (request.hpp)
    auto flushed = [](double x) { return std::abs(x) < 1e-15 ? 0.0 : x; };
    for (const State& s : at) {
      q.push_back(flushed(s.q));
      v.push_back(flushed(s.v));
      a.push_back(flushed(s.a));
    }
  }
  return out;
}

Result<JointTrajectory> plan_scurve_via(const ViaStates& via, const std::vector<Limits>& limits,
                                        std::vector<double>* times) {
  const size_t n = via.q.size();
  if (n < 2) return Error{"via points: " + std::to_string(n) + " given, at least 2 needed"};
  if (n > kMaxViaPoints) {
    return Error{"via points: " + std::to_string(n) + " given, a plan takes at most " + std::to_string(kMaxViaPoints)};
  }
  const size_t joints = limits.size();
  if (via.v.size() != n || via.a.size() != n) return Error{"via states: one velocity and acceleration row per point"};
  for (size_t k = 0; k < n; ++k) {
    if (via.q[k].size() != joints || via.v[k].size() != joints || via.a[k].size() != joints) {
      return Error{point_name(k) + ": " + std::to_string(via.q[k].size()) + " joints, the limits have " +
                   std::to_string(joints)};
    }
  }
  std::vector<std::vector<Segment>> axes(joints);
  std::vector<AxisRequest> requests(joints);
  double start = 0;
  std::vector<double> at = {0.0};
  for (size_t k = 0; k + 1 < n; ++k) {
    for (size_t i = 0; i < joints; ++i) {
      AxisRequest& r = requests[i];
      // a velocity or acceleration of at most 1e-9 times its limit is the rounding noise of a
      // joint at rest (the Omega's wrists carry 1e-11 rad/s from the optimizer) and is taken as 0:
      // such states are below what the fits resolve (scurve_general.hpp)
      auto quiet = [](double x, const std::optional<double>& limit) {
        return limit && std::abs(x) <= kQuietFraction * *limit ? 0.0 : x;
      };
      r.q0 = via.q[k][i];
      r.v0 = quiet(via.v[k][i], limits[i].vmax);
      r.a0 = quiet(via.a[k][i], limits[i].amax);
      r.qf = via.q[k + 1][i];
      r.vf = quiet(via.v[k + 1][i], limits[i].vmax);
      r.af = quiet(via.a[k + 1][i], limits[i].amax);
      r.limits = limits[i];
    }
    auto segment = plan_synchronized(Family::scurve, requests);
    if (!segment) {
      return Error{"segment " + std::to_string(k) + " (" + point_name(k) + " to " + std::to_string(k + 1) +
                   "): " + segment.error().message};
    }
    for (size_t i = 0; i < joints; ++i) {
      for (Segment seg : segment->axis(i).segments()) {
        seg.start += start;
        axes[i].push_back(seg);
      }
    }
    start += segment->duration();
    at.push_back(start);
  }
  std::vector<Profile> profiles;
  for (auto& segs : axes) profiles.emplace_back(std::move(segs));
  if (times != nullptr) *times = std::move(at);
  return JointTrajectory(std::move(profiles));
}

}  // namespace trajsim::planners
