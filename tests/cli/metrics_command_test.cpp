// `trajsim metrics`: every column defined once, and the same words in the commands' --help
// and in docs/ARCHITECTURE.md ("Column definitions").
#include <gtest/gtest.h>

#include <string>

#include "support/files.hpp"
#include "support/run_command.hpp"

namespace {

using trajsim::testing::read;
using trajsim::testing::run_command;
using trajsim::testing::source_dir;

std::string bin() { return TRAJSIM_BIN; }

TEST(MetricsCommandTest, DefinesEveryColumnOrThoseNamed) {
  auto all = run_command(bin() + " metrics");
  all.out = "\n" + all.out;  // every entry after a line break
  ASSERT_EQ(all.status, 0) << all.err;
  for (const char* k : {"move_time [s]", "settling_time [s]", "arrival [s]", "overshoot [m]", "residual_pp [m]",
                        "peak_deviation [m]", "offset [m]", "energy [J]", "stop_distance [m]"}) {
    EXPECT_NE(all.out.find(std::string("\n") + k + "   (tables: "), std::string::npos) << k;
  }
  // by key or by CSV name, in the order asked
  const auto two = run_command(bin() + " metrics residual_pp 'overshoot [m]'");
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(two.out.rfind("residual_pp [m]   (tables: residual p-p [mm])\n", 0), 0u) << two.out;
  EXPECT_NE(two.out.find("\novershoot [m]   (tables: overshoot [mm])\n"), std::string::npos) << two.out;
  EXPECT_EQ(two.out.find("settling_time"), std::string::npos) << two.out;
  // each block of the two is a block of the whole list
  EXPECT_NE(all.out.find(two.out.substr(0, two.out.find("\novershoot") + 1)), std::string::npos);
}

TEST(MetricsCommandTest, AnUnknownMetricIsRefusedWithTheKnownOnes) {
  const auto r = run_command(bin() + " metrics settle_time");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("trajsim metrics: no metric 'settle_time' (the metrics: move_time, settling_time,"),
            std::string::npos)
      << r.err;
}

TEST(MetricsCommandTest, RunAndCompareHelpQuoteTheHoldWindowsDefinitions) {
  const auto defs = run_command(bin() +
                                " metrics settling_time arrival overshoot residual_pp frequency offset "
                                "peak_deviation");
  ASSERT_EQ(defs.status, 0) << defs.err;
  for (const char* cmd : {"run", "compare"}) {
    const auto help = run_command(bin() + " " + cmd + " --help");
    ASSERT_EQ(help.status, 0) << help.err;
    EXPECT_NE(help.out.find(defs.out), std::string::npos) << cmd << " --help:\n" << help.out;
  }
}

TEST(MetricsCommandTest, TheDocsHoldTheSameTable) {
  const auto md = run_command(bin() + " metrics --markdown");
  ASSERT_EQ(md.status, 0) << md.err;
  const std::string docs = read(source_dir() + "/docs/ARCHITECTURE.md");
  EXPECT_NE(docs.find(md.out), std::string::npos)
      << "docs/ARCHITECTURE.md \"Column definitions\" differs from `trajsim metrics --markdown`; paste it:\n"
      << md.out;
}

}  // namespace
