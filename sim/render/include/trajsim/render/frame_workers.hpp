// Frames rendered in parallel by worker processes.
//
// A recorded run's frames are independent, so they can be drawn side by side. Not by threads:
// Mesa's llvmpipe rasterizes every OSMesa context of a process on one shared pool of threads,
// one scene at a time (two Renderers on two threads made 12.4 frames/s against one's 11.8,
// bench/README.md). So render_frames forks worker processes, each of which makes its own
// renderer (the first OSMesa context of that process) and draws every W-th frame; the frames
// come back through memory shared with each worker (up to 8 frames' worth, so that a worker
// may run a few frames ahead), announced through a pipe, and are handed to the sink
// in order, in this process, while the workers draw the next ones (and ffmpeg, a process of
// its own, encodes).
//
// Forking needs a process of one thread in which OSMesa has not been loaded: its rasterizer
// threads do not survive fork (a child would wait for them for ever), nor does any other
// thread (a child would inherit the locks it held). The commands never render in their own
// process (every frame is drawn by a worker); where OSMesa was loaded before (a program that
// made a Renderer itself) or other threads run, render_frames draws the frames in this
// process, one by one.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "trajsim/planners/result.hpp"
#include "trajsim/render/video.hpp"

namespace trajsim::sim {

/// Draws frame k (0-based) and returns it; the image stays valid until the next call. Made once
/// per worker, in the worker.
using FrameFunction = std::function<const Image&(long k)>;

/// What to draw.
struct FrameJob {
  long frames = 0;  //!< frames 0 .. frames - 1, >= 0
  int width = 0;    //!< of every frame [px], > 0
  int height = 0;   //!< [px], > 0
  /// Worker processes; 0: one per CPU this process may run on (sched_getaffinity). At most
  /// `frames` of them are started.
  int workers = 0;
  /// Called once in each worker (or once here, without workers): makes what draws the frames,
  /// e.g. a Renderer, or says why it cannot.
  std::function<Result<FrameFunction>()> setup;
};

/// Receives frame k, in order k = 0, 1, ...; an error stops the rendering and is returned.
using FrameSink = std::function<std::optional<Error>(long k, const Image& frame)>;

/// How the frames were made.
struct FrameStats {
  int workers = 0;  //!< worker processes used; 0: drawn in this process (OSMesa loaded or threads here)
  /// LP_NUM_THREADS given to each worker: llvmpipe's rasterizer threads, 0 for none (the worker
  /// rasterizes in its own thread); unset: the environment's, left as it was.
  std::optional<int> threads;
};

/// Draws job.frames frames in job.workers processes and gives them to `sink` in order. Unless
/// the environment sets LP_NUM_THREADS, a worker rasterizes in its own thread when there are
/// at least as many workers as CPUs (measured 9 % faster end to end than one rasterizer thread
/// each, bench/README.md), else with CPUs / workers rasterizer threads.
/// Errors: a worker's setup or frame error (its message), a worker that died (its signal or
/// status), a frame of the wrong size, the sink's error, `cancel` set (kInterrupted). On any
/// error every worker is killed and reaped before returning; nothing is left running.
Result<FrameStats> render_frames(const FrameJob& job, const FrameSink& sink, const std::atomic<bool>* cancel = nullptr);

/// The CPUs this process may run on (at least 1): the default number of workers.
int available_cpus();

}  // namespace trajsim::sim
