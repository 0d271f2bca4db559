#include "trajsim/planners/stop.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace trajsim::planners {

const char* name(Brake b) {
  switch (b) {
    case Brake::jerk_limited: return "jerk_limited";
    case Brake::acceleration_limited: return "acceleration_limited";
  }
  return "";
}

std::optional<Brake> brake_from_name(std::string_view n) {
  for (Brake b : {Brake::jerk_limited, Brake::acceleration_limited}) {
    if (n == name(b)) return b;
  }
  return std::nullopt;
}

namespace {

// appends a phase of constant jerk j and length t from the state at the end of the last phase
void append(AxisBrake& out, const char* phase, State at, double j, double t) {
  if (!(t > 0)) return;
  at.j = j;
  out.phases.push_back(Segment::from_state(phase, out.duration, t, at));
  out.duration += t;
}

State end_of(const AxisBrake& b, const State& from) {
  if (b.phases.empty()) return from;
  return b.phases.back().eval(b.phases.back().duration);
}

}  // namespace

Result<AxisBrake> brake_to_rest(const State& from, const Limits& limits, Brake brake) {
  if (!std::isfinite(from.q) || !std::isfinite(from.v) || !std::isfinite(from.a)) {
    return Error{"the state to stop from is not finite (q " + format_number(from.q) + ", v " + format_number(from.v) +
                 ", a " + format_number(from.a) + ")"};
  }
  if (!limits.amax || !(*limits.amax > 0)) return Error{"a stop needs the acceleration limit amax"};
  const double amax = *limits.amax;
  AxisBrake out;
  // planned from q = 0 and shifted at the end: the distance keeps its own precision (taken as
  // a difference of positions it would carry the rounding of |q|)
  State s{0, from.v, from.a, 0};
  if (brake == Brake::acceleration_limited) {
    if (s.v == 0) return out;
    s.a = s.v > 0 ? -amax : amax;
    append(out, "brake", s, 0, std::abs(s.v) / amax);
  } else {
    if (!limits.jmax || !(*limits.jmax > 0)) return Error{"a jerk-limited stop needs the jerk limit jmax"};
    const double j = *limits.jmax;
    // the velocity left when the acceleration is ramped to zero at full jerk: its sign is the
    // direction the brake must push (sg = +1: decelerate a positive velocity)
    const double v_ramp = s.v + s.a * std::abs(s.a) / (2 * j);
    if (v_ramp == 0) {
      append(out, "brake-jerk-out", s, s.a > 0 ? -j : j, std::abs(s.a) / j);
    } else {
      const double sg = v_ramp > 0 ? 1.0 : -1.0;
      // in the normalized frame (velocity to remove v > 0, acceleration a), with jerk -j to
      // the peak deceleration -ap and +j back to zero:
      //   dv = (a^2 - ap^2) / (2j) - ap^2 / (2j) = -v   =>   ap^2 = a^2 / 2 + j v
      // (the change of velocity while a goes from a1 to a2 at jerk J is (a2^2 - a1^2) / (2J))
      const double v = sg * s.v, a = sg * s.a;
      const double ap = std::sqrt(std::max(0.0, a * a / 2 + j * v));
      if (ap <= amax) {
        append(out, "brake-jerk-in", s, -sg * j, std::max(0.0, (a + ap) / j));
      } else if (a >= -amax) {
        // to -amax at jerk -j, the plateau, back at +j:
        //   (a^2 - amax^2) / (2j) - amax t2 - amax^2 / (2j) = -v
        append(out, "brake-jerk-in", s, -sg * j, (a + amax) / j);
        const double t2 = (v + (a * a - 2 * amax * amax) / (2 * j)) / amax;
        append(out, "brake-const", end_of(out, s), 0, std::max(0.0, t2));
      } else {
        // a < -amax (beyond the limit, decelerating already): up to -amax at +j, the plateau:
        //   (amax^2 - a^2) / (2j) - amax t2 - amax^2 / (2j) = -v   =>   t2 = (v - a^2 / (2j)) / amax
        append(out, "brake-jerk-in", s, sg * j, (-amax - a) / j);
        append(out, "brake-const", end_of(out, s), 0, std::max(0.0, v_ramp * sg / amax));
      }
      const State e = end_of(out, s);
      append(out, "brake-jerk-out", e, sg * j, std::abs(e.a) / j);
    }
  }
  out.distance = end_of(out, s).q;
  for (Segment& seg : out.phases) seg.c[0] += from.q;
  return out;
}

Result<StoppedTrajectory> stop_at(const JointTrajectory& traj, double time, const std::vector<Limits>& limits,
                                  Brake brake) {
  if (!(time > 0) || !(time < traj.duration())) {
    return Error{"stop time = " + format_number(time) + " s: must be after the start and before the end of the " +
                 format_number(traj.duration()) + " s move (a stop while it moves)"};
  }
  if (limits.size() != traj.size()) {
    return Error{std::to_string(limits.size()) + " axes' limits for a " + std::to_string(traj.size()) +
                 "-axis trajectory"};
  }
  // each axis: the original up to `time` (the segment it falls in cut there), its brake from
  // the state there, and the position it rests at
  double stop_time = 0;
  std::vector<double> axis_time, axis_distance;
  std::vector<std::vector<Segment>> axes(traj.size());
  std::vector<State> rest(traj.size());
  for (size_t i = 0; i < traj.size(); ++i) {
    for (const Segment& seg : traj.axis(i).segments()) {
      if (!(seg.start < time)) break;
      axes[i].push_back(seg);
      axes[i].back().duration = std::min(seg.duration, time - seg.start);
    }
    const Segment& last = axes[i].back();
    rest[i] = last.eval(last.duration);
    auto b = brake_to_rest(rest[i], limits[i], brake);
    if (!b) return Error{"axis " + std::to_string(i) + ": " + b.error().message};
    for (Segment seg : b->phases) {
      seg.start += time;
      axes[i].push_back(seg);
    }
    if (!b->phases.empty()) rest[i] = b->phases.back().eval(b->phases.back().duration);
    rest[i].v = rest[i].a = rest[i].j = 0;  // at rest: the brake's end, exactly
    stop_time = std::max(stop_time, b->duration);
    axis_time.push_back(b->duration);
    axis_distance.push_back(b->distance);
  }
  // every axis held at rest until the slowest has stopped
  std::vector<Profile> profiles;
  for (size_t i = 0; i < traj.size(); ++i) {
    const double held = stop_time - axis_time[i];
    if (held > 0) axes[i].push_back(Segment::from_state("stopped", time + axis_time[i], held, rest[i]));
    profiles.emplace_back(std::move(axes[i]), AfterEnd::rest);
  }
  return StoppedTrajectory{JointTrajectory(std::move(profiles)), time, stop_time, std::move(axis_time),
                           std::move(axis_distance)};
}

}  // namespace trajsim::planners
