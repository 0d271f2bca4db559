// Small helpers shared by the subcommands: list parsing and the exit-2 error line (the
// progress line of the commands that run several runs: sweep_command.hpp).
#pragma once

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "trajsim/planners/result.hpp"
#include "trajsim/planners/shaper.hpp"

namespace trajsim::cli {

/// Exit status for bad input (usage errors, invalid values, infeasible requests).
inline constexpr int kExitBadInput = 2;

/// Parses "1,2.5,-3" into numbers; the error names the flag and the bad item.
Result<std::vector<double>> parse_list(const std::string& flag, const std::string& text);

/// Parses "a,b;c,d" (rows separated by ';') into rows of numbers.
Result<std::vector<std::vector<double>>> parse_rows(const std::string& flag, const std::string& text);

/// Parses --shaper TYPE:FREQUENCY_HZ[:DAMPING_RATIO] (zvd:9.8:0.04) and designs it; the
/// error quotes the flag's text.
Result<planners::Shaper> parse_shaper(const std::string& text);

/// Prints "trajsim <command>: <message>" on stderr and returns kExitBadInput.
int fail(const std::string& command, const Error& e);

/// Exit status of an internal error caught by main's last-resort guard (EX_SOFTWARE, 70).
inline constexpr int kExitInternal = 70;

/// Exit status of a command stopped by SIGINT or SIGTERM (128 + SIGINT, for both).
inline constexpr int kExitInterrupted = 130;

/// fail(), unless `cancel` is set (a signal stopped the work): then "trajsim <command>:
/// interrupted (SIGINT or SIGTERM); <kept>" on stderr and kExitInterrupted. `kept` says what
/// stays ("nothing was written").
int fail_or_interrupted(const std::string& command, const Error& e, const std::atomic<bool>* cancel,
                        const std::string& kept);

/// For commands that simulate on several threads (sweep, tune, compare): every run allocates
/// several mjData (~13 MB each: MuJoCo's stack and buffer) and frees them; glibc would map
/// and unmap each one, and the page faults of threads that share one address space
/// serialize on its memory map lock (measured: 2 workers no faster than 1, where 2
/// processes ran 1.7x). Served from the heap instead, freed blocks are reused by the next
/// run without faults. Only where memory comes from changes. Also for `run` and `plan`: the
/// bspline5 optimizer's IPOPT has MUMPS allocate and clear its workspace at every
/// factorization (the Omega's optimum: 0.068 s with the faults, 0.057 s without).
void serve_large_blocks_from_the_heap();

}  // namespace trajsim::cli
