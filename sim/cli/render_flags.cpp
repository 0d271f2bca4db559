#include "render_flags.hpp"

#include <cstdio>
#include <string>

namespace trajsim::cli {

void add_render_flags(CLI::App& command, RenderFlags& f) {
  command.add_flag("--render", f.render,
                   "also write video.mp4 and plots/ (H.264 through ffmpeg, plots through gnuplot) from the "
                   "recorded run; compare adds side_by_side.mp4 and report.html");
  command.add_flag("--frames", f.frames, "with --render: also write frames/frame_NNNNN.png (implies --render)");
  command.add_option("--size", f.size,
                     "video size WxH in pixels, even (default: the scenario's render: block, else 1280x720)");
  f.fps_option = command.add_option("--fps", f.fps,
                                    "video frames per second of run time (default: the scenario's, else 30)");
  command
      .add_option("--render-workers", f.workers,
                  "processes drawing the frames in parallel, each with its own OSMesa context (default 0: one "
                  "per CPU; the frames are the same bits whatever the number)")
      ->check(CLI::Range(0, 64));
  command.add_flag("--quiet,-q", f.quiet, "no progress lines (they are shown only on a terminal anyway)");
}

Result<sim::RenderOptions> render_options(const RenderFlags& f, const sim::Scenario& s) {
  sim::RenderOptions o = sim::render_options(s.render);
  o.frames = f.frames;
  o.quiet = f.quiet;
  o.workers = f.workers;
  if (!f.size.empty()) {
    // digits only, each side at most 5 of them: no sign, no overflow (4294967360 does not wrap to 64)
    const auto x = f.size.find('x');
    auto side = [&](const std::string& d) {
      return !d.empty() && d.size() <= 5 && d.find_first_not_of("0123456789") == std::string::npos;
    };
    if (x == std::string::npos || !side(f.size.substr(0, x)) || !side(f.size.substr(x + 1))) {
      return Error{"--size " + f.size + ": expected WIDTHxHEIGHT, e.g. 1280x720"};
    }
    const int w = std::stoi(f.size.substr(0, x)), h = std::stoi(f.size.substr(x + 1));
    if (w < 16 || h < 16 || w > 8192 || h > 8192 || w % 2 != 0 || h % 2 != 0) {
      return Error{"--size " + f.size + ": width and height must be even numbers of pixels in [16, 8192]"};
    }
    o.width = w;
    o.height = h;
  }
  if (f.fps_option != nullptr && f.fps_option->count() > 0) {
    if (!(f.fps > 0 && f.fps <= 1000)) return Error{"--fps " + format_number(f.fps) + ": must be in (0, 1000]"};
    o.fps = f.fps;
  }
  return o;
}

std::string workers_phrase(int workers) {
  if (workers == 0) return "drawn in this process";
  return std::to_string(workers) + (workers == 1 ? " worker process" : " worker processes");
}

}  // namespace trajsim::cli
