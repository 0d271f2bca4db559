// render_run: the pictures of recorded runs — video.mp4 (and PNG frames) of a
// run, its plots, and for a comparison a side-by-side video of the profiles,
// overlaid settling plots and report.html. Everything is made from run.h5 (and
// summary.json): nothing is simulated again, so the pictures show exactly
// what was measured.
//
// Outputs (docs/ARCHITECTURE.md "Outputs"), each written under a temporary name and renamed:
//   <run_dir>/video.mp4            H.264, options.fps, the whole run (move + hold)
//   <run_dir>/frames/frame_NNNNN.png   with options.frames (the directory is replaced whole)
//   <run_dir>/plots/*.png          see plots.hpp
//   <out_dir>/side_by_side.mp4     every profile in one tiled video, one clock
//   <out_dir>/plots/*.png          settling overlaid per profile
//   <out_dir>/report.html          table, plots, videos (relative links)
#pragma once

#include <atomic>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/records/comparison.hpp"
#include "trajsim/render/renderer.hpp"
#include "trajsim/render/report.hpp"
#include "trajsim/scenario/scenario.hpp"

namespace trajsim::sim {

/// Where the camera is (the scenario's camera keys map onto this).
struct CameraSpec {
  enum class Mode {
    automatic,   //!< the nearest view at the angles that holds everything the robot sweeps (fit_view_to_spheres)
    fixed,       //!< look at `lookat` from `distance`
    track_tool,  //!< look at the measured tool position of each frame
  };
  Mode mode = Mode::automatic;
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();  //!< fixed: the point looked at, world frame [m]
  /// Camera to lookat [m]; 0: automatic (fit), track_tool: 40% of the fit distance.
  double distance = 0;
  /// About world +z [deg] (MuJoCo: 0 looks along +x, 90 along +y). Unset: the
  /// camera faces the tool's path from outside, 30 degrees off the horizontal
  /// line from the path's centre to the robot's base (so the arm does not hide it).
  std::optional<double> azimuth;
  double elevation = -25;  //!< above the horizontal [deg]; negative looks down
};

/// What render_run and render_comparison make, and how.
struct RenderOptions {
  int width = 1280;  //!< video width [px], even
  int height = 720;  //!< video height [px], even
  double fps = 30;   //!< frames per second of run time [1/s]
  /// Multisamples (0: none). llvmpipe's 4x multisampling doubles a frame's cost; fxaa draws
  /// edges as smooth for a few milliseconds (fxaa_test.cpp compares the two).
  int samples = 0;
  bool fxaa = true;     //!< anti-alias each frame after drawing it (fxaa.hpp), before the text
  bool shadows = true;  //!< shadows from the light above (off: ~2x faster)
  /// The shadow map's size [px]. 1024 costs 12 % less a frame, but its shadows' edges show
  /// steps at 1280x720 (bench/README.md "Rendering"): the videos keep 2048.
  int shadow_size = 2048;
  /// Processes that draw the frames in parallel (frame_workers.hpp); 0: one per CPU.
  int workers = 0;
  double robot_alpha = 1;  //!< opacity of the robot (RendererOptions::robot_alpha)
  CameraSpec camera;
  bool video = true;    //!< write video.mp4
  bool frames = false;  //!< write frames/frame_NNNNN.png too
  bool plots = true;    //!< write plots/ (gnuplot)
  /// Draw the tool paths: the intended one (tool reference, the whole run) as a
  /// thin green line, the simulated one (measured tool, up to the frame's time)
  /// as a wider orange line over it.
  bool traces = true;
  int crf = 20;                     //!< H.264 quality (0..51, lower is better)
  std::string preset = "veryfast";  //!< x264 preset (VideoOptions)
  /// render_comparison: one tile of the side-by-side video [px], even. Tiles
  /// are laid out as tile_grid() says; a tile the runs leave free shows their results.
  int tile_width = 640;
  int tile_height = 360;
  /// render_comparison: also each profile's own video.mp4 and plots (render_run).
  bool run_videos = true;
  /// render_comparison: report.html carries its images and videos as data: URIs (one file
  /// to send; larger by the media's size and a third).
  bool self_contained_report = false;
  /// No progress on the terminal. Progress (frames, fps, ETA) is shown on
  /// stderr only when it is a terminal.
  bool quiet = false;
  /// When it turns true (a SIGINT/SIGTERM handler), rendering stops before the next frame
  /// or plot and returns the error kInterrupted; what it had begun is removed (the video's
  /// and the frames' temporaries, ffmpeg stopped), finished files stay.
  const std::atomic<bool>* cancel = nullptr;
};

/// The scenario's `render:` block as options (camera, size, rate); the rest default.
RenderOptions render_options(const RenderSpec& spec);

/// What render_run wrote.
struct RenderOutputs {
  std::string video;               //!< path of video.mp4; "" when not written
  std::string frames_dir;          //!< path of frames/; "" when not written
  std::vector<std::string> plots;  //!< paths of the plots
  long frames = 0;                 //!< frames rendered
  int workers = 0;                 //!< worker processes that drew them (0: this process)
  double render_s = 0;             //!< wall-clock time of render_run, plots included [s]
  double frames_s = 0;             //!< wall-clock time of the frames: drawn, encoded, the video closed [s]
};

/// Reads <run_dir>/run.h5 (and summary.json, for the move duration and the
/// settling time; without it T = end - scenario hold) and the scenario's
/// robot, and writes <run_dir>/video.mp4, frames/ and plots/ as the options
/// ask. Frame k shows the recorded state nearest to t = k / fps; frames cover
/// [0, end of the recording]. Errors: bad options, a missing or malformed
/// run.h5, a run.h5 that does not match the robot, ffmpeg or gnuplot missing
/// or failing.
Result<RenderOutputs> render_run(const Scenario& s, const std::string& run_dir, const RenderOptions& options = {});

/// Columns and rows of the side-by-side video for n runs: n in one row up to 3, else at
/// least as many columns as rows, ceil(sqrt(n)) or one more, whichever leaves fewer tiles
/// free (the fewer columns among equals): 4 -> 2 x 2, 5 -> 3 x 2, 7 -> 4 x 2, 10 -> 5 x 2.
std::pair<int, int> tile_grid(int n);

/// The corners of every geom's bounding box at `data`'s poses (after mj_kinematics), eight
/// per geom, as points: the box of its size for a primitive, of its vertices for a mesh
/// (which MuJoCo keeps in the geom's frame); planes and height fields have none. A geom lies
/// in the convex hull of its corners, so a camera that holds the corners holds the geom.
std::vector<Sphere> geom_corners(const mjModel* model, const mjData* data);

/// What render_comparison wrote.
struct ComparisonRenderOutputs {
  std::vector<RenderOutputs> runs;  //!< per profile, in row order (empty when !run_videos)
  std::string side_by_side;         //!< path of side_by_side.mp4; "" when not written
  std::vector<std::string> plots;   //!< the comparison's plots
  std::string report;               //!< path of report.html
};

/// For a comparison written by compare_scenario into out_dir: each profile's
/// render_run (when options.run_videos), <out_dir>/side_by_side.mp4 (the same
/// move, the same camera, one clock: a profile that has finished holds its last
/// recorded state), <out_dir>/plots/ (with pareto.png when out_dir has a pareto.csv) and
/// <out_dir>/report.html, which shows `checks` (the scenario's, evaluated by the caller).
Result<ComparisonRenderOutputs> render_comparison(const Scenario& s, const Comparison& c, const std::string& out_dir,
                                                  const RenderOptions& options = {},
                                                  const std::vector<CheckResult>& checks = {});

}  // namespace trajsim::sim
