#include "trajsim/campaign/tune.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <compare>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "trajsim/campaign/compare.hpp"
#include "trajsim/campaign/run_scenario.hpp"
#include "trajsim/io/directory_lock.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/planners/planner.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string fixed_text(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// the numbers joined by `separator`, each the shortest text that reads back as the same double
std::string joined(const std::vector<double>& v, const char* separator) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += separator;
    s += format_number(v[i]);
  }
  return s;
}

// a YAML flow list: "[1, 2.5]"
std::string list_text(const std::vector<double>& v) { return "[" + joined(v, ", ") + "]"; }

Result<double> parse_number(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    return Error{what + " = '" + text + "': not a number"};
  }
  return v;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// one candidate and its free factors
struct Candidate {
  std::string profile;
  bool shaped = false;
  bool jerk = false;         // the S-curve: k_j is one of its factors
  std::vector<int> factors;  // 0: k_a, 1: k_j, those that are free
};

// a point in log space: x[0] = ln k_a, x[1] = ln k_j
struct Key {
  std::size_t candidate;
  long long a, j;
  auto operator<=>(const Key&) const = default;
};
Key key_of(std::size_t c, const std::array<double, 2>& x) {
  return {c, std::llround(x[0] * 1e9), std::llround(x[1] * 1e9)};
}

// one compass search
struct Search {
  std::size_t candidate = 0;
  std::array<double, 2> centre{};
  std::array<double, 2> step{};
  std::size_t best = 0;  // the centre's point
  int rounds = 0;
  bool active = true;
};

}  // namespace

Result<TuneRange> parse_tune_range(const std::string& text, const std::string& what) {
  const auto parts = split(text, ':');
  if (parts.size() > 2) return Error{what + " = '" + text + "': expected LO:HI or one value"};
  TuneRange r;
  auto lo = parse_number(parts[0], what);
  if (!lo) return lo.error();
  r.lo = r.hi = *lo;
  if (parts.size() == 2) {
    auto hi = parse_number(parts[1], what);
    if (!hi) return hi.error();
    r.hi = *hi;
  }
  if (!(r.lo > 0)) return Error{what + " = '" + text + "': the factors must be > 0 (they scale the limits)"};
  if (r.hi < r.lo) return Error{what + " = '" + text + "': HI < LO"};
  return r;
}

Result<TuneRobust> parse_tune_robust(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Error{"--robust = '" + text + "': expected KEY=LO:HI[:N] (e.g. payload.mass=0:2)"};
  }
  TuneRobust r;
  r.key = text.substr(0, eq);
  const auto parts = split(text.substr(eq + 1), ':');
  if (parts.size() < 2 || parts.size() > 3) {
    return Error{"--robust = '" + text + "': expected KEY=LO:HI[:N] (e.g. payload.mass=0:2)"};
  }
  auto lo = parse_number(parts[0], "--robust " + r.key + " LO");
  if (!lo) return lo.error();
  auto hi = parse_number(parts[1], "--robust " + r.key + " HI");
  if (!hi) return hi.error();
  int n = 3;
  if (parts.size() == 3) {
    auto v = parse_number(parts[2], "--robust " + r.key + " N");
    if (!v) return v.error();
    if (*v != std::floor(*v) || *v < 2 || *v > 50) {
      return Error{"--robust = '" + text + "': N must be a whole number from 2 to 50 (the cases, ends included)"};
    }
    n = static_cast<int>(*v);
  }
  if (!(*hi > *lo)) return Error{"--robust = '" + text + "': HI must exceed LO"};
  for (int i = 0; i < n; ++i) r.values.push_back(*lo + (*hi - *lo) * i / (n - 1));
  r.values.back() = *hi;
  return r;
}

std::vector<std::string> default_tune_profiles() {
  std::vector<std::string> out;
  for (auto f : planners::kFamilies) out.emplace_back(planners::name(f));
  for (const char* s : {"zv", "zvd", "mzv", "ei"}) out.push_back(std::string("trapezoidal+") + s);
  return out;
}

bool tune_uses_jerk(const std::string& profile) {
  auto p = parse_profile_name(profile);
  return p && p->family == planners::name(planners::Family::scurve);
}

bool tune_better(const TunePoint& a, const TunePoint& b) {
  auto cls = [](const TunePoint& p) { return !p.feasible ? 2 : p.settled ? 0 : 1; };
  auto value = [&](const TunePoint& p) {
    switch (cls(p)) {
      case 0: return *p.cycle_time;
      case 1: return p.residual;
      default: return p.saturated_time;
    }
  };
  const int ca = cls(a), cb = cls(b);
  if (ca != cb) return ca < cb;
  const double va = value(a), vb = value(b);
  if (va != vb) return va < vb;
  return a.index < b.index;
}

Result<TuneOutcome> run_tune(const Scenario& s, const TuneOptions& options) {
  const std::string where = s.path.empty() ? s.name : s.path;
  const auto t0 = std::chrono::steady_clock::now();
  if (s.cartesian) return Error{where + ": tune: a path scenario; the tuner plans point-to-point moves"};
  if (s.profile.duration) {
    return Error{where + ": profile.duration: fixed at " + format_number(*s.profile.duration) +
                 " s; the tuner finds the move time from the limits (remove the key)"};
  }
  auto robot = Robot::load(s.robot, s.tool);
  if (!robot) return Error{where + ": robot: " + robot.error().message};
  const auto limits = scenario_limits(s, *robot);

  // the candidates
  TuneOutcome out;
  out.scenario = s.name;
  out.robust = options.robust;
  out.amax_box = options.amax;
  out.jmax_box = options.jmax;
  const bool defaults = options.profiles.empty();
  const std::vector<std::string> names = defaults ? default_tune_profiles() : options.profiles;
  std::vector<Candidate> cands;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& n = names[k];
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(k), n) != names.begin() + k) {
      return Error{"--profiles: '" + n + "' is given twice"};
    }
    auto p = parse_profile_name(n);
    if (!p) return Error{"--profiles: " + p.error().message};
    bool p2p = false;
    for (auto f : planners::kFamilies) p2p = p2p || p->family == planners::name(f);
    if (!p2p) return Error{"--profiles: '" + n + "': not a point-to-point family"};
    Candidate c;
    c.profile = n;
    c.shaped = p->shaper.has_value();
    c.jerk = tune_uses_jerk(n);
    if (!options.amax.fixed()) c.factors.push_back(0);
    if (c.jerk && !options.jmax.fixed()) c.factors.push_back(1);
    cands.push_back(c);
  }
  bool need_jerk = false;
  for (const auto& c : cands) need_jerk = need_jerk || c.jerk;
  std::vector<double> amax0, jmax0;
  for (int i = 0; i < robot->dof(); ++i) {
    const std::string joint = robot->joints()[i].name;
    if (!limits[i].amax) {
      return Error{where + ": profile.amax: none for joint " + joint + "; the tuner scales the scenario's limits"};
    }
    amax0.push_back(*limits[i].amax);
    if (need_jerk && !limits[i].jmax) {
      return Error{where + ": profile.jmax: none for joint " + joint + "; the S-curve's k_j scales it"};
    }
    jmax0.push_back(limits[i].jmax.value_or(0));
  }
  if (options.robust) {
    const std::string& key = options.robust->key;
    if (key == "profile" || key == "profile.type" || key == "profile.amax" || key == "profile.jmax" ||
        key == "profile.shaper") {
      return Error{"--robust: " + key + ": the tuner sets it (the candidates, their limits and the shaper design)"};
    }
    for (double v : options.robust->values) {
      if (auto e = with_override(s, options.robust->key, format_number(v)); !e) {
        return Error{"--robust: " + e.error().message};
      }
    }
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) return Error{options.out_dir + ": cannot create the output directory (" + ec.message() + ")"};
  auto lock = DirectoryLock::acquire(options.out_dir);  // one tuner per directory
  if (!lock) return lock.error();

  // the probe: the scenario as given, whose dominant closed-loop mode the shapers are designed on
  Summary probe_summary;
  {
    RunOptions ro;
    ro.robot = &*robot;
    ro.cancel = options.cancel;
    const std::string dir = (fs::path(options.out_dir) / "probe").string();
    fs::remove_all(dir, ec);
    auto r = run_scenario(s, "", dir, ro);
    if (!r) return r.error();
    ++out.runs;
    if (r->cancelled) {
      out.interrupted = true;
      return out;
    }
    out.probe_profile = r->summary.profile;
    probe_summary = r->summary;
    if (r->summary.ok && r->summary.settling.settled && r->summary.settling.time) {
      out.probe_cycle = r->summary.duration + *r->summary.settling.time;
    }
    const auto& m = r->summary.model;
    if (m && m->closed_loop && m->closed_loop->dominant_natural_frequency && m->closed_loop->dominant_damping_ratio) {
      out.design = TuneDesign{*m->closed_loop->dominant_natural_frequency, *m->closed_loop->dominant_damping_ratio};
    }
  }
  if (!out.design) {
    std::vector<Candidate> kept;
    for (const auto& c : cands) {
      if (!c.shaped) {
        kept.push_back(c);
      } else if (!defaults) {
        fs::remove_all(fs::path(options.out_dir) / "probe", ec);
        return Error{"--profiles: '" + c.profile + "': " + where +
                     " has no closed-loop mode to design a shaper on (a rigid robot)"};
      }
    }
    cands = kept;
  }
  if (cands.empty()) return Error{"--profiles: no candidate left to search"};
  for (const auto& c : cands) out.profiles.push_back(c.profile);

  // the box in log units, per factor
  const std::array<double, 2> lo{std::log(options.amax.lo), std::log(options.jmax.lo)};
  const std::array<double, 2> hi{std::log(options.amax.hi), std::log(options.jmax.hi)};
  auto clamp = [&](std::array<double, 2> x) {
    for (int f = 0; f < 2; ++f) x[f] = std::clamp(x[f], lo[f], hi[f]);
    return x;
  };

  // the axes every round's sweep has: the profile, its limits, the design, the robust key
  std::vector<SweepAxis> axes{{"profile", 0, {}}, {"profile.amax", 0, {}}};
  if (need_jerk) axes.push_back({"profile.jmax", 0, {}});
  if (out.design) axes.push_back({"profile.shaper", 0, {}});
  if (options.robust) axes.push_back({options.robust->key, 0, {}});
  const std::string design_text = out.design ? "[{frequency_hz: " + format_number(out.design->natural_frequency) +
                                                   ", damping_ratio: " + format_number(out.design->damping_ratio) + "}]"
                                             : "";
  const std::size_t cases = options.robust ? options.robust->values.size() : 1;

  std::map<Key, std::size_t> seen;
  std::vector<std::size_t> candidate_of;  // per point
  std::vector<bool> has_h5;               // per point: its runs' run.h5 are still on disk
  std::vector<Summary> worst_case;        // per point: the summary of its worst case's run
  std::vector<std::size_t> worst_index;   // and which case that is
  // run.h5 (~8 MB at 8 kHz) is kept for each candidate's best point so far only: a point
  // that is not its candidate's best never becomes it again (bests only improve)
  auto prune = [&] {
    if (options.keep_runs) return;
    std::vector<std::optional<std::size_t>> best(cands.size());
    for (const auto& p : out.history) {
      auto& b = best[candidate_of[p.index]];
      if (!b || tune_better(p, out.history[*b])) b = p.index;
    }
    for (const auto& p : out.history) {
      if (!has_h5[p.index] || best[candidate_of[p.index]] == p.index) continue;
      for (const auto& r : p.runs) fs::remove(fs::path(options.out_dir) / r / "run.h5", ec);
      has_h5[p.index] = false;
    }
  };
  // runs the new points of a round (those not seen), appends them to the history; false: interrupted
  auto run_round = [&](const std::vector<std::pair<std::size_t, std::array<double, 2>>>& wanted) -> Result<bool> {
    SweepPlan plan;
    char round_name[16];
    std::snprintf(round_name, sizeof round_name, "%02d", out.rounds);
    plan.name = s.name + " tune round " + round_name;
    plan.path = where;
    plan.base = s;
    plan.axes = axes;
    const std::size_t first = out.history.size();
    for (const auto& [c, x] : wanted) {
      const Key k = key_of(c, x);
      if (seen.count(k)) continue;
      seen[k] = out.history.size();
      candidate_of.push_back(c);
      has_h5.push_back(true);
      worst_case.emplace_back();
      worst_index.push_back(0);
      TunePoint p;
      p.index = out.history.size();
      p.round = out.rounds;
      p.profile = cands[c].profile;
      p.amax_scale = std::exp(x[0]);
      p.jmax_scale = cands[c].jerk ? std::exp(x[1]) : 1.0;
      for (double a : amax0) p.amax.push_back(a * p.amax_scale);
      if (need_jerk) {
        for (double j : jmax0) p.jmax.push_back(j * p.jmax_scale);
      }
      for (std::size_t k2 = 0; k2 < cases; ++k2) {
        SweepRun run;
        run.index = plan.runs.size();
        char id[16];
        std::snprintf(id, sizeof id, "r%04zu", run.index);
        run.id = id;
        run.profile = p.profile;
        run.values = {p.profile, list_text(p.amax)};
        if (need_jerk) run.values.push_back(list_text(p.jmax));
        if (out.design) run.values.push_back(design_text);
        if (options.robust) run.values.push_back(format_number(options.robust->values[k2]));
        p.runs.push_back((fs::path("rounds") / round_name / "runs" / id).string());
        plan.runs.push_back(run);
      }
      out.history.push_back(p);
    }
    if (plan.runs.empty()) return true;
    SweepOptions so;
    so.out_dir = (fs::path(options.out_dir) / "rounds" / round_name).string();
    so.jobs = std::max(1, options.jobs);
    so.cancel = options.cancel;
    const std::size_t before = out.runs;
    const int round = out.rounds;
    if (options.progress) so.progress = [&](const SweepProgress& p) { options.progress(round, p, before); };
    fs::remove_all(so.out_dir, ec);
    auto r = run_sweep(plan, so);
    if (!r) return r.error();
    if (r->interrupted) return false;
    out.runs += plan.runs.size();
    // each point's cases, judged together
    for (std::size_t i = first; i < out.history.size(); ++i) {
      TunePoint& p = out.history[i];
      p.feasible = p.settled = true;
      double cycle = 0, settle = 0;
      double worst = -1;  // the worst case: unsettled (infinite cycle) before the longest cycle
      for (std::size_t k2 = 0; k2 < cases; ++k2) {
        const Summary& m = r->rows[(i - first) * cases + k2].parsed;
        const double c = m.ok && m.settling.settled && m.settling.time ? m.duration + *m.settling.time : INFINITY;
        if (c > worst) {
          worst = c;
          worst_case[i] = m;
          worst_index[i] = k2;
        }
        p.move_time = std::max(p.move_time, m.duration);
        p.feasible = p.feasible && m.ok && m.torque.saturated_time == 0;
        p.saturated_time = std::max(p.saturated_time, m.torque.saturated_time);
        for (double f : m.torque.peak_fraction) p.peak_torque_fraction = std::max(p.peak_torque_fraction, f);
        const double band = m.settling.band > 0 ? m.settling.band : 1;
        p.residual = std::max(p.residual, m.settling.peak_deviation / band);
        if (m.settling.settled && m.settling.time) {
          settle = std::max(settle, *m.settling.time);
          cycle = std::max(cycle, m.duration + *m.settling.time);
        } else {
          p.settled = false;
        }
      }
      if (p.settled) {
        p.settling_time = settle;
        p.cycle_time = cycle;
      }
    }
    prune();
    ++out.rounds;
    return true;
  };
  auto finish_interrupted = [&] {
    out.interrupted = true;
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };

  // round 0: the grids
  std::vector<std::pair<std::size_t, std::array<double, 2>>> grid;
  std::vector<std::vector<std::size_t>> grid_points(cands.size());  // per candidate, its grid's point indices
  std::vector<int> grid_n(cands.size(), 1);
  for (std::size_t c = 0; c < cands.size(); ++c) {
    const auto& f = cands[c].factors;
    const int n = f.empty() ? 1 : f.size() == 1 ? kTuneGrid1 : kTuneGrid2;
    grid_n[c] = n;
    const int total = f.size() == 2 ? n * n : n;
    for (int g = 0; g < total; ++g) {
      std::array<double, 2> x{lo[0], lo[1]};
      const int idx[2] = {g % n, g / n};
      for (std::size_t d = 0; d < f.size(); ++d) {
        x[f[d]] = n == 1 ? lo[f[d]] : lo[f[d]] + (hi[f[d]] - lo[f[d]]) * idx[d] / (n - 1);
        if (idx[d] == n - 1) x[f[d]] = hi[f[d]];
      }
      grid.emplace_back(c, x);
    }
  }
  // and the seeds: where a joint's acceleration time (k_a) or jerk time (k_j, the S-curve)
  // is a whole number of periods of the design mode, the zeros of an undamped mode's residual
  // (docs/ARCHITECTURE.md "Tuner files"); a grid coarser than the residual's oscillation misses them
  std::vector<std::pair<std::size_t, std::array<double, 2>>> seeds;
  if (out.design) {
    const double zeta = out.design->damping_ratio;
    const double period = 1 / (out.design->natural_frequency * std::sqrt(std::max(0.0, 1 - zeta * zeta)));
    auto inside = [&](int f, double k) { return k > 0 && std::log(k) >= lo[f] && std::log(k) <= hi[f]; };
    for (std::size_t c = 0; c < cands.size(); ++c) {
      const auto& f = cands[c].factors;
      if (f.empty()) continue;
      const bool free_a = !options.amax.fixed();
      std::vector<double> ka;  // k_a values: the seeds' own, and (the S-curve) the grid's
      if (free_a) {
        for (int i = 0; i < robot->dof(); ++i) {
          if (!limits[i].vmax) continue;
          for (int n = 1; n <= kTuneSeedPeriods; ++n) {
            const double k = *limits[i].vmax / (n * period * amax0[i]);
            if (inside(0, k)) ka.push_back(k);
          }
        }
      }
      if (!cands[c].jerk) {
        for (double k : ka) seeds.emplace_back(c, std::array<double, 2>{std::log(k), lo[1]});
        continue;
      }
      if (!free_a) ka.push_back(options.amax.lo);
      for (const auto& [gc, gx] : grid) {
        if (gc == c && free_a && gx[1] == lo[1]) ka.push_back(std::exp(gx[0]));
      }
      for (double a : ka) {
        if (free_a) seeds.emplace_back(c, std::array<double, 2>{std::log(a), lo[1]});
        if (options.jmax.fixed()) continue;
        for (int i = 0; i < robot->dof(); ++i) {
          for (int n = 1; n <= kTuneSeedPeriods; ++n) {
            const double kj = a * amax0[i] / (n * period * jmax0[i]);
            if (inside(1, kj)) seeds.emplace_back(c, std::array<double, 2>{std::log(a), std::log(kj)});
          }
        }
      }
    }
  }
  // and the scenario's own limits (k = 1), when inside the box: the tuner never reports a
  // candidate worse than it is at the limits it was given
  for (std::size_t c = 0; c < cands.size(); ++c) {
    if (cands[c].factors.empty()) continue;
    const std::array<double, 2> one{0.0, cands[c].jerk ? 0.0 : lo[1]};
    if (clamp(one) == one) seeds.emplace_back(c, one);
  }
  auto round0 = grid;
  round0.insert(round0.end(), seeds.begin(), seeds.end());
  auto r0 = run_round(round0);
  if (!r0) return r0.error();
  if (!*r0) return finish_interrupted();
  for (const auto& [c, x] : grid) grid_points[c].push_back(seen.at(key_of(c, x)));

  // the compass searches: from each candidate's best local minima of its grid
  std::vector<Search> searches;
  for (std::size_t c = 0; c < cands.size(); ++c) {
    const auto& f = cands[c].factors;
    if (f.empty()) continue;
    const int n = grid_n[c];
    const auto& pts = grid_points[c];
    auto at = [&](int i, int j) -> const TunePoint& { return out.history[pts[j * n + i]]; };
    std::vector<std::size_t> minima;
    const int nj = f.size() == 2 ? n : 1;
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < n; ++i) {
        const TunePoint& p = at(i, j);
        bool local = true;
        const int nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[0] >= n || q[1] < 0 || q[1] >= nj) continue;
          if (tune_better(at(q[0], q[1]), p)) local = false;
        }
        if (local) minima.push_back(p.index);
      }
    }
    for (const auto& [sc, sx] : seeds) {
      if (sc != c) continue;
      const std::size_t i = seen.at(key_of(sc, sx));
      if (std::find(minima.begin(), minima.end(), i) == minima.end()) minima.push_back(i);
    }
    std::sort(minima.begin(), minima.end(),
              [&](std::size_t a, std::size_t b) { return tune_better(out.history[a], out.history[b]); });
    for (std::size_t m = 0; m < minima.size() && m < static_cast<std::size_t>(kTuneStarts); ++m) {
      Search sr;
      sr.candidate = c;
      sr.best = minima[m];
      const TunePoint& p = out.history[sr.best];
      sr.centre = {std::log(p.amax_scale), cands[c].jerk ? std::log(p.jmax_scale) : lo[1]};
      for (int d : f) sr.step[d] = (hi[d] - lo[d]) / (n - 1) / 2;
      searches.push_back(sr);
    }
  }
  while (true) {
    std::vector<std::pair<std::size_t, std::array<double, 2>>> wanted;
    for (const auto& sr : searches) {
      if (!sr.active) continue;
      for (int d : cands[sr.candidate].factors) {
        for (double sign : {-1.0, 1.0}) {
          auto x = sr.centre;
          x[d] += sign * sr.step[d];
          x = clamp(x);
          if (key_of(sr.candidate, x) != key_of(sr.candidate, sr.centre)) wanted.emplace_back(sr.candidate, x);
        }
      }
    }
    if (wanted.empty()) break;
    auto r = run_round(wanted);
    if (!r) return r.error();
    if (!*r) return finish_interrupted();
    for (auto& sr : searches) {
      if (!sr.active) continue;
      std::size_t best = sr.best;
      for (int d : cands[sr.candidate].factors) {
        for (double sign : {-1.0, 1.0}) {
          auto x = sr.centre;
          x[d] += sign * sr.step[d];
          x = clamp(x);
          const std::size_t i = seen.at(key_of(sr.candidate, x));
          if (tune_better(out.history[i], out.history[best])) best = i;
        }
      }
      if (best != sr.best) {
        sr.best = best;
        const TunePoint& p = out.history[best];
        sr.centre = {std::log(p.amax_scale), cands[sr.candidate].jerk ? std::log(p.jmax_scale) : lo[1]};
      } else {
        for (auto& h : sr.step) h /= 2;
      }
      ++sr.rounds;
      double h = 0;
      for (int d : cands[sr.candidate].factors) h = std::max(h, sr.step[d]);
      if (h < kTuneMinStep || sr.rounds >= kTuneMaxRounds) sr.active = false;
    }
  }

  // the results
  out.best.assign(cands.size(), 0);
  std::vector<bool> any(cands.size(), false);
  for (const auto& p : out.history) {
    std::size_t c = 0;
    while (cands[c].profile != p.profile) ++c;
    if (!any[c] || tune_better(p, out.history[out.best[c]])) out.best[c] = p.index;
    any[c] = true;
  }
  out.overall = out.best.front();
  for (std::size_t b : out.best) {
    if (tune_better(out.history[b], out.history[out.overall])) out.overall = b;
  }
  std::vector<std::size_t> ok;
  for (const auto& p : out.history) {
    if (p.feasible && p.settled) ok.push_back(p.index);
  }
  std::sort(ok.begin(), ok.end(), [&](std::size_t a, std::size_t b) {
    const auto &pa = out.history[a], &pb = out.history[b];
    if (pa.move_time != pb.move_time) return pa.move_time < pb.move_time;
    if (*pa.settling_time != *pb.settling_time) return *pa.settling_time < *pb.settling_time;
    return a < b;
  });
  double least = INFINITY;
  for (std::size_t i : ok) {
    if (*out.history[i].settling_time < least) {
      out.pareto.push_back(i);
      least = *out.history[i].settling_time;
    }
  }

  // the comparison: the scenario as given, then each candidate's best (its worst case's run)
  out.comparison.scenario = s.name;
  {
    Summary as_given = probe_summary;
    as_given.profile += " (as given)";
    out.comparison.rows.push_back(comparison_row(as_given, (fs::path(options.out_dir) / "probe").string()));
  }
  for (std::size_t b : out.best) {
    const TunePoint& p = out.history[b];
    Summary m = worst_case[b];
    m.profile = p.profile + " k_a=" + fixed_text(p.amax_scale, 4);
    if (cands[candidate_of[b]].jerk) m.profile += " k_j=" + fixed_text(p.jmax_scale, 4);
    out.comparison.rows.push_back(comparison_row(m, (fs::path(options.out_dir) / p.runs[worst_index[b]]).string()));
  }

  // best.yaml: the scenario with the winner's profile; its robot relative to out_dir
  const TunePoint& w = out.history[out.overall];
  std::vector<std::pair<std::string, std::string>> ov{{"profile.type", w.profile}, {"profile.amax", list_text(w.amax)}};
  if (tune_uses_jerk(w.profile)) ov.emplace_back("profile.jmax", list_text(w.jmax));
  if (out.design) ov.emplace_back("profile.shaper", design_text);
  auto tuned = with_overrides(s, ov);
  if (!tuned) return Error{"tune: the best point's scenario: " + tuned.error().message};
  YAML::Node root = YAML::Load(tuned->text);
  root["name"] = s.name + "_tuned";
  root.remove("checks");  // they judged the scenario's own profiles, not the tuned one
  root["robot"] = fs::relative(fs::absolute(s.robot), fs::absolute(options.out_dir)).string();
  YAML::Emitter em;
  em << root;
  std::ostringstream best_yaml;
  best_yaml << "# " << s.name << ", tuned by `trajsim tune` for the least cycle time (move + settling within "
            << format_number(s.band) << " m)\n# " << w.profile << ": k_a = " << format_number(w.amax_scale);
  if (tune_uses_jerk(w.profile)) best_yaml << ", k_j = " << format_number(w.jmax_scale);
  best_yaml << "; move " << format_number(w.move_time) << " s";
  if (w.cycle_time) best_yaml << ", cycle " << format_number(*w.cycle_time) << " s";
  best_yaml << " (" << out.runs << " runs; tune.md has the search)\n" << em.c_str() << "\n";

  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::pair<const char*, std::string> files[] = {{"history.csv", tune_history_csv(out)},
                                                       {"pareto.csv", tune_pareto_csv(out)},
                                                       {"tune.md", tune_markdown(out)},
                                                       {"tune.json", tune_json(out)},
                                                       {"best.yaml", best_yaml.str()}};
  for (const auto& [name, text] : files) {
    if (auto e = write_file_atomic((fs::path(options.out_dir) / name).string(), text)) return *e;
  }
  if (auto e = write_comparison(out.comparison, options.out_dir)) return *e;
  return out;
}

// ---------------------------------------------------------------- tables

namespace {

std::string opt(const std::optional<double>& v) { return v ? format_number(*v) : ""; }

ordered_json point_json(const TunePoint& p) {
  ordered_json j;
  j["index"] = p.index;
  j["round"] = p.round;
  j["profile"] = p.profile;
  j["amax_scale"] = p.amax_scale;
  j["jmax_scale"] = p.jmax_scale;
  j["amax"] = p.amax;
  j["jmax"] = p.jmax;
  j["feasible"] = p.feasible;
  j["settled"] = p.settled;
  j["move_time"] = p.move_time;
  j["settling_time"] = p.settling_time ? ordered_json(*p.settling_time) : ordered_json(nullptr);
  j["cycle_time"] = p.cycle_time ? ordered_json(*p.cycle_time) : ordered_json(nullptr);
  j["residual"] = p.residual;
  j["peak_torque_fraction"] = p.peak_torque_fraction;
  j["saturated_time"] = p.saturated_time;
  j["runs"] = p.runs;
  return j;
}

// the best unshaped candidate's best point, if any
std::optional<std::size_t> best_unshaped(const TuneOutcome& t) {
  std::optional<std::size_t> b;
  for (std::size_t c = 0; c < t.profiles.size(); ++c) {
    if (t.profiles[c].find('+') != std::string::npos) continue;
    if (!b || tune_better(t.history[t.best[c]], t.history[*b])) b = t.best[c];
  }
  return b;
}

}  // namespace

std::string tune_history_csv(const TuneOutcome& t) {
  std::ostringstream os;
  os << "index,round,profile,amax_scale [1],jmax_scale [1],amax [joint unit/s^2],jmax [joint unit/s^3],feasible,settled,"
        "move_time [s],settling_time [s],cycle_time [s],residual [1],peak_torque_fraction [1],saturated_time [s],runs\n";
  for (const auto& p : t.history) {
    std::string runs;
    for (const auto& r : p.runs) {
      if (!runs.empty()) runs += ';';
      runs += r;
    }
    os << p.index << ',' << p.round << ',' << p.profile << ',' << format_number(p.amax_scale) << ','
       << format_number(p.jmax_scale) << ',' << joined(p.amax, ";") << ',' << joined(p.jmax, ";") << ','
       << (p.feasible ? 1 : 0) << ',' << (p.settled ? 1 : 0) << ',' << format_number(p.move_time) << ','
       << opt(p.settling_time) << ',' << opt(p.cycle_time) << ',' << format_number(p.residual) << ','
       << format_number(p.peak_torque_fraction) << ',' << format_number(p.saturated_time) << ',' << runs << '\n';
  }
  return os.str();
}

std::string tune_pareto_csv(const TuneOutcome& t) {
  std::ostringstream os;
  os << "index,profile,amax_scale [1],jmax_scale [1],move_time [s],settling_time [s],cycle_time [s]\n";
  for (std::size_t i : t.pareto) {
    const auto& p = t.history[i];
    os << p.index << ',' << p.profile << ',' << format_number(p.amax_scale) << ',' << format_number(p.jmax_scale) << ','
       << format_number(p.move_time) << ',' << format_number(*p.settling_time) << ',' << format_number(*p.cycle_time)
       << '\n';
  }
  return os.str();
}

std::string tune_markdown(const TuneOutcome& t) {
  // a factor, marked when it lies on its box's edge (the box may be too small)
  auto factor = [](double k, const TuneRange& box) {
    std::string s = fixed_text(k, 4);
    if (!box.fixed() && (std::abs(std::log(k / box.lo)) < 1e-9 || std::abs(std::log(k / box.hi)) < 1e-9)) {
      s += " (edge)";
    }
    return s;
  };
  std::ostringstream os;
  os << "# Tune: " << t.scenario << "\n\n";
  os << "The box: k_a (amax) in [" << format_number(t.amax_box.lo) << ", " << format_number(t.amax_box.hi)
     << "], k_j (the S-curve's jmax) in [" << format_number(t.jmax_box.lo) << ", " << format_number(t.jmax_box.hi)
     << "] times the scenario's limits; \"(edge)\": the best "
     << "point lies on the box's edge, and a wider box may do better.\n";
  if (t.design) {
    os << "Shapers designed on the dominant closed-loop mode of the scenario as given: "
       << fixed_text(t.design->natural_frequency, 4) << " Hz natural, zeta " << fixed_text(t.design->damping_ratio, 4)
       << ".\n";
  } else {
    os << "A rigid robot: no closed-loop mode, no shaped candidates.\n";
  }
  if (t.robust) {
    os << "Robust: every point is judged on its worst case over " << t.robust->key << " =";
    for (double v : t.robust->values) os << " " << format_number(v);
    os << " (the shapers designed on the scenario as given).\n";
  }
  os << t.history.size() << " points, " << t.runs << " runs (the probe included), " << t.rounds << " rounds.\n\n";
  os << "| candidate | k_a | k_j | move [s] | settling [s] | cycle [s] | peak torque [% of limit] | points |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t c = 0; c < t.profiles.size(); ++c) {
    const TunePoint& p = t.history[t.best[c]];
    std::size_t n = 0;
    for (const auto& q : t.history) n += q.profile == t.profiles[c];
    os << "| " << t.profiles[c] << (t.best[c] == t.overall ? " **(best)**" : "") << " | "
       << factor(p.amax_scale, t.amax_box) << " | "
       << (tune_uses_jerk(p.profile) ? factor(p.jmax_scale, t.jmax_box) : "-") << " | " << fixed_text(p.move_time, 4)
       << " | ";
    if (!p.feasible) {
      os << "infeasible (saturated " << fixed_text(p.saturated_time, 4) << " s) | - | ";
    } else if (!p.settled) {
      os << "never (residual " << fixed_text(p.residual, 2) << " x band) | - | ";
    } else {
      os << fixed_text(*p.settling_time, 4) << " | " << fixed_text(*p.cycle_time, 4) << " | ";
    }
    os << fixed_text(100 * p.peak_torque_fraction, 1) << " | " << n << " |\n";
  }
  const TunePoint& w = t.history[t.overall];
  os << "\nBest: " << w.profile;
  if (w.cycle_time) os << ", cycle " << fixed_text(*w.cycle_time, 4) << " s";
  os << " (best.yaml).";
  os << " The scenario as given (" << t.probe_profile << ", its own limits" << (t.robust ? ", its own case only" : "")
     << "): " << (t.probe_cycle ? "cycle " + fixed_text(*t.probe_cycle, 4) + " s." : std::string("never settles."));
  if (auto b = best_unshaped(t); b && *b != t.overall && w.cycle_time && t.history[*b].cycle_time) {
    const double cb = *t.history[*b].cycle_time;
    os << " The best unshaped, " << t.history[*b].profile << ", cycles in " << fixed_text(cb, 4) << " s: the best is "
       << fixed_text(100 * (cb - *w.cycle_time) / cb, 1) << " % shorter.";
  }
  os << "\n\n## Pareto set (move time, settling time)\n\n| point | candidate | k_a | k_j | move [s] | settling [s] | "
        "cycle [s] |\n|---:|---|---:|---:|---:|---:|---:|\n";
  for (std::size_t i : t.pareto) {
    const auto& p = t.history[i];
    os << "| " << p.index << " | " << p.profile << " | " << fixed_text(p.amax_scale, 4) << " | "
       << (tune_uses_jerk(p.profile) ? fixed_text(p.jmax_scale, 4) : "-") << " | " << fixed_text(p.move_time, 4)
       << " | " << fixed_text(*p.settling_time, 4) << " | " << fixed_text(*p.cycle_time, 4) << " |\n";
  }
  return os.str();
}

std::string tune_json(const TuneOutcome& t) {
  ordered_json j;
  j["scenario"] = t.scenario;
  j["design"] = t.design ? ordered_json{{"natural_frequency", t.design->natural_frequency},
                                        {"damping_ratio", t.design->damping_ratio}}
                         : ordered_json(nullptr);
  j["profiles"] = t.profiles;
  j["box"] = {{"amax_scale", {t.amax_box.lo, t.amax_box.hi}}, {"jmax_scale", {t.jmax_box.lo, t.jmax_box.hi}}};
  j["as_given"] = {{"profile", t.probe_profile},
                   {"cycle_time", t.probe_cycle ? ordered_json(*t.probe_cycle) : ordered_json(nullptr)}};
  if (t.robust) {
    j["robust"] = {{"key", t.robust->key}, {"values", t.robust->values}};
  } else {
    j["robust"] = nullptr;
  }
  j["runs"] = t.runs;
  j["rounds"] = t.rounds;
  j["best"] = ordered_json::object();
  for (std::size_t c = 0; c < t.profiles.size(); ++c) j["best"][t.profiles[c]] = point_json(t.history[t.best[c]]);
  j["overall"] = point_json(t.history[t.overall]);
  auto b = best_unshaped(t);
  j["best_unshaped"] = b ? point_json(t.history[*b]) : ordered_json(nullptr);
  j["pareto"] = t.pareto;
  return json_text(j) + "\n";
}

}  // namespace trajsim::sim
