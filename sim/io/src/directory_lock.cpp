#include "trajsim/io/directory_lock.hpp"

#include "trajsim/io/atomic_path.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <utility>

namespace trajsim::sim {
namespace {

// the directories this process holds: (device, inode) packed -> its descriptor and holders
struct Held {
  int fd = -1;
  int holders = 0;
};
std::mutex g_mutex;
std::map<unsigned long long, Held> g_held;

unsigned long long key_of(const struct stat& st) {
  // device and inode mixed into one non-zero key (a collision would only make two
  // directories share one lock within this process)
  const unsigned long long k = (static_cast<unsigned long long>(st.st_dev) << 40) ^
                               static_cast<unsigned long long>(st.st_ino);
  return k == 0 ? 1 : k;
}

}  // namespace

Result<DirectoryLock> DirectoryLock::acquire(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Error{dir + ": cannot open the output directory to lock it (" + std::strerror(errno) + ")"};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return Error{dir + ": cannot lock the output directory (" + std::strerror(err) + ")"};
  }
  const unsigned long long key = key_of(st);
  std::unique_lock guard(g_mutex);
  if (auto it = g_held.find(key); it != g_held.end()) {
    // this process holds it already: one more holder
    ::close(fd);
    ++it->second.holders;
    DirectoryLock lock;
    lock.key_ = key;
    return lock;
  }
  int rc;
  do {
    rc = ::flock(fd, LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) {
      return Error{dir +
                   ": the output directory is being written by another trajsim process; wait for it to "
                   "finish, or write elsewhere (--out)"};
    }
    return Error{dir + ": cannot lock the output directory (" + std::strerror(err) + ")"};
  }
  g_held[key] = Held{fd, 1};
  guard.unlock();
  // the one writer now: what dead processes left here half-written goes (the registry's
  // mutex released: other threads lock their own directories meanwhile)
  remove_stale_temporaries(dir);
  DirectoryLock lock;
  lock.key_ = key;
  return lock;
}

std::optional<Error> DirectoryLock::hold_once_it_exists(const std::string& dir) {
  std::error_code ec;
  if (held() || !std::filesystem::is_directory(dir, ec)) return std::nullopt;
  auto lock = acquire(dir);
  if (!lock) return lock.error();
  *this = std::move(lock).value();
  return std::nullopt;
}

void DirectoryLock::release() {
  if (key_ == 0) return;
  std::lock_guard guard(g_mutex);
  if (auto it = g_held.find(key_); it != g_held.end() && --it->second.holders == 0) {
    ::close(it->second.fd);  // releases the flock
    g_held.erase(it);
  }
  key_ = 0;
}

DirectoryLock::~DirectoryLock() { release(); }

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept : key_(std::exchange(other.key_, 0)) {}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
  if (this != &other) {
    release();
    key_ = std::exchange(other.key_, 0);
  }
  return *this;
}

}  // namespace trajsim::sim
