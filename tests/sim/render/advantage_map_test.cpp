// The advantage map from a sweep table: parsing (quoted list values), the per-cell ratios and
// the region counts, on a hand-made table whose answers are simple arithmetic.
#include "trajsim/render/advantage_map.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/media.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

// 2 x 2 cells; x is a quoted list value (its first entry places it), y a number
//   (x=10, y=1): settle a 0.1, b 0.2 -> 1 - 0.1/0.2 = 0.5;  cycle a 0.4, b 0.5 -> 0.2
//   (x=10, y=2): a 0.3, b 0.2 -> -0.5;                     cycle 0.6 vs 0.5 -> -0.2
//   (x=20, y=1): both 0 -> 0;                               cycle 0.3 vs 0.25 -> -0.2
//   (x=20, y=2): b never settled -> undefined;             cycle undefined
// (the header as sweep.csv writes it, each value column with its unit)
constexpr const char* kTable =
    "run,compliance.stiffness,profile.jmax,profile,ok,move_time [s],settling_time [s],cycle_time [s],error\n"
    "r0000,\"[10, 3]\",1,scurve,true,0.3,0.1,0.4,\n"
    "r0001,\"[10, 3]\",2,scurve,true,0.3,0.3,0.6,\n"
    "r0002,\"[20, 6]\",1,scurve,true,0.3,0,0.3,\n"
    "r0003,\"[20, 6]\",2,scurve,true,0.3,0,0.3,\n"
    "r0004,\"[10, 3]\",1,trapezoidal,true,0.3,0.2,0.5,\n"
    "r0005,\"[10, 3]\",2,trapezoidal,true,0.3,0.2,0.5,\n"
    "r0006,\"[20, 6]\",1,trapezoidal,true,0.25,0,0.25,\n"
    "r0007,\"[20, 6]\",2,trapezoidal,true,0.25,,,\"a, quoted \"\"error\"\"\"\n";

// a sweep.csv written before the headers had units reads the same
TEST(AdvantageMapTest, HeadersWithoutUnitsReadTheSame) {
  std::string old = kTable;
  const std::string with = "move_time [s],settling_time [s],cycle_time [s]";
  old.replace(old.find(with), with.size(), "move_time,settling_time,cycle_time");
  auto a = advantage_map(kTable, "compliance.stiffness", "profile.jmax", "scurve", "trapezoidal");
  auto b = advantage_map(old, "compliance.stiffness", "profile.jmax", "scurve", "trapezoidal");
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(advantage_map_csv(*a), advantage_map_csv(*b));
  // a key is not matched by a longer one that merely starts with it
  auto bad = advantage_map(kTable, "compliance", "profile.jmax", "scurve", "trapezoidal");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "sweep.csv: no column 'compliance'");
}

TEST(AdvantageMapTest, CellsRatiosAndRegions) {
  auto m = advantage_map(kTable, "compliance.stiffness", "profile.jmax", "scurve", "trapezoidal");
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->xs, (std::vector<double>{10, 20}));
  ASSERT_EQ(m->ys, (std::vector<double>{1, 2}));
  ASSERT_EQ(m->cells.size(), 4u);
  EXPECT_NEAR(*m->cells[0].settling_advantage(), 0.5, 1e-15);
  EXPECT_NEAR(*m->cells[0].cycle_advantage(), 0.2, 1e-15);
  EXPECT_NEAR(*m->cells[1].settling_advantage(), -0.5, 1e-15);
  EXPECT_NEAR(*m->cells[1].cycle_advantage(), -0.2, 1e-15);
  EXPECT_EQ(*m->cells[2].settling_advantage(), 0.0);
  EXPECT_NEAR(*m->cells[2].cycle_advantage(), -0.2, 1e-15);
  EXPECT_FALSE(m->cells[3].settling_advantage());
  EXPECT_FALSE(m->cells[3].cycle_advantage());
  // band [0.4, 0.6]: one cell in it (0.5), two below (-0.5, 0), one undefined; a wins 1 of 3 cycles
  const std::string md = advantage_map_markdown(*m, 0.4, 0.6);
  EXPECT_NE(md.find("| below 40.0% | 2 | 50.0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 40.0% to 60.0% | 1 | 25.0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("| undefined (not settled) | 1 | 25.0% |"), std::string::npos) << md;
  EXPECT_NE(md.find("scurve wins the cycle in 1 of 3 cells"), std::string::npos) << md;
  const std::string csv = advantage_map_csv(*m);
  EXPECT_NE(csv.find("10,1,0.1,0.2,0.4,0.5,0.5,0.2\n"), std::string::npos) << csv;
}

TEST(AdvantageMapTest, ErrorsNameTheColumnOrTheProfile) {
  auto m = advantage_map(kTable, "payload.mass", "profile.jmax", "scurve", "trapezoidal");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "sweep.csv: no column 'payload.mass'");
  m = advantage_map(kTable, "compliance.stiffness", "profile.jmax", "septic", "trapezoidal");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "sweep.csv: no run of profile 'septic'");
}

}  // namespace
}  // namespace trajsim::sim

namespace trajsim::sim {
namespace {

// how many pixels of the PNG are exactly the colour rgb (0xRRGGBB), decoded by ffmpeg
long count_colour(const std::string& png, unsigned rgb) {
  const auto r = testing::run_command("ffmpeg -v error -i '" + png + "' -f rawvideo -pix_fmt rgb24 -");
  EXPECT_EQ(r.status, 0) << r.err;
  long n = 0;
  for (std::size_t k = 0; k + 2 < r.out.size(); k += 3) {
    const unsigned c = (static_cast<unsigned char>(r.out[k]) << 16) | (static_cast<unsigned char>(r.out[k + 1]) << 8) |
                       static_cast<unsigned char>(r.out[k + 2]);
    n += c == rgb;
  }
  return n;
}

TEST(AdvantageMapTest, EveryCellIsDrawnTheSameSizeAndAnUnsettledOneGrey) {
  // kTable's settling map: one cell in the band (0.5: gold #ffd700), one undefined (the
  // grey background #c8c8c8 shows through), two others. Each cell is the same square, so the
  // gold and the grey areas are equal (less their labels' pixels); an earlier build drew the
  // cells corner to corner and lost the last row and column, here the undefined cell
  if (!testing::have("gnuplot") || !testing::have("ffmpeg")) GTEST_SKIP() << "needs gnuplot and ffmpeg";
  auto m = advantage_map(kTable, "compliance.stiffness", "profile.jmax", "scurve", "trapezoidal");
  ASSERT_TRUE(m) << m.error().message;
  const std::string dir = ::testing::TempDir() + "advantage_map_plots";
  fs::remove_all(dir);
  auto paths = write_advantage_plots(*m, dir, "hand-made", 0.4, 0.6);
  ASSERT_TRUE(paths) << paths.error().message;
  ASSERT_EQ(paths->size(), 2u);
  EXPECT_EQ((*paths)[0], dir + "/settling_advantage.png");
  for (const auto& p : *paths) EXPECT_TRUE(fs::is_regular_file(p)) << p;
  const long gold = count_colour((*paths)[0], 0xffd700), grey = count_colour((*paths)[0], 0xc8c8c8);
  RecordProperty("gold_pixels", std::to_string(gold));
  RecordProperty("grey_pixels", std::to_string(grey));
  EXPECT_GT(gold, 20000);  // a quarter of a ~900 x 570 plot area
  EXPECT_NEAR(static_cast<double>(gold) / static_cast<double>(grey), 1.0, 0.05);
  // nothing but the two images
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
}

}  // namespace
}  // namespace trajsim::sim

namespace trajsim::sim {
namespace {

// three profiles over one key; scurve never settles at x = 2
constexpr const char* kLinesTable =
    "run,payload.mass,profile,ok,move_time,settling_time,cycle_time,error\n"
    "r0000,1,trapezoidal,true,0.8,0.4,1.2,\n"
    "r0001,2,trapezoidal,true,0.8,0.3,1.1,\n"
    "r0002,1,trapezoidal+zv,true,0.85,0,0.85,\n"
    "r0003,2,trapezoidal+zv,true,0.85,0.1,0.95,\n"
    "r0004,1,scurve,true,0.9,0.05,0.95,\n"
    "r0005,2,scurve,true,0.9,,,\n";

TEST(AdvantageMapTest, ProfileLinesTabulateEveryProfileAgainstOneKey) {
  auto l = profile_lines(kLinesTable, "payload.mass");
  ASSERT_TRUE(l) << l.error().message;
  EXPECT_EQ(l->xs, (std::vector<double>{1, 2}));
  EXPECT_EQ(l->profiles, (std::vector<std::string>{"trapezoidal", "trapezoidal+zv", "scurve"}));
  EXPECT_EQ(l->settle[1][1], 0.1);
  EXPECT_EQ(l->cycle[0][0], 1.2);
  EXPECT_FALSE(l->settle[2][1]);
  EXPECT_EQ(profile_lines_csv(*l),
            "payload.mass,settle_trapezoidal [s],cycle_trapezoidal [s],settle_trapezoidal+zv [s],cycle_trapezoidal+zv "
            "[s],settle_scurve [s],cycle_scurve [s]\n1,0.4,1.2,0,0.85,0.05,0.95\n2,0.3,1.1,0.1,0.95,,\n");
  const std::string md = profile_lines_markdown(*l);
  EXPECT_NE(md.find("| 1 | 1.2000 | **0.8500** | 0.9500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 2 | 0.3000 | 0.1000 | – |"), std::string::npos) << md;
  // a second run at one x: another key varies
  auto twice = profile_lines(std::string(kLinesTable) + "r0006,1,scurve,true,0.9,0.05,0.95,\n", "payload.mass");
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().message,
            "sweep.csv:8: a second run of scurve at payload.mass = 1: the sweep varies another key (map it with --y)");
  if (!testing::have("gnuplot")) GTEST_SKIP() << "needs gnuplot";
  const std::string dir = ::testing::TempDir() + "profile_lines_plots";
  fs::remove_all(dir);
  auto paths = write_profile_line_plots(*l, dir, "hand-made");
  ASSERT_TRUE(paths) << paths.error().message;
  EXPECT_EQ(*paths, (std::vector<std::string>{dir + "/settling_time.png", dir + "/cycle_time.png"}));
  for (const auto& p : *paths) EXPECT_GT(fs::file_size(p), 1000u) << p;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
}

}  // namespace
}  // namespace trajsim::sim
