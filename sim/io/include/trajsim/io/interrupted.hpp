// Cooperative interruption: long work (a simulation, a sweep, rendering, a merge) takes a
// `const std::atomic<bool>* cancel` that a SIGINT/SIGTERM handler sets; the work stops at its
// next step, removes what it had begun (temporaries go with their owners' destructors) and
// returns the error kInterrupted, on which the commands exit 130.
#pragma once

#include <atomic>

namespace trajsim::sim {

/// The message of work stopped by its cancel flag.
inline constexpr const char* kInterrupted = "interrupted (SIGINT or SIGTERM)";

/// True when `cancel` is set (a null flag never is).
inline bool interrupted(const std::atomic<bool>* cancel) { return cancel != nullptr && cancel->load(); }

}  // namespace trajsim::sim
