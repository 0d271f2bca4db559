// report.html: escaped, relative links; and a real comparison's report opened
// in headless Chromium renders with every image loaded (skipped, saying why,
// when chromium is not installed). Also the side-by-side video's shape.
#include "trajsim/render/report.hpp"

#include "trajsim/io/xml_escape.hpp"
#include "trajsim/records/results_table.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "support/files.hpp"
#include "support/run_command.hpp"
#include "trajsim/campaign/compare.hpp"
#include "trajsim/render/render_run.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using trajsim::testing::source_dir;

using trajsim::testing::run_command;

bool have(const std::string& program) { return run_command("command -v " + program + " >/dev/null").status == 0; }

std::string chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    if (have(name)) return name;
  }
  return "";
}

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_report_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

ComparisonRow row(const std::string& profile, bool ok, std::optional<double> settling) {
  ComparisonRow r;
  r.summary.profile = profile;
  r.summary.ok = ok;
  if (!ok) r.summary.error = "t = 0.5 s: <unstable> & gone";
  r.summary.settling.settled = settling.has_value();
  r.summary.settling.time = settling;
  r.summary.torque.peak_fraction = {0.5, 0.75};
  r.move_time = 1.0;
  r.settling_time = settling;
  if (settling) r.cycle_time = 1.0 + *settling;
  return r;
}

TEST(ReportTest, TableEscapesTextAndHighlightsTheShortestCycle) {
  ReportInput in;
  in.scenario = "a<b>&\"c\"";
  in.robot = "ur5";
  in.controller = "pd";
  in.runs.push_back({row("quintic", true, 0.2), "quintic/video.mp4", {"quintic/plots/q.png"}});
  in.runs.push_back({row("scurve", true, 0.1), "", {}});
  in.runs.push_back({row("cubic", false, std::nullopt), "", {}});
  in.side_by_side = "side_by_side.mp4";
  in.comparison_plots = {"plots/settling.png", "plots/with space.png"};
  const std::string html = report_html(in);
  EXPECT_NE(html.find("<h1>a&lt;b&gt;&amp;&quot;c&quot;</h1>"), std::string::npos);
  EXPECT_EQ(html.find("<unstable>"), std::string::npos);
  EXPECT_NE(html.find("&lt;unstable&gt; &amp; gone"), std::string::npos);
  // the shortest cycle (scurve: 1.1 s) is the highlighted row
  EXPECT_NE(html.find("<tr class=\"best\"><td>scurve</td>"), std::string::npos);
  EXPECT_NE(html.find("The highlighted row (scurve) has the shortest cycle (move + settling)"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"failed\"><td>cubic</td>"), std::string::npos);
  // every column of the table defined, in the registry's words
  EXPECT_NE(html.find("<summary>What the columns mean</summary>"), std::string::npos);
  for (const char* k : result_tables::report_html) {
    EXPECT_NE(html.find("<code>" + std::string(k) + "</code></dt><dd>" + xml_escape(result_column(k).definition)),
              std::string::npos)
        << k;
  }
  EXPECT_NE(html.find("not settled"), std::string::npos);
  // relative links, percent-encoded; videos as <video>
  EXPECT_NE(html.find("src=\"plots/with%20space.png\""), std::string::npos);
  EXPECT_NE(html.find("<video controls muted loop preload=\"metadata\" src=\"side_by_side.mp4\""), std::string::npos);
  EXPECT_NE(html.find("src=\"quintic/video.mp4\""), std::string::npos);
  // no topp run: no table against the time-optimal bound
  EXPECT_EQ(html.find("Against the time-optimal bound"), std::string::npos);
  // self-contained: nothing fetched from elsewhere
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
}

// RFC 4648's test vectors (section 10)
TEST(ReportTest, Base64IsRfc4648) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  // all 256 byte values, against coreutils' base64
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  const std::string file = temp_dir("b64") + "/all.bin";
  std::ofstream(file, std::ios::binary) << bytes;
  const auto r = run_command("base64 -w0 '" + file + "'");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(base64(bytes), r.out);
}

// a design review's sections: the inputs, the model's modes, the checks with pass/fail
TEST(ReportTest, InputsModesAndChecksAreShown) {
  ReportInput in;
  in.scenario = "flex";
  in.runs.push_back({row("scurve", true, 0.1), "", {}});
  ModelSummary model;
  model.passive_joints = {"elbow_spring"};
  model.stiffness = {20000};
  model.damping = {10};
  model.static_deflection = {1.5e-3};
  model.natural_frequencies = {11.86};
  ClosedLoopSummary loop;
  loop.goal.frequency = {10.26};
  loop.goal.natural_frequency = {10.27};
  loop.goal.damping_ratio = {0.038};
  loop.goal.tool_gain = {1.03};
  model.closed_loop = loop;
  in.runs[0].row.summary.model = model;
  in.inputs = {{"controller", "computed_torque <kp>"}, {"hold window / settling band", "2 s / 0.1 mm"}};
  in.scenario_text = "name: flex\nhold: 2.0\n";
  in.has_checks = true;
  in.checks = {{"settling.time[scurve] <= 0.25", true, "settling.time of scurve = 0.1 (ok)"},
               {"cycle_time: scurve < trapezoidal", false, "scurve 1.2 vs trapezoidal 1.1"}};
  const std::string html = report_html(in);
  EXPECT_NE(html.find("<tr><td>controller</td><td>computed_torque &lt;kp&gt;</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<pre>name: flex\nhold: 2.0\n</pre>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>elbow_spring</td><td>20000</td><td>10</td><td>0.0015</td></tr>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<tr><td>natural frequencies, motors locked, at the goal [Hz]</td><td>11.86</td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>10.26</td><td>10.27</td><td>0.038</td><td>1.03</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<p>1 passed, 1 failed.</p>"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"fail\"><td><code>cycle_time: scurve &lt; trapezoidal</code></td><td>FAIL</td>"),
            std::string::npos);
  // sections in the order a review reads them
  EXPECT_LT(html.find("id=\"inputs\""), html.find("id=\"model\""));
  EXPECT_LT(html.find("id=\"model\""), html.find("id=\"checks\""));
  EXPECT_LT(html.find("id=\"checks\""), html.find("id=\"comparison-table\""));
  // a scenario without checks says so; a rigid robot has no structural mode
  ReportInput plain;
  plain.runs.push_back({row("scurve", true, 0.1), "", {}});
  plain.runs[0].row.summary.model = ModelSummary{};
  const std::string p = report_html(plain);
  EXPECT_NE(p.find("The scenario has no <code>checks:</code>"), std::string::npos);
  EXPECT_NE(p.find("Rigid: no passive joint, so no structural mode"), std::string::npos);
}

// embed: every image and video inside the page as a data: URI of the file's own bytes; a
// plot opens full size on click either way
TEST(ReportTest, EmbeddedReportCarriesItsMediaAsDataUris) {
  const std::string dir = temp_dir("embed");
  fs::create_directories(dir + "/plots");
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "not really a picture";
  std::ofstream(dir + "/plots/settling.png", std::ios::binary) << png;
  std::ofstream(dir + "/side_by_side.mp4", std::ios::binary) << "mp4 bytes";
  ReportInput in;
  in.runs.push_back({row("scurve", true, 0.1), "", {}});
  in.comparison_plots = {"plots/settling.png", "plots/gone.png"};
  in.side_by_side = "side_by_side.mp4";
  const std::string linked = report_html(in);
  EXPECT_NE(linked.find("<a href=\"plots/settling.png\" target=\"_blank\"><img src=\"plots/settling.png\""),
            std::string::npos);
  in.embed = true;
  in.base_dir = dir;
  const std::string html = report_html(in);
  EXPECT_NE(html.find("<img src=\"data:image/png;base64," + base64(png) + "\""), std::string::npos);
  EXPECT_NE(html.find("src=\"data:video/mp4;base64," + base64("mp4 bytes") + "\""), std::string::npos);
  // a file that is not there stays a link (the page's script marks it)
  EXPECT_NE(html.find("<img src=\"plots/gone.png\""), std::string::npos);
  EXPECT_EQ(html.find("src=\"plots/settling.png\""), std::string::npos);
}

TEST(ReportTest, APathComparisonWithToppHasTheTableAgainstTheBound) {
  ReportInput in;
  in.runs.push_back({row("bspline5", true, 0.0), "", {}});
  in.runs.push_back({row("topp", true, 0.1), "", {}});
  in.runs[0].row.move_time = 1.5;
  in.runs[0].row.cycle_time = 1.5;
  const std::string html = report_html(in);
  ASSERT_NE(html.find("<h2>Against the time-optimal bound</h2>"), std::string::npos);
  // bspline5 takes 1.5x topp's move and 1.5 / 1.1 of its cycle
  EXPECT_NE(html.find("<tr><td>bspline5</td><td>1.5x</td><td>1.364x</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<tr><td>topp</td><td>1x</td><td>1x</td>"), std::string::npos);
}

// a real comparison rendered small: two profiles, a short hold
class RenderedComparison : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!have("ffmpeg") || !have("gnuplot")) return;
    auto s = load_scenario(source_dir() + "/scenarios/ur5_p2p.yaml").value();
    s.hold = 0.2;
    // one directory per process: ctest runs each test of this fixture in its own, maybe in parallel
    dir_ = new std::string(temp_dir("cmp_" + std::to_string(::getpid())));
    auto c = compare_scenario(s, {"quintic", "scurve"}, *dir_);
    ASSERT_TRUE(c) << c.error().message;
    comparison_ = new Comparison(*c);
    RenderOptions o;
    o.width = 320;
    o.height = 240;
    o.tile_width = 240;
    o.tile_height = 180;
    o.fps = 20;
    o.preset = "ultrafast";
    o.quiet = true;
    auto out = render_comparison(s, *c, *dir_, o);
    ASSERT_TRUE(out) << out.error().message;
    outputs_ = new ComparisonRenderOutputs(*out);
  }
  static void TearDownTestSuite() {
    if (dir_ != nullptr) fs::remove_all(*dir_);
    delete dir_;
    delete comparison_;
    delete outputs_;
  }
  void SetUp() override {
    if (!have("ffmpeg") || !have("gnuplot"))
      GTEST_SKIP() << "ffmpeg or gnuplot is not installed (tools/install-deps.sh)";
    ASSERT_NE(outputs_, nullptr) << "the comparison did not render";
  }
  static std::string* dir_;
  static Comparison* comparison_;
  static ComparisonRenderOutputs* outputs_;
};
std::string* RenderedComparison::dir_ = nullptr;
Comparison* RenderedComparison::comparison_ = nullptr;
ComparisonRenderOutputs* RenderedComparison::outputs_ = nullptr;

TEST_F(RenderedComparison, SideBySideVideoTilesTheProfilesOnOneClock) {
  const auto r = run_command(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,r_frame_rate,nb_read_frames -of json '" +
      outputs_->side_by_side + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out)["streams"][0];
  EXPECT_EQ(s["codec_name"], "h264");
  EXPECT_EQ(s["width"], 2 * 240);  // two tiles side by side
  EXPECT_EQ(s["height"], 180);
  EXPECT_EQ(s["r_frame_rate"], "20/1");
  // one clock over the longer run: floor(max(T + hold) * fps) + 1 frames
  double end = 0;
  for (const auto& row : comparison_->rows) end = std::max(end, row.move_time + 0.2);
  EXPECT_NEAR(std::stol(s["nb_read_frames"].get<std::string>()), std::floor(end * 20) + 1, 1);
}

TEST_F(RenderedComparison, ReportLinksOnlyFilesThatExist) {
  std::ifstream in(outputs_->report);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  const std::regex src("src=\"([^\"]+)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator(); ++it) {
    ++links;
    EXPECT_TRUE(fs::exists(fs::path(*dir_) / (*it)[1].str())) << (*it)[1];
  }
  // 2 comparison plots + 8 per profile, the side-by-side video + one per profile
  EXPECT_EQ(links, 2 + 2 * 8 + 1 + 2);
}

TEST_F(RenderedComparison, ReportRendersInHeadlessChromiumWithEveryImageLoaded) {
  const std::string browser = chromium();
  if (browser.empty()) {
    GTEST_SKIP() << "chromium is not installed (apt package `chromium`, listed in tools/install-deps.sh): "
                    "report.html not checked in a browser";
  }
  const std::string profile = temp_dir("chromium_profile");
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --mute-audio "
      "--user-data-dir='" +
      profile + "' --virtual-time-budget=10000 ";
  const std::string url = "'file://" + fs::absolute(outputs_->report).string() + "'";

  // the DOM after load: the page's own script counted the images that decoded
  const auto dom = run_command("timeout 120 " + browser + flags + "--dump-dom " + url);
  ASSERT_EQ(dom.status, 0) << dom.err;
  const std::regex counts("data-images-loaded=\"(\\d+)\" data-images-total=\"(\\d+)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom.out, m, counts)) << "no image count in the DOM:\n" << dom.out.substr(0, 2000);
  EXPECT_EQ(m[2].str(), "18");  // 2 comparison plots + 8 per profile
  EXPECT_EQ(m[1].str(), m[2].str()) << "some images did not load";
  EXPECT_EQ(dom.out.find("<p class=\"missing\">"), std::string::npos) << "a broken image was marked";
  EXPECT_NE(dom.out.find("<table id=\"comparison\">"), std::string::npos);
  // at 1400 px the page needs no horizontal scrolling
  const auto wide = run_command("timeout 120 " + browser + flags + "--window-size=1400,1000 --dump-dom " + url);
  ASSERT_EQ(wide.status, 0) << wide.err;
  std::smatch overflow;
  ASSERT_TRUE(std::regex_search(wide.out, overflow, std::regex("data-horizontal-overflow=\"(-?\\d+)\"")));
  EXPECT_LE(std::stoi(overflow[1].str()), 0) << "the page scrolls sideways at 1400 px";

  // and a screenshot of it that is not blank: many distinct colours
  const std::string shot = temp_dir("shot") + "/report.png";
  const auto r = run_command("timeout 120 " + browser + flags + "--window-size=1280,1600 --screenshot='" + shot + "' " +
                             url);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto raw = run_command("ffmpeg -v error -i '" + shot + "' -vf scale=160:200 -f rawvideo -pix_fmt gray -");
  ASSERT_EQ(raw.status, 0) << raw.err;
  ASSERT_EQ(raw.out.size(), 160u * 200u);
  std::vector<int> histogram(256, 0);
  for (unsigned char c : raw.out) ++histogram[c];
  const int levels = static_cast<int>(std::count_if(histogram.begin(), histogram.end(), [](int n) { return n > 0; }));
  const int most = *std::max_element(histogram.begin(), histogram.end());
  EXPECT_GT(levels, 50) << "the screenshot looks blank";
  EXPECT_LT(most, static_cast<int>(raw.out.size() * 95 / 100)) << "the screenshot is one colour";
}

}  // namespace
}  // namespace trajsim::sim
