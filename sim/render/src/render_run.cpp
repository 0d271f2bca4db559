#include "trajsim/render/render_run.hpp"

#include <sys/stat.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "trajsim/io/interrupted.hpp"
#include "trajsim/io/atomic_path.hpp"
#include "trajsim/io/text.hpp"
#include "trajsim/io/version.hpp"
#include "trajsim/metrics/path_deviation.hpp"
#include "trajsim/model/compliance.hpp"
#include "trajsim/records/h5_recorder.hpp"
#include "trajsim/records/results_table.hpp"
#include "trajsim/render/frame_workers.hpp"
#include "trajsim/render/plots.hpp"
#include "trajsim/render/report.hpp"
#include "trajsim/render/video.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// trace colours: the intended path a thin green line, the simulated path a wider orange
// one over it (where they coincide only orange shows; where the tool strays, green does)
constexpr Rgba kReferenceRgba = {0.1f, 0.7f, 0.25f, 1.0f};
constexpr Rgba kMeasuredRgba = {0.9f, 0.3f, 0.0f, 1.0f};
// poses sampled per run when fitting the automatic camera
constexpr std::size_t kFitPoses = 200;
// plot files of a run, in report order (plots.hpp)
constexpr const char* kRunPlots[] = {
    "tool_deviation.png", "tool_path.png", "q.png",      "qd.png",         "qdd.png",
    "jerk.png",           "error.png",     "torque.png", "deflection.png", "tool_acceleration.png"};

std::string where(const Scenario& s) { return s.path.empty() ? s.name : s.path; }

std::optional<Error> check_options(const RenderOptions& o, bool comparison) {
  const auto even = [](int v) { return v > 0 && v % 2 == 0; };
  if (!even(o.width) || !even(o.height)) {
    return Error{"render: size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                 ": width and height must be positive and even (H.264 yuv420p)"};
  }
  if (comparison && (!even(o.tile_width) || !even(o.tile_height))) {
    return Error{"render: tile size " + std::to_string(o.tile_width) + "x" + std::to_string(o.tile_height) +
                 ": width and height must be positive and even"};
  }
  if (!(o.fps > 0) || !std::isfinite(o.fps) || o.fps > 1000) {
    return Error{"render: " + invalid("fps", o.fps, "must be in (0, 1000]").message};
  }
  if (o.camera.mode == CameraSpec::Mode::fixed && !(o.camera.distance > 0)) {
    return Error{"render: " +
                 invalid("camera.distance", o.camera.distance, "a fixed camera needs distance > 0").message};
  }
  if (!std::isfinite(o.camera.distance) || o.camera.distance < 0) {
    return Error{"render: " + invalid("camera.distance", o.camera.distance, "must be >= 0").message};
  }
  return std::nullopt;
}

// the robot as simulated: the scenario's compliance applied (the payload changes no geometry)
Result<Robot> plant_of(const Scenario& s) {
  auto robot = Robot::load(s.robot, s.tool);
  if (!robot) return Error{where(s) + ": robot: " + robot.error().message};
  auto plant = apply_compliance(*robot, s.compliance, s.start, where(s));
  if (!plant) return plant.error();
  return plant;
}

// progress on stderr when it is a terminal: frames, rate, ETA
class Progress {
 public:
  Progress(std::string label, long total, bool quiet)
      : label_(std::move(label)), total_(total), enabled_(!quiet && ::isatty(STDERR_FILENO)), start_(Clock::now()) {}

  void update(long done) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0;
    std::fprintf(stderr, "\r\033[K%s: frame %ld/%ld, %.1f fps, ETA %.0f s", label_.c_str(), done, total_, rate,
                 rate > 0 ? (total_ - done) / rate : 0.0);
    std::fflush(stderr);
  }

  void finish(const std::string& what) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "\r\033[K%s: %ld frames in %.1f s (%.1f fps)%s\n", label_.c_str(), total_, elapsed,
                 elapsed > 0 ? total_ / elapsed : 0.0, what.c_str());
  }

 private:
  std::string label_;
  long total_;
  bool enabled_;
  Clock::time_point start_, last_{};
};

// how the frames were drawn, for the progress line
std::string workers_text(const FrameStats& stats) {
  if (stats.workers == 0) return ", in this process";
  std::string text = ", " + std::to_string(stats.workers) + (stats.workers == 1 ? " worker" : " workers");
  if (stats.threads && *stats.threads > 0) {
    text += " x " + std::to_string(*stats.threads) + " rasterizer thread" + (*stats.threads == 1 ? "" : "s");
  }
  return text;
}

// the width of the simulated path's line [px]: 4 px at 720 rows, at least 2
double trace_width(int height) { return std::max(2.0, 4.0 * height / 720); }

// the indices of the points Douglas-Peucker keeps at `tolerance` [m] (first and last always)
std::vector<std::size_t> simplified(const std::vector<Eigen::Vector3d>& p, double tolerance) {
  const std::size_t n = p.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    const Eigen::Vector3d ab = p[b] - p[a];
    const double len2 = ab.squaredNorm();
    double worst = -1;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const Eigen::Vector3d ap = p[i] - p[a];
      const double s = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d = (ap - s * ab).norm();
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tolerance) {
      keep[at] = 1;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(i);
  }
  return out;
}

// a recorded run ready to be drawn: poses, tool paths, phase
class RecordedRun {
 public:
  static Result<RecordedRun> load(const Robot& plant, const std::string& run_dir, const Scenario& s,
                                  const std::string& label) {
    RecordedRun r(plant);
    r.label_ = label;
    const std::string h5 = (fs::path(run_dir) / "run.h5").string();
    auto data = read_run_h5(h5);
    if (!data) return data.error();
    r.run_ = std::move(data).value();
    if (r.run_.rows() == 0) return Error{h5 + ": no samples"};
    if (static_cast<int>(r.run_.q.cols) != plant.dof()) {
      return Error{h5 + ": " + std::to_string(r.run_.q.cols) + " joints, the robot " + plant.name() + " has " +
                   std::to_string(plant.dof())};
    }
    if (r.label_.empty()) r.label_ = r.run_.attributes.profile;
    // the move duration and the outcome from summary.json, when there
    r.move_duration_ = std::max(0.0, r.run_.time.back() - s.hold);
    std::ifstream in(fs::path(run_dir) / "summary.json");
    if (in) {
      std::stringstream text;
      text << in.rdbuf();
      if (auto sum = parse_summary(text.str())) r.summary_ = std::move(sum).value();
    }
    if (r.summary_) r.move_duration_ = r.summary_->duration;
    r.build_paths(s);
    r.build_figures(s);
    return r;
  }

  const RunData& data() const { return run_; }
  const std::string& label() const { return label_; }
  double move_duration() const { return move_duration_; }
  double start_time() const { return run_.time.front(); }
  double end_time() const { return run_.time.back(); }
  const std::optional<Summary>& summary() const { return summary_; }

  // the recorded sample nearest to t (clamped to the recording)
  std::size_t sample_at(double t) const {
    const auto& time = run_.time;
    auto it = std::lower_bound(time.begin(), time.end(), t);
    if (it == time.end()) return time.size() - 1;
    std::size_t i = static_cast<std::size_t>(it - time.begin());
    if (i > 0 && t - time[i - 1] <= time[i] - t) --i;
    return i;
  }

  // the full qpos of sample i: the controlled joints as recorded; passive joints as recorded
  // (run.h5's /measured/deflection), or at their static deflection in files without it
  const std::vector<double>& qpos(std::size_t i) {
    const mjModel* m = plant_.model();
    qpos_.assign(m->qpos0, m->qpos0 + m->nq);
    q_.resize(plant_.dof());
    for (int j = 0; j < plant_.dof(); ++j) q_[j] = run_.q(i, j);
    const auto& passive = plant_.passive_joints();
    if (!passive.empty() && run_.deflection.rows == run_.rows() && run_.deflection.cols == passive.size()) {
      for (int j = 0; j < plant_.dof(); ++j) qpos_[plant_.joints()[j].qpos_adr] = q_[j];
      for (std::size_t p = 0; p < passive.size(); ++p) qpos_[passive[p].qpos_adr] = run_.deflection(i, p);
      return qpos_;
    }
    if (rest_) {
      if (!rest_->set(q_)) {
        std::copy(rest_->data()->qpos, rest_->data()->qpos + m->nq, qpos_.begin());
        return qpos_;
      }
      ++rest_failures_;  // no equilibrium: drawn undeflected
    }
    for (int j = 0; j < plant_.dof(); ++j) qpos_[plant_.joints()[j].qpos_adr] = q_[j];
    return qpos_;
  }

  Eigen::Vector3d tool(std::size_t i) const { return {run_.tool(i, 0), run_.tool(i, 1), run_.tool(i, 2)}; }
  Eigen::Vector3d tool_ref(std::size_t i) const {
    return {run_.tool_ref(i, 0), run_.tool_ref(i, 1), run_.tool_ref(i, 2)};
  }

  // the intended path (whole run) and the simulated path up to sample i, as traces
  void traces(std::size_t i, double width, std::vector<Trace>& out) {
    const auto upto = std::upper_bound(measured_index_.begin(), measured_index_.end(), i) - measured_index_.begin();
    measured_now_.assign(measured_.begin(), measured_.begin() + upto);
    measured_now_.push_back(tool(i));
    Trace measured{measured_now_, kMeasuredRgba};
    measured.line_width = width;
    measured.depth_bias = 2e-3;  // over the intended path where they coincide
    Trace reference{reference_, kReferenceRgba};
    reference.line_width = std::max(1.0, 0.5 * width);
    out.push_back(reference);
    out.push_back(measured);
  }

  // overlay text: the phase of the move at time t, and in the hold whether the tool has
  // settled (summary.json's settling.time: from then on it stays within the band)
  std::string phase(double t) const {
    if (t > end_time() + 1e-9) return "ended at " + format_value("%.3f s", end_time());
    if (t < move_duration_) return "move (T = " + format_value("%.3f s)", move_duration_);
    const double since = t - move_duration_;
    if (summary_ && summary_->settling.time && since >= *summary_->settling.time - 1e-9) {
      return "settled at T + " + format_value("%.3f s", *summary_->settling.time);
    }
    if (summary_ && !summary_->settling.settled && t >= end_time() - 1e-9) return "not settled in the hold";
    return "settling, t - T = " + format_value("%.3f s", since);
  }

  // whether sample i lies in the move [0, T]: the metrics' rule (metrics.hpp), within a
  // tolerance of a thousandth of the sample period
  bool in_move(std::size_t i) const { return run_.time[i] <= move_duration_ + tolerance_; }
  // |tool - tool_ref| at sample i and its maximum over the move samples up to i [m]: the
  // summary's tracking.tool_max at the end of the move
  double tool_error(std::size_t i) const { return (tool(i) - tool_ref(i)).norm(); }
  double tool_error_max(std::size_t i) const { return tool_error_max_[i]; }
  // path scenarios: the tool's distance to the intended curve and its maximum over the move
  // samples up to i [m] (summary.json path.max_deviation at the end of the move); unset else
  std::optional<double> path_deviation(std::size_t i) const {
    if (curve_.empty()) return std::nullopt;
    return path_deviation_[i];
  }
  std::optional<double> path_deviation_max(std::size_t i) const {
    if (curve_.empty()) return std::nullopt;
    return path_deviation_max_[i];
  }
  // the tool's distance from the settling target (the plant at rest at the final reference:
  // the metrics' target, static sag included) [m]
  double from_target(std::size_t i) const { return (tool(i) - target_).norm(); }
  double band() const { return band_; }

  std::optional<std::string> failure() const {
    if (summary_ && !summary_->ok) return summary_->error.value_or("failed");
    return std::nullopt;
  }

  long rest_failures() const { return rest_failures_; }

 private:
  explicit RecordedRun(const Robot& plant) : plant_(plant) {
    if (!plant_.passive_joints().empty()) rest_ = std::make_shared<RestPose>(plant_);
  }

  // the figures the overlay shows: the running maxima over the move, the settling target
  void build_figures(const Scenario& s) {
    band_ = summary_ && summary_->settling.band > 0 ? summary_->settling.band : s.band;
    if (run_.rows() >= 2) tolerance_ = 1e-3 * (run_.time[1] - run_.time[0]);
    if (s.cartesian) curve_ = s.cartesian->glyph.curve;
    const std::size_t n = run_.rows();
    tool_error_max_.assign(n, 0.0);
    // each sample's distance to the curve, once (O(curve) a sample), and its running maximum
    path_deviation_.clear();
    for (std::size_t i = 0; i < n && !curve_.empty(); ++i)
      path_deviation_.push_back(point_polyline_distance(tool(i), curve_));
    path_deviation_max_.assign(path_deviation_.size(), 0.0);
    double e = 0, p = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (in_move(i)) {
        e = std::max(e, tool_error(i));
        if (!curve_.empty()) p = std::max(p, path_deviation_[i]);
      }
      tool_error_max_[i] = e;
      if (!curve_.empty()) path_deviation_max_[i] = p;
    }
    std::vector<double> goal(plant_.dof());
    for (int j = 0; j < plant_.dof(); ++j) goal[j] = run_.q_ref(n - 1, j);
    RestPose rest(plant_);
    if (auto err = rest.set(goal)) {
      target_ = tool_ref(n - 1);  // no equilibrium: the kinematic goal
    } else {
      target_ = rest.tool();
    }
  }

  // tool paths thinned by Douglas-Peucker: the polyline stays within 0.1% of the
  // model's size of every recorded point (1 mm for the UR5), so a smooth path
  // needs few segments
  void build_paths(const Scenario& s) {
    const double tolerance = 1e-3 * plant_.model()->stat.extent;
    std::vector<Eigen::Vector3d> ref(run_.rows()), meas(run_.rows());
    for (std::size_t i = 0; i < run_.rows(); ++i) {
      ref[i] = tool_ref(i);
      meas[i] = tool(i);
    }
    // the intended path: a path scenario's curve itself (the Omega), else the tool's reference
    if (s.cartesian) ref = s.cartesian->glyph.curve;
    for (std::size_t i : simplified(ref, tolerance)) reference_.push_back(ref[i]);
    measured_index_ = simplified(meas, tolerance);
    for (std::size_t i : measured_index_) measured_.push_back(meas[i]);
  }

  Robot plant_;
  std::shared_ptr<RestPose> rest_;  // shared: RecordedRun is moved into a Result
  RunData run_;
  std::string label_;
  double move_duration_ = 0;
  std::optional<Summary> summary_;
  std::vector<Eigen::Vector3d> reference_, measured_, measured_now_;
  std::vector<std::size_t> measured_index_;
  std::vector<double> qpos_, q_;
  long rest_failures_ = 0;
  std::vector<Eigen::Vector3d> curve_;  // the intended curve at full resolution (path scenarios)
  std::vector<double> tool_error_max_, path_deviation_, path_deviation_max_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double band_ = 0, tolerance_ = 0;
};

// a geom's bounding box in its own frame, as half-extents about its origin (a mesh's from its
// vertices, which MuJoCo keeps in the geom's frame); unset for a plane or a height field
std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> geom_box(const mjModel* m, int g) {
  const double* sz = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE: return std::pair{Eigen::Vector3d::Constant(-sz[0]), Eigen::Vector3d::Constant(sz[0])};
    case mjGEOM_CAPSULE:
      return std::pair{Eigen::Vector3d(-sz[0], -sz[0], -sz[1] - sz[0]), Eigen::Vector3d(sz[0], sz[0], sz[1] + sz[0])};
    case mjGEOM_CYLINDER:
      return std::pair{Eigen::Vector3d(-sz[0], -sz[0], -sz[1]), Eigen::Vector3d(sz[0], sz[0], sz[1])};
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      return std::pair{Eigen::Vector3d(-sz[0], -sz[1], -sz[2]), Eigen::Vector3d(sz[0], sz[1], sz[2])};
    case mjGEOM_MESH: {
      const int mesh = m->geom_dataid[g];
      if (mesh < 0 || m->mesh_vertnum[mesh] == 0) return std::nullopt;
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
      for (int i = 0; i < m->mesh_vertnum[mesh]; ++i) {
        const Eigen::Vector3d p(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      return std::pair{lo, hi};
    }
    default: return std::nullopt;
  }
}

// the automatic view: the nearest camera at the view's angles whose picture (of that aspect)
// holds, with a margin, the corners of every geom's bounding box over the runs' poses (planes
// aside: the renderer's floor is not framed) and every tool point. Corners are points, so the
// fit is exact: a geom lies in the convex hull of its box, whose picture is the hull of the
// corners' pictures.
View fit_view(const Robot& plant, std::vector<RecordedRun>& runs, const CameraSpec& cam, double aspect) {
  const mjModel* m = plant.model();
  DataPtr d = plant.make_data();
  std::vector<Sphere> spheres;
  for (auto& run : runs) {
    const std::size_t n = run.data().rows();
    const std::size_t stride = std::max<std::size_t>(1, n / kFitPoses);
    for (std::size_t i = 0; i < n; i += stride) {
      const auto& q = run.qpos(i);
      std::copy(q.begin(), q.end(), d->qpos);
      mj_kinematics(m, d.get());
      const std::vector<Sphere> corners = geom_corners(m, d.get());
      spheres.insert(spheres.end(), corners.begin(), corners.end());
      spheres.push_back({run.tool(i), 0.0});
    }
  }
  double azimuth = 150;
  if (cam.azimuth) {
    azimuth = *cam.azimuth;
  } else {
    // from the path's centre towards the base (the robot's root body), turned 30 degrees
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    std::size_t count = 0;
    for (const auto& run : runs) {
      for (std::size_t i = 0; i < run.data().rows(); ++i, ++count) centre += run.tool(i);
    }
    if (count > 0) centre /= static_cast<double>(count);
    const int root = m->nbody > 1 ? 1 : 0;
    DataPtr rest = plant.make_data();
    const Eigen::Vector2d to_base(rest->xpos[3 * root] - centre.x(), rest->xpos[3 * root + 1] - centre.y());
    azimuth = (to_base.norm() > 1e-6 ? std::atan2(to_base.y(), to_base.x()) * 180 / M_PI : 150) + 30;
  }
  View v = fit_view_to_spheres(spheres, azimuth, cam.elevation, m->vis.global.fovy, aspect);
  if (spheres.empty()) {
    v.lookat = Eigen::Vector3d(m->stat.center[0], m->stat.center[1], m->stat.center[2]);
    v.distance = 2.5 * m->stat.extent;
  }
  if (cam.mode == CameraSpec::Mode::fixed) {
    v.lookat = cam.lookat;
    v.distance = cam.distance;
  } else if (cam.distance > 0) {
    v.distance = cam.distance;
  } else if (cam.mode == CameraSpec::Mode::track_tool) {
    v.distance *= 0.4;
  }
  return v;
}

RendererOptions renderer_options(const RenderOptions& o, int width, int height) {
  RendererOptions r;
  r.width = width;
  r.height = height;
  r.samples = o.samples;
  r.fxaa = o.fxaa;
  r.shadows = o.shadows;
  r.shadow_size = o.shadow_size;
  r.robot_alpha = o.robot_alpha;
  return r;
}

// the encoder's settings of the options
VideoOptions video_options(const RenderOptions& o) {
  VideoOptions v;
  v.fps = o.fps;
  v.crf = o.crf;
  v.preset = o.preset;
  return v;
}

// one frame of one run at time t
const Image& draw(Renderer& renderer, RecordedRun& run, double t, const View& base, const RenderOptions& o,
                  const std::string& scenario, bool full_overlay, std::vector<Trace>& traces) {
  const std::size_t i = run.sample_at(t);
  View view = base;
  if (o.camera.mode == CameraSpec::Mode::track_tool) view.lookat = run.tool(i);
  traces.clear();
  if (o.traces) run.traces(i, trace_width(renderer.height()), traces);
  Decorations deco;
  deco.traces = traces;
  // the figures in the words of summary.json: the tool error (tracking.tool_max) and, along
  // a path, the deviation from the curve (path.max_deviation) over the move; in the hold the
  // distance from the settling target against the band
  const bool moving = run.in_move(i) && t < run.move_duration();
  const auto mm = [](double m) { return format_value("%.4f mm", 1e3 * m); };
  const std::string tool_error = moving ? mm(run.tool_error(i)) + " (max " + mm(run.tool_error_max(i)) + ")"
                                        : "max " + mm(run.tool_error_max(i)) + " in the move";
  const std::string target = moving ? std::string("-") : mm(run.from_target(i)) + " (band " + mm(run.band()) + ")";
  if (full_overlay) {
    deco.overlay_left = "scenario\nprofile\ncontroller\ntime\nphase\ntool error";
    deco.overlay_right = scenario + "\n" + run.label() + "\n" + run.data().attributes.controller + "\n" +
                         format_value("%.3f s", std::min(t, run.end_time())) + "\n" + run.phase(t) + "\n" + tool_error;
    if (const auto dev = run.path_deviation(i)) {
      deco.overlay_left += "\npath deviation";
      deco.overlay_right += "\n" + (moving ? mm(*dev) + " (max " + mm(*run.path_deviation_max(i)) + ")"
                                           : "max " + mm(*run.path_deviation_max(i)) + " in the move");
    }
    deco.overlay_left += "\nfrom target";
    deco.overlay_right += "\n" + target;
  } else {
    deco.overlay_left = std::string("profile\ntime\nphase\n") + (moving ? "tool error" : "from target");
    deco.overlay_right = run.label() + "\n" + format_value("%.3f s", t) + "\n" + run.phase(t) + "\n" +
                         (moving ? mm(run.tool_error(i)) : mm(run.from_target(i)));
  }
  if (auto f = run.failure()) {
    deco.overlay_left += "\nstatus";
    deco.overlay_right += "\nFAILED: " + f->substr(0, 60);
  }
  if (o.traces && full_overlay) {
    deco.footer_left = "intended tool path\nsimulated tool path";
    deco.footer_right = "green\norange";
  }
  return renderer.render(run.qpos(i), view, deco);
}

// frames of [t0, t1] at fps: t0 + k / fps for k = 0 .. n-1
long frame_count(double t0, double t1, double fps) { return static_cast<long>(std::floor((t1 - t0) * fps + 1e-6)) + 1; }

// <dir>/frames written under a temporary name, then swapped in whole
class FramesDir {
 public:
  explicit FramesDir(const std::string& run_dir)
      : final_((fs::path(run_dir) / "frames").string()), temp_(temporary_name(final_)) {}
  ~FramesDir() {
    std::error_code ec;
    if (!committed_) fs::remove_all(temp_, ec);
  }
  std::optional<Error> create() {
    // mkdir: fails on anything already there, a planted link included (the name is unguessable)
    if (::mkdir(temp_.c_str(), 0777) != 0) return Error{final_ + ": cannot create (" + std::strerror(errno) + ")"};
    return std::nullopt;
  }
  // a plain write: the directory is renamed into place whole, once complete
  std::optional<Error> write(long k, const std::string& png) const {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05ld.png", k);
    const std::string path = (fs::path(temp_) / name).string();
    std::ofstream out(path, std::ios::binary);
    out.write(png.data(), static_cast<std::streamsize>(png.size()));
    out.close();
    if (!out) return Error{path + ": cannot write"};
    return std::nullopt;
  }
  std::optional<Error> commit() {
    std::error_code ec;
    fs::remove_all(final_, ec);
    fs::rename(temp_, final_, ec);
    if (ec) return Error{final_ + ": cannot rename into place (" + ec.message() + ")"};
    committed_ = true;
    return std::nullopt;
  }
  const std::string& final_path() const { return final_; }

 private:
  std::string final_, temp_;
  bool committed_ = false;
};

// per controlled joint, the passive joint in series with it: of the same type, in a child
// body of the joint's, on a parallel axis (at qpos0); the sign of its axis against the
// joint's; -1 when there is none (a rigid joint, or a flexible link's spring elsewhere)
std::vector<std::pair<int, double>> series_springs(const Robot& plant) {
  const mjModel* m = plant.model();
  DataPtr d = plant.make_data();
  mj_kinematics(m, d.get());
  std::vector<std::pair<int, double>> out;
  for (const auto& j : plant.joints()) {
    std::pair<int, double> found{-1, 0.0};
    const auto& passive = plant.passive_joints();
    for (std::size_t p = 0; p < passive.size(); ++p) {
      const int jp = passive[p].joint_id;
      if (passive[p].type != j.type || m->body_parentid[m->jnt_bodyid[jp]] != m->jnt_bodyid[j.joint_id]) continue;
      const Eigen::Map<const Eigen::Vector3d> a(d->xaxis + 3 * j.joint_id), b(d->xaxis + 3 * jp);
      const double c = a.dot(b);
      if (std::abs(std::abs(c) - 1) < 1e-9) {
        found = {static_cast<int>(p), c > 0 ? 1.0 : -1.0};
        break;
      }
    }
    out.push_back(found);
  }
  return out;
}

// the results of every run, as summary.json has them: when it settled and its cycle (move +
// settling), the shortest cycle marked
Decorations results_panel(const std::vector<RecordedRun>& runs) {
  Decorations d;
  std::optional<std::size_t> best;
  std::optional<double> shortest;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& s = runs[i].summary();
    const auto cycle = s && s->ok ? cycle_time(*s) : std::nullopt;
    if (cycle && (!shortest || *cycle < *shortest)) {
      best = i;
      shortest = cycle;
    }
  }
  d.overlay_left = "at the end";
  d.overlay_right = "of each run (summary.json)";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& s = runs[i].summary();
    d.overlay_left += "\n" + runs[i].label();
    if (!s) {
      d.overlay_right += "\nno summary.json";
    } else if (!s->ok) {
      d.overlay_right += "\nFAILED";
    } else if (s->settling.time) {
      d.overlay_right += "\nsettled at T + " + format_value("%.3f s", *s->settling.time) + ", cycle " +
                         format_value("%.3f s", *cycle_time(*s)) + (best == i ? "  (shortest)" : "");
    } else {
      d.overlay_right += "\nnot settled, move " + format_value("%.3f s", s->duration);
    }
  }
  d.footer_left = "intended tool path\nsimulated tool path";
  d.footer_right = "green\norange";
  return d;
}

// the scenario's inputs, resolved, for the report: what a reviewer checks first
std::vector<std::pair<std::string, std::string>> scenario_inputs(const Scenario& s, const Robot& plant,
                                                                 const RunData& first) {
  std::vector<std::pair<std::string, std::string>> in;
  std::string joints;
  for (const auto& j : plant.joints()) {
    if (!joints.empty()) joints += ", ";
    joints += j.name;
    joints += j.type == JointType::prismatic ? " [m]" : " [rad]";
  }
  in.push_back({"robot", s.robot + " (" + plant.name() + ", tool site '" + s.tool + "')"});
  in.push_back({"joints", joints});
  std::string effort;
  for (const auto& j : plant.joints()) {
    if (!effort.empty()) effort += ", ";
    effort += std::isfinite(j.effort_limit) ? format_value("%.4g", j.effort_limit) : "none";
  }
  in.push_back({"effort limits [N·m or N]", effort});
  in.push_back({"controller", first.attributes.controller + " " + first.attributes.gains});
  if (s.cartesian) {
    in.push_back({"move", "path: " + std::to_string(s.cartesian->joints.size()) +
                              " Cartesian via points (their IK the joint via points); W_T " +
                              format_value("%.6g", s.profile.weight_time) + " 1/s, W_J " +
                              format_value("%.6g", s.profile.weight_jerk)});
  } else {
    in.push_back({"start", format_list(s.start, "%.6g")});
    in.push_back({"goal", format_list(s.goal, "%.6g")});
  }
  std::string profile = s.profile.type;
  if (!s.profile.vmax.empty()) profile += "; vmax " + format_list(s.profile.vmax, "%.6g");
  if (!s.profile.amax.empty()) profile += "; amax " + format_list(s.profile.amax, "%.6g");
  if (!s.profile.jmax.empty()) profile += "; jmax " + format_list(s.profile.jmax, "%.6g");
  if (s.profile.duration) profile += "; duration " + format_value("%.6g s", *s.profile.duration);
  in.push_back({"profile (the scenario's; each row of the table is its own)", profile});
  in.push_back({"payload", format_value("%.4g kg", s.payload.mass) + " at the tool; the controller believes " +
                               format_value("%.4g kg", s.controller.payload_mass)});
  if (s.compliance.present) {
    std::string c;
    if (!s.compliance.stiffness.empty()) c += "stiffness " + format_list(s.compliance.stiffness, "%.6g") + "; ";
    if (!s.compliance.damping.empty()) c += "damping " + format_list(s.compliance.damping, "%.6g") + "; ";
    if (s.compliance.frequency_hz) c += format_value("mode %.4g Hz; ", *s.compliance.frequency_hz);
    if (s.compliance.damping_ratio) c += format_value("damping ratio %.4g; ", *s.compliance.damping_ratio);
    in.push_back({"compliance", c.empty() ? "the model's own springs" : c.substr(0, c.size() - 2)});
  }
  in.push_back({"timestep / control period",
                format_value("%.6g s", s.timestep) + " / " + format_value("%.6g s", s.control_period)});
  in.push_back(
      {"hold window / settling band", format_value("%.6g s", s.hold) + " / " + format_value("%.6g mm", 1e3 * s.band)});
  in.push_back({"tool error bound (verdict)", format_value("%.6g mm", 1e3 * s.tool_error_bound)});
  in.push_back({"MuJoCo, trajsim", first.attributes.mujoco_version + ", " + first.attributes.trajsim_version});
  return in;
}

PlotInfo plot_info(const Scenario& s, const Robot& plant, const RecordedRun& run) {
  PlotInfo info;
  info.title = s.name + " / " + run.label() + " / " + run.data().attributes.controller;
  for (const auto& j : plant.joints()) {
    info.joint_names.push_back(j.name);
    info.prismatic.push_back(j.type == JointType::prismatic);
    info.effort_limits.push_back(j.effort_limit);
  }
  for (const auto& p : plant.passive_joints()) {
    info.passive_names.push_back(p.name);
    info.passive_prismatic.push_back(p.type == JointType::prismatic);
  }
  info.series_spring = series_springs(plant);
  if (s.cartesian) {
    for (const auto& p : s.cartesian->glyph.curve) info.curve.push_back({p.x(), p.y(), p.z()});
  }
  info.move_duration = run.move_duration();
  info.band = s.band;
  if (run.summary()) {
    info.band = run.summary()->settling.band > 0 ? run.summary()->settling.band : s.band;
    info.settling_time = run.summary()->settling.time;
    const auto& model = run.summary()->model;
    if (model && model->closed_loop) info.mode_frequencies = model->closed_loop->goal.frequency;
  }
  return info;
}

std::string relative_to(const std::string& path, const std::string& dir) {
  return fs::absolute(path).lexically_normal().lexically_relative(fs::absolute(dir).lexically_normal()).string();
}

}  // namespace

std::pair<int, int> tile_grid(int n) {
  if (n <= 3) return {std::max(n, 1), 1};
  const int a = static_cast<int>(std::ceil(std::sqrt(n))), b = a + 1;
  const int rows_a = (n + a - 1) / a, rows_b = (n + b - 1) / b;
  return b * rows_b < a * rows_a ? std::pair{b, rows_b} : std::pair{a, rows_a};
}

std::vector<Sphere> geom_corners(const mjModel* m, const mjData* d) {
  std::vector<Sphere> out;
  for (int g = 0; g < m->ngeom; ++g) {
    const auto box = geom_box(m, g);
    if (!box) continue;
    const Eigen::Map<const Eigen::Vector3d> p(d->geom_xpos + 3 * g);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(d->geom_xmat + 9 * g);
    const auto& [lo, hi] = *box;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
      out.push_back({p + rot * corner, 0.0});
    }
  }
  return out;
}

RenderOptions render_options(const RenderSpec& spec) {
  RenderOptions o;
  o.width = spec.width;
  o.height = spec.height;
  o.fps = spec.fps;
  if (spec.camera == "fixed") {
    o.camera.mode = CameraSpec::Mode::fixed;
    o.camera.lookat = Eigen::Vector3d(spec.lookat.at(0), spec.lookat.at(1), spec.lookat.at(2));
  } else if (spec.camera == "track_tool") {
    o.camera.mode = CameraSpec::Mode::track_tool;
  }
  o.camera.distance = spec.distance;
  o.camera.azimuth = spec.azimuth;
  o.camera.elevation = spec.elevation;
  o.robot_alpha = spec.robot_alpha;
  return o;
}

Result<RenderOutputs> render_run(const Scenario& s, const std::string& run_dir, const RenderOptions& o) {
  if (auto e = check_options(o, false)) return *e;
  const auto t_start = Clock::now();
  auto plant = plant_of(s);
  if (!plant) return plant.error();
  auto loaded = RecordedRun::load(*plant, run_dir, s, "");
  if (!loaded) return loaded.error();
  std::vector<RecordedRun> runs;
  runs.push_back(std::move(loaded).value());
  RecordedRun& run = runs.front();
  RenderOutputs out;

  if (o.video || o.frames) {
    const View view = fit_view(*plant, runs, o.camera, static_cast<double>(o.width) / o.height);
    const double t0 = run.start_time();
    FrameJob job;
    job.frames = frame_count(t0, run.end_time(), o.fps);
    job.width = o.width;
    job.height = o.height;
    job.workers = o.workers;
    // in each worker: its renderer, then frame k at t0 + k / fps
    job.setup = [&, view, t0]() -> Result<FrameFunction> {
      auto made = Renderer::create(plant->model(), renderer_options(o, o.width, o.height));
      if (!made) return made.error();
      std::shared_ptr<Renderer> renderer = std::move(made).value();
      auto traces = std::make_shared<std::vector<Trace>>();
      return FrameFunction([&, renderer, traces, view, t0](long k) -> const Image& {
        return draw(*renderer, run, t0 + k / o.fps, view, o, s.name, true, *traces);
      });
    };
    // here: the video (ffmpeg encodes while the workers draw) and the PNG frames
    std::unique_ptr<VideoWriter> video;
    if (o.video) {
      auto w = VideoWriter::create((fs::path(run_dir) / "video.mp4").string(), o.width, o.height, video_options(o));
      if (!w) return w.error();
      video = std::move(w).value();
    }
    FramesDir frames(run_dir);
    if (o.frames) {
      if (auto e = frames.create()) return *e;
    }
    Progress progress("render " + run.label(), job.frames, o.quiet);
    const auto frames_start = Clock::now();
    auto stats = render_frames(
        job,
        [&](long k, const Image& im) -> std::optional<Error> {
          if (video) {
            if (auto e = video->add(im)) return e;
          }
          if (o.frames) {
            if (auto e = frames.write(k, encode_png(im, 3))) return e;
          }
          progress.update(k + 1);
          return std::nullopt;
        },
        o.cancel);
    if (!stats) return stats.error();
    if (video) {
      if (auto e = video->finish()) return *e;
      out.video = video->final_path();
    }
    if (o.frames) {
      if (auto e = frames.commit()) return *e;
      out.frames_dir = frames.final_path();
    }
    out.frames = job.frames;
    out.workers = stats->workers;
    out.frames_s = std::chrono::duration<double>(Clock::now() - frames_start).count();
    progress.finish(workers_text(*stats) + (out.video.empty() ? "" : ", wrote " + out.video));
  }
  if (o.plots) {
    if (interrupted(o.cancel)) return Error{kInterrupted};
    auto plots = write_run_plots(run.data(), plot_info(s, *plant, run), (fs::path(run_dir) / "plots").string());
    if (!plots) return plots.error();
    out.plots = std::move(plots).value();
  }
  out.render_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return out;
}

Result<ComparisonRenderOutputs> render_comparison(const Scenario& s, const Comparison& c, const std::string& out_dir,
                                                  const RenderOptions& o, const std::vector<CheckResult>& checks) {
  if (auto e = check_options(o, true)) return *e;
  if (c.rows.empty()) return Error{out_dir + ": the comparison has no runs"};
  ComparisonRenderOutputs out;

  // each profile on its own
  if (o.run_videos) {
    for (const auto& row : c.rows) {
      auto r = render_run(s, row.out_dir, o);
      if (!r) return r.error();
      out.runs.push_back(std::move(r).value());
    }
  }

  auto plant = plant_of(s);
  if (!plant) return plant.error();
  std::vector<RecordedRun> runs;
  for (const auto& row : c.rows) {
    auto r = RecordedRun::load(*plant, row.out_dir, s, row.summary.profile);
    if (!r) return r.error();
    runs.push_back(std::move(r).value());
  }

  // side by side: the tiles, one clock over the longest run; the first tile the runs leave
  // free (5 runs in 3 x 2) shows the results instead
  if (o.video) {
    const int count = static_cast<int>(runs.size());
    const auto [cols, rows] = tile_grid(count);
    const bool panel = cols * rows > count;
    const Decorations results = results_panel(runs);
    const View view = fit_view(*plant, runs, o.camera, static_cast<double>(o.tile_width) / o.tile_height);
    double t0 = runs.front().start_time(), t1 = runs.front().end_time();
    for (const auto& r : runs) {
      t0 = std::min(t0, r.start_time());
      t1 = std::max(t1, r.end_time());
    }
    FrameJob job;
    job.frames = frame_count(t0, t1, o.fps);
    job.width = cols * o.tile_width;
    job.height = rows * o.tile_height;
    job.workers = o.workers;
    // in each worker: a tile renderer and the canvas, the results panel drawn once
    job.setup = [&, view, t0, cols = cols, rows = rows, panel]() -> Result<FrameFunction> {
      auto made = Renderer::create(plant->model(), renderer_options(o, o.tile_width, o.tile_height));
      if (!made) return made.error();
      std::shared_ptr<Renderer> renderer = std::move(made).value();
      auto canvas = std::make_shared<Image>(cols * o.tile_width, rows * o.tile_height, 40, 44, 52);
      if (panel) {
        canvas->paste(renderer->render_panel(results), (count % cols) * o.tile_width, (count / cols) * o.tile_height);
      }
      auto traces = std::make_shared<std::vector<Trace>>();
      return FrameFunction([&, renderer, canvas, traces, view, t0, cols](long k) -> const Image& {
        for (int i = 0; i < count; ++i) {
          const Image& tile = draw(*renderer, runs[i], t0 + k / o.fps, view, o, s.name, false, *traces);
          canvas->paste(tile, (i % cols) * o.tile_width, (i / cols) * o.tile_height);
        }
        return *canvas;
      });
    };
    const std::string path = (fs::path(out_dir) / "side_by_side.mp4").string();
    auto video = VideoWriter::create(path, job.width, job.height, video_options(o));
    if (!video) return video.error();
    Progress progress("render side by side", job.frames, o.quiet);
    auto stats = render_frames(
        job,
        [&](long k, const Image& im) -> std::optional<Error> {
          if (auto e = (*video)->add(im)) return e;
          progress.update(k + 1);
          return std::nullopt;
        },
        o.cancel);
    if (!stats) return stats.error();
    if (auto e = (*video)->finish()) return *e;
    out.side_by_side = path;
    progress.finish(workers_text(*stats) + ", wrote " + path);
  }

  // settling, overlaid
  if (o.plots) {
    if (interrupted(o.cancel)) return Error{kInterrupted};
    std::vector<SettlingSeries> series;
    for (const auto& r : runs) {
      series.push_back(
          {r.label(), &r.data(), r.move_duration(), r.summary() ? r.summary()->settling.time : std::nullopt});
    }
    auto plots = write_comparison_plots(series, s.band, s.name, (fs::path(out_dir) / "plots").string());
    if (!plots) return plots.error();
    out.plots = std::move(plots).value();
  }

  // a path comparison's Pareto front (pareto.csv, written by compare)
  std::string pareto;
  if (o.plots && fs::exists(fs::path(out_dir) / "pareto.csv")) {
    if (interrupted(o.cancel)) return Error{kInterrupted};
    auto p = write_pareto_plot((fs::path(out_dir) / "pareto.csv").string(), s.name,
                               (fs::path(out_dir) / "plots").string());
    if (!p) return p.error();
    pareto = "plots/pareto.png";
  } else if (fs::exists(fs::path(out_dir) / "plots" / "pareto.png")) {
    pareto = "plots/pareto.png";
  }

  // the report links whatever exists now (also outputs of an earlier render)
  ReportInput report;
  report.inputs = scenario_inputs(s, *plant, runs.front().data());
  report.scenario_text = s.text;
  report.has_checks = !s.checks.empty();
  report.checks = checks;
  report.pareto_plot = pareto;
  report.embed = o.self_contained_report;
  report.base_dir = out_dir;
  report.scenario = s.name;
  report.robot = plant->name();
  report.controller = runs.front().data().attributes.controller;
  report.band = s.band;
  report.hold = s.hold;
  report.generator = std::string("trajsim ") + kTrajsimVersion + ", MuJoCo " + mj_versionString();
  const auto exists = [](const fs::path& p) { return fs::exists(p); };
  if (exists(fs::path(out_dir) / "side_by_side.mp4")) report.side_by_side = "side_by_side.mp4";
  for (const char* p : {"settling.png", "tool_error.png"}) {
    if (exists(fs::path(out_dir) / "plots" / p)) report.comparison_plots.push_back(std::string("plots/") + p);
  }
  for (const auto& row : c.rows) {
    ReportRun rr;
    rr.row = row;
    if (exists(fs::path(row.out_dir) / "video.mp4")) {
      rr.video = relative_to((fs::path(row.out_dir) / "video.mp4").string(), out_dir);
    }
    for (const char* p : kRunPlots) {
      const fs::path plot = fs::path(row.out_dir) / "plots" / p;
      if (exists(plot)) rr.plots.push_back(relative_to(plot.string(), out_dir));
    }
    report.runs.push_back(std::move(rr));
  }
  out.report = (fs::path(out_dir) / "report.html").string();
  if (auto e = write_report(out.report, report)) return *e;
  return out;
}

}  // namespace trajsim::sim
