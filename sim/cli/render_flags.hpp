// The rendering options `run` and `compare` share: --render, --frames, --size,
// --fps, --render-workers, --quiet. The scenario's `render:` block gives the camera and the
// defaults; the flags override size and rate.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "trajsim/planners/result.hpp"
#include "trajsim/render/render_run.hpp"
#include "trajsim/scenario/scenario.hpp"

namespace trajsim::cli {

struct RenderFlags {
  bool render = false;  //!< --render
  bool frames = false;  //!< --frames (implies --render)
  std::string size;     //!< --size WxH
  double fps = 0;       //!< --fps (when given: fps_option counts it); else the scenario's
  CLI::Option* fps_option = nullptr;
  int workers = 0;     //!< --render-workers (0: one per CPU)
  bool quiet = false;  //!< --quiet
};

/// Adds the flags to a subcommand.
void add_render_flags(CLI::App& command, RenderFlags& flags);

/// The options for this scenario: its `render:` block with the flags applied.
/// Errors name the flag and the rule (e.g. "--size 641x480: width and height must be even").
Result<sim::RenderOptions> render_options(const RenderFlags& flags, const sim::Scenario& s);

/// How the frames were drawn, for the report line: "2 worker processes", or "drawn in this
/// process" (0).
std::string workers_phrase(int workers);

}  // namespace trajsim::cli
