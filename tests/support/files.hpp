// Files for tests: where the source tree is, and a file's whole content.
// The including target defines TRAJSIM_DEFAULT_SOURCE_DIR (its CMakeLists.txt).
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace trajsim::testing {

/// The source tree (models/, scenarios/, tests/data/): TRAJSIM_SOURCE_DIR when set and not
/// empty, else the tree the test was built from.
inline std::string source_dir() {
  const char* env = std::getenv("TRAJSIM_SOURCE_DIR");
  return env != nullptr && *env != '\0' ? env : TRAJSIM_DEFAULT_SOURCE_DIR;
}

/// The bytes of a file ("" when it cannot be read).
inline std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace trajsim::testing
