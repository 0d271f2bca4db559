// Rendering throughput of the Omega video's look: a bare MuJoCo loop of the same look, the
// Renderer in one process, and render_frames with 1, 2, 3 worker processes, measured side by
// side in one run (rounds interleaved; medians, and ratios taken within each round). Not a
// Google Benchmark: every bare loop and in-process Renderer runs in a forked child, so that
// this process never loads OSMesa and render_frames can fork its workers from it.
//
//   build/bench/render_scaling [FRAMES [ROUNDS]]   (default 120 5)
//   TRAJSIM_RENDER_ROWS='side by side|2 workers' build/bench/render_scaling   (those rows only)
//
// What is compared, at 1280x720, the UR5 moving through FRAMES poses of a sweep:
//   bare      mjv_updateScene + mjr_render + mjr_overlay + mjr_readPixels of the same look in
//             MuJoCo's own terms (the shadow map's size, the see-through robot, the floor
//             plane and the fog it fades into, the headlight, the shadow-casting light from
//             above, the two traces as line geoms, the overlay text), without multisampling
//             (as the videos draw now) and with 4x (as they drew before); once more without
//             the fog (the reference before 2026-12-25). Not what trajsim adds: the background
//             gradient, fxaa, the rows turned top-down, the frame sent to the parent. In one
//             process (rasterizing in its own thread, or with a rasterizer thread per CPU) and
//             as one process per CPU side by side (the throughput of them all).
//   renderer  trajsim's Renderer with the Omega's look (render_run's defaults: no
//             multisampling, fxaa; floor, shadows, the background gradient, two traces of 200
//             segments, the overlay), in one process, and as one process per CPU side by side
//   workers W render_frames with W workers of that Renderer, the frames handed to a sink that
//             drops them, in this process; set-up (fork, OSMesa context) included, and without
//             it ("steady": the frames after each worker's first, over the time they took)
//   hand-over render_frames with 1 and CPUs workers whose frames are not drawn: the frames/s
//             and the CPU a frame costs this process and the workers
// Bare loops and in-process Renderers draw kWarmUp frames before their clock starts.
// Per worker: W workers' throughput / W against the bare loop drawing the same way (one
// worker: the one bare loop with every CPU's rasterizer; one worker per CPU: as many bare
// loops side by side, per loop).
#include <mujoco/mujoco.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <GL/osmesa.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "trajsim/model/robot.hpp"
#include "trajsim/render/frame_workers.hpp"
#include "trajsim/render/render_run.hpp"
#include "trajsim/render/renderer.hpp"

namespace {

using namespace trajsim::sim;
using Clock = std::chrono::steady_clock;

constexpr int kWidth = 1280, kHeight = 720;
// frames a bare loop or an in-process Renderer draws before its clock starts: llvmpipe compiles
// a shader variant when it first draws with it (or reads it from Mesa's cache), which made the
// bare loop's first frames, and its rate over 120, vary by up to 1.4x between runs
constexpr long kWarmUp = 3;

struct Setup {
  Robot robot;
  int shadow = 2048;  // RendererOptions' default
  std::vector<Eigen::Vector3d> arc;
  View view;
};

const Setup* g_setup = nullptr;
std::map<int, std::vector<double>> g_steady;  // render_frames' steady rate per worker count, per round

// pose k of a sweep of every joint
std::vector<double> pose(const Setup& s, long k) {
  const mjModel* m = s.robot.model();
  std::vector<double> q(m->qpos0, m->qpos0 + m->nq);
  const double base[6] = {0.3, -1.2, 1.0, -1.4, -1.57, 0.0};
  for (int j = 0; j < s.robot.dof(); ++j) q[s.robot.joints()[j].qpos_adr] = base[j] + 0.4 * std::sin(0.05 * k + j);
  return q;
}

Decorations decorations(long k) {
  const Setup& s = *g_setup;
  Decorations deco;
  Trace measured{s.arc, {0.95f, 0.4f, 0.05f, 1}};
  measured.line_width = 4;
  Trace reference{s.arc, {0.1f, 0.7f, 0.25f, 1}};
  reference.line_width = 2;
  deco.traces = {reference, measured};
  deco.overlay_left = "scenario\nprofile\ncontroller\ntime\nphase\ntool error\npath deviation\nfrom target";
  deco.overlay_right = "omega_ur5\nbspline5\ncomputed_torque\n" + std::to_string(k / 30.0) +
                       " s\nmove (T = 3.1 s)\n0.0001 mm (max 0.0001 mm)\n0.52 mm (max 1.04 mm)\n-";
  deco.footer_left = "intended tool path\nsimulated tool path";
  deco.footer_right = "green\norange";
  return deco;
}

// fn in `n` forked children at once, each with LP_NUM_THREADS = threads (-1: unset): what
// each returned, NaN for a child that failed
std::vector<double> in_children(int n, int threads, const std::function<double()>& fn) {
  std::vector<int> fds;
  std::vector<pid_t> pids;
  for (int i = 0; i < n; ++i) {
    int p[2];
    if (::pipe(p) != 0) break;
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(p[0]);
      if (threads >= 0) ::setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
      else ::unsetenv("LP_NUM_THREADS");
      const double v = fn();
      (void)!::write(p[1], &v, sizeof v);
      ::_exit(0);
    }
    ::close(p[1]);
    fds.push_back(p[0]);
    pids.push_back(pid);
  }
  std::vector<double> values(static_cast<std::size_t>(n), NAN);
  for (std::size_t i = 0; i < fds.size(); ++i) {
    if (::read(fds[i], &values[i], sizeof(double)) != sizeof(double)) values[i] = NAN;
    ::close(fds[i]);
    int status = 0;
    ::waitpid(pids[i], &status, 0);
  }
  return values;
}

// fn in one child: what it returned (frames/s), or NaN
double in_child_value(int threads, const std::function<double()>& fn) { return in_children(1, threads, fn)[0]; }

double bare(long frames, int samples, bool fog = true);
double renderer_here(long frames);

// the throughput of `n` loops side by side [frames/s], each `draw` in a child drawing `frames`
// frames: n x frames over the longest of their own durations (set-up excluded); NaN when one
// failed
double side_by_side(int n, long frames, const std::function<double()>& draw) {
  double longest = 0;
  for (double t : in_children(n, 0, draw)) {
    if (std::isnan(t)) return NAN;
    longest = std::max(longest, t);
  }
  return n * frames / longest;
}

// the bare loop with `samples` multisamples: frames [s] after the set-up and kWarmUp frames
double bare(long frames, int samples, bool fog) {
  const Setup& s = *g_setup;
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  std::vector<unsigned char> window(4 * static_cast<std::size_t>(kWidth) * kHeight);
  if (!ctx || !OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, kWidth, kHeight)) return NAN;
  mjModel* m = mj_copyModel(nullptr, s.robot.model());
  m->vis.global.offwidth = kWidth;
  m->vis.global.offheight = kHeight;
  m->vis.quality.offsamples = samples;
  m->vis.quality.shadowsize = s.shadow;
  // the Renderer's fog (MuJoCo's own: the floor fading into the bottom of the background) and
  // its softer headlight
  const RendererOptions defaults;
  m->vis.map.fogstart = 3;
  m->vis.map.fogend = 15;
  for (int i = 0; i < 4; ++i) m->vis.rgba.fog[i] = defaults.background_bottom[i];
  for (int i = 0; i < 3; ++i) {
    m->vis.headlight.ambient[i] = 0.25f;
    m->vis.headlight.diffuse[i] = 0.45f;
    m->vis.headlight.specular[i] = 0.2f;
  }
  mjData* d = mj_makeData(m);
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 2000);
  scn.flags[mjRND_FOG] = fog ? 1 : 0;
  mjrContext con;
  mjr_defaultContext(&con);
  mjr_makeContext(m, &con, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  mjvOption opt;
  mjv_defaultOption(&opt);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  for (int i = 0; i < 3; ++i) cam.lookat[i] = s.view.lookat[i];
  cam.distance = s.view.distance;
  cam.azimuth = s.view.azimuth;
  cam.elevation = s.view.elevation;
  const mjrRect viewport = {0, 0, kWidth, kHeight};
  std::vector<unsigned char> rgb(3 * static_cast<std::size_t>(kWidth) * kHeight);
  auto t0 = Clock::now();
  for (long k = -kWarmUp; k < frames; ++k) {
    if (k == 0) t0 = Clock::now();
    const auto q = pose(s, k);
    std::copy(q.begin(), q.end(), d->qpos);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_camlight(m, d);
    mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
    for (int g = 0; g < scn.ngeom; ++g) {
      scn.geoms[g].rgba[3] *= 0.35f;
      scn.geoms[g].transparent = 1;
    }
    const mjtNum size[3] = {15, 15, 0.75}, pos[3] = {0, 0, 0};
    const float floor_rgba[4] = {0.55f, 0.57f, 0.6f, 1};
    mjv_initGeom(scn.geoms + scn.ngeom++, mjGEOM_PLANE, size, pos, nullptr, floor_rgba);
    mjvLight& l = scn.lights[scn.nlight++];
    l = mjvLight{};
    const float dir[3] = {0.28f, 0.14f, -0.95f};
    for (int i = 0; i < 3; ++i) {
      l.pos[i] = static_cast<float>(s.view.lookat[i] - 3 * dir[i]);
      l.dir[i] = dir[i];
      l.diffuse[i] = 0.55f;
    }
    l.directional = 1;
    l.castshadow = 1;
    // the two traces as MuJoCo line geoms, the overlay as mjr_overlay draws it
    for (int t = 0; t < 2; ++t) {
      const float rgba[4] = {t ? 0.95f : 0.1f, t ? 0.4f : 0.7f, t ? 0.05f : 0.25f, 1};
      for (std::size_t i = 1; i < s.arc.size() && scn.ngeom < scn.maxgeom; ++i) {
        mjvGeom* g = scn.geoms + scn.ngeom++;
        mjv_initGeom(g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
        const Eigen::Vector3d& a = s.arc[i - 1];
        const Eigen::Vector3d& b = s.arc[i];
        mjv_makeConnector(g, mjGEOM_LINE, t ? 4 : 2, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
      }
    }
    mjr_render(viewport, &scn, &con);
    const Decorations deco = decorations(k);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, deco.overlay_left.c_str(), deco.overlay_right.c_str(), &con);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, deco.footer_left.c_str(), deco.footer_right.c_str(), &con);
    mjr_readPixels(rgb.data(), nullptr, viewport, &con);
  }
  const double t = std::chrono::duration<double>(Clock::now() - t0).count();
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  mj_deleteData(d);
  mj_deleteModel(m);
  OSMesaDestroyContext(ctx);
  return t;
}

// the Omega's look: render_run's anti-aliasing, the see-through robot
RendererOptions look() {
  const RenderOptions video;
  RendererOptions o;
  o.width = kWidth;
  o.height = kHeight;
  o.samples = video.samples;
  o.fxaa = video.fxaa;
  o.shadow_size = g_setup->shadow;
  o.robot_alpha = 0.35;
  return o;
}

// the Renderer drawing frames in this (child) process: [s] after the set-up and kWarmUp frames
double renderer_here(long frames) {
  auto r = Renderer::create(g_setup->robot.model(), look());
  if (!r) return NAN;
  auto t0 = Clock::now();
  for (long k = -kWarmUp; k < frames; ++k) {
    if (k == 0) t0 = Clock::now();
    (*r)->render(pose(*g_setup, k), g_setup->view, decorations(k));
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// a job of `frames` frames at the benchmark's size for `workers` workers, made by `setup`
FrameJob job_of(long frames, int workers, std::function<trajsim::Result<FrameFunction>()> setup) {
  FrameJob job;
  job.frames = frames;
  job.width = kWidth;
  job.height = kHeight;
  job.workers = workers;
  job.setup = std::move(setup);
  return job;
}

// render_frames with `workers` workers, the sink dropping the frames: [s], set-up included
double pool(long frames, int workers) {
  const FrameJob job = job_of(frames, workers, []() -> trajsim::Result<FrameFunction> {
    auto made = Renderer::create(g_setup->robot.model(), look());
    if (!made) return made.error();
    std::shared_ptr<Renderer> r = std::move(made).value();
    return FrameFunction(
        [r](long k) -> const Image& { return r->render(pose(*g_setup, k), g_setup->view, decorations(k)); });
  });
  const auto t0 = Clock::now();
  std::vector<Clock::time_point> arrived;
  auto stats = render_frames(job, [&](long, const Image&) -> std::optional<trajsim::Error> {
    arrived.push_back(Clock::now());
    return std::nullopt;
  });
  if (!stats) {
    std::fprintf(stderr, "render_frames: %s\n", stats.error().message.c_str());
    return NAN;
  }
  // the steady rate: the frames after every worker's first (set-up and the first frames' shader
  // compilation excluded)
  if (frames > workers) {
    g_steady[workers].push_back((frames - workers) /
                                std::chrono::duration<double>(arrived.back() - arrived[workers - 1]).count());
  }
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The hand-over alone: render_frames with `workers` workers whose frames are not drawn (one
// image of the size, the same every time), the sink dropping them. Frames/s, and the CPU a frame
// costs in this process and in the workers together [ms] (getrusage: the workers are reaped,
// so their CPU is this process's children's, by the time it returns).
struct HandOver {
  double fps = NAN, parent_ms = NAN, workers_ms = NAN;
};
HandOver hand_over(long frames, int workers) {
  const FrameJob job = job_of(frames, workers, []() -> trajsim::Result<FrameFunction> {
    auto image = std::make_shared<Image>(kWidth, kHeight, 90, 120, 150);
    return FrameFunction([image](long) -> const Image& { return *image; });
  });
  const auto cpu = [](int who) {
    rusage u{};
    ::getrusage(who, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  const double self0 = cpu(RUSAGE_SELF), children0 = cpu(RUSAGE_CHILDREN);
  const auto t0 = Clock::now();
  auto stats = render_frames(job, [](long, const Image&) -> std::optional<trajsim::Error> { return std::nullopt; });
  const double t = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!stats) return {};
  return {frames / t, 1e3 * (cpu(RUSAGE_SELF) - self0) / frames, 1e3 * (cpu(RUSAGE_CHILDREN) - children0) / frames};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const long frames = argc > 1 ? std::atol(argv[1]) : 120;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 5;
  const char* env = std::getenv("TRAJSIM_SOURCE_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : TRAJSIM_DEFAULT_SOURCE_DIR;
  auto robot = Robot::load(dir + "/models/ur5/ur5.urdf");
  if (!robot) {
    std::fprintf(stderr, "%s\n", robot.error().message.c_str());
    return 1;
  }
  Setup setup{std::move(robot).value(), 2048, {}, {}};
  for (int i = 0; i <= 200; ++i) setup.arc.emplace_back(-0.5 * std::cos(i * 0.01), -0.5 * std::sin(i * 0.01), 0.4);
  setup.view.lookat = Eigen::Vector3d(-0.3, 0.0, 0.35);
  setup.view.distance = 2.0;
  setup.view.azimuth = 90;
  setup.view.elevation = -70;
  g_setup = &setup;

  const int cpus = available_cpus();
  struct Row {
    std::string name;
    int threads;  // LP_NUM_THREADS of the child (0: rasterizing in its own thread; -1: unset)
    std::function<double()> run;
    std::vector<double> fps;
  };
  const std::string all = std::to_string(cpus) + " rasterizer threads";
  const std::string side = std::to_string(cpus) + " processes side by side";
  std::vector<Row> rows = {
      {"bare loop, in its own thread", 0, [&] { return frames / bare(frames, 0); }, {}},
      {"bare loop, " + all, cpus, [&] { return frames / bare(frames, 0); }, {}},
      {"bare loop, " + side, 0, [&] { return side_by_side(cpus, frames, [&] { return bare(frames, 0); }); }, {}},
      {"Renderer in one process, in its own thread", 0, [&] { return frames / renderer_here(frames); }, {}},
      {"Renderer in one process, " + all, cpus, [&] { return frames / renderer_here(frames); }, {}},
      {"Renderer, " + side, 0, [&] { return side_by_side(cpus, frames, [&] { return renderer_here(frames); }); }, {}},
  };
  const std::size_t first_pool = rows.size();
  const int max_workers = std::max(3, cpus + 1);
  for (int w = 1; w <= max_workers; ++w) {
    rows.push_back({"render_frames, " + std::to_string(w) + " worker" + (w > 1 ? "s" : ""),
                    -1,
                    [&, w] { return frames / pool(frames, w); },
                    {}});
  }
  // the reference before the bare loop drew the fog (bench/README.md, 2026-12-24)
  const std::size_t no_fog = rows.size();
  rows.push_back({"bare loop without fog, " + side,
                  0,
                  [&] { return side_by_side(cpus, frames, [&] { return bare(frames, 0, false); }); },
                  {}});
  rows.push_back({"bare loop, MSAA 4, in its own thread", 0, [&] { return frames / bare(frames, 4); }, {}});
  rows.push_back({"bare loop, MSAA 4, " + all, cpus, [&] { return frames / bare(frames, 4); }, {}});
  rows.push_back({"bare loop, MSAA 4, " + side,
                  0,
                  [&] { return side_by_side(cpus, frames, [&] { return bare(frames, 4); }); },
                  {}});
  std::printf("render_scaling: %ld frames at %dx%d, shadow map %d, %d CPUs, %d rounds (frames/s: median, range)\n",
              frames, kWidth, kHeight, setup.shadow, cpus, rounds);
  // TRAJSIM_RENDER_ROWS: only the rows whose names contain one of its |-separated words (the
  // others NaN); unset: all
  const char* only = std::getenv("TRAJSIM_RENDER_ROWS");
  const auto wanted = [&](const std::string& name) {
    if (only == nullptr || *only == '\0') return true;
    std::string words = only;
    for (std::size_t at = 0; at <= words.size();) {
      const std::size_t bar = std::min(words.find('|', at), words.size());
      if (bar > at && name.find(words.substr(at, bar - at)) != std::string::npos) return true;
      at = bar + 1;
    }
    return false;
  };
  for (int r = 0; r < rounds; ++r) {
    for (Row& row : rows) {
      if (!wanted(row.name)) row.fps.push_back(NAN);
      else row.fps.push_back(row.threads < 0 ? row.run() : in_child_value(row.threads, row.run));
    }
  }
  // W workers against the bare loop drawing the same way in the same round: W >= CPUs workers
  // rasterize in their own threads, as the CPUs bare loops side by side; one worker has every
  // CPU's rasterizer thread, as the one bare loop with as many. Medians of the rounds' ratios.
  const auto ratio = [&](std::size_t a, std::size_t b, double scale) {
    std::vector<double> v;
    for (int r = 0; r < rounds; ++r) v.push_back(rows[a].fps[r] / rows[b].fps[r] * scale);
    return median(v);
  };
  std::printf("%-46s %8s %13s %24s %12s %8s\n", "", "frames/s", "range", "per worker / bare loop", "x 1 worker",
              "steady");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const auto [lo, hi] = std::minmax_element(row.fps.begin(), row.fps.end());
    std::printf("%-46s %8.1f %6.1f-%-6.1f", row.name.c_str(), median(row.fps), *lo, *hi);
    if (i == first_pool - 1) std::printf(" %24.2f", ratio(i, 2, 1.0));  // Renderers side by side / bare loops
    if (i >= first_pool && i < first_pool + static_cast<std::size_t>(max_workers)) {
      const int workers = static_cast<int>(i - first_pool) + 1;
      if (workers == 1) std::printf(" %24.2f", ratio(i, 1, 1.0));
      else if (workers == cpus) std::printf(" %13.2f (%.2f)*", ratio(i, 2, 1.0), ratio(i, no_fog, 1.0));
      else std::printf(" %24s", "");
      std::printf(" %12.2f %8.1f", ratio(i, first_pool, 1.0), median(g_steady[workers]));
    }
    std::printf("\n");
  }
  std::printf("* in brackets: against the bare loops without fog\n");
  {
    std::vector<double> v, w;
    for (int r = 0; r < rounds && r < static_cast<int>(g_steady[cpus].size()); ++r) {
      v.push_back(g_steady[cpus][r] / rows[2].fps[r]);  // per worker over per loop: the counts cancel
      w.push_back(g_steady[cpus][r] / rows[no_fog].fps[r]);
    }
    if (!v.empty()) {
      std::printf(
          "%d workers, steady (after each worker's first frame) per worker / bare loop: %.2f (%.2f without fog)\n",
          cpus, median(v), median(w));
    }
  }
  // the hand-over alone, after the table (its rounds one after the other)
  std::vector<int> counts{1};
  if (cpus > 1) counts.push_back(cpus);
  for (int w : counts) {
    std::vector<double> fps, parent, workers;
    for (int r = 0; r < rounds; ++r) {
      const HandOver h = hand_over(4 * frames, w);
      fps.push_back(h.fps);
      parent.push_back(h.parent_ms);
      workers.push_back(h.workers_ms);
    }
    std::printf(
        "hand-over alone (frames not drawn), %d worker%s: %.0f frames/s; CPU a frame: %.2f ms here, %.2f ms in "
        "the workers (medians of %d rounds of %ld frames)\n",
        w, w > 1 ? "s" : "", median(fps), median(parent), median(workers), rounds, 4 * frames);
  }
  return 0;
}
