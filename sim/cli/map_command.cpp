#include "map_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>

#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/input_file.hpp"
#include "cli_util.hpp"
#include "trajsim/planners/planner.hpp"
#include "trajsim/render/advantage_map.hpp"
#include "trajsim/render/report.hpp"
#include "trajsim/campaign/residual.hpp"
#include "trajsim/planners/shaper.hpp"

namespace trajsim::cli {
namespace {

namespace fs = std::filesystem;

struct MapOptions {
  std::string dir, x, y, profiles = "scurve,trapezoidal", out, band = "0.4,0.6", title;
};

// STEM.csv and STEM.md into the output directory, then the two plots (draw(out, title));
// prints the table and what was written
int write_outputs(const MapOptions& o, const std::string& stem, const std::string& csv, const std::string& md,
                  std::chrono::steady_clock::time_point t0,
                  const std::function<Result<std::vector<std::string>>(const std::string&, const std::string&)>& draw) {
  const std::string out = o.out.empty() ? o.dir : o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (auto e = sim::write_file_atomic((fs::path(out) / (stem + ".csv")).string(), csv)) return fail("map", *e);
  if (auto e = sim::write_file_atomic((fs::path(out) / (stem + ".md")).string(), md)) return fail("map", *e);
  auto plots = draw(out, o.title.empty() ? fs::path(o.dir).filename().string() : o.title);
  if (!plots) {
    std::fprintf(stderr, "trajsim map: %s\n", plots.error().message.c_str());
    return 1;
  }
  // a page of the plots and the table, to look at or send
  std::vector<std::string> relative;
  for (const auto& p : *plots) relative.push_back(fs::path(p).lexically_relative(out).string());
  const std::string title = o.title.empty() ? fs::path(o.dir).filename().string() : o.title;
  if (auto e = sim::write_file_atomic((fs::path(out) / (stem + ".html")).string(),
                                      sim::sweep_page_html(title, md, relative))) {
    return fail("map", *e);
  }
  std::fputs(md.c_str(), stdout);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\nwrote %s/%s.{csv,md,html}, %s, %s (%.2f s)\n", out.c_str(), stem.c_str(), (*plots)[0].c_str(),
              (*plots)[1].c_str(), wall);
  return 0;
}

// one axis: every profile's settling and cycle time against x
int run_lines(const MapOptions& o, const std::string& csv, std::chrono::steady_clock::time_point t0) {
  auto l = sim::profile_lines(csv, o.x);
  if (!l) return fail("map", l.error());
  return write_outputs(
      o, "lines", sim::profile_lines_csv(*l), sim::profile_lines_markdown(*l), t0,
      [&](const std::string& out, const std::string& title) { return sim::write_profile_line_plots(*l, out, title); });
}

int run_map(const MapOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string table = (fs::path(o.dir) / "sweep.csv").string();
  if (!fs::exists(table)) return fail("map", Error{o.dir + "/sweep.csv: cannot read (run `trajsim sweep` first)"});
  auto text = sim::read_input_file(table, sim::kMaxTableBytes, "sweep table");
  if (!text) return fail("map", text.error());
  const auto comma = o.profiles.find(',');
  if (comma == std::string::npos) return fail("map", Error{"--profiles: two profiles a,b are needed"});
  const std::string a = o.profiles.substr(0, comma), b = o.profiles.substr(comma + 1);
  auto band = parse_list("--band", o.band);
  if (!band) return fail("map", band.error());
  if (band->size() != 2 || !((*band)[0] < (*band)[1]))
    return fail("map", Error{"--band: two fractions lo,hi with lo < hi"});
  if (o.y.empty()) return run_lines(o, *text, t0);
  auto m = sim::advantage_map(*text, o.x, o.y, a, b);
  if (!m) return fail("map", m.error());
  return write_outputs(o, "map", sim::advantage_map_csv(*m), sim::advantage_map_markdown(*m, (*band)[0], (*band)[1]),
                       t0, [&](const std::string& out, const std::string& title) {
                         return sim::write_advantage_plots(*m, out, title, (*band)[0], (*band)[1]);
                       });
}

struct ResidualOptions {
  std::string profile = "trapezoidal";
  double q0 = 0, qf = 1, zeta = 0, fmin = 0.25, fmax = 10;
  std::optional<double> vmax, amax, jmax, duration;
  int steps = 40;
  std::string csv;
  std::vector<std::string> shapers;  // --shaper TYPE:F[:ZETA], convolved
};

int run_residual(const ResidualOptions& o) {
  const auto family = planners::family_from_name(o.profile);
  if (!family) return fail("residual", Error{"--profile: '" + o.profile + "' is not a point-to-point profile"});
  planners::AxisRequest r;
  r.q0 = o.q0;
  r.qf = o.qf;
  r.limits.vmax = o.vmax;
  r.limits.amax = o.amax;
  r.limits.jmax = o.jmax;
  r.duration = o.duration;
  auto p = planners::plan(*family, r);
  if (!p) return fail("residual", p.error());
  if (!(o.fmin > 0 && o.fmax > o.fmin && o.steps >= 1 && o.zeta >= 0 && o.zeta < 1)) {
    return fail("residual", Error{"--fmin > 0, --fmax > --fmin, --steps >= 1 and 0 <= --zeta < 1 are required"});
  }
  // shaped: the curve is the shaped move's, beside it the percentage of the unshaped residual
  // (the shaper's sensitivity curve, V(f) = R_shaped / R_unshaped)
  std::string label = o.profile;
  std::optional<planners::Shaper> shaper;
  for (const auto& text : o.shapers) {
    auto d = parse_shaper(text);
    if (!d) return fail("residual", d.error());
    shaper = shaper ? planners::convolve(*shaper, *d) : std::move(d).value();
    label += "+" + text.substr(0, text.find(':'));
  }
  std::optional<planners::Profile> shaped;
  if (shaper) {
    auto q = planners::shape(*p, *shaper);
    if (!q) return fail("residual", Error{"--shaper: " + q.error().message});
    shaped = std::move(q).value();
  }
  const planners::Profile& move = shaped ? *shaped : *p;
  // the reference amplitude: the trapezoid-envelope 4 a_peak / w^2 is profile-specific; report R
  // and R w^2 / (a_peak) (the dimensionless residual per unit peak acceleration)
  const double apeak = move.peaks().acceleration;
  std::ostringstream os;
  // (the residual in the unit of --q0 and --qf, u: units are the user's)
  os << "f [Hz],f_times_T [1],residual [u],residual_w2_over_apeak [1]" << (shaper ? ",percent_of_unshaped [%]" : "")
     << "\n";
  std::printf("%s %g -> %g: T = %.6g s, peak |a| %.6g, zeta %g\n%10s %10s %14s %14s%s\n", label.c_str(), o.q0, o.qf,
              move.duration(), apeak, o.zeta, "f [Hz]", "f T", "R", "R w^2 / a_pk", shaper ? "  % of unshaped" : "");
  for (int k = 0; k <= o.steps; ++k) {
    const double f = o.fmin + (o.fmax - o.fmin) * k / o.steps, w = 2 * M_PI * f;
    const double res = sim::residual_amplitude(move, f, o.zeta);
    const double scaled = apeak > 0 ? res * w * w / apeak : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g", f, f * move.duration(), res, scaled);
    os << line;
    std::printf("%10.4f %10.4f %14.6e %14.6f", f, f * move.duration(), res, scaled);
    if (shaper) {
      // the shaper's own V(f); the transforms' ratio, which equals it, is 0/0 at the profile's zeros
      const double v = 100 * planners::shaper_residual(*shaper, f, o.zeta);
      std::snprintf(line, sizeof line, ",%.9g", v);
      os << line;
      std::printf(" %15.4f", v);
    }
    os << "\n";
    std::printf("\n");
  }
  if (!o.csv.empty()) {
    if (auto e = sim::write_file_atomic(o.csv, os.str())) return fail("residual", *e);
  }
  return 0;
}

}  // namespace

std::function<int()> add_map_command(CLI::App& app) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "map",
      "Heatmaps of one profile's settling and cycle advantage over another, or (one axis) every profile's times, from a sweep");
  cmd->add_option("sweep_dir", o->dir, "a finished sweep's output directory (holds sweep.csv)")->required();
  cmd->add_option("--x", o->x, "swept key on the x axis (a sweep.csv column)")->required();
  cmd->add_option("--y", o->y,
                  "swept key on the y axis; without it, every profile's settling and cycle time against --x "
                  "(lines.{csv,md}, settling_time.png, cycle_time.png)");
  cmd->add_option("--profiles", o->profiles, "a,b: the advantage of a over b (default scurve,trapezoidal)");
  cmd->add_option("--band", o->band, "lo,hi: the settling-advantage band to mark (default 0.4,0.6)");
  cmd->add_option("--title", o->title, "plot title (default: the directory name)");
  cmd->add_option("--out", o->out, "output directory (default: the sweep directory)");
  return [o] { return run_map(*o); };
}

std::function<int()> add_residual_command(CLI::App& app) {
  auto o = std::make_shared<ResidualOptions>();
  CLI::App* cmd = app.add_subcommand("residual",
                                     "Residual vibration of a planned move on an oscillator, against frequency");
  cmd->add_option("--profile", o->profile, "cubic quintic septic trapezoidal scurve");
  cmd->add_option("--q0", o->q0, "start");
  cmd->add_option("--qf", o->qf, "goal");
  cmd->add_option("--vmax", o->vmax, "velocity limit");
  cmd->add_option("--amax", o->amax, "acceleration limit");
  cmd->add_option("--jmax", o->jmax, "jerk limit");
  cmd->add_option("--duration", o->duration, "fitted duration [s]");
  cmd->add_option("--zeta", o->zeta, "the oscillator's damping ratio (default 0)");
  cmd->add_option("--fmin", o->fmin, "lowest frequency [Hz]");
  cmd->add_option("--fmax", o->fmax, "highest frequency [Hz]");
  cmd->add_option("--steps", o->steps, "frequency steps");
  cmd->add_option("--csv", o->csv, "write the curve as CSV");
  cmd->add_option("--shaper", o->shapers,
                  "TYPE:FREQUENCY_HZ[:DAMPING_RATIO]: the shaped move's curve, and the shaper's residual in % of "
                  "the unshaped one (repeatable: convolved)");
  return [o] { return run_residual(*o); };
}

}  // namespace trajsim::cli
