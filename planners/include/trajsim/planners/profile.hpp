// Profile: one axis' motion as contiguous polynomial segments.
//
// Every family trajsim plans (polynomials, trapezoid, S-curve, splines, LSPB,
// B-splines) is piecewise polynomial in time, so one value type carries them
// all: each segment is a named phase with its start, its length and the
// coefficients of q(tau) = sum_k c[k] tau^k in local time tau = t - start.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace trajsim::planners {

/// Kinematic state of one axis. Units follow the axis: [m] or [rad], per [s^k].
struct State {
  double q = 0;  //!< position
  double v = 0;  //!< velocity, per [s]
  double a = 0;  //!< acceleration, per [s^2]
  double j = 0;  //!< jerk, per [s^3]
};

/// Highest polynomial degree a segment holds (septic).
inline constexpr int kMaxDegree = 7;

/// One phase of a profile: a polynomial in local time on [start, start + duration].
struct Segment {
  const char* name = "";                   //!< phase name (static string), e.g. "cruise"
  double start = 0;                        //!< phase start [s]
  double duration = 0;                     //!< phase length [s], >= 0
  std::array<double, kMaxDegree + 1> c{};  //!< q(tau) = sum c[k] tau^k, tau in [0, duration]

  /// State at local time tau (not clamped).
  State eval(double tau) const {
    if (c[4] == 0 && c[5] == 0 && c[6] == 0 && c[7] == 0) return eval_cubic(tau);
    return eval_general(tau);
  }

  /// eval() of a segment of degree <= 3 (c[4..7] zero): Horner without the zero terms, bit for
  /// bit eval_general's values (0 * tau + 0 is exactly 0) at a third of the cost.
  State eval_cubic(double tau) const {
    return {c[0] + tau * (c[1] + tau * (c[2] + tau * c[3])), c[1] + tau * (2 * c[2] + tau * (3 * c[3])),
            2 * c[2] + tau * (6 * c[3]), 6 * c[3]};
  }

  /// eval() by Horner over all kMaxDegree + 1 coefficients.
  State eval_general(double tau) const;

  /// Segment for q(tau) = q + v tau + a tau^2/2 + j tau^3/6 (trapezoid and S-curve phases).
  static Segment from_state(const char* name, double start, double duration, const State& s);
};

/// Largest absolute values of the derivatives over [0, duration()].
struct Peaks {
  double velocity = 0;      //!< max |v|
  double acceleration = 0;  //!< max |a|
  double jerk = 0;          //!< max |j|
};

/// What a profile's state is from its end on (t >= duration()).
enum class AfterEnd {
  /// Frozen: position, velocity and acceleration as at the boundary, jerk zero
  /// (a boundary condition the family matched, e.g. a quintic's a(T) = af).
  frozen,
  /// At rest: the end position, every derivative exactly zero. For a move that
  /// ends with zero velocity and no acceleration condition (trapezoid, S-curve,
  /// cubic, splines): the reference after the move is a held position, and the
  /// acceleration a phase had just before T (the trapezoid's -amax, the cubic's
  /// end value) is not carried on. Right-continuous at T like every phase boundary.
  rest,
};

/// Tag for Profile's constructor: every segment is of degree <= 3 (c[4..7] zero), as the
/// caller built them (trapezoid, S-curve, cubic spline and LSPB phases: Segment::from_state
/// or four coefficients); at() then evaluates them as cubics without checking.
struct CubicSegments {};

/// One axis' trajectory. Before 0 it holds the start state, from duration() on
/// the end state (see AfterEnd; the state is never extrapolated).
class Profile {
 public:
  Profile() = default;
  /// Takes segments that are contiguous from t = 0 (start[i+1] = start[i] + duration[i]).
  /// An empty list is a programmer error.
  explicit Profile(std::vector<Segment> segments, AfterEnd after = AfterEnd::frozen);
  /// The same for segments known to be cubics (see CubicSegments).
  Profile(std::vector<Segment> segments, AfterEnd after, CubicSegments);

  /// Rewrites the profile in place with n cubic segments (see CubicSegments), reusing its
  /// storage: no allocation once it has held n segments. `fill(Segment* s)` writes all n of
  /// them (contiguous from t = 0, as the constructors take them); n = 0 is a programmer error.
  /// For planners writing into a trajectory the caller keeps (plan_synchronized_into).
  template <class Fill>
  void rewrite_cubic(size_t n, AfterEnd after, Fill fill) {
    if (n == 0) throw_no_segments();
    segments_.resize(n);
    fill(segments_.data());
    after_ = after;
    cubic_ = true;
    duration_ = segments_.back().start + segments_.back().duration;
  }

  double duration() const { return duration_; }
  /// (inline: sampling several axes per time step is the hot loop of a run)
  State at(double t) const {
    if (!(t > 0)) return start_state();  // also catches NaN: hold the start
    if (t >= duration_) return end_state();
    // the last segment starting at or before t: a scan from the end (profiles have a few
    // segments; this is what upper_bound found, in fewer instructions)
    const Segment* first = segments_.data();
    const Segment* s = first + segments_.size() - 1;
    while (s != first && s->start > t) --s;
    const double tau = std::min(t - s->start, s->duration);
    return cubic_ ? s->eval_cubic(tau) : s->eval(tau);
  }
  State start_state() const;
  State end_state() const;
  const std::vector<Segment>& segments() const { return segments_; }

  /// Exact peaks, from the real roots of the next derivative on each segment.
  Peaks peaks() const;

 private:
  [[noreturn]] static void throw_no_segments();

  std::vector<Segment> segments_;
  double duration_ = 0;
  AfterEnd after_ = AfterEnd::frozen;
  bool cubic_ = false;  //!< every segment of degree <= 3 (Segment::eval_cubic)
};

/// Largest |d^k q / dt^k| of a segment over [0, duration], for order k in 1..3,
/// found from the endpoints and the real roots of derivative k + 1.
double segment_peak(const Segment& s, int order);

}  // namespace trajsim::planners
