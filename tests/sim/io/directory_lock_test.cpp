// DirectoryLock: a second process is refused while the first holds the directory, and may
// lock it once the first has let go (or died); within one process the lock is re-entrant;
// nothing is left in the directory. The other process is util-linux's flock(1).
#include "trajsim/io/directory_lock.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_lock_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// another process holding dir: util-linux's flock(1), an implementation of the same lock
// independent of this one (flock -w 10 DIR sleep 600), started and confirmed holding it
pid_t hold_in_child(const fs::path& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);  // its own group: flock and the sleep holding the lock end together
    // waiting (up to 10 s) rather than -n: the probe below holds the lock for an instant
    ::execlp("flock", "flock", "-w", "10", dir.c_str(), "sleep", "600", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // wait until it holds the lock, or has exited (refused, or no flock(1))
  for (int i = 0; i < 500; ++i) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return -1;
    if (::system(("flock -n " + dir.string() + " true").c_str()) != 0) return pid;
    ::usleep(10000);
  }
  return pid;
}

void end_child(pid_t pid) {
  ::kill(-pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

TEST(DirectoryLockTest, ASecondProcessIsRefusedUntilTheFirstEnds) {
  const fs::path dir = fresh("two");
  const pid_t child = hold_in_child(dir);
  ASSERT_GT(child, 0) << "the child could not lock " << dir;
  auto refused = DirectoryLock::acquire(dir.string());
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find(dir.string()), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("another trajsim process"), std::string::npos) << refused.error().message;
  end_child(child);  // killed: the kernel releases its lock once flock and its sleep have exited
  auto mine = DirectoryLock::acquire(dir.string());
  for (int i = 0; i < 500 && !mine; ++i) {  // the sleep's exit may lag flock's by a moment
    ::usleep(10000);
    mine = DirectoryLock::acquire(dir.string());
  }
  EXPECT_TRUE(mine) << mine.error().message;
  EXPECT_TRUE(fs::is_empty(dir)) << "the lock leaves no file";
}

TEST(DirectoryLockTest, ReentrantWithinAProcessAndReleasedByTheLastHolder) {
  const fs::path dir = fresh("reentrant");
  {
    auto outer = DirectoryLock::acquire(dir.string());
    ASSERT_TRUE(outer) << outer.error().message;
    {
      auto inner = DirectoryLock::acquire(dir.string());
      ASSERT_TRUE(inner) << inner.error().message;
      EXPECT_TRUE(inner->held());
    }
    // the inner holder is gone; the outer one still holds it against other processes
    EXPECT_NE(::system(("flock -n " + dir.string() + " true").c_str()), 0)
        << "another process locked a directory this one holds";
  }
  // released: another process may lock it now
  const pid_t child = hold_in_child(dir);
  EXPECT_GT(child, 0);
  if (child > 0) end_child(child);
}

TEST(DirectoryLockTest, AMissingDirectoryNamesThePath) {
  const fs::path dir = fresh("missing") / "absent";
  auto lock = DirectoryLock::acquire(dir.string());
  ASSERT_FALSE(lock);
  EXPECT_NE(lock.error().message.find(dir.string()), std::string::npos) << lock.error().message;
}

}  // namespace
}  // namespace trajsim::sim
