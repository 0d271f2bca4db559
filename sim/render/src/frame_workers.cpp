#include "trajsim/render/frame_workers.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "osmesa_api.hpp"
#include "trajsim/io/interrupted.hpp"

namespace trajsim::sim {
namespace {

// A worker's frames travel through memory shared with the parent: a few frame buffers (slots)
// per worker. The worker copies frame k into slot i % slots (its i-th frame) and writes a
// header through its pipe; the parent copies the slot out and writes one byte back through the
// worker's second channel, which frees the slot. A worker waits for that byte before it reuses
// a slot, so it runs at most `slots` frames ahead of the parent, which takes the frames in
// order, from the workers in turn. (Through the pipe itself, 2.8 MB a frame at 1280x720, two
// workers drew 0.70 of two bare loops' throughput: bench/README.md.) An error's message
// follows its header through the pipe.
struct Header {
  std::int64_t frame;  // k
  std::int32_t kind;   // kFrame (in slot `slot`) or kError (the message follows)
  std::int32_t bytes;  // the frame's size, or the message's
  std::int32_t slot;   // kFrame: which slot holds it
  std::int32_t unused = 0;
};
constexpr std::int32_t kFrame = 1, kError = 2;

// Slots per worker: 8 (a worker a few frames slower than the other then does not hold it up),
// fewer where 8 frames would take more than 64 MiB, at least 2.
int slots_for(std::size_t bytes) {
  constexpr std::size_t kBudget = std::size_t{64} << 20;
  return static_cast<int>(std::clamp<std::size_t>(kBudget / std::max<std::size_t>(bytes, 1), 2, 8));
}

// `slots` frames of `bytes` each, shared with the processes forked after it is made
class SharedFrames {
 public:
  SharedFrames(std::size_t bytes, int slots) : bytes_(bytes), slots_(slots) {
    void* p = ::mmap(nullptr, size(), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    data_ = p == MAP_FAILED ? nullptr : static_cast<std::uint8_t*>(p);
  }
  ~SharedFrames() {
    if (data_ != nullptr) ::munmap(data_, size());
  }
  SharedFrames(const SharedFrames&) = delete;
  SharedFrames& operator=(const SharedFrames&) = delete;
  bool ok() const { return data_ != nullptr; }
  int slots() const { return slots_; }
  std::size_t size() const { return static_cast<std::size_t>(slots_) * bytes_; }
  std::uint8_t* slot(int i) const { return data_ + static_cast<std::size_t>(i) * bytes_; }

 private:
  std::size_t bytes_;
  int slots_;
  std::uint8_t* data_ = nullptr;
};

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// reads exactly size bytes; false at end of file or on an error (errno says which: 0 for EOF)
bool read_all(int fd, void* data, std::size_t size, const std::atomic<bool>* cancel) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR && !interrupted(cancel)) continue;
    if (n <= 0) {
      if (n == 0) errno = 0;
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// why frame k does not fit the job, if it does not
std::optional<std::string> wrong_size(const FrameJob& job, long k, const Image& im) {
  if (im.width == job.width && im.height == job.height && im.rgb.size() == 3 * std::size_t(im.width) * im.height) {
    return std::nullopt;
  }
  return "frame " + std::to_string(k) + " is " + std::to_string(im.width) + "x" + std::to_string(im.height) +
         ", the job's frames " + std::to_string(job.width) + "x" + std::to_string(job.height);
}

// The body of worker w of `workers`: frames w, w + workers, ... into `frames`, their headers
// into fd, the freed slots' bytes from `freed`; never returns.
[[noreturn]] void worker_main(const FrameJob& job, int w, int workers, std::optional<int> threads, int fd, int freed,
                              const SharedFrames& frames) {
  // this process dies with its parent, and on Ctrl-C (the parent sees the pipe close)
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  for (int sig : {SIGINT, SIGTERM, SIGPIPE}) ::signal(sig, SIG_DFL);
  if (threads) ::setenv("LP_NUM_THREADS", std::to_string(*threads).c_str(), 1);
  const auto fail = [&](long k, const std::string& message) {
    const Header h{k, kError, static_cast<std::int32_t>(message.size()), 0};
    write_all(fd, &h, sizeof h);
    write_all(fd, message.data(), message.size());
    ::_exit(1);
  };
  try {
    auto draw = job.setup();
    if (!draw) fail(w, draw.error().message);
    const std::size_t bytes = 3 * static_cast<std::size_t>(job.width) * job.height;
    long i = 0;
    for (long k = w; k < job.frames; k += workers, ++i) {
      const Image& im = (*draw)(k);
      if (auto wrong = wrong_size(job, k, im)) fail(k, *wrong);
      const int slot = static_cast<int>(i % frames.slots());
      char byte;
      if (i >= frames.slots() && !read_all(freed, &byte, 1, nullptr)) ::_exit(1);  // the parent left
      std::memcpy(frames.slot(slot), im.rgb.data(), bytes);
      const Header h{k, kFrame, static_cast<std::int32_t>(bytes), slot};
      if (!write_all(fd, &h, sizeof h)) ::_exit(1);  // the parent left
    }
  } catch (const std::exception& e) {
    fail(w, e.what());
  } catch (...) {
    fail(w, "unknown exception");
  }
  // _exit: no atexit handlers, no destructors of what the parent owns (its HDF5 files, ...)
  ::_exit(0);
}

// The workers: their pids and the read ends of their pipes. Killed and reaped on destruction
// unless they were all waited for.
class Pool {
 public:
  ~Pool() {
    for (std::size_t i = 0; i < pid_.size(); ++i) {
      if (fd_[i] >= 0) ::close(fd_[i]);
      if (freed_[i] >= 0) ::close(freed_[i]);
      if (pid_[i] > 0) {
        ::kill(pid_[i], SIGKILL);
        reap(i);
      }
    }
  }

  std::optional<Error> start(const FrameJob& job, int workers, std::optional<int> threads) {
    const std::size_t bytes = 3 * static_cast<std::size_t>(job.width) * job.height;
    for (int w = 0; w < workers; ++w) {
      frames_.push_back(std::make_unique<SharedFrames>(bytes, slots_for(bytes)));
      if (!frames_.back()->ok()) {
        return Error{"render workers: cannot map " + std::to_string(frames_.back()->size()) +
                     " bytes of shared memory (" + std::strerror(errno) + ")"};
      }
      int p[2], f[2];
      if (::pipe2(p, O_CLOEXEC) != 0)
        return Error{std::string("render workers: cannot create a pipe (") + std::strerror(errno) + ")"};
      // a socket, not a pipe: send's MSG_NOSIGNAL makes a worker that died an error here, not
      // a SIGPIPE
      if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, f) != 0) {
        ::close(p[0]);
        ::close(p[1]);
        return Error{std::string("render workers: cannot create a socket pair (") + std::strerror(errno) + ")"};
      }
      const pid_t pid = ::fork();
      if (pid < 0) {
        for (int fd : {p[0], p[1], f[0], f[1]}) ::close(fd);
        return Error{std::string("render workers: cannot fork (") + std::strerror(errno) + ")"};
      }
      if (pid == 0) {
        // nothing of the parent's but the standard streams and this worker's ends of its pipe
        // and its socket: not the earlier workers' pipes, not ffmpeg's input (which would then
        // not see its end), not the parent's files
        const unsigned lo = static_cast<unsigned>(std::min(p[1], f[0])),
                       hi = static_cast<unsigned>(std::max(p[1], f[0]));
        if (lo > 3) ::close_range(3, lo - 1, 0);
        if (hi > lo + 1) ::close_range(lo + 1, hi - 1, 0);
        ::close_range(hi + 1, ~0U, 0);
        worker_main(job, w, workers, threads, p[1], f[0], *frames_.back());
      }
      ::close(p[1]);
      ::close(f[0]);
      pid_.push_back(pid);
      fd_.push_back(p[0]);
      freed_.push_back(f[1]);
    }
    return std::nullopt;
  }

  int fd(int w) const { return fd_[w]; }
  const std::uint8_t* slot(int w, int i) const { return frames_[w]->slot(i); }
  int slots() const { return frames_.front()->slots(); }
  // worker w may draw into the oldest slot it has filled again; false when it has gone
  bool free(int w) const {
    const char byte = 0;
    ssize_t n;
    while ((n = ::send(freed_[w], &byte, 1, MSG_NOSIGNAL)) < 0 && errno == EINTR) {
    }
    return n == 1;
  }

  // worker w's exit, as words; its pid is cleared
  std::string reap(std::size_t w) {
    int status = 0;
    pid_t r;
    while ((r = ::waitpid(pid_[w], &status, 0)) < 0 && errno == EINTR) {
    }
    pid_[w] = -1;
    if (r < 0) return "could not be waited for";
    if (WIFEXITED(status))
      return WEXITSTATUS(status) == 0 ? "" : "exited with status " + std::to_string(WEXITSTATUS(status));
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  }

  // waits for every worker after the last frame; an error for any that did not exit 0
  std::optional<Error> finish() {
    for (std::size_t w = 0; w < pid_.size(); ++w) {
      ::close(fd_[w]);
      ::close(freed_[w]);
      fd_[w] = freed_[w] = -1;
      const std::string how = reap(w);
      if (!how.empty()) return Error{"render worker " + std::to_string(w) + " " + how};
    }
    return std::nullopt;
  }

 private:
  std::vector<pid_t> pid_;
  std::vector<int> fd_;     // the frames' headers (and an error's message), from the worker
  std::vector<int> freed_;  // the freed slots, to the worker
  std::vector<std::unique_ptr<SharedFrames>> frames_;
};

// the number of threads of this process (/proc/self/status); 0 when it cannot be read
int thread_count() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return 0;
  char line[256];
  int threads = 0;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "Threads: %d", &threads) == 1) break;
  }
  std::fclose(f);
  return threads;
}

}  // namespace

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

Result<FrameStats> render_frames(const FrameJob& job, const FrameSink& sink, const std::atomic<bool>* cancel) {
  if (job.frames < 0) return Error{invalid("frames", static_cast<double>(job.frames), "must be >= 0").message};
  if (job.width <= 0 || job.height <= 0) {
    return Error{"render workers: frame size " + std::to_string(job.width) + "x" + std::to_string(job.height) +
                 " must be positive"};
  }
  if (job.workers < 0) return Error{invalid("workers", job.workers, "must be >= 0 (0: one per CPU)").message};
  if (!job.setup) throw std::invalid_argument("render_frames: no setup function");
  FrameStats stats;
  if (job.frames == 0) return stats;

  // OSMesa already in this process, or any other thread (a fork would copy its locks, not
  // it): no fork, the frames one by one here
  if (gl::requested() || thread_count() != 1) {
    auto draw = job.setup();
    if (!draw) return draw.error();
    for (long k = 0; k < job.frames; ++k) {
      if (interrupted(cancel)) return Error{kInterrupted};
      const Image& im = (*draw)(k);
      if (auto wrong = wrong_size(job, k, im)) return Error{*wrong};
      if (auto e = sink(k, im)) return *e;
    }
    return stats;
  }

  const int cpus = available_cpus();
  const int workers = static_cast<int>(std::min<long>(job.workers > 0 ? job.workers : cpus, job.frames));
  const char* env = std::getenv("LP_NUM_THREADS");
  stats.workers = workers;
  if (env == nullptr || *env == '\0') stats.threads = workers >= cpus ? 0 : cpus / workers;
  Pool pool;
  if (auto e = pool.start(job, workers, stats.threads)) return *e;

  Image frame(job.width, job.height);
  const std::size_t bytes = frame.rgb.size();
  for (long k = 0; k < job.frames; ++k) {
    if (interrupted(cancel)) return Error{kInterrupted};
    const int w = static_cast<int>(k % workers);
    Header h{};
    if (!read_all(pool.fd(w), &h, sizeof h, cancel)) {
      if (interrupted(cancel)) return Error{kInterrupted};
      const std::string how = pool.reap(static_cast<std::size_t>(w));
      return Error{"render worker " + std::to_string(w) + " stopped before frame " + std::to_string(k) +
                   (how.empty() ? "" : ": it " + how)};
    }
    if (h.kind == kError && h.bytes >= 0 && h.bytes < (1 << 20)) {
      std::string message(static_cast<std::size_t>(h.bytes), '\0');
      read_all(pool.fd(w), message.data(), message.size(), cancel);
      return Error{message};
    }
    if (h.kind != kFrame || h.frame != k || static_cast<std::size_t>(h.bytes) != bytes || h.slot < 0 ||
        h.slot >= pool.slots()) {
      return Error{"render worker " + std::to_string(w) + ": unexpected record for frame " + std::to_string(k)};
    }
    std::memcpy(frame.rgb.data(), pool.slot(w, h.slot), bytes);
    // the slot is free again if the worker has a frame to draw into it (a worker that died is
    // found at its next header)
    if (k + static_cast<long>(pool.slots()) * workers < job.frames) pool.free(w);
    if (auto e = sink(k, frame)) return *e;
  }
  if (auto e = pool.finish()) return *e;
  return stats;
}

}  // namespace trajsim::sim
