// Rendering throughput: trajsim's Renderer against a bare MuJoCo loop
// (mjv_updateScene + mjr_render + mjr_readPixels) on its own OSMesa context,
// same model, pose, camera, resolution and multisampling, in the same run.
// Frames per second are reported as items_per_second.
//
//   build-*/bench/render_bench [--benchmark_min_time=2]
#include <GL/osmesa.h>
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "trajsim/render/fxaa.hpp"
#include "trajsim/render/renderer.hpp"
#include "trajsim/model/robot.hpp"

namespace {

using namespace trajsim::sim;

const Robot& ur5() {
  static const Robot robot = [] {
    const char* env = std::getenv("TRAJSIM_SOURCE_DIR");
    const std::string dir = env != nullptr && *env != '\0' ? env : TRAJSIM_DEFAULT_SOURCE_DIR;
    auto r = Robot::load(dir + "/models/ur5/ur5.urdf");
    if (!r) throw std::runtime_error(r.error().message);
    return std::move(r).value();
  }();
  return robot;
}

std::vector<double> pose() {
  const Robot& robot = ur5();
  std::vector<double> qpos(robot.model()->qpos0, robot.model()->qpos0 + robot.model()->nq);
  const double q[6] = {0.3, -1.2, 1.0, -1.4, -1.57, 0.0};
  for (int j = 0; j < robot.dof(); ++j) qpos[robot.joints()[j].qpos_adr] = q[j];
  return qpos;
}

View view() {
  View v;
  v.lookat = Eigen::Vector3d(-0.3, 0.0, 0.35);
  v.distance = 2.0;
  v.azimuth = 90;
  v.elevation = -15;
  return v;
}

// args: width, height, samples
void BM_BareMujocoLoop(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  std::vector<unsigned char> window(4 * static_cast<std::size_t>(w) * h);
  if (!ctx || !OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, w, h)) {
    state.SkipWithError("no OSMesa context");
    return;
  }
  mjModel* m = mj_copyModel(nullptr, ur5().model());
  m->vis.global.offwidth = w;
  m->vis.global.offheight = h;
  m->vis.quality.offsamples = static_cast<int>(state.range(2));
  mjData* d = mj_makeData(m);
  const auto q = pose();
  std::copy(q.begin(), q.end(), d->qpos);
  mj_forward(m, d);
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 1000);
  mjrContext con;
  mjr_defaultContext(&con);
  mjr_makeContext(m, &con, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  mjvOption opt;
  mjv_defaultOption(&opt);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  const View v = view();
  for (int i = 0; i < 3; ++i) cam.lookat[i] = v.lookat[i];
  cam.distance = v.distance;
  cam.azimuth = v.azimuth;
  cam.elevation = v.elevation;
  const mjrRect viewport = {0, 0, w, h};
  std::vector<unsigned char> rgb(3 * static_cast<std::size_t>(w) * h);
  for (auto _ : state) {
    mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
    mjr_render(viewport, &scn, &con);
    mjr_readPixels(rgb.data(), nullptr, viewport, &con);
    benchmark::DoNotOptimize(rgb.data());
  }
  state.SetItemsProcessed(state.iterations());
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  mj_deleteData(d);
  mj_deleteModel(m);
  OSMesaDestroyContext(ctx);
}

// args: width, height, samples, look (0: plain like the bare loop, 1: the default look:
// floor, fog, shadows, background, overlay, two tool traces; 2: that look with the Omega's
// see-through robot), shadow map size (0: the default), fxaa (0 or 1)
void BM_Renderer(benchmark::State& state) {
  RendererOptions o;
  o.width = static_cast<int>(state.range(0));
  o.height = static_cast<int>(state.range(1));
  o.samples = static_cast<int>(state.range(2));
  const bool full = state.range(3) != 0;
  o.floor = full;
  o.shadows = full;
  if (state.range(3) == 2) o.robot_alpha = 0.35;
  if (state.range(4) > 0) o.shadow_size = static_cast<int>(state.range(4));
  o.fxaa = state.range(5) != 0;
  auto r = Renderer::create(ur5().model(), o);
  if (!r) {
    state.SkipWithError(r.error().message.c_str());
    return;
  }
  // an arc of 60 segments, twice (the intended and the simulated path), like a thinned tool path
  std::vector<Eigen::Vector3d> arc;
  for (int i = 0; i <= 60; ++i) arc.emplace_back(-0.5 * std::cos(i * 0.02), -0.5 * std::sin(i * 0.02), 0.4);
  Decorations deco;
  if (full) {
    Trace measured{arc, {0.95f, 0.4f, 0.05f, 1}};
    measured.line_width = 4;
    Trace reference{arc, {0.1f, 0.7f, 0.25f, 1}};
    reference.line_width = 2;
    deco.traces = {measured, reference};
    deco.overlay_left = "scenario\nprofile\ncontroller\ntime\nphase\ntool deviation";
    deco.overlay_right = "ur5_p2p\nscurve\npd\n0.533 s\nmove (T = 1.234 s)\n0.1234 mm";
    deco.footer_left = "intended tool path\nsimulated tool path";
    deco.footer_right = "green\norange";
  }
  const auto q = pose();
  const View v = view();
  for (auto _ : state) benchmark::DoNotOptimize((*r)->render(q, v, deco).rgb.data());
  state.SetItemsProcessed(state.iterations());
}

// fxaa alone on a 1280x720 frame of the Omega's look without multisampling
void BM_Fxaa(benchmark::State& state) {
  RendererOptions o;
  o.samples = 0;
  o.robot_alpha = 0.35;
  auto r = Renderer::create(ur5().model(), o);
  if (!r) {
    state.SkipWithError(r.error().message.c_str());
    return;
  }
  const Image frame = (*r)->render(pose(), view());
  Image out;
  for (auto _ : state) {
    fxaa(frame, out);
    benchmark::DoNotOptimize(out.rgb.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Fxaa)->Unit(benchmark::kMillisecond);

// the default video size (1280x720, MSAA 4) and 640x480
BENCHMARK(BM_BareMujocoLoop)->Args({1280, 720, 4})->Args({640, 480, 4})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Renderer)
    ->Args({1280, 720, 4, 0, 0, 0})
    ->Args({1280, 720, 4, 1, 0, 0})
    ->Args({1280, 720, 0, 1, 0, 0})
    ->Args({640, 480, 4, 0, 0, 0})
    ->Args({640, 480, 4, 1, 0, 0})
    ->Args({1280, 720, 4, 2, 2048, 0})
    ->Args({1280, 720, 4, 2, 1024, 0})
    ->Args({1280, 720, 2, 2, 2048, 0})
    ->Args({1280, 720, 0, 2, 2048, 0})
    ->Args({1280, 720, 0, 2, 1024, 0})
    ->Args({1280, 720, 0, 2, 2048, 1})
    ->Args({1280, 720, 0, 2, 1024, 1})
    ->Args({1280, 720, 0, 2, 512, 1})
    ->Args({1280, 720, 0, 1, 2048, 1})
    ->Args({1280, 720, 0, 0, 2048, 1})
    ->Args({1280, 720, 0, 0, 2048, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
