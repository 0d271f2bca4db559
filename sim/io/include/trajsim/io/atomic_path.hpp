// AtomicPath: a temporary name beside a final path, renamed onto it on commit.
// Any writer (HDF5 by file name, JSON by stream, a FILE*) writes to temp_path();
// a failed or interrupted write never leaves a half-written file under the
// final name, and an existing file there stays intact until the rename.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

class AtomicPath {
 public:
  /// Chooses the temporary name "<final_path>.tmp-<pid>-<n>-<64 random bits in hex>" (n
  /// counts the AtomicPaths of this process, so concurrent writers never share a name; the
  /// random part makes it unguessable, so no link can be planted there beforehand).
  /// Creates nothing: the writer creates temp_path() itself, with create_exclusive() when
  /// it opens the file itself.
  explicit AtomicPath(std::string final_path);

  /// Removes the temporary file unless committed.
  ~AtomicPath();

  AtomicPath(AtomicPath&& other) noexcept;
  AtomicPath& operator=(AtomicPath&& other) noexcept;
  AtomicPath(const AtomicPath&) = delete;
  AtomicPath& operator=(const AtomicPath&) = delete;

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

  /// Syncs the (closed, complete) temporary file to disk, renames it onto the
  /// final path, then syncs the directory. On failure the temporary file is
  /// removed, the final path is untouched, and the error names the final path.
  /// Committing twice is a programmer error (std::logic_error).
  [[nodiscard]] std::optional<Error> commit();

  /// Removes the temporary file now (if it exists); the destructor then has nothing to do.
  void discard();

 private:
  std::string final_path_;
  std::string temp_path_;
  bool committed_ = false;
};

/// Commits a data file and the record describing it (a run's run.h5 and its summary.json) as
/// one unit: the record's final name is cleared first, then the data and the record are
/// renamed in that order. A reader therefore never finds an old record beside new data: a kill
/// between the steps leaves the data without a record (an incomplete output), or the old pair.
/// Both temporaries must be complete and closed. On failure neither temporary is left.
[[nodiscard]] std::optional<Error> commit_with_record(AtomicPath& data, AtomicPath& record);

/// A temporary name beside `final_path`, as AtomicPath chooses it (unguessable, never
/// repeated in a process); for a temporary directory, create it with mkdir (never through a
/// link).
std::string temporary_name(const std::string& final_path);

/// Removes from `dir` (not below it) the temporaries of processes that no longer exist: files
/// and directories named "<name>.tmp-<pid>-<n>-<16 hex digits>" (temporary_name) whose pid
/// is not this process's and names no live process. The caller holds the directory's lock
/// (DirectoryLock::acquire calls it), so no other writer can be using them. Returns how many
/// were removed.
std::size_t remove_stale_temporaries(const std::string& dir);

/// Creates `path` for writing only if nothing is there, not even a link (O_CREAT | O_EXCL |
/// O_NOFOLLOW): a file descriptor, or -1 with errno set.
int create_exclusive(const std::string& path);

/// Creates target's temporary file exclusively and writes `content` into it, closed and
/// uncommitted. On failure the temporary file is removed. Errors name the final path.
[[nodiscard]] std::optional<Error> write_temporary(AtomicPath& target, std::string_view content);

/// Writes `content` to `path` atomically: a temporary file beside it, fsync,
/// rename. Errors name `path` and the reason.
[[nodiscard]] std::optional<Error> write_file_atomic(const std::string& path, std::string_view content);

}  // namespace trajsim::sim
