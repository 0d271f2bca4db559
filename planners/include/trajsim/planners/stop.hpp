// Stopping a trajectory part-way: at a given time every axis brakes from its current state
// (q, v, a) to rest, time-optimally within its limits, and holds there.
//
// The brake of one axis is the time-optimal change of velocity to zero; its end position is
// free (a stop, not a move to a target). Two orders:
//   - jerk_limited: |j| <= jmax, |a| <= amax. With s the sign of the velocity the axis would
//     have if its acceleration were ramped to zero at once, v_s = v + a|a| / (2 jmax), the
//     brake is jerk -s jmax to a peak deceleration -s ap, a plateau there when ap reaches
//     amax, and jerk +s jmax back to a = 0. Without the plateau the velocity balance gives
//     ap^2 = a^2/2 + jmax v s (closed form, derived in stop.cpp). A start acceleration beyond
//     amax toward the brake is brought back to amax first (jerk +s jmax), then the plateau.
//     Every case is bang-bang in jerk with at most one switch of sign and a constraint arc:
//     Pontryagin's minimum principle for the double integrator (v, a) with bounded a.
//   - acceleration_limited: second order, as the trapezoid plans. The acceleration steps to
//     -sign(v) amax at once (an unbounded jerk) and the axis stops after |v| / amax.
// Each axis stops in its own shortest time; the trajectory ends when the slowest is at rest,
// the others hold their rest position until then (an independent, not synchronized, stop:
// the quickest stop of every joint, as a category 2 stop of IEC 60204-1 without a path).
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/request.hpp"

namespace trajsim::planners {

/// How a stop brakes each axis.
enum class Brake { jerk_limited, acceleration_limited };

/// "jerk_limited", "acceleration_limited".
const char* name(Brake b);
std::optional<Brake> brake_from_name(std::string_view name);

/// One axis' brake from a state to rest, as segments from local time 0: at most three
/// ("brake-jerk-in", "brake-const", "brake-jerk-out"; acceleration_limited: one "brake"),
/// none when the axis is already at rest. Needs amax (and jmax when jerk_limited).
struct AxisBrake {
  std::vector<Segment> phases;  //!< contiguous from 0; the end state is at rest
  double duration = 0;          //!< [s]
  double distance = 0;          //!< end position - start position
};
Result<AxisBrake> brake_to_rest(const State& from, const Limits& limits, Brake brake);

/// A trajectory stopped at `time`.
struct StoppedTrajectory {
  JointTrajectory trajectory;         //!< the original on [0, time], then the brakes, then rest
  double time = 0;                    //!< when the stop began [s]
  double stop_time = 0;               //!< from `time` until every axis is at rest [s]
  std::vector<double> axis_time;      //!< per axis, its brake's duration [s]
  std::vector<double> axis_distance;  //!< per axis, rest position - position at `time`
};

/// Stops `traj` at `time` (0 < time < traj.duration(): while it moves), each axis braked to rest
/// under limits[i]. Errors name the field, the value and the rule.
Result<StoppedTrajectory> stop_at(const JointTrajectory& traj, double time, const std::vector<Limits>& limits,
                                  Brake brake);

}  // namespace trajsim::planners
