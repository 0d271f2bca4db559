#include "trajsim/io/atomic_path.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace trajsim::sim {
namespace {

// distinguishes the AtomicPaths of one process (threads, several outputs at once)
std::atomic<unsigned long> g_sequence{0};

std::string reason(int err) { return std::strerror(err); }

// the directory holding `path`, for syncing the rename
std::string parent_directory(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

// syncs the file's data to disk; returns errno, or 0
int sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int err = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return err;
}

}  // namespace

std::string temporary_name(const std::string& final_path) {
  // 64 random bits: a name nobody can plant a link at beforehand
  std::uint64_t r = 0;
  if (::getrandom(&r, sizeof r, 0) != static_cast<ssize_t>(sizeof r)) {
    // no entropy (not expected on Linux >= 3.17): the clock's bits, still unguessable in practice
    r = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()) * 0x9e3779b97f4a7c15ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(r));
  return final_path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_sequence++) + "-" + hex;
}

AtomicPath::AtomicPath(std::string final_path)
    : final_path_(std::move(final_path)), temp_path_(temporary_name(final_path_)) {}

int create_exclusive(const std::string& path) {
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
}

AtomicPath::~AtomicPath() { discard(); }

AtomicPath::AtomicPath(AtomicPath&& other) noexcept
    : final_path_(std::move(other.final_path_)), temp_path_(std::move(other.temp_path_)), committed_(other.committed_) {
  // the moved-from object owns no file any more
  other.temp_path_.clear();
  other.committed_ = true;
}

AtomicPath& AtomicPath::operator=(AtomicPath&& other) noexcept {
  if (this != &other) {
    discard();
    final_path_ = std::move(other.final_path_);
    temp_path_ = std::move(other.temp_path_);
    committed_ = other.committed_;
    other.temp_path_.clear();
    other.committed_ = true;
  }
  return *this;
}

void AtomicPath::discard() {
  if (committed_ || temp_path_.empty()) return;
  ::unlink(temp_path_.c_str());  // ENOENT is fine: the writer may never have created it
}

std::optional<Error> AtomicPath::commit() {
  if (committed_) throw std::logic_error("AtomicPath::commit() called twice for " + final_path_);

  // data on disk first, then the name
  if (const int err = sync_file(temp_path_); err != 0) {
    discard();
    return Error{final_path_ + ": cannot sync the temporary file " + temp_path_ + " (" + reason(err) + ")"};
  }
  if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
    const int err = errno;
    discard();
    return Error{final_path_ + ": cannot rename into place (" + reason(err) + ")"};
  }
  committed_ = true;

  // make the rename itself durable; best effort (not every file system syncs directories)
  const int dir = ::open(parent_directory(final_path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return std::nullopt;
}

namespace {

// the pid of a temporary's name "<name>.tmp-<pid>-<n>-<16 hex>", or -1 when it is not one
long temporary_pid(const std::string& name) {
  const auto at = name.rfind(".tmp-");
  if (at == std::string::npos) return -1;
  const std::string rest = name.substr(at + 5);
  const auto d1 = rest.find('-'), d2 = rest.find('-', d1 == std::string::npos ? d1 : d1 + 1);
  if (d1 == std::string::npos || d2 == std::string::npos || d1 == 0 || d2 == d1 + 1) return -1;
  const auto digits = [](const std::string& s) { return s.find_first_not_of("0123456789") == std::string::npos; };
  const std::string pid = rest.substr(0, d1), n = rest.substr(d1 + 1, d2 - d1 - 1), hex = rest.substr(d2 + 1);
  if (!digits(pid) || !digits(n) || pid.size() > 9 || hex.size() != 16 ||
      hex.find_first_not_of("0123456789abcdef") != std::string::npos) {
    return -1;
  }
  return std::stol(pid);
}

}  // namespace

std::size_t remove_stale_temporaries(const std::string& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const long pid = temporary_pid(name);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    // alive (kill succeeds, or EPERM: someone else's live process): leave it
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (std::filesystem::remove_all(entry.path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

std::optional<Error> commit_with_record(AtomicPath& data, AtomicPath& record) {
  if (::unlink(record.final_path().c_str()) != 0 && errno != ENOENT) {
    const int err = errno;
    data.discard();
    record.discard();
    return Error{record.final_path() + ": cannot replace (" + reason(err) + ")"};
  }
  if (auto e = data.commit()) {
    record.discard();
    return e;
  }
  return record.commit();
}

std::optional<Error> write_temporary(AtomicPath& target, std::string_view content) {
  const std::string& path = target.final_path();
  const int fd = create_exclusive(target.temp_path());
  if (fd < 0) return Error{path + ": cannot create (" + reason(errno) + ")"};

  // write all of it, across partial writes and signals
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      target.discard();
      return Error{path + ": write failed (" + reason(err) + ")"};
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    target.discard();
    return Error{path + ": write failed (" + reason(err) + ")"};
  }
  return std::nullopt;
}

std::optional<Error> write_file_atomic(const std::string& path, std::string_view content) {
  AtomicPath target(path);
  if (auto e = write_temporary(target, content)) return e;
  return target.commit();
}

}  // namespace trajsim::sim
