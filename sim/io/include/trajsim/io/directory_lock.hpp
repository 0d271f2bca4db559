// DirectoryLock: one writer per output directory. Two trajsim processes writing one
// directory would leave one run's run.h5 beside another's summary.json; the second one is
// refused instead, at once, with an error naming the directory.
//
// The lock is flock(2) on the directory itself (no lock file is left behind; the kernel
// releases it when the process ends, however it ends). Within one process the lock is
// re-entrant: a sweep holds its directory while the runs it starts lock their own, and a
// comparison may lock a directory its caller holds already.
#pragma once

#include <optional>
#include <string>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

class DirectoryLock {
 public:
  /// Locks the existing directory `dir` for writing, or says why not: another process holds
  /// it ("... is being written by another trajsim process"), or it cannot be opened. The
  /// first holder in this process then removes the temporaries dead processes left there
  /// (remove_stale_temporaries).
  static Result<DirectoryLock> acquire(const std::string& dir);

  DirectoryLock() = default;
  ~DirectoryLock();
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&& other) noexcept;
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  /// Locks `dir` into this object unless it holds a lock already, or `dir` does not exist
  /// yet (then call again once the writer has created it): for a writer whose directory
  /// appears part-way (a sweep, a comparison). The error is acquire()'s.
  [[nodiscard]] std::optional<Error> hold_once_it_exists(const std::string& dir);

  /// True when this object holds a lock.
  bool held() const { return key_ != 0; }

 private:
  void release();
  unsigned long long key_ = 0;  // the directory's (device, inode), packed; 0: none
};

}  // namespace trajsim::sim
