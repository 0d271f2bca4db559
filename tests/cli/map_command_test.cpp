// `trajsim residual` and `trajsim map` end to end (sim/cli/map_command.cpp): the residual
// curve's CSV against the closed form, and the maps' bad-input line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_command.hpp"

namespace {

using std::numbers::pi;
using trajsim::testing::run_command;

std::string trajsim(const std::string& args) {
  std::string line = TRAJSIM_BIN;
  line += ' ';
  line += args;
  return line;
}

TEST(MapCommandTest, ResidualCsvIsTheTrapezoidsClosedForm) {
  // q 0 -> 1 at vmax 1, amax 2: t_a = t_v = 0.5 s, T = 1.5 s. Undamped residual envelope by
  // hand (tests/sim/campaign/residual_test.cpp): R = 4 amax |sin(pi f t_a) sin(pi f (t_a + t_v))| / w^2;
  // at 0.5 Hz 8 sin(pi/4) / pi^2 = 0.573159..., at 1 Hz zero (f (t_a + t_v) = 1)
  const std::string csv = ::testing::TempDir() + "residual_" + std::to_string(::getpid()) + ".csv";
  auto r = run_command(
      trajsim("residual --profile trapezoidal --q0 0 --qf 1 --vmax 1 --amax 2 --fmin 0.5 --fmax 1 "
              "--steps 1 --csv " +
              csv));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  std::string header, row;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header, "f [Hz],f_times_T [1],residual [u],residual_w2_over_apeak [1]");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, row)) {
    std::stringstream ss(row);
    std::vector<double> v;
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), 2u);  // fmin and fmax: steps + 1 rows
  EXPECT_DOUBLE_EQ(rows[0][0], 0.5);
  EXPECT_NEAR(rows[0][1], 0.75, 1e-9);                            // f T
  EXPECT_NEAR(rows[0][2], 8 * std::sqrt(0.5) / (pi * pi), 1e-8);  // printed to 9 digits
  // R w^2 / a_peak = 4 |sin sin| = 4 sin(pi / 4)
  EXPECT_NEAR(rows[0][3], 4 * std::sqrt(0.5), 1e-8);
  EXPECT_NEAR(rows[1][2], 0.0, 1e-12);
  std::remove(csv.c_str());
}

// the CSV's rows of numbers
std::vector<std::vector<double>> csv_rows(const std::string& path, std::string& header) {
  std::ifstream in(path);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string row; std::getline(in, row);) {
    std::stringstream ss(row);
    std::vector<double> v;
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    rows.push_back(v);
  }
  return rows;
}

TEST(MapCommandTest, ResidualWithAShaperIsTheShapersSensitivityCurve) {
  // the same trapezoid shaped by an undamped ZVD at 0.75 Hz (impulses 1/4, 1/2, 1/4 at 0,
  // 2/3, 4/3 s): V(f) = cos^2(pi f / (2 f_d)), so 0 at 0.75 Hz and 1/2 at 0.375 and 1.125 Hz;
  // the shaped move's R there is V times the unshaped one's (the transform of a convolution)
  const std::string base =
      "residual --profile trapezoidal --q0 0 --qf 1 --vmax 1 --amax 2 --fmin 0.375 --fmax 1.125 "
      "--steps 2 --csv ";
  const std::string plain_csv = ::testing::TempDir() + "residual_plain.csv",
                    shaped_csv = ::testing::TempDir() + "residual_shaped.csv";
  auto r = run_command(trajsim(base + plain_csv));
  ASSERT_EQ(r.status, 0) << r.err;
  r = run_command(trajsim(base + shaped_csv + " --shaper zvd:0.75"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("trapezoidal+zvd 0 -> 1: T = 2.83333"), std::string::npos) << r.out;  // 1.5 + 4/3 s
  std::string h_plain, h_shaped;
  const auto plain = csv_rows(plain_csv, h_plain), shaped = csv_rows(shaped_csv, h_shaped);
  EXPECT_EQ(h_shaped, "f [Hz],f_times_T [1],residual [u],residual_w2_over_apeak [1],percent_of_unshaped [%]");
  ASSERT_EQ(shaped.size(), 3u);
  const double v[3] = {50, 0, 50};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(shaped[k][4], v[k], 1e-6) << k;
    EXPECT_NEAR(shaped[k][2], plain[k][2] * v[k] / 100, 1e-8) << k;
  }
  r = run_command(trajsim(base + shaped_csv + " --shaper zvd"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "trajsim residual: --shaper = 'zvd': expected TYPE:FREQUENCY_HZ[:DAMPING_RATIO], e.g. zvd:9.8:0.04\n");
}

// one swept key: lines.{csv,md}, the two plots and lines.html showing them with the table
TEST(MapCommandTest, AMapWritesAPageOfItsPlotsAndTable) {
  if (run_command("command -v gnuplot >/dev/null").status != 0) GTEST_SKIP() << "gnuplot is not installed";
  const std::string dir = ::testing::TempDir() + "trajsim_map_page_" + std::to_string(::getpid());
  run_command("rm -rf '" + dir + "' && mkdir -p '" + dir + "'");
  std::ofstream(dir + "/sweep.csv")
      << "run,payload.mass,profile,ok,move_time [s],settling_time [s],cycle_time [s],error\n"
         "r0000,1,trapezoidal,true,0.8,0.4,1.2,\nr0001,2,trapezoidal,true,0.8,0.3,1.1,\n"
         "r0002,1,scurve,true,0.9,0.05,0.95,\nr0003,2,scurve,true,0.9,,,\n";
  const auto r = run_command(trajsim("map '" + dir + "' --x payload.mass"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("/lines.{csv,md,html}"), std::string::npos) << r.out;
  std::ifstream in(dir + "/lines.html");
  std::stringstream page;
  page << in.rdbuf();
  const std::string html = page.str();
  int images = 0;
  for (std::size_t at = html.find("<img src=\""); at != std::string::npos; at = html.find("<img src=\"", at + 1)) {
    const std::size_t from = at + 10, to = html.find('"', from);
    std::ifstream png(dir + "/" + html.substr(from, to - from));
    EXPECT_TRUE(png.good()) << html.substr(from, to - from);
    ++images;
  }
  EXPECT_EQ(images, 2);
  EXPECT_NE(html.find("<pre>"), std::string::npos);  // the table
  run_command("rm -rf '" + dir + "'");
}

TEST(MapCommandTest, BadInputIsExitTwoWithOneLine) {
  auto r = run_command(trajsim("map /nonexistent-sweep-dir --x a --y b"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "trajsim map: /nonexistent-sweep-dir/sweep.csv: cannot read (run `trajsim sweep` first)\n");
  r = run_command(trajsim("residual --profile trapezoidal --qf 1 --vmax 1 --amax 2 --fmin 2 --fmax 1"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "trajsim residual: --fmin > 0, --fmax > --fmin, --steps >= 1 and 0 <= --zeta < 1 are required\n");
}

}  // namespace
