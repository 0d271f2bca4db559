// Reading an input file (a scenario, a sweep, a URDF, a sweep table) with the checks a
// hostile or mistaken path needs: it must be a regular file, not a FIFO (which would block
// forever), a device such as /dev/zero (which never ends) or a directory, and it must not be
// larger than its kind can sensibly be (so a wrong file cannot exhaust memory).
#pragma once

#include <cstddef>
#include <string>

#include "trajsim/planners/result.hpp"

namespace trajsim::sim {

/// The limits per kind [bytes]: a scenario or sweep file is a few kB of text; a URDF with its
/// inline geometry a few MB; a sweep table one line per run.
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{4} << 20;
inline constexpr std::size_t kMaxRobotFileBytes = std::size_t{64} << 20;
inline constexpr std::size_t kMaxTableBytes = std::size_t{512} << 20;

/// The whole file at `path`, read without blocking on a FIFO. Errors, each naming the path
/// and `what` it should have been ("scenario file"): no such file, not a regular file, larger
/// than max_bytes, a read error.
Result<std::string> read_input_file(const std::string& path, std::size_t max_bytes, const std::string& what);

}  // namespace trajsim::sim
