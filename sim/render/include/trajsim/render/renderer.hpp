// Renderer: headless pictures of a robot state, through OSMesa (software
// OpenGL: no X server, no GPU) and MuJoCo's mjv_/mjr_ API.
//
// The renderer owns an OSMesa context, its own copy of the mjModel (whose
// <visual><global offwidth offheight> are set to the requested size before
// mjr_makeContext, so the offscreen buffer has that size), an mjData, an
// mjvScene and an mjrContext. It never steps physics: render() sets qpos and
// runs kinematics only (mj_kinematics, mj_comPos, mj_camlight: everything
// mjv_updateScene reads for geoms, sites, lights and cameras), so a picture of
// a recorded state shows exactly that state. The same state and view give the
// same bits.
//
// Beyond the model: a floor plane at z = floor_height, a light from above
// casting shadows, a vertical background gradient (drawn behind everything,
// where the depth buffer is empty), tool traces (lines or capsules between
// points, added to the mjvScene after mjv_updateScene) and a text overlay
// (mjr_overlay, top-left and bottom-left).
//
// One Renderer is used from one thread at a time; it makes its context
// current on that thread in each call.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/render/fxaa.hpp"
#include "trajsim/render/video.hpp"

namespace trajsim::sim {

/// A free camera looking at a point (MuJoCo's mjvCamera conventions).
struct View {
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();  //!< point looked at, world frame [m]
  double distance = 2.0;                             //!< camera to lookat [m], > 0
  double azimuth = 150;                              //!< about world +z [deg]; 0 looks along +x, 90 along +y
  double elevation = -25;                            //!< above the horizontal [deg]; negative looks down
};

/// A ball to keep in the picture (a geom's bounding sphere, a point of a path: radius 0).
struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  //!< world frame [m]
  double radius = 0;                                 //!< [m], >= 0
};

/// The nearest free camera at `azimuth` and `elevation` [deg] (MuJoCo's conventions) whose
/// picture holds every sphere: with a vertical field of view `fovy` [deg] and width / height
/// `aspect`, each sphere lies inside the picture inset by `margin` (a fraction of the half
/// width and half height, each side). The lookat point is placed in the plane through the
/// spheres' centroid facing the camera so that the framing is tightest; the distance is then
/// the least that holds every sphere. A sphere's extent on the picture is that of its
/// extreme points at its centre's depth, (|x| + r) / depth: its true silhouette is wider by
/// the factor 1 / sqrt(1 - r^2 / distance^2), which the margin absorbs for a sphere that is
/// small beside its distance (a geom's bounding sphere, seen from beyond the robot). Exact in
/// closed form: the distance needed is, per picture axis, the maximum of lines in the
/// lookat's offset, minimized where the two steepest meet. Nothing to frame: the lookat at
/// the origin, distance 1.
View fit_view_to_spheres(std::span<const Sphere> spheres, double azimuth, double elevation, double fovy, double aspect,
                         double margin = 0.1);

/// An RGBA colour, each channel in [0, 1].
using Rgba = std::array<float, 4>;

/// How a trace is drawn. Lines are nearly free; a capsule is hundreds of
/// triangles in every pass (shadow map, lit scene), which on llvmpipe costs
/// ~6 ms per capsule at 1280x720 with shadows and MSAA.
enum class TraceStyle { line, capsule };

/// A polyline drawn into the scene, a segment between consecutive points.
struct Trace {
  std::span<const Eigen::Vector3d> points;  //!< world frame [m]
  Rgba rgba = {0.95f, 0.4f, 0.05f, 1};
  TraceStyle style = TraceStyle::line;
  double line_width = 3;  //!< TraceStyle::line: width [px]
  double radius = 0.003;  //!< TraceStyle::capsule: radius [m]
  /// Points are drawn this fraction of their distance closer to the camera,
  /// along their line of sight: the picture is the same, but the trace wins
  /// depth ties with another drawn over the same points (0: none).
  double depth_bias = 0;
};

/// What is drawn on top of the robot in one frame.
struct Decorations {
  std::vector<Trace> traces;
  /// Top-left overlay: two columns, lines separated by '\n' (mjr_overlay's
  /// overlay and overlay2); nothing when both are empty.
  std::string overlay_left, overlay_right;
  /// Bottom-left overlay, the same way.
  std::string footer_left, footer_right;
};

/// How pictures are made (fixed for a Renderer's lifetime).
struct RendererOptions {
  int width = 1280;  //!< image width [px]
  int height = 720;  //!< image height [px]
  int samples = 4;   //!< multisamples of the offscreen buffer (anti-aliasing); 0 for none
  /// Anti-alias the scene after drawing it (fxaa.hpp), before the text overlays; meant with
  /// samples = 0, where it costs a few milliseconds instead of multisampling's doubling.
  bool fxaa = false;
  FxaaOptions fxaa_options;
  /// Opacity of the model's own geoms in (0, 1]: below 1 the robot is see-through,
  /// so a trace it would hide stays visible (drawn with depth sorting, slower).
  double robot_alpha = 1;
  bool floor = true;        //!< draw a floor plane
  double floor_height = 0;  //!< z of the floor [m]
  double floor_size = 0;    //!< floor half-size [m]; 0: 15 × the model's extent (mjModel::stat.extent),
                            //!< where the fog (from 3 to 15 extents, in background_bottom) has hidden it
  bool shadows = true;      //!< the light from above casts shadows
  int shadow_size = 2048;   //!< shadow map size [px] (MuJoCo's default 4096 is 4× the work)
  Rgba floor_rgba = {0.55f, 0.57f, 0.6f, 1};
  Rgba background_top = {0.80f, 0.86f, 0.93f, 1};     //!< gradient, top of the image
  Rgba background_bottom = {0.64f, 0.68f, 0.74f, 1};  //!< gradient, bottom of the image; the fog colour
  /// Leave the background out where the floor provably covers the whole view (seen from above;
  /// the same picture, bit for bit, a full-screen pass less); false: draw it always.
  bool skip_hidden_background = true;
  int max_trace_segments = 4000;  //!< segments per frame, all traces together; more are dropped
  /// mjtFontScale for the overlay (50, 100, 150, ...); 0: by image height
  /// (100 up to 480 px, 150 up to 800 px, else 200).
  int font_scale = 0;
};

/// Renders robot states to RGB images.
class Renderer {
 public:
  /// Creates the OSMesa context and the MuJoCo rendering resources for
  /// `model` (copied: the renderer never changes the caller's). Errors: bad
  /// options, no OSMesa context, an offscreen buffer smaller than requested.
  static Result<std::unique_ptr<Renderer>> create(const mjModel* model, const RendererOptions& options = {});

  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the model at joint positions `qpos` (mjModel::nq values, as
  /// mjData::qpos) seen from `view`, with `deco`. The image is owned by the
  /// renderer and valid until the next render(). A qpos of the wrong size is a
  /// programmer error (std::invalid_argument).
  const Image& render(std::span<const double> qpos, const View& view, const Decorations& deco = {});

  /// A picture of text alone: the background_bottom colour and `deco`'s overlays (its
  /// traces ignored), e.g. a panel of results beside rendered tiles. Valid until the next
  /// render() or render_panel().
  const Image& render_panel(const Decorations& deco);

  /// Whether the last render() drew the background gradient (false where the floor covered
  /// the whole view and RendererOptions::skip_hidden_background left it out).
  bool drew_background() const;

  /// The pixel (x right, y down, [px], pixel centres at +0.5) where a world
  /// point [m] appears in the last render(); unset when it is behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& world) const;

  /// The renderer's copy of the model (vis.global.offwidth/offheight set).
  const mjModel* model() const;
  /// The state of the last render() (kinematics valid), e.g. for site_xpos.
  const mjData* data() const;

  int width() const;
  int height() const;

 private:
  struct State;
  explicit Renderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace trajsim::sim
