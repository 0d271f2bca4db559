// Input shapers: a move convolved with a few impulses so that a lightly damped mode is left
// (nearly) at rest after it.
//
// A shaper is impulses A_i at times t_i (0 = t_0 < t_1 < ..., A_i > 0, sum A_i = 1). Shaping a
// profile q(t) gives q_s(t) = sum_i A_i q(t - t_i): a convex combination of time-shifted copies,
// so |v_s| <= vmax and |a_s| <= amax wherever the profile keeps its limits, and the move lasts
// T + t_last. An oscillator of natural frequency w and damping ratio zeta excited by the
// shaped move is left with the residual of the unshaped one times
//     V(w, zeta) = e^{-sigma t_last} |sum_i A_i e^{sigma t_i} e^{i w_d t_i}|,
//     sigma = zeta w, w_d = w sqrt(1 - zeta^2)
// (the shaper's transform on the mode's pole: the Laplace transform of a convolution is the
// product). The designs, for a mode of frequency f [Hz] and damping ratio zeta, with the
// damped period T_d = 1 / (f sqrt(1 - zeta^2)) and K = exp(-zeta pi / sqrt(1 - zeta^2)) (the
// decay over half a damped period):
//   zv    [1, K] / (1 + K) at [0, T_d/2]: V = 0 at the design (Singer & Seering 1990)
//   zvd   [1, 2K, K^2] / (1 + K)^2 at [0, T_d/2, T_d]: V and dV/dw = 0 there
//   zvdd  [1, 3K, 3K^2, K^3] / (1 + K)^3 at [0, T_d/2, T_d, 3T_d/2]: the second derivative too
//   mzv   [a, b K', a K'^2] / S at [0, 3T_d/8, 3T_d/4], a = 1 - 1/sqrt 2, b = sqrt 2 - 1,
//         K' = K^(3/4): three impulses 135 degrees of the mode apart, whose phasors close
//         (a + b e^{i 3pi/4} + a e^{i 3pi/2} = 0): V = 0 at the design in 3/4 of ZVD's length
//   ei    [(1 + V)/4, (1 - V) K / 2, (1 + V) K^2 / 4] / S at [0, T_d/2, T_d] (extra-insensitive,
//         Singhose et al. 1994): undamped, V(design) = the tolerance Vtol = 5% and V has zeros
//         either side of it, so the band where V <= Vtol is wider than ZVD's
//   2hump_ei  [A1, A2 K, A2 K^2, A1 K^3] / S at [0, T_d/2, T_d, 3T_d/2], with
//         X = (Vtol^2 (sqrt(1 - Vtol^2) + 1))^(1/3), A1 = (3X^2 + 2X + 3Vtol^2) / (16 X),
//         A2 = 1/2 - A1 (Singhose 1994's closed form): undamped, V = 0 at the design and at
//         0.691 and 1.309 of it, with two humps of height Vtol between (at 0.826 and 1.174): the
//         widest band of the set.
// The damped designs multiply impulse i by e^{-sigma t_i} (the K powers): that makes the phasor
// sum of the damped shaper the undamped one's, so ZV, ZVD, ZVDD and MZV vanish at the damped
// design exactly. For the EI shapers the same scaling leaves V(design) = Vtol e^{-sigma t_last}
// / S instead of Vtol (S the normalizing sum): 0.97 Vtol at zeta 0.01, 0.85 Vtol at 0.05 (the
// curve keeps its shape; shaper_residual gives it exactly).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/profile.hpp"
#include "trajsim/planners/result.hpp"

namespace trajsim::planners {

/// The shaper designs (names as in a scenario's `shaper.type` and `plan --shaper`).
enum class ShaperType { zv, zvd, zvdd, mzv, ei, two_hump_ei };

/// Every design, in the order messages list them.
inline constexpr ShaperType kShaperTypes[] = {ShaperType::zv,  ShaperType::zvd, ShaperType::zvdd,
                                              ShaperType::mzv, ShaperType::ei,  ShaperType::two_hump_ei};

/// "zv", "zvd", "zvdd", "mzv", "ei", "2hump_ei".
const char* shaper_name(ShaperType type);
std::optional<ShaperType> shaper_from_name(std::string_view name);
/// The names joined by `separator`, for messages.
std::string shaper_names(std::string_view separator = " ");

/// The residual tolerance the EI designs are built for (5%).
inline constexpr double kEiTolerance = 0.05;

/// One impulse of a shaper.
struct Impulse {
  double amplitude = 0;  //!< A_i > 0
  double time = 0;       //!< t_i [s] >= 0
};

/// Impulses in time order, the first at t = 0, amplitudes summing to 1.
struct Shaper {
  std::vector<Impulse> impulses;
  /// t_last [s]: how much longer the shaped move lasts.
  double duration() const { return impulses.empty() ? 0.0 : impulses.back().time; }
};

/// The design `type` for a mode of frequency_hz > 0 [Hz] and damping ratio zeta in [0, 1).
/// Errors name the field ("frequency_hz", "damping_ratio"), the value and the rule.
Result<Shaper> design_shaper(ShaperType type, double frequency_hz, double zeta);

/// The shaper whose impulses are every product of a's and b's (times added, amplitudes
/// multiplied; coinciding times merged): shapes for the modes of both (multi-mode shaping).
Shaper convolve(const Shaper& a, const Shaper& b);

/// V(w, zeta) above: the residual vibration the shaper leaves of a mode of frequency_hz [Hz]
/// and damping ratio zeta in [0, 1), as a fraction of the unshaped residual.
double shaper_residual(const Shaper& s, double frequency_hz, double zeta);

/// q_s(t) = sum_i A_i q(t - t_i), exactly: a piecewise polynomial on the union of the copies'
/// phase boundaries (each copy's segment re-expanded about the new segment's start). The
/// profile must start and end with zero velocity (each copy holds q0 before its impulse and
/// qf after its end; shifted copies of a moving start would not). Its segments are named
/// "shaped"; it is at rest after its end.
Result<Profile> shape(const Profile& p, const Shaper& s);

/// Every axis shaped by the same impulses (so they stay synchronized). Errors name the axis.
Result<JointTrajectory> shape(const JointTrajectory& t, const Shaper& s);

}  // namespace trajsim::planners
