// Plots: gnuplot writes every promised PNG (valid, of the promised width),
// atomically, and a missing gnuplot is an error that says so.
#include "trajsim/render/plots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/run_command.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

bool have_gnuplot() { return trajsim::testing::run_command("command -v gnuplot >/dev/null").status == 0; }

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_plots_" + name);
  fs::remove_all(p);
  return p.string();
}

Table<double> table(std::size_t rows, std::size_t cols) { return {std::vector<double>(rows * cols, 0.0), rows, cols}; }

// a two-joint run: a cosine move over [0, 1] s, then a decaying tool oscillation over the 0.5 s hold
RunData synthetic_run() {
  const std::size_t n = 1501;
  RunData r;
  r.attributes.profile = "cubic";
  r.attributes.controller = "pd";
  r.q_ref = r.qd_ref = r.qdd_ref = r.qddd_ref = r.q = r.qd = r.torque = table(n, 2);
  r.tool_ref = r.tool = r.tool_acc = table(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i * 1e-3;
    r.time.push_back(t);
    const double s = t < 1 ? 0.5 * (1 - std::cos(M_PI * t)) : 1.0;
    for (std::size_t j = 0; j < 2; ++j) {
      const std::size_t k = i * 2 + j;
      r.q_ref.values[k] = s;
      r.q.values[k] = s - 1e-3 * std::sin(10 * t);
      r.qd.values[k] = r.qd_ref.values[k] = t < 1 ? 0.5 * M_PI * std::sin(M_PI * t) : 0.0;
      r.qdd_ref.values[k] = t < 1 ? 0.5 * M_PI * M_PI * std::cos(M_PI * t) : 0.0;
      r.torque.values[k] = 20 * std::sin(3 * t);
    }
    const double dev = t < 1 ? 1e-3 : 1e-3 * std::exp(-(t - 1) / 0.05) * std::cos(60 * (t - 1));
    r.tool.values[3 * i] = 0.5 + dev;
    r.tool_ref.values[3 * i] = 0.5;
    // the accelerometer: gravity on z, the ring's acceleration -60^2 dev on x
    r.tool_acc.values[3 * i] = -3600 * (t < 1 ? 0.0 : dev);
    r.tool_acc.values[3 * i + 2] = 9.81;
  }
  return r;
}

// width and height of a PNG from its IHDR chunk; {0, 0} when not a PNG
std::pair<int, int> png_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  if (!in || h[0] != 0x89 || h[1] != 'P' || h[12] != 'I' || h[13] != 'H') return {0, 0};
  const auto be = [&](int at) { return (h[at] << 24) | (h[at + 1] << 16) | (h[at + 2] << 8) | h[at + 3]; };
  return {be(16), be(20)};
}

TEST(PlotsTest, RunPlotsAreEveryPromisedPng) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (Debian package gnuplot-nox; tools/install-deps.sh)";
  const RunData run = synthetic_run();
  PlotInfo info;
  info.title = "synthetic / cubic / pd";
  info.joint_names = {"a_joint", "b_joint"};  // underscores: gnuplot must not read them as subscripts
  info.prismatic = {false, true};
  info.effort_limits = {30, INFINITY};
  info.move_duration = 1.0;
  info.band = 1e-4;
  info.settling_time = 0.12;
  info.mode_frequencies = {60 / (2 * M_PI), 250};  // the second beyond the plotted 0-200 Hz
  const std::string dir = temp_dir("run");
  auto paths = write_run_plots(run, info, dir);
  ASSERT_TRUE(paths) << paths.error().message;
  std::vector<std::string> names;
  for (const auto& p : *paths) names.push_back(fs::path(p).filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"q.png", "qd.png", "qdd.png", "jerk.png", "error.png", "torque.png",
                                             "tool_deviation.png", "tool_acceleration.png"}));
  for (const auto& p : *paths) {
    const auto [w, h] = png_size(p);
    EXPECT_EQ(w, PlotOptions{}.width) << p;
    EXPECT_GT(h, 200) << p;
  }
  // nothing but the plots in the directory: no temporaries
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 8);
}

// a path scenario's run: tool_path.png after the others, XY beside 3-D
TEST(PlotsTest, APathRunAlsoGetsItsToolPath) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (Debian package gnuplot-nox; tools/install-deps.sh)";
  const RunData run = synthetic_run();
  PlotInfo info;
  info.title = "path";
  info.move_duration = 1.0;
  for (int k = 0; k <= 100; ++k)
    info.curve.push_back({0.5 + 0.1 * std::cos(k * 0.0314), 0.1 * std::sin(k * 0.0314), 0.3});
  auto paths = write_run_plots(run, info, temp_dir("path"));
  ASSERT_TRUE(paths) << paths.error().message;
  ASSERT_EQ(fs::path(paths->back()).filename(), "tool_path.png");
  EXPECT_EQ(png_size(paths->back()), std::pair(PlotOptions{}.width, 3 * PlotOptions{}.panel_height + 60));
}

TEST(PlotsTest, TheParetoPlotReadsTheColumnsByName) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (Debian package gnuplot-nox; tools/install-deps.sh)";
  const std::string dir = temp_dir("pareto");
  fs::create_directories(dir);
  std::ofstream(dir + "/pareto.csv") << "weight_time [1/s],weight_jerk [s^5/rad^2],execution_time [s],"
                                        "jerk_integral [rad^2/s^5],max_jerk [rad/s^3]\n"
                                        "1,0,2.9,1900,40\n1,0.001,3.47,700,16\n1,0.1,7.5,15,3\n";
  auto png = write_pareto_plot(dir + "/pareto.csv", "omega", dir + "/plots");
  ASSERT_TRUE(png) << png.error().message;
  EXPECT_EQ(png_size(*png), std::pair(PlotOptions{}.width, 2 * PlotOptions{}.panel_height + 60));
  // with the measured columns of --pareto-runs, a second panel
  std::ofstream(dir + "/runs.csv") << "weight_jerk [s^5/rad^2],execution_time [s],jerk_integral [rad^2/s^5],"
                                      "path_max_deviation [m]\n0,2.9,1900,0.0012\n0.1,7.5,15,0.0009\n";
  auto two = write_pareto_plot(dir + "/runs.csv", "omega", dir + "/plots2");
  ASSERT_TRUE(two) << two.error().message;
  EXPECT_EQ(png_size(*two).second, 4 * PlotOptions{}.panel_height + 60);
  std::ofstream(dir + "/bad.csv") << "a,b\n1,2\n";
  auto bad = write_pareto_plot(dir + "/bad.csv", "omega", dir + "/plots3");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("no weight_jerk, execution_time and jerk_integral columns"), std::string::npos);
}

TEST(PlotsTest, ComparisonPlotsOverlayEveryProfile) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot is not installed (Debian package gnuplot-nox; tools/install-deps.sh)";
  const RunData a = synthetic_run(), b = synthetic_run();
  const SettlingSeries series[] = {{"cubic", &a, 1.0, 0.1}, {"s_curve", &b, 1.0, std::nullopt}};
  auto paths = write_comparison_plots(series, 1e-4, "synthetic", temp_dir("cmp"));
  ASSERT_TRUE(paths) << paths.error().message;
  ASSERT_EQ(paths->size(), 2u);
  for (const auto& p : *paths) EXPECT_GT(png_size(p).first, 0) << p;
}

TEST(PlotsTest, MissingGnuplotOrEmptyRunIsAnError) {
  const std::string dir = temp_dir("missing");
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", "/nonexistent", 1);
  auto r = write_run_plots(synthetic_run(), PlotInfo{}, dir);
  ::setenv("PATH", saved.c_str(), 1);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("gnuplot: not found on PATH"), std::string::npos) << r.error().message;
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_FALSE(write_run_plots(RunData{}, PlotInfo{}, dir));
}

}  // namespace
}  // namespace trajsim::sim
