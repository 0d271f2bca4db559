// compare: the default profiles, a comparison run and its files, the checks evaluated on a
// comparison made by hand (every message worked out below), and the profiles the checks name.
#include "trajsim/campaign/compare.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "support/files.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using trajsim::testing::read;
using trajsim::testing::source_dir;

std::string temp_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_compare_" + name);
  fs::remove_all(p);
  return p.string();
}

TEST(CompareTest, DefaultProfilesAreEveryFamilyOfTheScenariosKind) {
  const std::vector<std::string> p2p = {"cubic", "quintic", "septic", "trapezoidal", "scurve"};
  EXPECT_EQ(default_profiles(), p2p);
  EXPECT_EQ(default_profiles(load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value()), p2p);
  EXPECT_EQ(default_profiles(load_scenario(source_dir() + "/scenarios/omega_ur5.yaml").value()),
            (std::vector<std::string>{"cubic_spline", "lspb", "bspline5", "scurve", "topp"}));
}

TEST(CompareTest, RunsEachProfileAndWritesTheTables) {
  Scenario s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  s.hold = 0.3;  // keep the test quick
  const std::string out = temp_dir("run");
  std::vector<std::tuple<size_t, size_t, std::string>> calls;
  auto c = compare_scenario(s, {"trapezoidal", "scurve"}, out, [&](size_t done, size_t total, const std::string& p) {
    calls.emplace_back(done, total, p);
  });
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->scenario, "scara_p2p");
  ASSERT_EQ(c->rows.size(), 2u);
  EXPECT_EQ(calls, (std::vector<std::tuple<size_t, size_t, std::string>>{{1, 2, "trapezoidal"}, {2, 2, "scurve"}}));
  const Robot robot = Robot::load(s.robot).value();
  for (const auto& row : c->rows) {
    SCOPED_TRACE(row.summary.profile);
    EXPECT_TRUE(row.summary.ok) << row.summary.error.value_or("");
    // each at its own minimum time: the duration of the scenario's plan with that profile
    EXPECT_EQ(row.move_time, plan_scenario(s, robot, row.summary.profile).value().duration());
    EXPECT_EQ(row.move_time, row.summary.duration);
    // cycle = move + settling, both set or neither
    EXPECT_EQ(row.settling_time.has_value(), row.cycle_time.has_value());
    if (row.cycle_time) {
      EXPECT_EQ(*row.cycle_time, row.move_time + *row.settling_time);
    }
    EXPECT_EQ(row.out_dir, (fs::path(out) / row.summary.profile).string());
    EXPECT_TRUE(fs::exists(fs::path(row.out_dir) / "summary.json"));
  }
  EXPECT_EQ(c->rows[0].summary.profile, "trapezoidal");
  EXPECT_EQ(c->rows[1].summary.profile, "scurve");
  // the S-curve's jerk limit makes it the longer move
  EXPECT_GT(c->rows[1].move_time, c->rows[0].move_time);
  // the files are the functions' text of the returned comparison
  EXPECT_EQ(read(fs::path(out) / "comparison.json"), comparison_json(*c).dump(2) + "\n");
  EXPECT_EQ(read(fs::path(out) / "comparison.csv"), comparison_csv(*c));
  EXPECT_EQ(read(fs::path(out) / "comparison.md"), comparison_markdown(*c));
  const std::string csv = comparison_csv(*c);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // a header and a row per profile
}

TEST(CompareTest, SeveralJobsGiveTheSameTablesAndTheFirstFailingProfilesError) {
  // the five families on 1 and on 3 threads: the same rows in the same order and the same
  // files, byte for byte; progress counts 1..5 from one thread at a time
  Scenario s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  s.hold = 0.3;
  const std::string one = temp_dir("jobs1"), three = temp_dir("jobs3");
  auto a = compare_scenario(s, default_profiles(), one, {}, nullptr, 1);
  std::vector<size_t> counts;
  auto b = compare_scenario(
      s, default_profiles(), three, [&](size_t done, size_t, const std::string&) { counts.push_back(done); }, nullptr,
      3);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(counts, (std::vector<size_t>{1, 2, 3, 4, 5}));
  for (const char* f : {"comparison.json", "comparison.csv", "comparison.md"}) {
    EXPECT_EQ(read(fs::path(one) / f), read(fs::path(three) / f)) << f;
  }
  // a failing profile: its error, the first in the order given, whatever ran beside it
  for (unsigned jobs : {1u, 2u, 4u}) {
    auto c = compare_scenario(s, {"trapezoidal", "wobble", "scurve", "bspline5"}, temp_dir("fail"), {}, nullptr, jobs);
    ASSERT_FALSE(c);
    EXPECT_NE(c.error().message.find("wobble"), std::string::npos) << jobs << ": " << c.error().message;
  }
}

TEST(CompareTest, AGivenDurationIsCommonToEveryProfile) {
  Scenario s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  s.hold = 0.2;
  s.profile.duration = 2.5;  // longer than any family's minimum here
  auto c = compare_scenario(s, {"quintic", "trapezoidal"}, temp_dir("fixed"));
  ASSERT_TRUE(c) << c.error().message;
  for (const auto& row : c->rows) EXPECT_NEAR(row.move_time, 2.5, 1e-12) << row.summary.profile;
}

// a comparison by hand: quintic moves in 1.5 s and settles 0.2 s later (cycle 1.7 s); scurve
// in 1.4 s, cycle 1.6 s; trapezoidal never settles; septic failed
Comparison hand_comparison() {
  Comparison c;
  c.scenario = "hand";
  auto row = [](const std::string& profile, double move, std::optional<double> settle, bool ok) {
    ComparisonRow r;
    r.summary.profile = profile;
    r.summary.ok = ok;
    if (!ok) r.summary.error = "boom";
    r.summary.duration = move;
    r.summary.settling.overshoot = 0.002;
    // a row is its summary (compare_scenario copies these out of it; the tables read the summary)
    r.summary.settling.time = settle;
    r.summary.settling.settled = settle.has_value();
    r.move_time = move;
    r.settling_time = settle;
    if (settle) r.cycle_time = move + *settle;
    return r;
  };
  c.rows = {row("quintic", 1.5, 0.2, true), row("scurve", 1.4, 0.2, true), row("trapezoidal", 1.2, std::nullopt, true),
            row("septic", 1.6, 0.1, false)};
  return c;
}

CheckSpec bound(int line, const std::string& metric, const std::string& profile, std::optional<double> min,
                std::optional<double> max) {
  CheckSpec k;
  k.line = line, k.metric = metric, k.profile = profile, k.min = min, k.max = max;
  return k;
}

CheckSpec lower(int line, const std::string& metric, const std::string& a, const std::string& b,
                std::optional<double> by) {
  CheckSpec k;
  k.line = line, k.compare = metric, k.lower = a, k.than = b, k.by = by;
  return k;
}

TEST(CompareTest, ChecksOnTheComparisonsColumnsAndTheSummary) {
  Scenario s;
  s.name = "hand";
  s.path = "/x/hand.yaml";
  s.checks = {bound(10, "move_time", "quintic", std::nullopt, 2.0),
              bound(11, "settling.overshoot", "quintic", std::nullopt, 0.001),
              bound(12, "cycle_time", "scurve", 1.0, 2.0), lower(13, "cycle_time", "scurve", "quintic", 0.1),
              lower(14, "cycle_time", "scurve", "quintic", std::nullopt)};
  const auto r = evaluate_checks(s, hand_comparison());
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0].name, "move_time[quintic] <= 2");
  EXPECT_TRUE(r[0].passed);
  EXPECT_EQ(r[0].message, "move_time of quintic = 1.5 (ok)");
  // 0.002 > 0.001
  EXPECT_EQ(r[1].name, "settling.overshoot[quintic] <= 0.001");
  EXPECT_FALSE(r[1].passed);
  EXPECT_EQ(r[1].message, "settling.overshoot of quintic = 0.002 (outside the bound)");
  // 1 <= 1.6 <= 2
  EXPECT_EQ(r[2].name, "cycle_time[scurve] >= 1 and <= 2");
  EXPECT_TRUE(r[2].passed);
  EXPECT_EQ(r[2].message, "cycle_time of scurve = 1.6 (ok)");
  // needs 1.6 <= 1.7 (1 - 0.1) = 1.53: fails; the gain is (1.7 - 1.6) / 1.7 = 5.88 %
  EXPECT_EQ(r[3].name, "cycle_time: scurve < quintic by >= 10%");
  EXPECT_FALSE(r[3].passed);
  EXPECT_EQ(r[3].message, "scurve 1.6 vs quintic 1.7 (5.9% lower, needed 10.0%)");
  // without `by`, lower is enough: 1.6 < 1.7
  EXPECT_EQ(r[4].name, "cycle_time: scurve < quintic");
  EXPECT_TRUE(r[4].passed);
  EXPECT_EQ(r[4].message, "scurve 1.6 vs quintic 1.7 (5.9% lower)");
}

TEST(CompareTest, ChecksThatCannotBeEvaluatedFailAndSayWhy) {
  Scenario s;
  s.name = "hand";
  s.path = "/x/hand.yaml";
  s.checks = {bound(20, "cycle_time", "trapezoidal", std::nullopt, 5.0),
              bound(21, "move_time", "cubic", 0.0, std::nullopt), bound(22, "move_time", "septic", 0.0, std::nullopt),
              lower(23, "cycle_time", "quintic", "trapezoidal", 0.1),
              bound(24, "settling.no_such_key", "quintic", std::nullopt, 1.0)};
  const auto r = evaluate_checks(s, hand_comparison());
  ASSERT_EQ(r.size(), 5u);
  for (const auto& x : r) EXPECT_FALSE(x.passed) << x.name;
  EXPECT_EQ(r[0].message, "/x/hand.yaml:20: cycle_time of trapezoidal is null (e.g. never settled)");
  EXPECT_EQ(r[1].message, "/x/hand.yaml:21: profile 'cubic' was not run");
  EXPECT_EQ(r[2].message, "/x/hand.yaml:22: septic run failed: boom");
  EXPECT_EQ(r[3].message, "/x/hand.yaml:23: cycle_time is null for trapezoidal");
  EXPECT_EQ(r[4].message.rfind("/x/hand.yaml:24: ", 0), 0u) << r[4].message;
  // a scenario without a file is named by its name
  s.path.clear();
  s.checks = {bound(5, "move_time", "cubic", 0.0, std::nullopt)};
  EXPECT_EQ(evaluate_checks(s, hand_comparison())[0].message, "hand:5: profile 'cubic' was not run");
}

TEST(CompareTest, ProfilesInChecksInFirstMentionOrder) {
  Scenario s;
  s.checks = {bound(1, "move_time", "scurve", 0.0, std::nullopt), lower(2, "cycle_time", "quintic", "scurve", 0.1),
              lower(3, "cycle_time", "trapezoidal", "quintic", std::nullopt)};
  EXPECT_EQ(profiles_in_checks(s), (std::vector<std::string>{"scurve", "quintic", "trapezoidal"}));
  EXPECT_TRUE(profiles_in_checks(Scenario{}).empty());
}

TEST(CompareTest, CsvAndMarkdownOfTheHandComparison) {
  const Comparison c = hand_comparison();
  const std::string csv = comparison_csv(c);
  // no path groups: the 17 columns; an unsettled row leaves settling and cycle empty
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "profile,ok,move_time [s],settling_time [s],cycle_time [s],settled,overshoot [m],residual_pp [m],"
            "frequency [Hz],tool_rms [m],tool_max [m],peak_fraction_max [1],saturated_time [s],energy [J],"
            "arrival [s],peak_deviation [m],offset [m]");
  EXPECT_NE(csv.find("\nquintic,true,1.5,0.2,1.7,true,0.002,0,,0,0,0,0,0,,0,0\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ntrapezoidal,true,1.2,,,false,0.002,0,,0,0,0,0,0,,0,0\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nseptic,false,1.6,0.1,1.7,"), std::string::npos) << csv;
  const std::string md = comparison_markdown(c);
  EXPECT_EQ(md.rfind("# hand\n\n", 0), 0u);
  // overshoot in mm: 0.002 m -> 2
  EXPECT_NE(md.find("| quintic | 1.5000 | 0.2000 | 1.7000 | 2 | 0 | — | 0 | 0.00 | 0 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| trapezoidal | 1.2000 | not settled | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("| septic (FAILED) |"), std::string::npos) << md;
  EXPECT_NE(md.find("\nseptic failed: boom\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("## Along the path"), std::string::npos);
  EXPECT_EQ(md.find("## Stop"), std::string::npos);
}

TEST(CompareTest, StoppedRunsGetTheStopColumnsAndTable) {
  Comparison c = hand_comparison();
  c.rows.resize(2);
  // quintic stopped with a jerk-limited brake and rang at 13.2 Hz; the modes at its rest pose
  // are 10.4 and 13.18 Hz: the nearer one is named. scurve: no stop group (a mix is shown as —)
  Summary& q = c.rows[0].summary;
  q.disturbances = DisturbanceSummary{};
  q.disturbances->stop = DisturbanceSummary::Stop{0.5, "jerk_limited", 1.25, 0.35, {0.2, 0.1}, 0.2036};
  q.vibration = VibrationSummary{13.2, 0.055, 1.2e-4, 1e-6, 4.5};
  q.model = ModelSummary{};
  q.model->closed_loop = ClosedLoopSummary{};
  q.model->closed_loop->goal.frequency = {10.4, 13.18};
  q.model->closed_loop->goal.damping_ratio = {0.0525, 0.0552};
  q.model->closed_loop->goal.tool_gain = {1.0, 0.82};
  const std::string csv = comparison_csv(c);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",offset [m],brake,stop_time [s],stop_distance [m],ring_amplitude [m],ring_frequency [Hz],"
                        "ring_damping_ratio [1],ring_mode_frequency [Hz],ring_mode_damping_ratio [1]"),
            std::string::npos)
      << header;
  EXPECT_NE(csv.find(",jerk_limited,0.35,0.2036,0.00012,13.2,0.055,13.18,0.0552\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nscurve,true,1.4,0.2,1.6,true,0.002,0,,0,0,0,0,0,,0,0,,,,,,,,\n"), std::string::npos) << csv;
  const std::string md = comparison_markdown(c);
  EXPECT_NE(md.find("## Stop\n\nAt t = 0.5 s every joint's reference brakes to rest"), std::string::npos) << md;
  EXPECT_NE(md.find("| quintic | jerk_limited | 0.3500 | 203.6 | 0.2000 | 0 | 0.12 | 13.2 | 0.055 | 13.18 | 0.0552 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| scurve | — | — | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("Closed-loop modes at rest where quintic stopped"), std::string::npos) << md;
}

}  // namespace
}  // namespace trajsim::sim
