#include "plan_command.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli_util.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/planners/joint_trajectory.hpp"
#include "trajsim/planners/kinematics.hpp"
#include "trajsim/planners/planner.hpp"
#include "trajsim/planners/polynomial.hpp"
#include "trajsim/planners/bspline5.hpp"
#include "trajsim/planners/bspline5_optimizer.hpp"
#include "trajsim/planners/shaper.hpp"
#include "trajsim/planners/topp.hpp"
#include "trajsim/planners/via_points.hpp"

namespace trajsim::cli {
namespace {

using sim::AtomicPath;
using planners::AxisRequest;
using planners::Family;
using planners::JointTrajectory;
using planners::Profile;

// at most this many CSV rows: beyond it --dt is surely a mistake
constexpr double kMaxSamples = 1e7;

struct PlanOptions {
  std::string profile;
  std::string q0, qf, v0, vf, a0, af;
  std::string vmax, amax, jmax, vmin, amin;
  std::optional<double> duration;
  std::string via, times, blend;
  double weight_time = 1, weight_jerk = 1e-3;
  bool json = false;
  std::string samples;
  std::optional<double> dt;
  std::vector<std::string> shapers;  // --shaper TYPE:FREQ_HZ[:ZETA], convolved in order
  std::string robot;                 // --robot FILE: topp within its torque limits
  double payload = 0;                // --payload KG at the robot's tool
  double torque_fraction = 1;        // --torque-fraction F of the effort limits
  PlanRobotLoader robot_loader;      // how --robot is loaded (none in the planner-only build)
};

// topp with --robot: the peak |tau| / limit of each joint over the grid points, both ends of
// every interval (where the interpolation scheme constrains it)
std::vector<double> topp_torque_use(const planners::ToppPlan& plan, const JointTrajectory& path,
                                    planners::PathDynamics& dynamics, const std::vector<double>& limit) {
  const std::size_t n = limit.size();
  std::vector<double> q(n), dq(n), ddq(n), a(n), b(n), c(n), use(n, 0.0);
  for (std::size_t i = 0; i < plan.s.size(); ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const auto st = planners::path_state(path.axis(j), plan.s[i]);
      q[j] = st.q;
      dq[j] = st.v;
      ddq[j] = st.a;
    }
    dynamics.coefficients(q.data(), dq.data(), ddq.data(), a.data(), b.data(), c.data());
    for (std::size_t side = 0; side < 2; ++side) {
      if ((side == 0 && i == 0) || (side == 1 && i + 1 == plan.s.size())) continue;
      const double u = plan.u[side == 0 ? i - 1 : i];
      for (std::size_t j = 0; j < n; ++j)
        use[j] = std::max(use[j], std::abs(a[j] * u + b[j] * plan.x[i] + c[j]) / limit[j]);
    }
  }
  return use;
}

// the largest step of the acceleration between phases and at the ends (a jerk impulse: the
// trapezoid's and LSPB's, and what a shaper leaves of them); 0 for a profile continuous in a
// (up to rounding: 1e-9 of the peak acceleration)
double largest_acceleration_step(const Profile& p) {
  const auto& segs = p.segments();
  double step = std::abs(segs.front().eval(0).a);
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    step = std::max(step, std::abs(segs[i].eval(segs[i].duration).a - segs[i + 1].eval(0).a));
  }
  step = std::max(step, std::abs(segs.back().eval(segs.back().duration).a - p.end_state().a));
  return step > 1e-9 * p.peaks().acceleration ? step : 0.0;  // rounding is no step
}

// a list flag: empty text means "not given"; one value broadcasts to every axis
Result<std::vector<double>> axis_values(const std::string& flag, const std::string& text, size_t axes,
                                        double fallback) {
  if (text.empty()) return std::vector<double>(axes, fallback);
  auto v = parse_list(flag, text);
  if (!v) return v.error();
  if (v->size() == 1) return std::vector<double>(axes, (*v)[0]);
  if (v->size() != axes) {
    return Error{flag + ": " + std::to_string(v->size()) + " values for " + std::to_string(axes) +
                 " axes (give one, or one per axis)"};
  }
  return v;
}

int degree_of(const std::string& profile) {
  return profile == "cubic" ? 3 : profile == "quintic" ? 5 : profile == "septic" ? 7 : 0;
}

// point-to-point: one request per axis from the flags
Result<JointTrajectory> plan_point_to_point(Family family, const PlanOptions& o) {
  if (o.q0.empty() || o.qf.empty()) return Error{"--q0 and --qf are required for the " + o.profile + " profile"};
  auto q0 = parse_list("--q0", o.q0);
  if (!q0) return q0.error();
  const size_t n = q0->size();
  auto qf = axis_values("--qf", o.qf, n, 0);
  auto v0 = axis_values("--v0", o.v0, n, 0);
  auto vf = axis_values("--vf", o.vf, n, 0);
  auto a0 = axis_values("--a0", o.a0, n, 0);
  auto af = axis_values("--af", o.af, n, 0);
  for (auto* r : {&qf, &v0, &vf, &a0, &af}) {
    if (!*r) return r->error();
  }
  // limits: unset unless given
  std::vector<std::optional<double>> limits[5];
  const std::pair<const char*, const std::string*> limit_flags[5] = {
      {"--vmax", &o.vmax}, {"--amax", &o.amax}, {"--jmax", &o.jmax}, {"--vmin", &o.vmin}, {"--amin", &o.amin}};
  for (int k = 0; k < 5; ++k) {
    limits[k].assign(n, std::nullopt);
    if (limit_flags[k].second->empty()) continue;
    auto v = axis_values(limit_flags[k].first, *limit_flags[k].second, n, 0);
    if (!v) return v.error();
    for (size_t i = 0; i < n; ++i) limits[k][i] = (*v)[i];
  }
  std::vector<AxisRequest> axes(n);
  for (size_t i = 0; i < n; ++i) {
    AxisRequest& r = axes[i];
    r.q0 = (*q0)[i];
    r.qf = (*qf)[i];
    r.v0 = (*v0)[i];
    r.vf = (*vf)[i];
    r.a0 = (*a0)[i];
    r.af = (*af)[i];
    r.limits = {limits[0][i], limits[1][i], limits[2][i], limits[3][i], limits[4][i]};
  }
  if (n == 1) {
    axes[0].duration = o.duration;
    auto p = planners::plan(family, axes[0]);
    if (!p) return p.error();
    return JointTrajectory({std::move(p).value()});
  }
  return planners::plan_synchronized(family, std::move(axes), o.duration);
}

// topp: the cubic spline through the via points at their times, time-optimal along it within
// --vmax and --amax (both required without --robot: they bound the path speed); with --robot,
// also within --torque-fraction of its effort limits (the payload at its tool), vmax defaulting
// to the model's velocity limits and amax to none. With `torque_use` set, it receives each
// joint's peak |tau| / limit (with --robot).
Result<JointTrajectory> plan_topp_via(const planners::ViaPoints& via, const PlanOptions& o,
                                      std::vector<double>* torque_use) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::size_t n = via.points.front().size();
  std::optional<PlanRobot> robot;
  if (!o.robot.empty()) {
    if (!o.robot_loader) return Error{"--robot: this build has no simulation library (TRAJSIM_BUILD_SIM=OFF)"};
    auto r = o.robot_loader(o.robot, o.payload);
    if (!r) return Error{"--robot: " + r.error().message};
    if (r->effort.size() != n) {
      return Error{"--q0: " + std::to_string(n) + " values for a robot of " + std::to_string(r->effort.size()) +
                   " joints (" + o.robot + ")"};
    }
    robot = std::move(r).value();
  } else if (o.vmax.empty() || o.amax.empty()) {
    return Error{"--vmax and --amax: required for topp (or --robot FILE for its limits)"};
  }
  if (!(o.torque_fraction > 0 && o.torque_fraction <= 1)) {
    return invalid("--torque-fraction", o.torque_fraction, "must be in (0, 1]");
  }
  planners::ToppLimits lim;
  auto vmax = axis_values("--vmax", o.vmax, n, kInf);
  if (!vmax) return vmax.error();
  auto amax = axis_values("--amax", o.amax, n, kInf);
  if (!amax) return amax.error();
  lim.vmax = *vmax;
  lim.amax = *amax;
  if (robot) {
    for (std::size_t j = 0; j < n; ++j) {
      if (o.vmax.empty()) lim.vmax[j] = robot->velocity[j];
      lim.torque.push_back(robot->effort[j] * o.torque_fraction);
    }
  }
  auto path = planners::plan_cubic_spline(via);
  if (!path) return path.error();
  auto plan = planners::plan_topp(*path, lim,
                                  {planners::kDefaultToppGrid, planners::ToppDiscretization::interpolation,
                                   robot ? robot->dynamics.get() : nullptr});
  if (!plan) return plan.error();
  if (robot && torque_use != nullptr) {
    *torque_use = topp_torque_use(*plan, *path, *robot->dynamics, robot->effort);
  }
  return std::move(plan->trajectory);
}

// via points: --via holds the interior points; --q0/--qf the ends
Result<JointTrajectory> plan_via(planners::PathFamily family, const PlanOptions& o, std::vector<double>* torque_use) {
  using planners::PathFamily;
  planners::ViaPoints via;
  if (o.q0.empty() || o.qf.empty()) return Error{"--q0 and --qf are required for the " + o.profile + " profile"};
  if (!o.vmin.empty() || !o.amin.empty()) {
    return Error{std::string(!o.vmin.empty() ? "--vmin" : "--amin") +
                 ": asymmetric limits are taken by point-to-point scurve plans only, not through via points"};
  }
  auto q0 = parse_list("--q0", o.q0);
  auto qf = parse_list("--qf", o.qf);
  if (!q0) return q0.error();
  if (!qf) return qf.error();
  via.points.push_back(*q0);
  if (!o.via.empty()) {
    auto rows = parse_rows("--via", o.via);
    if (!rows) return rows.error();
    for (auto& row : *rows) via.points.push_back(row);
  }
  via.points.push_back(*qf);
  // bounded work: the optimizer's count is the smaller one
  // the S-curve through via points takes its via states from the bspline5 optimum
  if (family == PathFamily::scurve && !o.times.empty()) {
    return Error{
        "--times: not for scurve through via points (its segments are time-optimal between the via "
        "states of the bspline5 optimum under --vmax --amax --jmax)"};
  }
  const bool optimized = (family == PathFamily::bspline5 || family == PathFamily::scurve ||
                          family == PathFamily::topp) &&
                         o.times.empty();
  const std::size_t most = optimized ? planners::kMaxOptimizedViaPoints : planners::kMaxViaPoints;
  if (via.points.size() > most) {
    return Error{"--via: " + std::to_string(via.points.size() - 2) + " points (" + std::to_string(via.points.size()) +
                 " via points with --q0 and --qf); " +
                 (!optimized ? "a plan takes at most " + std::to_string(most)
                  : family == PathFamily::scurve
                      ? "scurve takes its via states from the bspline5 optimizer, which takes at most " +
                            std::to_string(most) + " (a bound on its time)"
                      : "the bspline5 optimizer takes at most " + std::to_string(most) +
                            " (a bound on its time; give --times to skip it)")};
  }
  if (optimized) {
    // no times: the optimizer chooses the intervals under the limits
    const size_t n = q0->size();
    std::vector<planners::Limits> limits(n);
    const std::pair<const char*, const std::string*> flags[3] = {
        {"--vmax", &o.vmax}, {"--amax", &o.amax}, {"--jmax", &o.jmax}};
    for (int k = 0; k < 3; ++k) {
      if (flags[k].second->empty()) continue;
      auto v = axis_values(flags[k].first, *flags[k].second, n, 0);
      if (!v) return v.error();
      for (size_t i = 0; i < n; ++i) (k == 0 ? limits[i].vmax : k == 1 ? limits[i].amax : limits[i].jmax) = (*v)[i];
    }
    if (family == PathFamily::scurve) {
      for (size_t i = 0; i < n; ++i) {
        if (!limits[i].vmax || !limits[i].amax || !limits[i].jmax) {
          return Error{"--vmax, --amax and --jmax: required for scurve through via points (joint " + std::to_string(i) +
                       " lacks one)"};
        }
      }
    }
    auto opt = planners::optimize_bspline5(via.points, limits, {o.weight_time, o.weight_jerk});
    if (!opt) return opt.error();
    via.times = opt->times;
    if (family == PathFamily::scurve) {
      return planners::plan_scurve_via(planners::via_states(opt->trajectory, opt->times), limits);
    }
    if (family == PathFamily::topp) return plan_topp_via(via, o, torque_use);
    return planners::plan_bspline5(via);
  }
  if (o.times.empty()) return Error{"--times: required for " + o.profile + " (one time per point, from 0)"};
  auto times = parse_list("--times", o.times);
  if (!times) return times.error();
  via.times = *times;
  switch (family) {
    case PathFamily::cubic_spline: {
      std::vector<double> v0, vf;
      if (!o.v0.empty()) {
        auto v = axis_values("--v0", o.v0, q0->size(), 0);
        if (!v) return v.error();
        v0 = *v;
      }
      if (!o.vf.empty()) {
        auto v = axis_values("--vf", o.vf, q0->size(), 0);
        if (!v) return v.error();
        vf = *v;
      }
      return planners::plan_cubic_spline(via, v0, vf);
    }
    case PathFamily::bspline5: return planners::plan_bspline5(via);
    case PathFamily::scurve: break;  // refused above with --times
    case PathFamily::topp: return plan_topp_via(via, o, torque_use);
    case PathFamily::lspb: {
      if (o.blend.empty()) return Error{"--blend: required for lspb (one blend time, or one per point) [s]"};
      auto blends = parse_list("--blend", o.blend);
      if (!blends) return blends.error();
      return planners::plan_lspb(via, *blends);
    }
  }
  throw std::logic_error("plan_via: unknown family");
}

nlohmann::ordered_json axis_json(const Profile& p, const std::string& profile) {
  const auto pk = p.peaks();
  nlohmann::ordered_json j;
  j["profile"] = profile;
  j["duration"] = p.duration();
  j["peak"] = {{"velocity", pk.velocity}, {"acceleration", pk.acceleration}, {"jerk", pk.jerk}};
  j["acceleration_step"] = largest_acceleration_step(p);
  j["phases"] = nlohmann::ordered_json::array();
  for (const auto& s : p.segments()) {
    j["phases"].push_back({{"name", s.name}, {"start", s.start}, {"duration", s.duration}});
  }
  if (int deg = degree_of(profile)) j["coefficients"] = planners::polynomial_coefficients(p, deg);
  return j;
}

// a number of the text table: 12 significant digits, so that rounding does not show
// (1.8749999999998108 is 1.875; --json keeps every digit)
std::string shown(double x) {
  if (x == 0) return "0";  // (also -0)
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

// a table lists at most this many phases of an axis (a topp plan has one or two per grid
// interval: the count is given instead, --json lists them all)
constexpr std::size_t kMostPhasesShown = 40;

void print_table(const JointTrajectory& traj, const std::string& profile, bool path) {
  std::printf("%s: duration %s s\n", profile.c_str(), shown(traj.duration()).c_str());
  if (path && traj.size() == 6) {
    // the cheat sheet's figure of a path: how near a singularity it passes (a six-joint path
    // is read as the UR5's, kUr5Dh; the same 2000 samples a run's report takes)
    const auto scan = planners::scan_singularities(planners::kUr5Dh, traj, 2000);
    std::printf("min manipulability %s m^3 at t = %s s (as the UR5's joints: DH of planners/kinematics.hpp)\n",
                shown(scan.min_manipulability).c_str(), shown(scan.time).c_str());
  }
  for (size_t i = 0; i < traj.size(); ++i) {
    const Profile& p = traj.axis(i);
    const auto pk = p.peaks();
    if (traj.size() > 1) std::printf("\naxis %zu\n", i);
    std::printf("  peak |v| %-14s |a| %-14s |j| %s\n", shown(pk.velocity).c_str(), shown(pk.acceleration).c_str(),
                shown(pk.jerk).c_str());
    if (const double step = largest_acceleration_step(p); step > 0) {
      std::printf("  largest acceleration step %s (a jerk impulse; |j| is the peak between the steps)\n",
                  shown(step).c_str());
    }
    if (p.segments().size() > kMostPhasesShown) {
      std::printf("  %zu phases '%s' (--json lists them)\n", p.segments().size(), p.segments().front().name);
      continue;
    }
    std::printf("  %-14s %-22s %-22s\n", "phase", "start [s]", "duration [s]");
    for (const auto& s : p.segments()) {
      std::printf("  %-14s %-22s %-22s\n", s.name, shown(s.start).c_str(), shown(s.duration).c_str());
    }
    if (int deg = degree_of(profile)) {
      std::printf("  coefficients (q(t) = c0 + c1 t + ...):\n");
      const auto c = planners::polynomial_coefficients(p, deg);
      for (size_t k = 0; k < c.size(); ++k) std::printf("    c%zu = %s\n", k, shown(c[k]).c_str());
    }
  }
}

std::optional<Error> write_samples(const JointTrajectory& traj, const std::string& path, double dt) {
  if (!(std::isfinite(dt) && dt > 0)) return invalid("--dt", dt, "must be a positive finite number");
  // rows at k dt for k = 0..n, and the final instant unless it is one of them
  const double n_steps = std::floor(traj.duration() / dt);
  const bool final_row = traj.duration() - n_steps * dt > 1e-12 * std::max(1.0, traj.duration());
  const double count = n_steps + 1 + (final_row ? 1 : 0);
  if (count > kMaxSamples) {
    return invalid("--dt", dt, "would write " + format_number(count) + " samples (the limit is 1e7)");
  }
  AtomicPath target(path);
  const int fd = sim::create_exclusive(target.temp_path());
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> owned(fd >= 0 ? ::fdopen(fd, "wb") : nullptr, &std::fclose);
  if (fd >= 0 && !owned) ::close(fd);
  if (!owned) return Error{"--samples: " + path + ": cannot create (" + std::strerror(errno) + ")"};
  std::FILE* file = owned.get();
  // header
  if (traj.size() == 1) {
    std::fputs("t [s],q [u],v [u/s],a [u/s^2],j [u/s^3]\n", file);
  } else {
    // (axis_i_q, not q0: q0 is the start position of --q0; u: the unit of --q0, the user's)
    std::fputs("t [s]", file);
    for (size_t i = 0; i < traj.size(); ++i) {
      std::fprintf(file, ",axis%zu_q [u],axis%zu_v [u/s],axis%zu_a [u/s^2],axis%zu_j [u/s^3]", i, i, i, i);
    }
    std::fputs("\n", file);
  }
  std::vector<planners::State> states;
  const long n = static_cast<long>(n_steps);
  for (long k = 0; k <= n + (final_row ? 1 : 0); ++k) {
    const double t = k <= n ? k * dt : traj.duration();
    traj.at(t, states);
    std::fprintf(file, "%.15g", t);
    for (const auto& s : states) std::fprintf(file, ",%.15g,%.15g,%.15g,%.15g", s.q, s.v, s.a, s.j);
    std::fputs("\n", file);
  }
  const bool written = std::fflush(file) == 0 && std::ferror(file) == 0;
  const int err = errno;
  if (std::fclose(owned.release()) != 0 && written)
    return Error{"--samples: " + path + ": write failed (" + std::strerror(errno) + ")"};
  if (!written) return Error{"--samples: " + path + ": write failed (" + std::strerror(err) + ")"};
  if (auto e = target.commit()) return Error{"--samples: " + e->message};
  return std::nullopt;
}

int run_plan(const PlanOptions& o) {
  serve_large_blocks_from_the_heap();  // the bspline5 optimizer's MUMPS workspace
  const std::string cmd = "plan";
  Result<JointTrajectory> traj = Error{""};
  std::vector<double> torque_use;  // topp with --robot: peak |tau| / limit per joint
  // `scurve` is both: with --via it is the via-point family
  const auto family = planners::family_from_name(o.profile);
  const auto path_family = planners::path_family_from_name(o.profile);
  if ((!o.robot.empty() || o.payload != 0 || o.torque_fraction != 1) && o.profile != "topp") {
    return fail(cmd, Error{std::string(!o.robot.empty() ? "--robot"
                                       : o.payload != 0 ? "--payload"
                                                        : "--torque-fraction") +
                           ": only for the topp profile (its torque limits)"});
  }
  if (o.robot.empty() && (o.payload != 0 || o.torque_fraction != 1)) {
    return fail(cmd, Error{std::string(o.payload != 0 ? "--payload" : "--torque-fraction") + ": needs --robot"});
  }
  if (path_family && (!family || !o.via.empty())) {
    traj = plan_via(*path_family, o, &torque_use);
  } else if (family) {
    traj = plan_point_to_point(*family, o);
  } else {
    // every name once (scurve is in both registries)
    std::string names = planners::family_names();
    for (auto f : planners::kPathFamilies) {
      if (!planners::family_from_name(planners::name(f))) {
        names += ' ';
        names += planners::name(f);
      }
    }
    return fail(cmd, Error{"--profile = '" + o.profile + "': unknown (" + names + ")"});
  }
  if (!traj) return fail(cmd, traj.error());
  // the label: the profile and its shapers (trapezoidal+zvd), which also drops the
  // coefficients a polynomial family prints of its one segment
  std::string label = o.profile;
  std::optional<planners::Shaper> shaper;
  for (const auto& text : o.shapers) {
    auto d = parse_shaper(text);
    if (!d) return fail(cmd, d.error());
    shaper = shaper ? planners::convolve(*shaper, *d) : std::move(d).value();
    label += "+" + text.substr(0, text.find(':'));
  }
  if (shaper) {
    auto shaped = planners::shape(*traj, *shaper);
    if (!shaped) return fail(cmd, Error{"--shaper: " + shaped.error().message});
    traj = std::move(shaped).value();
  }

  if (!o.samples.empty()) {
    if (!o.dt) return fail(cmd, Error{"--dt: required with --samples"});
    if (auto e = write_samples(*traj, o.samples, *o.dt)) return fail(cmd, *e);
  }
  if (o.json) {
    nlohmann::ordered_json j;
    if (traj->size() == 1) {
      j = axis_json(traj->axis(0), label);
    } else {
      j["profile"] = label;
      j["duration"] = traj->duration();
      j["axes"] = nlohmann::ordered_json::array();
      for (const auto& p : traj->axes()) j["axes"].push_back(axis_json(p, label));
    }
    if (!torque_use.empty()) j["peak_torque_fraction"] = torque_use;
    if (shaper) {
      j["shaper"] = {{"duration", shaper->duration()}, {"impulses", nlohmann::ordered_json::array()}};
      for (const auto& i : shaper->impulses)
        j["shaper"]["impulses"].push_back({{"amplitude", i.amplitude}, {"time", i.time}});
    }
    std::printf("%s\n", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  } else {
    if (shaper) {
      std::printf("shaper: %zu impulses over %s s (the move is that much longer)\n", shaper->impulses.size(),
                  shown(shaper->duration()).c_str());
      std::printf("  %-22s %-22s\n", "amplitude", "time [s]");
      for (const auto& i : shaper->impulses) {
        std::printf("  %-22s %-22s\n", shown(i.amplitude).c_str(), shown(i.time).c_str());
      }
      std::printf("\n");
    }
    print_table(*traj, label, path_family && (!family || !o.via.empty()));
    if (!torque_use.empty()) {
      std::printf("\npeak torque / limit at the grid points (limit x %s planned):", shown(o.torque_fraction).c_str());
      for (double u : torque_use) std::printf(" %.4f", u);
      std::printf("\n");
    }
  }
  return 0;
}

}  // namespace

std::function<int()> add_plan_command(CLI::App& app, PlanRobotLoader robot_loader) {
  auto o = std::make_shared<PlanOptions>();
  o->robot_loader = std::move(robot_loader);
  CLI::App* plan = app.add_subcommand("plan", "Plan one move and print its duration, phases, peaks and coefficients");
  plan->footer(
      "Units are yours: give positions in m, mm, rad or deg and limits in the same unit per s^k.\n"
      "Comma lists plan several axes time-synchronized: --q0 0,0,0 --qf 250,230,-50.\n"
      "Limits take one value for every axis or one per axis. Without --duration the move is\n"
      "time-optimal under the limits (polynomials: the shortest duration within them).\n"
      "Via points (cubic_spline, lspb): --via 'q,q;q,q' holds the interior points (';' between\n"
      "points), --times one time per point from 0, --blend the LSPB blend time(s). bspline5\n"
      "without --times chooses them: min W_T T + W_J sum int jerk^2 under --vmax/--amax/--jmax.\n"
      "scurve with --via: jerk-limited segments through the via points, each time-optimal between\n"
      "the via states (q, v, a) of that bspline5 optimum (no --times; --vmax --amax --jmax needed).\n"
      "topp: the cubic spline through the via points (at --times, else at that bspline5 optimum's\n"
      "times) traversed time-optimally within --vmax and --amax (TOPP-RA, 1000 grid intervals;\n"
      "--robot FILE (URDF or MJCF) adds its torque limits: the robot's inverse dynamics along the\n"
      "path (MuJoCo, --payload KG at its tool; viscous friction left out), within\n"
      "--torque-fraction of the effort limits; vmax defaults to the model's, amax to none.\n"
      "--shaper zvd:9.8:0.04 convolves the move with an input shaper for a 9.8 Hz mode of damping\n"
      "ratio 0.04 (the move ends later by the shaper's length); the impulses are printed first.\n"
      "A shaped polynomial has many segments: its one-segment coefficients are not printed.\n"
      "Exit status: 0 ok, 2 bad input (one line on stderr naming the field and the rule).");
  plan->add_option("--profile", o->profile,
                   "cubic | quintic | septic | trapezoidal | scurve | cubic_spline | lspb | bspline5 | topp")
      ->required();
  plan->add_option("--q0", o->q0, "start position(s)");
  plan->add_option("--qf", o->qf, "end position(s)");
  plan->add_option("--v0", o->v0, "start velocity(ies), default 0 (beyond vmax: trapezoid, scurve brake first)");
  plan->add_option("--vf", o->vf, "end velocity(ies), default 0");
  plan->add_option("--a0", o->a0, "start acceleration(s), default 0 (quintic, septic, scurve)");
  plan->add_option("--af", o->af, "end acceleration(s), default 0 (quintic, septic, scurve)");
  plan->add_option("--duration", o->duration, "move duration [s]; default: the minimum under the limits");
  plan->add_option("--vmax", o->vmax, "velocity limit(s)");
  plan->add_option("--amax", o->amax, "acceleration limit(s)");
  plan->add_option("--jmax", o->jmax, "jerk limit(s)");
  plan->add_option("--vmin", o->vmin, "lower velocity limit(s), negative (scurve only; default -vmax)");
  plan->add_option("--amin", o->amin, "lower acceleration limit(s), negative (scurve only; default -amax)");
  plan->add_option("--via", o->via,
                   "interior via points for cubic_spline / lspb / bspline5 / scurve / topp: 'q,q;q,q'");
  plan->add_option("--times", o->times, "via-point times [s], from 0, one per point including the ends");
  plan->add_option("--blend", o->blend, "LSPB blend time(s) [s]: one, or one per point");
  plan->add_option("--weight-time", o->weight_time, "bspline5 optimizer: W_T [1/s] (default 1)");
  plan->add_option("--weight-jerk", o->weight_jerk, "bspline5 optimizer: W_J (default 1e-3)");
  plan->add_flag("--json", o->json, "print one JSON object instead of the table");
  plan->add_option(
      "--samples", o->samples,
      "write samples to this CSV (t [s], then q [u], v [u/s], a [u/s^2], j [u/s^3] per axis; u: the unit of --q0)");
  plan->add_option("--dt", o->dt, "sample period for --samples [s]");
  plan->add_option("--robot", o->robot, "topp: a robot file (URDF, MJCF) whose torque limits the plan keeps");
  plan->add_option("--payload", o->payload, "topp with --robot: a payload at the tool [kg] (default 0)");
  plan->add_option("--torque-fraction", o->torque_fraction,
                   "topp with --robot: plan within this fraction of the effort limits (default 1)");
  plan->add_option("--shaper", o->shapers,
                   "TYPE:FREQUENCY_HZ[:DAMPING_RATIO]: shape the move (zv zvd zvdd mzv ei 2hump_ei); repeat for "
                   "several modes (convolved)");
  return [o] { return run_plan(*o); };
}

}  // namespace trajsim::cli
