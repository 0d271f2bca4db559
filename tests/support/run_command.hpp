// Runs a shell command and captures its exit status, stdout and stderr (for CLI tests).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace trajsim::testing {

struct CommandResult {
  int status = -1;
  std::string out, err;
};

inline CommandResult run_command(const std::string& command) {
  // one file per process: tests run in parallel under ctest -j
  const std::string err_file = ::testing::TempDir() + "trajsim_stderr_" + std::to_string(::getpid()) + ".txt";
  CommandResult r;
  FILE* pipe = popen((command + " 2>" + err_file).c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

/// Bad input found before anything runs: `command` exits 2 with one line on stderr holding
/// `expected`, and `out` (the output it names) does not exist afterwards.
inline void expect_refused(const std::string& command, const std::string& expected, const std::string& out) {
  SCOPED_TRACE(command);
  const CommandResult r = run_command(command);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << "expected: " << expected << "\n     got: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << "something was written";
}

}  // namespace trajsim::testing
