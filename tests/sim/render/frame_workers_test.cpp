// render_frames: frames drawn by worker processes arrive in order, each exactly as drawn, with
// any number of workers; a worker's error, crash or wrong frame, the sink's error and a cancel
// stop it with the reason and leave no process behind; the frames a Renderer draws in workers
// are the bits it draws in this process.
//
// Most tests draw synthetic frames (no OSMesa), so the workers are forked from a process that
// has not loaded it. The last test loads OSMesa here; ctest runs each test in a process of its
// own, and run as one binary that test comes last.
#include "trajsim/render/frame_workers.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "osmesa_api.hpp"
#include "support/files.hpp"
#include "trajsim/io/interrupted.hpp"
#include "trajsim/model/robot.hpp"
#include "trajsim/render/renderer.hpp"

namespace trajsim::sim {
namespace {

constexpr int kW = 24, kH = 16;

// frame k: pixel (x, y) = (k, x + 7 k, y + 3 x) mod 256, so frames differ from each other and
// pixels within a frame
Image pattern(long k, int lp_threads = 0) {
  Image im(kW, kH);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(k);
      p[1] = static_cast<std::uint8_t>(x + 7 * k);
      p[2] = static_cast<std::uint8_t>(y + 3 * x);
    }
  }
  im.pixel(0, 0)[2] = static_cast<std::uint8_t>(lp_threads);
  return im;
}

// a job of synthetic frames; `hook(k)` runs in the worker before frame k is drawn
FrameJob synthetic(long frames, int workers, std::function<void(long)> hook = {}) {
  FrameJob job;
  job.frames = frames;
  job.width = kW;
  job.height = kH;
  job.workers = workers;
  job.setup = [hook]() -> Result<FrameFunction> {
    auto image = std::make_shared<Image>();
    return FrameFunction([image, hook](long k) -> const Image& {
      if (hook) hook(k);
      *image = pattern(k);
      return *image;
    });
  };
  return job;
}

// no child process of this one is left, running or unreaped
bool no_children() {
  int status = 0;
  return ::waitpid(-1, &status, WNOHANG) < 0 && errno == ECHILD;
}

TEST(FrameWorkersTest, FramesArriveInOrderExactlyAsDrawnWithAnyNumberOfWorkers) {
  ASSERT_FALSE(gl::requested());
  for (int workers : {1, 2, 3, 5}) {
    long next = 0;
    auto stats = render_frames(synthetic(17, workers), [&](long k, const Image& im) -> std::optional<Error> {
      EXPECT_EQ(k, next) << workers << " workers";
      EXPECT_TRUE(im == pattern(k)) << "frame " << k << ", " << workers << " workers";
      ++next;
      return std::nullopt;
    });
    ASSERT_TRUE(stats) << stats.error().message;
    EXPECT_EQ(next, 17);
    EXPECT_EQ(stats->workers, workers);
    EXPECT_TRUE(no_children());
  }
}

TEST(FrameWorkersTest, NoMoreWorkersThanFramesAndNoneForNoFrames) {
  long seen = 0;
  const auto count = [&](long, const Image&) -> std::optional<Error> {
    ++seen;
    return std::nullopt;
  };
  auto two = render_frames(synthetic(2, 5), count);
  ASSERT_TRUE(two) << two.error().message;
  EXPECT_EQ(two->workers, 2);
  EXPECT_EQ(seen, 2);
  auto none = render_frames(synthetic(0, 3), count);
  ASSERT_TRUE(none) << none.error().message;
  EXPECT_EQ(seen, 2);
  auto automatic = render_frames(synthetic(40, 0), count);
  ASSERT_TRUE(automatic) << automatic.error().message;
  EXPECT_EQ(automatic->workers, available_cpus());
  EXPECT_EQ(seen, 42);
}

// a worker rasterizes in its own thread (LP_NUM_THREADS 0) when there are as many workers as
// CPUs or more, else with its share of the CPUs; unless the environment says
TEST(FrameWorkersTest, EachWorkerGetsItsShareOfTheCpusAsRasterizerThreads) {
  ::unsetenv("LP_NUM_THREADS");
  // the worker's LP_NUM_THREADS + 1 in a pixel (0: unset)
  const auto job_of = [](int workers) {
    FrameJob job = synthetic(2 * workers, workers);
    job.setup = []() -> Result<FrameFunction> {
      auto image = std::make_shared<Image>();
      return FrameFunction([image](long k) -> const Image& {
        const char* env = std::getenv("LP_NUM_THREADS");
        *image = pattern(k, env ? 1 + std::atoi(env) : 0);
        return *image;
      });
    };
    return job;
  };
  const int cpus = available_cpus();
  for (int workers : {1, cpus, cpus + 1}) {
    const int expected = workers >= cpus ? 0 : cpus / workers;
    auto stats = render_frames(job_of(workers), [&](long k, const Image& im) -> std::optional<Error> {
      EXPECT_EQ(im.pixel(0, 0)[2], 1 + expected) << "frame " << k << ", " << workers << " workers";
      return std::nullopt;
    });
    ASSERT_TRUE(stats) << stats.error().message;
    ASSERT_TRUE(stats->threads.has_value());
    EXPECT_EQ(*stats->threads, expected);
  }

  ::setenv("LP_NUM_THREADS", "7", 1);
  auto given = render_frames(job_of(3), [&](long k, const Image& im) -> std::optional<Error> {
    EXPECT_EQ(im.pixel(0, 0)[2], 8) << "frame " << k;
    return std::nullopt;
  });
  ::unsetenv("LP_NUM_THREADS");
  ASSERT_TRUE(given) << given.error().message;
  EXPECT_FALSE(given->threads.has_value());  // the environment's, as it was
}

TEST(FrameWorkersTest, AWorkersSetupErrorIsReturnedAndNoProcessIsLeft) {
  FrameJob job = synthetic(10, 2);
  job.setup = []() -> Result<FrameFunction> { return Error{"renderer: cannot create an OSMesa context"}; };
  auto stats = render_frames(job, [](long, const Image&) -> std::optional<Error> { return std::nullopt; });
  ASSERT_FALSE(stats);
  EXPECT_EQ(stats.error().message, "renderer: cannot create an OSMesa context");
  EXPECT_TRUE(no_children());
}

TEST(FrameWorkersTest, AFrameThatThrowsStopsTheRenderingWithItsMessage) {
  long seen = 0;
  auto stats = render_frames(synthetic(12, 3,
                                       [](long k) {
                                         if (k == 5) throw std::runtime_error("frame 5: qpos has 5 values");
                                       }),
                             [&](long, const Image&) -> std::optional<Error> {
                               ++seen;
                               return std::nullopt;
                             });
  ASSERT_FALSE(stats);
  EXPECT_EQ(stats.error().message, "frame 5: qpos has 5 values");
  EXPECT_EQ(seen, 5);  // frames 0..4, in order, before the one that failed
  EXPECT_TRUE(no_children());
}

TEST(FrameWorkersTest, AWorkerThatDiesIsNamedWithItsSignal) {
  auto stats = render_frames(synthetic(8, 2,
                                       [](long k) {
                                         if (k == 3) ::raise(SIGKILL);
                                       }),
                             [](long, const Image&) -> std::optional<Error> { return std::nullopt; });
  ASSERT_FALSE(stats);
  EXPECT_EQ(stats.error().message, "render worker 1 stopped before frame 3: it was killed by signal 9 (Killed)");
  EXPECT_TRUE(no_children());
}

TEST(FrameWorkersTest, AFrameOfTheWrongSizeIsRefused) {
  FrameJob job = synthetic(4, 2);
  job.setup = []() -> Result<FrameFunction> {
    auto image = std::make_shared<Image>(kW, kH + 2);
    return FrameFunction([image](long) -> const Image& { return *image; });
  };
  auto stats = render_frames(job, [](long, const Image&) -> std::optional<Error> { return std::nullopt; });
  ASSERT_FALSE(stats);
  EXPECT_EQ(stats.error().message, "frame 0 is 24x18, the job's frames 24x16");
  EXPECT_TRUE(no_children());
}

TEST(FrameWorkersTest, TheSinksErrorAndACancelStopItAndReapTheWorkers) {
  auto failed = render_frames(synthetic(30, 2), [](long k, const Image&) -> std::optional<Error> {
    if (k == 4) return Error{"video.mp4: ffmpeg stopped reading its input"};
    return std::nullopt;
  });
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().message, "video.mp4: ffmpeg stopped reading its input");
  EXPECT_TRUE(no_children());

  std::atomic<bool> cancel{false};
  long seen = 0;
  auto stopped = render_frames(
      synthetic(30, 2),
      [&](long k, const Image&) -> std::optional<Error> {
        ++seen;
        if (k == 2) cancel.store(true);
        return std::nullopt;
      },
      &cancel);
  ASSERT_FALSE(stopped);
  EXPECT_EQ(stopped.error().message, kInterrupted);
  EXPECT_EQ(seen, 3);
  EXPECT_TRUE(no_children());
}

TEST(FrameWorkersTest, BadJobsAreRefusedNamingTheField) {
  const auto sink = [](long, const Image&) -> std::optional<Error> { return std::nullopt; };
  FrameJob job = synthetic(3, -1);
  auto negative = render_frames(job, sink);
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("workers"), std::string::npos) << negative.error().message;
  job = synthetic(3, 1);
  job.height = 0;
  auto empty = render_frames(job, sink);
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().message, "render workers: frame size 24x0 must be positive");
}

// (last: it loads OSMesa into this process) the UR5 drawn by three workers and then here,
// frame by frame: the same bits; with OSMesa loaded here no worker is forked
TEST(FrameWorkersTest, RendererFramesFromWorkersAreTheBitsDrawnInThisProcess) {
  if (gl::requested()) GTEST_SKIP() << "OSMesa was loaded by an earlier test of this process (ctest runs it alone)";
  auto robot = Robot::load(trajsim::testing::source_dir() + "/models/ur5/ur5.urdf");
  ASSERT_TRUE(robot) << robot.error().message;
  const mjModel* model = robot->model();
  RendererOptions ro;
  ro.width = 160;
  ro.height = 120;
  FrameJob job;
  job.frames = 6;
  job.width = ro.width;
  job.height = ro.height;
  job.workers = 3;
  job.setup = [&]() -> Result<FrameFunction> {
    auto made = Renderer::create(model, ro);
    if (!made) return made.error();
    std::shared_ptr<Renderer> r = std::move(made).value();
    return FrameFunction([r, model](long k) -> const Image& {
      std::vector<double> q(model->qpos0, model->qpos0 + model->nq);
      for (int j = 0; j < model->nq; ++j) q[j] += 0.2 * k * (j + 1) / model->nq;
      View v;
      v.lookat = Eigen::Vector3d(0, 0, 0.4);
      v.distance = 1.8;
      return r->render(q, v);
    });
  };
  std::vector<Image> from_workers, here;
  const auto keep = [](std::vector<Image>& into) {
    return [&into](long, const Image& im) -> std::optional<Error> {
      into.push_back(im);
      return std::nullopt;
    };
  };
  auto a = render_frames(job, keep(from_workers));
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->workers, 3);
  EXPECT_FALSE(gl::requested()) << "the parent loaded OSMesa";

  std::string error;
  ASSERT_NE(gl::api(error), nullptr) << error;
  auto b = render_frames(job, keep(here));
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->workers, 0);
  ASSERT_EQ(from_workers.size(), 6u);
  ASSERT_EQ(here.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(from_workers[k] == here[k]) << "frame " << k;
  EXPECT_FALSE(from_workers[0] == from_workers[5]);  // the poses differ
}

}  // namespace
}  // namespace trajsim::sim
