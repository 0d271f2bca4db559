#include "trajsim/render/renderer.hpp"

#include <GL/gl.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "osmesa_api.hpp"
#include "trajsim/render/fxaa.hpp"
#include "trajsim/model/robot.hpp"

namespace trajsim::sim {
namespace {

// the largest image we accept [px per side]; Mesa's limit is 16384
constexpr int kMaxSize = 8192;
// scene geoms reserved beyond the model's own and the traces (floor, decor)
constexpr int kSpareGeoms = 256;

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};

}  // namespace

struct Renderer::State {
  RendererOptions options;
  const gl::Api* gl = nullptr;  // OSMesa, loaded with the first renderer (osmesa_api.hpp)
  OSMesaContext osmesa = nullptr;
  std::vector<GLubyte> window;  // the OSMesa colour buffer (unused: we draw offscreen)
  std::unique_ptr<mjModel, ModelDeleter> model;
  DataPtr data;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  bool scene_made = false, context_made = false;
  std::vector<std::uint8_t> bottom_up;  // mjr_readPixels' rows, bottom first
  std::vector<std::uint8_t> overlaid;   // options.fxaa: the scene with the overlays, read back
  double overlay_alpha = 1;             // options.fxaa: the opacity of mjr_overlay's box
  Image image;
  mjvGLCamera last_camera{};
  bool drew_background = false;  // in the last render()

  ~State() {
    if (osmesa) gl->MakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, options.width, options.height);
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (osmesa) gl->DestroyContext(osmesa);
  }

  bool make_current() {
    if (gl->GetCurrentContext() == osmesa) return true;
    return gl->MakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, options.width, options.height);
  }

  // the model's size, for the floor and the light
  double extent() const { return model->stat.extent > 0 ? model->stat.extent : 1.0; }
  // the floor's half size [m]
  double floor_half() const { return options.floor_size > 0 ? options.floor_size : 15 * extent(); }

  void add_floor();
  void add_light(const View& view);
  void add_traces(std::span<const Trace> traces);
  void draw_background() const;
  bool floor_fills_view() const;
  void draw_overlays(const Decorations& deco);
  double measure_overlay_alpha();
  void draw_text_and_read(const Decorations& deco, bool scene);
};

Renderer::Renderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::create(const mjModel* model, const RendererOptions& options) {
  if (model == nullptr) throw std::invalid_argument("Renderer::create: null model");
  const auto bad = [](const char* field, double v, const std::string& rule) {
    return Error{"renderer: " + invalid(field, v, rule).message};
  };
  if (options.width < 1 || options.width > kMaxSize) return bad("width", options.width, "must be in 1..8192");
  if (options.height < 1 || options.height > kMaxSize) return bad("height", options.height, "must be in 1..8192");
  if (options.samples < 0 || options.samples > 16) return bad("samples", options.samples, "must be in 0..16");
  if (options.shadow_size < 64 || options.shadow_size > kMaxSize) {
    return bad("shadow_size", options.shadow_size, "must be in 64..8192");
  }
  if (options.max_trace_segments < 0) return bad("max_trace_segments", options.max_trace_segments, "must be >= 0");

  auto s = std::make_unique<State>();
  s->options = options;

  // the OSMesa context and its (small, unused) window buffer
  std::string load_error;
  s->gl = gl::api(load_error);
  if (!s->gl) return Error{load_error};
  const gl::Api* gl = s->gl;
  s->osmesa = gl->CreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!s->osmesa) return Error{"renderer: cannot create an OSMesa context (is libOSMesa from Mesa installed?)"};
  s->window.resize(4 * static_cast<std::size_t>(options.width) * options.height);
  if (!s->make_current()) return Error{"renderer: cannot make the OSMesa context current"};

  // our copy of the model, its offscreen buffer sized to the image
  s->model.reset(mj_copyModel(nullptr, model));
  if (!s->model) return Error{"renderer: cannot copy the model"};
  mjModel* m = s->model.get();
  m->vis.global.offwidth = options.width;
  m->vis.global.offheight = options.height;
  m->vis.quality.offsamples = options.samples;
  m->vis.quality.shadowsize = options.shadow_size;
  // a softer headlight: the light from above does the modelling
  m->vis.headlight.ambient[0] = m->vis.headlight.ambient[1] = m->vis.headlight.ambient[2] = 0.25f;
  m->vis.headlight.diffuse[0] = m->vis.headlight.diffuse[1] = m->vis.headlight.diffuse[2] = 0.45f;
  m->vis.headlight.specular[0] = m->vis.headlight.specular[1] = m->vis.headlight.specular[2] = 0.2f;
  // a large floor fading into the background: fog in the bottom gradient colour
  m->vis.map.fogstart = 3;
  m->vis.map.fogend = 15;
  for (int i = 0; i < 4; ++i) m->vis.rgba.fog[i] = options.background_bottom[i];
  s->data.reset(mj_makeData(m));
  if (!s->data) return Error{"renderer: cannot allocate mjData"};

  // abstract scene: the model's geoms and sites, the traces, the floor
  mjv_defaultOption(&s->option);
  mjv_defaultCamera(&s->camera);
  mjv_defaultScene(&s->scene);
  mjv_makeScene(m, &s->scene, m->ngeom + m->nsite + options.max_trace_segments + kSpareGeoms);
  s->scene_made = true;
  s->scene.flags[mjRND_FOG] = options.floor ? 1 : 0;

  // the OpenGL resources; mjr_makeContext sizes the offscreen buffer from offwidth/offheight
  int font = options.font_scale;
  if (font == 0)
    font = options.height <= 480 ? mjFONTSCALE_100 : options.height <= 800 ? mjFONTSCALE_150 : mjFONTSCALE_200;
  mjr_defaultContext(&s->context);
  mjr_makeContext(m, &s->context, font);
  s->context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &s->context);
  if (s->context.currentBuffer != mjFB_OFFSCREEN || s->context.offFBO == 0) {
    return Error{"renderer: no offscreen framebuffer (OpenGL lacks framebuffer objects)"};
  }
  if (s->context.offWidth < options.width || s->context.offHeight < options.height) {
    return Error{"renderer: offscreen buffer is " + std::to_string(s->context.offWidth) + "x" +
                 std::to_string(s->context.offHeight) + ", smaller than the requested " +
                 std::to_string(options.width) + "x" + std::to_string(options.height)};
  }
  s->bottom_up.resize(3 * static_cast<std::size_t>(options.width) * options.height);
  if (options.fxaa) {
    s->overlay_alpha = s->measure_overlay_alpha();
  }
  s->image = Image(options.width, options.height);
  return std::unique_ptr<Renderer>(new Renderer(std::move(s)));
}

namespace {

// The eye and its axes of a camera mjr_render draws with, and the half width of its frustum on
// the near plane (left and right from the image's aspect ratio, as mjr_render sets them)
struct CameraFrame {
  Eigen::Vector3d pos, forward, up, right;
  double halfwidth;
};
CameraFrame camera_frame(const mjvGLCamera& c, int width, int height) {
  CameraFrame f;
  f.pos = Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
  f.forward = Eigen::Vector3d(c.forward[0], c.forward[1], c.forward[2]).normalized();
  f.up = Eigen::Vector3d(c.up[0], c.up[1], c.up[2]).normalized();
  f.right = f.forward.cross(f.up);
  f.halfwidth = 0.5 * static_cast<double>(width) / height * (c.frustum_top - c.frustum_bottom);
  return f;
}

}  // namespace

// a plane at the floor height, under the model's centre
void Renderer::State::add_floor() {
  if (!options.floor || scene.ngeom >= scene.maxgeom) return;
  const double half = floor_half();
  const mjtNum size[3] = {half, half, half / 20};
  const mjtNum pos[3] = {0, 0, options.floor_height};
  mjvGeom* g = scene.geoms + scene.ngeom++;
  mjv_initGeom(g, mjGEOM_PLANE, size, pos, nullptr, options.floor_rgba.data());
  g->category = mjCAT_DECOR;
  g->specular = 0.1f;
  g->shininess = 0.2f;
}

// a directional light from above and slightly behind the default view, casting
// shadows over the region around the lookat point (MuJoCo projects a directional
// light's shadow map orthographically from its position along its direction)
void Renderer::State::add_light(const View& view) {
  if (scene.nlight >= mjMAXLIGHT) return;
  mjvLight& l = scene.lights[scene.nlight++];
  l = mjvLight{};
  Eigen::Vector3d dir(0.3, 0.15, -1.0);
  dir.normalize();
  const Eigen::Vector3d pos = view.lookat - 3 * extent() * dir;
  for (int i = 0; i < 3; ++i) {
    l.pos[i] = static_cast<float>(pos[i]);
    l.dir[i] = static_cast<float>(dir[i]);
    l.ambient[i] = 0.05f;
    l.diffuse[i] = 0.55f;
    l.specular[i] = 0.25f;
  }
  l.attenuation[0] = 1;
  l.cutoff = 45;
  l.exponent = 10;
  l.directional = 1;
  l.castshadow = options.shadows ? 1 : 0;
}

// lines or capsules between consecutive points, within the segment budget
void Renderer::State::add_traces(std::span<const Trace> traces) {
  int budget = options.max_trace_segments;
  const Eigen::Vector3d eye(last_camera.pos[0], last_camera.pos[1], last_camera.pos[2]);
  for (const Trace& t : traces) {
    const bool line = t.style == TraceStyle::line;
    const int type = line ? mjGEOM_LINE : mjGEOM_CAPSULE;
    for (std::size_t i = 1; i < t.points.size() && budget > 0 && scene.ngeom < scene.maxgeom; ++i) {
      const Eigen::Vector3d a = eye + (1 - t.depth_bias) * (t.points[i - 1] - eye);
      const Eigen::Vector3d b = eye + (1 - t.depth_bias) * (t.points[i] - eye);
      if ((b - a).squaredNorm() == 0) continue;  // a connector needs a direction
      mjvGeom* g = scene.geoms + scene.ngeom++;
      mjv_initGeom(g, type, nullptr, nullptr, nullptr, t.rgba.data());
      mjv_makeConnector(g, type, line ? t.line_width : t.radius, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
      g->category = mjCAT_DECOR;
      g->emission = line ? 0.3f : 0.25f;
      g->specular = 0;
      g->transparent = t.rgba[3] < 1;  // mjr_render draws these last, sorted by depth
      --budget;
    }
  }
}

// Whether the (opaque) floor covers every pixel of the last camera's view, so that the
// background cannot show anywhere: the rays through the image's four corners hit the floor
// from above, inside its square, between the near and the far plane (with a margin). The
// screen's preimage on the floor plane is then the quadrilateral of those four points, inside
// the (convex) square, and the depth, linear on the plane, lies between the corners' depths.
// From above (the Omega's view, elevation -70) it does; the background quad, depth-tested at
// every pixel, then draws nothing.
bool Renderer::State::floor_fills_view() const {
  if (!options.floor || options.floor_rgba[3] < 1) return false;
  const mjvGLCamera& c = last_camera;
  const CameraFrame f = camera_frame(c, options.width, options.height);
  const double height = f.pos.z() - options.floor_height;
  if (!(height > 0)) return false;
  const double half = floor_half();
  for (const double x : {c.frustum_center - f.halfwidth, c.frustum_center + f.halfwidth}) {
    for (const double y : {static_cast<double>(c.frustum_bottom), static_cast<double>(c.frustum_top)}) {
      // the corner on the near plane, from the eye; the ray's forward component is `near`
      const Eigen::Vector3d d = c.frustum_near * f.forward + x * f.right + y * f.up;
      if (!(d.z() < 0)) return false;
      const double t = height / -d.z();
      const Eigen::Vector3d hit = f.pos + t * d;
      if (std::abs(hit.x()) > 0.999 * half || std::abs(hit.y()) > 0.999 * half) return false;
      const double depth = t * c.frustum_near;
      if (!(depth > 1.001 * c.frustum_near && depth < 0.999 * c.frustum_far)) return false;
    }
  }
  return true;
}

// a vertical gradient where nothing was drawn: a screen quad at the far plane,
// depth-tested LEQUAL against the cleared depth (1), so geometry stays in front
void Renderer::State::draw_background() const {
  const Rgba& top = options.background_top;
  const Rgba& bottom = options.background_bottom;
  const gl::Api& g = *gl;
  g.PushAttrib(GL_ALL_ATTRIB_BITS);
  g.MatrixMode(GL_PROJECTION);
  g.PushMatrix();
  g.LoadIdentity();
  g.MatrixMode(GL_MODELVIEW);
  g.PushMatrix();
  g.LoadIdentity();
  g.Viewport(0, 0, options.width, options.height);
  g.DepthRange(0, 1);
  g.Disable(GL_LIGHTING);
  g.Disable(GL_TEXTURE_2D);
  g.Disable(GL_BLEND);
  g.Disable(GL_FOG);
  g.Disable(GL_CULL_FACE);
  g.Disable(GL_STENCIL_TEST);
  g.Disable(GL_SCISSOR_TEST);
  g.Enable(GL_DEPTH_TEST);
  g.DepthFunc(GL_LEQUAL);
  g.DepthMask(GL_FALSE);
  g.ShadeModel(GL_SMOOTH);
  g.Begin(GL_QUADS);
  g.Color3f(bottom[0], bottom[1], bottom[2]);
  g.Vertex3f(-1, -1, 1);
  g.Vertex3f(1, -1, 1);
  g.Color3f(top[0], top[1], top[2]);
  g.Vertex3f(1, 1, 1);
  g.Vertex3f(-1, 1, 1);
  g.End();
  g.MatrixMode(GL_MODELVIEW);
  g.PopMatrix();
  g.MatrixMode(GL_PROJECTION);
  g.PopMatrix();
  g.PopAttrib();
}

const Image& Renderer::render(std::span<const double> qpos, const View& view, const Decorations& deco) {
  State& s = *state_;
  const mjModel* m = s.model.get();
  mjData* d = s.data.get();
  if (static_cast<int>(qpos.size()) != m->nq) {
    throw std::invalid_argument("Renderer::render: qpos has " + std::to_string(qpos.size()) +
                                " values, the model nq = " + std::to_string(m->nq));
  }
  if (!s.make_current()) throw std::runtime_error("Renderer::render: cannot make the OSMesa context current");

  // the recorded state: positions only, kinematics only (no physics step)
  std::copy(qpos.begin(), qpos.end(), d->qpos);
  mju_zero(d->qvel, m->nv);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_camlight(m, d);

  // the abstract scene, then what we add to it
  s.camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) s.camera.lookat[i] = view.lookat[i];
  s.camera.distance = view.distance;
  s.camera.azimuth = view.azimuth;
  s.camera.elevation = view.elevation;
  mjv_updateScene(m, d, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  s.last_camera = mjv_averageCamera(s.scene.camera, s.scene.camera + 1);
  if (s.options.robot_alpha < 1) {
    for (int g = 0; g < s.scene.ngeom; ++g) {
      mjvGeom& geom = s.scene.geoms[g];
      geom.rgba[3] *= static_cast<float>(s.options.robot_alpha);
      geom.transparent = 1;  // mjr_render draws these last, sorted by depth
    }
  }
  s.add_floor();
  s.add_traces(deco.traces);
  s.add_light(view);

  // draw, read back
  const mjrRect viewport = {0, 0, s.options.width, s.options.height};
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  mjr_render(viewport, &s.scene, &s.context);
  s.drew_background = !(s.options.skip_hidden_background && s.floor_fills_view());
  if (s.drew_background) s.draw_background();
  s.draw_text_and_read(deco, true);
  return s.image;
}

const Image& Renderer::render_panel(const Decorations& deco) {
  State& s = *state_;
  if (!s.make_current()) throw std::runtime_error("Renderer::render_panel: cannot make the OSMesa context current");
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  const Rgba& c = s.options.background_bottom;
  mjr_rectangle({0, 0, s.options.width, s.options.height}, c[0], c[1], c[2], 1);
  s.draw_text_and_read(deco, false);
  return s.image;
}

void Renderer::State::draw_overlays(const Decorations& deco) {
  const mjrRect viewport = {0, 0, options.width, options.height};
  if (!deco.overlay_left.empty() || !deco.overlay_right.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, deco.overlay_left.c_str(), deco.overlay_right.c_str(),
                &context);
  }
  if (!deco.footer_left.empty() || !deco.footer_right.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, deco.footer_left.c_str(), deco.footer_right.c_str(),
                &context);
  }
}

// the opacity of mjr_overlay's box behind the text: the box drawn over black (K) and over
// white (W) is a c and (1 - a) 255 + a c, so W - K = (1 - a) 255 at every box pixel that no
// glyph covers: the most common W - K among the pixels the overlay changed
double Renderer::State::measure_overlay_alpha() {
  const mjrRect viewport = {0, 0, options.width, options.height};
  Decorations probe;
  probe.overlay_left = "box";
  probe.overlay_right = "opacity";
  std::vector<std::uint8_t> black(bottom_up.size()), white(bottom_up.size());
  mjr_rectangle(viewport, 0, 0, 0, 1);
  draw_overlays(probe);
  mjr_readPixels(black.data(), nullptr, viewport, &context);
  mjr_rectangle(viewport, 1, 1, 1, 1);
  draw_overlays(probe);
  mjr_readPixels(white.data(), nullptr, viewport, &context);
  std::array<long, 256> count{};
  for (std::size_t i = 0; i < black.size(); ++i) {
    if (black[i] != 0 || white[i] != 255) ++count[std::max(0, white[i] - black[i])];
  }
  const long* most = std::max_element(count.begin(), count.end());
  return *most == 0 ? 1.0 : 1.0 - static_cast<double>(most - count.begin()) / 255.0;
}

// The overlays, then the pixels read back into the image (rows top-down). With options.fxaa
// a scene is anti-aliased without its text, which stays as sharp as the font draws it: the
// scene is read back (A) and smoothed into the image (S), the overlays drawn over it and read
// back (B); where the overlay changed nothing, S; where it did, B + (1 - a) (S - A), which is
// the overlay over S for the box's opacity a (exact on the box, and on a glyph wherever the
// scene under it is no edge, S = A). Drawing S back under the text instead (mjr_drawPixels)
// cost 7 ms a frame.
void Renderer::State::draw_text_and_read(const Decorations& deco, bool scene) {
  const mjrRect viewport = {0, 0, options.width, options.height};
  const bool text = !deco.overlay_left.empty() || !deco.overlay_right.empty() || !deco.footer_left.empty() ||
                    !deco.footer_right.empty();
  const std::size_t stride = 3 * static_cast<std::size_t>(options.width);
  if (!(scene && options.fxaa)) {
    draw_overlays(deco);
    mjr_readPixels(bottom_up.data(), nullptr, viewport, &context);
    // OpenGL rows run bottom-up; Image rows top-down
    for (int y = 0; y < options.height; ++y) {
      std::copy_n(bottom_up.data() + (options.height - 1 - y) * stride, stride, image.pixel(0, y));
    }
    return;
  }
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &context);
  fxaa(bottom_up.data(), image.rgb.data(), options.width, options.height, options.fxaa_options, true);
  if (!text) return;
  draw_overlays(deco);
  overlaid.resize(bottom_up.size());
  mjr_readPixels(overlaid.data(), nullptr, viewport, &context);
  // 1 - a in 1/256ths; (S - A) (1 - a) rounded half away from zero
  const int keep = static_cast<int>(std::lround(256 * (1 - overlay_alpha)));
  for (int y = 0; y < options.height; ++y) {
    const std::uint8_t* a = bottom_up.data() + y * stride;
    const std::uint8_t* b = overlaid.data() + y * stride;
    if (std::equal(a, a + stride, b)) continue;  // no overlay in this row
    std::uint8_t* out = image.pixel(0, options.height - 1 - y);
    for (std::size_t i = 0; i < stride; i += 3) {
      if (a[i] == b[i] && a[i + 1] == b[i + 1] && a[i + 2] == b[i + 2]) continue;
      for (std::size_t c = i; c < i + 3; ++c) {
        const int d = keep * (out[c] - a[c]);
        const int v = b[c] + (d >= 0 ? (d + 128) >> 8 : -((128 - d) >> 8));
        out[c] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
      }
    }
  }
}

bool Renderer::drew_background() const { return state_->drew_background; }

std::optional<Eigen::Vector2d> Renderer::project(const Eigen::Vector3d& world) const {
  const State& s = *state_;
  const mjvGLCamera& c = s.last_camera;
  const CameraFrame f = camera_frame(c, s.options.width, s.options.height);
  const Eigen::Vector3d v = world - f.pos;
  const double z = v.dot(f.forward);
  if (z <= 0) return std::nullopt;
  // on the near plane, then the frustum mjr_render uses
  const double xn = v.dot(f.right) * c.frustum_near / z;
  const double yn = v.dot(f.up) * c.frustum_near / z;
  const double w = s.options.width, h = s.options.height;
  const double left = c.frustum_center - f.halfwidth;
  const double px = (xn - left) / (2 * f.halfwidth) * w;
  const double py = (yn - c.frustum_bottom) / (c.frustum_top - c.frustum_bottom) * h;
  return Eigen::Vector2d(px, h - py);
}

View fit_view_to_spheres(std::span<const Sphere> spheres, double azimuth, double elevation, double fovy, double aspect,
                         double margin) {
  View v;
  v.azimuth = azimuth;
  v.elevation = elevation;
  v.distance = 1;
  if (spheres.empty()) return v;
  // MuJoCo's free camera: forward from the angles, up in the vertical plane through it
  const double az = azimuth * M_PI / 180, el = elevation * M_PI / 180;
  const Eigen::Vector3d forward(std::cos(az) * std::cos(el), std::sin(az) * std::cos(el), std::sin(el));
  const Eigen::Vector3d up(-std::cos(az) * std::sin(el), -std::sin(az) * std::sin(el), std::cos(el));
  const Eigen::Vector3d right = forward.cross(up);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Sphere& s : spheres) centroid += s.centre;
  centroid /= static_cast<double>(spheres.size());
  const double ty = std::tan(0.5 * fovy * M_PI / 180) * (1 - margin);
  const double tx = std::tan(0.5 * fovy * M_PI / 180) * aspect * (1 - margin);
  // with the lookat at centroid + a right + b up and the camera D behind it, a sphere at
  // (x, y, z) needs D >= (|x - a| + r) / t - z on each axis: per axis the maximum over the
  // spheres of max(P - a / t, a / t + Q), least at a = t (P - Q) / 2 with the value (P + Q) / 2
  double px = -INFINITY, qx = -INFINITY, py = -INFINITY, qy = -INFINITY;
  for (const Sphere& s : spheres) {
    const Eigen::Vector3d p = s.centre - centroid;
    const double x = p.dot(right), y = p.dot(up), z = p.dot(forward), r = s.radius;
    const double cx = r / tx - z, cy = r / ty - z;
    px = std::max(px, x / tx + cx);
    qx = std::max(qx, cx - x / tx);
    py = std::max(py, y / ty + cy);
    qy = std::max(qy, cy - y / ty);
  }
  const double a = 0.5 * tx * (px - qx), b = 0.5 * ty * (py - qy);
  v.lookat = centroid + a * right + b * up;
  v.distance = std::max({0.5 * (px + qx), 0.5 * (py + qy), 1e-3});
  return v;
}

const mjModel* Renderer::model() const { return state_->model.get(); }
const mjData* Renderer::data() const { return state_->data.get(); }
int Renderer::width() const { return state_->options.width; }
int Renderer::height() const { return state_->options.height; }

}  // namespace trajsim::sim
