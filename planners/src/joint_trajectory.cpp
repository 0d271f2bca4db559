#include "trajsim/planners/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "trajsim/planners/scurve.hpp"
#include "trajsim/planners/trapezoidal.hpp"

namespace trajsim::planners {

JointTrajectory::JointTrajectory(std::vector<Profile> axes) : axes_(std::move(axes)) {
  if (axes_.empty()) throw std::logic_error("JointTrajectory: no axes");
  set_duration();
}

void JointTrajectory::clear() {
  axes_.clear();
  duration_ = 0;
}

void JointTrajectory::set_duration() {
  duration_ = 0;
  for (const Profile& p : axes_) duration_ = std::max(duration_, p.duration());
  for (const Profile& p : axes_) {
    if (std::abs(p.duration() - duration_) > 1e-9 * std::max(1.0, duration_)) {
      throw std::logic_error("JointTrajectory: axes of different durations");
    }
  }
}

std::vector<State> JointTrajectory::at(double t) const {
  std::vector<State> out;
  at(t, out);
  return out;
}

Result<JointTrajectory> plan_synchronized(Family f, const std::vector<AxisRequest>& axes,
                                          std::optional<double> duration) {
  JointTrajectory out;
  if (auto e = plan_synchronized_into(f, axes, out, duration)) return *e;
  return out;
}

namespace {

// every family: the common duration, then each axis planned to it (each request checked
// twice; the errors name the axis)
Result<JointTrajectory> plan_synchronized_general(Family f, const std::vector<AxisRequest>& axes,
                                                  std::optional<double> duration) {
  auto axis_error = [](size_t i, const Error& e) { return in_context("axis " + std::to_string(i), e); };

  // the common duration: given, or the earliest one every axis can take from the slowest
  // axis' minimum on (trapezoid and S-curve from a moving start cannot take every longer one)
  double T = 0;
  if (duration) {
    T = *duration;
  } else {
    std::vector<DurationSet> sets;
    for (size_t i = 0; i < axes.size(); ++i) {
      AxisRequest r = axes[i];
      r.duration.reset();
      if (f == Family::trapezoidal || f == Family::scurve) {
        auto d = f == Family::trapezoidal ? trapezoidal_durations(r) : scurve_durations(r);
        if (!d) return axis_error(i, d.error());
        sets.push_back(*d);
        T = std::max(T, d->t_min);
      } else {
        auto t = min_duration(f, r);
        if (!t) return axis_error(i, t.error());
        T = std::max(T, *t);
      }
    }
    T = earliest_common_duration(sets, T);
  }

  // refit every axis to it
  std::vector<Profile> profiles;
  profiles.reserve(axes.size());
  for (size_t i = 0; i < axes.size(); ++i) {
    // a duration of zero (every axis standing still) is each family's own optimum
    AxisRequest r = axes[i];
    r.duration = T > 0 ? std::optional<double>(T) : std::nullopt;
    auto p = plan(f, r);
    if (!p) return axis_error(i, p.error());
    profiles.push_back(std::move(p).value());
  }
  return JointTrajectory(std::move(profiles));
}

}  // namespace

std::optional<Error> plan_synchronized_into(Family f, const std::vector<AxisRequest>& axes, JointTrajectory& out,
                                            std::optional<double> duration) {
  if (axes.empty()) {
    out.clear();
    return Error{"axes: at least one axis is required"};
  }
  // the S-curve and the trapezoid in one pass, into out's profiles; an invalid request takes
  // the general path, for its error
  if ((f == Family::scurve && plan_scurve_synchronized(axes, duration, out.axes_)) ||
      (f == Family::trapezoidal && plan_trapezoidal_synchronized(axes, duration, out.axes_))) {
    out.set_duration();
    return std::nullopt;
  }
  auto t = plan_synchronized_general(f, axes, duration);
  if (!t) {
    out.clear();
    return t.error();
  }
  out = std::move(*t);
  return std::nullopt;
}

}  // namespace trajsim::planners
