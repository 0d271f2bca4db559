// The tiny sweep of the `sweep` and `merge` end-to-end tests, and the check that two sweep
// directories hold the same tables byte for byte.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/files.hpp"

namespace trajsim::testing {

/// Writes a tiny sweep into dir: base.yaml, the SCARA move with `hold` [s] after it, and
/// tiny_sweep.yaml, profiles x jmax (2 x 3 = 6 runs). With `own_robot` the SCARA model is
/// copied to dir/scara.xml and base.yaml names that copy, so a test may edit it. Returns the
/// sweep file's path.
inline std::string write_tiny_sweep(const std::filesystem::path& dir, double hold = 0.1, bool own_robot = false) {
  std::string scenario = read(source_dir() + "/scenarios/scara_p2p.yaml");
  if (own_robot) {
    std::filesystem::copy_file(source_dir() + "/models/scara/scara.xml", dir / "scara.xml",
                               std::filesystem::copy_options::overwrite_existing);
    const std::string robot = "../models/scara/scara.xml";
    scenario.replace(scenario.find(robot), robot.size(), "scara.xml");
  } else {
    scenario.replace(scenario.find("../models"), 9, source_dir() + "/models");
  }
  scenario.replace(scenario.find("hold: 1.0"), 9, "hold: " + std::to_string(hold));
  std::ofstream(dir / "base.yaml") << scenario;
  std::ofstream(dir / "tiny_sweep.yaml") << "name: tiny\nscenario: base.yaml\ngrid:\n"
                                            "  profile: [trapezoidal, scurve]\n"
                                            "  profile.jmax: {from: 100, to: 300, step: 100}\n";
  return (dir / "tiny_sweep.yaml").string();
}

/// The files of a sweep directory that must be the same bytes however the sweep ran.
inline const char* const kSweepTables[] = {"sweep.csv", "sweep.json", "sweep.md", "plan.json"};

/// Expects every kSweepTables file to exist in a and b with the same bytes.
inline void expect_same_tables(const std::filesystem::path& a, const std::filesystem::path& b) {
  for (const char* f : kSweepTables) {
    ASSERT_TRUE(std::filesystem::exists(a / f)) << a / f;
    ASSERT_TRUE(std::filesystem::exists(b / f)) << b / f;
    EXPECT_EQ(read(a / f), read(b / f)) << f << " differs between " << a << " and " << b;
  }
}

}  // namespace trajsim::testing
