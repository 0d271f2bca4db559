// JointTrajectory: one profile per joint, all sharing one duration.
#pragma once

#include <optional>
#include <vector>

#include "trajsim/planners/planner.hpp"
#include "trajsim/planners/profile.hpp"

namespace trajsim::planners {

/// Time-synchronized multi-axis trajectory: every axis starts at 0 and arrives
/// at duration(). Outside [0, duration()] each axis holds its boundary state.
class JointTrajectory {
 public:
  /// No axes, duration 0: a trajectory to plan into (plan_synchronized_into).
  JointTrajectory() = default;
  /// Takes profiles of equal duration (to 1e-9 relative); anything else is a programmer error.
  explicit JointTrajectory(std::vector<Profile> axes);

  double duration() const { return duration_; }
  size_t size() const { return axes_.size(); }
  const Profile& axis(size_t i) const { return axes_.at(i); }
  const std::vector<Profile>& axes() const { return axes_; }

  /// The state of every axis at time t [s], written into out (resized to size()). Inline,
  /// with Profile::at: the sampling loop of every run and of a caller's controller.
  void at(double t, std::vector<State>& out) const {
    const size_t n = axes_.size();
    if (out.size() != n) out.resize(n);
    State* o = out.data();
    for (const Profile& p : axes_) *o++ = p.at(t);
  }
  std::vector<State> at(double t) const;

 private:
  friend std::optional<Error> plan_synchronized_into(Family f, const std::vector<AxisRequest>& axes,
                                                     JointTrajectory& out, std::optional<double> duration);
  // duration_ from axes_, with the constructor's check of equal durations
  void set_duration();
  // no axes, duration 0 (a plan into it that failed)
  void clear();

  std::vector<Profile> axes_;
  double duration_ = 0;
};

/// Plans every axis with one family so that all arrive together. With
/// `duration` set, all axes are fitted to it; otherwise the duration is the
/// earliest one every axis can take from the slowest axis' minimum on (an axis
/// starting in motion may have blocked intervals: trapezoidal_durations,
/// scurve_durations) and every other axis is refitted to it within its own limits
/// (the requests' own `duration` fields are ignored). Errors name the axis.
Result<JointTrajectory> plan_synchronized(Family f, const std::vector<AxisRequest>& axes,
                                          std::optional<double> duration = std::nullopt);

/// plan_synchronized written into `out`, the way a controller replans every cycle: the
/// S-curve and the trapezoid reuse out's storage (no allocation once it has held as many
/// axes and phases; the other families build anew). The error, or nothing; on an error
/// `out` is left without axes (nothing half-written).
std::optional<Error> plan_synchronized_into(Family f, const std::vector<AxisRequest>& axes, JointTrajectory& out,
                                            std::optional<double> duration = std::nullopt);

}  // namespace trajsim::planners
