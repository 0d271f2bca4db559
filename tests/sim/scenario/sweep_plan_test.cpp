// Sweep plans: grid expansion (order, ids, ranges), shards (disjoint, covering, Slurm
// variables), bad sweep files (file, line, key path, value, rule), and `compare --sweep`'s
// plan: "KEY=V1,V2,..." parsed, one key overridden, the values by the profiles.
#include "trajsim/scenario/sweep_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;

std::string source_dir() {
  const char* s = std::getenv("TRAJSIM_SOURCE_DIR");
  return s ? s : TRAJSIM_DEFAULT_SOURCE_DIR;
}

// a sweep file in a temporary directory, its scenario the SCARA move (by absolute path)
std::string write_sweep(const std::string& name, const std::string& grid_and_more) {
  const fs::path dir = fs::path(::testing::TempDir()) / "trajsim_sweep_plan";
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "scenario: " << source_dir() << "/scenarios/scara_p2p.yaml\n" << grid_and_more;
  return p.string();
}

TEST(SweepPlanTest, GridIsTheProductInFileOrderFirstKeySlowest) {
  const auto path = write_sweep("product",
                                "grid:\n"
                                "  profile: [trapezoidal, scurve]\n"
                                "  profile.jmax: {from: 50, to: 150, step: 50}\n"
                                "  payload.mass: [0, 1.5]\n");
  auto plan = load_sweep(path);
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->name, "product");  // the file stem
  ASSERT_EQ(plan->axes.size(), 3u);
  EXPECT_EQ(plan->axes[1].values, (std::vector<std::string>{"50", "100", "150"}));
  ASSERT_EQ(plan->runs.size(), 12u);  // 2 x 3 x 2
  // run i = (profile i / 6, jmax (i / 2) % 3, mass i % 2)
  for (std::size_t i = 0; i < plan->runs.size(); ++i) {
    const auto& r = plan->runs[i];
    EXPECT_EQ(r.index, i);
    EXPECT_EQ(r.profile, i < 6 ? "trapezoidal" : "scurve");
    EXPECT_EQ(r.values[1], plan->axes[1].values[(i / 2) % 3]);
    EXPECT_EQ(r.values[2], plan->axes[2].values[i % 2]);
  }
  EXPECT_EQ(plan->runs[0].id, "r0000");
  EXPECT_EQ(plan->runs[11].id, "r0011");
  // the run's scenario carries its values
  auto s = scenario_of(*plan, plan->runs[11]);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->profile.jmax, std::vector<double>{150});
  EXPECT_EQ(s->payload.mass, 1.5);
}

TEST(SweepPlanTest, DecimalRangesReadAsWrittenAndIncludeTheirEnd) {
  // 0.1 + 2 * 0.1 is 0.30000000000000004 in binary; the range prints 12 digits, and
  // (0.7 - 0.1) / 0.1 = 5.999999999999999 still counts the end point
  const auto path = write_sweep("decimal", "grid:\n  hold: {from: 0.1, to: 0.7, step: 0.1}\n");
  auto plan = load_sweep(path);
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->axes[0].values, (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"}));
  // no profile axis: every run plans the scenario's own profile
  EXPECT_EQ(plan->runs[3].profile, plan->base.profile.type);
}

TEST(SweepPlanTest, IdsWidenPastTenThousandRuns) {
  std::vector<SweepAxis> axes(1);
  axes[0].key = "hold";
  for (int i = 0; i < 12000; ++i) axes[0].values.push_back(std::to_string(i));
  const auto runs = expand_grid(axes, "quintic");
  EXPECT_EQ(runs[7].id, "r00007");
  EXPECT_EQ(runs[11999].id, "r11999");
}

TEST(SweepPlanTest, ShardsAreDisjointAndCoverEveryRun) {
  for (std::size_t total = 0; total <= 40; ++total) {
    for (std::size_t count = 1; count <= 7; ++count) {
      std::map<std::size_t, int> seen;
      for (std::size_t i = 0; i < count; ++i) {
        for (std::size_t run : shard_runs(total, Shard{i, count})) {
          EXPECT_EQ(run % count, i);
          ++seen[run];
        }
      }
      ASSERT_EQ(seen.size(), total) << total << " runs in " << count << " shards";
      for (const auto& [run, n] : seen)
        EXPECT_EQ(n, 1) << "run " << run << " of " << total << ", " << count << " shards";
    }
  }
}

TEST(SweepPlanTest, ShardOptionAndSlurmVariables) {
  EXPECT_EQ(*parse_shard("2/5"), (Shard{2, 5}));
  for (const char* bad : {"5/5", "1/0", "-1/3", "a/3", "3", "1/2/3", ""}) {
    auto s = parse_shard(bad);
    ASSERT_FALSE(s) << bad;
    EXPECT_NE(s.error().message.find("--shard"), std::string::npos) << s.error().message;
  }
  auto env = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  // not an array task
  EXPECT_FALSE(*shard_from_environment(env({})));
  // --array=0-3: ids from 0; --array=1-4: ids from SLURM_ARRAY_TASK_MIN; --array=0-6:2
  EXPECT_EQ(**shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})),
            (Shard{2, 4}));
  EXPECT_EQ(**shard_from_environment(
                env({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "1"}})),
            (Shard{3, 4}));
  EXPECT_EQ(**shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "4"},
                                          {"SLURM_ARRAY_TASK_COUNT", "4"},
                                          {"SLURM_ARRAY_TASK_MIN", "0"},
                                          {"SLURM_ARRAY_TASK_STEP", "2"}})),
            (Shard{2, 4}));
  // inconsistent: an id beyond the count, a missing count, an id off the step
  EXPECT_FALSE(shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})));
  EXPECT_FALSE(shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "1"}})));
  EXPECT_FALSE(shard_from_environment(
      env({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_STEP", "2"}})));
}

TEST(SweepPlanTest, BadSweepFilesNameTheFileTheLineAndTheKey) {
  // line 1 of every file is `scenario:`, line 2 `grid:` (or the misspelt key)
  struct Case {
    const char* name;
    const char* text;
    std::vector<std::string> expected;  // fragments of the one-line message
  };
  const Case cases[] = {
      {"unknown_key", "grdi:\n  hold: [1]\n", {":2: grdi: unknown key"}},
      {"bad_step", "grid:\n  hold: {from: 1, to: 2, step: 0}\n", {":3: grid.hold.step: 0 must be positive"}},
      {"backwards", "grid:\n  hold: {from: 2, to: 1, step: 0.5}\n", {":3: grid.hold.to: 1 is below from = 2"}},
      {"range_key",
       "grid:\n  hold: {from: 1, to: 2, stp: 1}\n",
       {":3: grid.hold.stp: unknown key (known here: from, to, step)"}},
      {"empty_list", "grid:\n  hold: []\n", {":3: grid.hold: an empty list"}},
      {"bad_value",
       "grid:\n  hold: [0.5]\n  profile.jmax: [10, -5]\n",
       {":4: grid.profile.jmax = -5:", "profile.jmax: -5 must be positive"}},
      {"unknown_scenario_key", "grid:\n  profile.jmaxx: [10]\n", {":3: grid.profile.jmaxx = 10:", "jmaxx"}},
      {"bad_profile",
       "grid:\n  profile: [scurve, zigzag]\n",
       {":3: grid.profile: 'zigzag' is not a point-to-point profile"}},
      {"duplicate_value", "grid:\n  hold: [1, 1]\n", {":3: grid.hold: the value 1 appears twice"}},
      {"no_grid", "name: x\n", {"grid: missing"}},
      {"escaping_name",
       "name: ../../x\ngrid:\n  hold: [1]\n",
       {":2: name: '../../x': holds a path separator (the name is a directory under the output root)"}},
      {"dot_name", "name: \"..\"\ngrid:\n  hold: [1]\n", {":2: name: '..': not a directory name of its own"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const auto path = write_sweep(c.name, c.text);
    auto plan = load_sweep(path);
    ASSERT_FALSE(plan);
    const std::string& m = plan.error().message;
    EXPECT_EQ(m.rfind(path, 0), 0u) << m;  // starts with the file
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    for (const auto& f : c.expected)
      EXPECT_NE(m.find(f), std::string::npos) << "expected: " << f << "\n     got: " << m;
  }
  // a missing base scenario names the sweep file's line
  const fs::path dir = fs::path(::testing::TempDir()) / "trajsim_sweep_plan";
  std::ofstream(dir / "missing.yaml") << "scenario: nowhere.yaml\ngrid:\n  hold: [1]\n";
  auto plan = load_sweep((dir / "missing.yaml").string());
  ASSERT_FALSE(plan);
  EXPECT_NE(plan.error().message.find("missing.yaml:1: scenario: 'nowhere.yaml': no such file"), std::string::npos)
      << plan.error().message;
}

// ---------------------------------------------------------------- compare --sweep

Scenario scara() { return load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value(); }

TEST(SweepPlanTest, ParseSweepSplitsOnCommasOutsideBrackets) {
  auto a = parse_sweep("profile.jmax=20,40,80");
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->key, "profile.jmax");
  EXPECT_EQ(a->values, (std::vector<std::string>{"20", "40", "80"}));
  auto b = parse_sweep("profile.vmax=[1, 2],3");
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->key, "profile.vmax");
  EXPECT_EQ(b->values, (std::vector<std::string>{"[1, 2]", "3"}));
  auto one = parse_sweep("hold=0.5");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->values, (std::vector<std::string>{"0.5"}));
}

TEST(SweepPlanTest, ParseSweepErrorsQuoteTheText) {
  for (const char* text : {"hold", "=1,2", "hold="}) {
    auto r = parse_sweep(text);
    ASSERT_FALSE(r) << text;
    EXPECT_EQ(r.error().message,
              std::string("--sweep = '") + text + "': expected KEY=V1,V2,... (e.g. profile.jmax=20,40,80)");
  }
  auto empty = parse_sweep("hold=1,,2");
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().message, "--sweep = 'hold=1,,2': an empty value");
}

TEST(SweepPlanTest, WithOverrideReplacesOneKeyAndKeepsTheRest) {
  const Scenario s = scara();
  auto r = with_override(s, "hold", "0.25");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->hold, 0.25);
  EXPECT_EQ(s.hold, 1.0);  // the file's
  EXPECT_EQ(r->name, s.name);
  EXPECT_EQ(r->path, s.path);
  EXPECT_EQ(r->robot, s.robot);
  EXPECT_EQ(r->start, s.start);
  EXPECT_EQ(r->goal, s.goal);
  // a list value, one per joint
  auto v = with_override(s, "profile.vmax", "[1, 2, 0.5, 3]");
  ASSERT_TRUE(v) << v.error().message;
  EXPECT_EQ(v->profile.vmax, (std::vector<double>{1, 2, 0.5, 3}));
}

TEST(SweepPlanTest, WithOverrideErrorsNameTheKey) {
  const Scenario s = scara();
  auto not_map = with_override(s, "start.x", "1");
  ASSERT_FALSE(not_map);
  EXPECT_EQ(not_map.error().message, "start.x: start is not a mapping in scara_p2p");
  auto bad = with_override(s, "hold", "-1");
  ASSERT_FALSE(bad);
  // validated like a file (tests/data/bad/negative_hold.yaml): the key, the value, the rule
  EXPECT_NE(bad.error().message.find("hold: -1 must not be negative"), std::string::npos) << bad.error().message;
}

TEST(SweepPlanTest, CompareSweepPlanIsTheValuesByTheProfiles) {
  // hold = 0.2, 0.3 by two profiles: the key's axis first (slowest), then the profiles
  const Scenario s = scara();
  auto plan = sweep_plan_of(s, parse_sweep("hold=0.2,0.3").value(), {"trapezoidal", "scurve"});
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->name, "compare --sweep hold");
  EXPECT_EQ(plan->path, s.path);
  EXPECT_EQ(plan->base.text, s.text);
  ASSERT_EQ(plan->axes.size(), 2u);
  EXPECT_EQ(plan->axes[0].key, "hold");
  EXPECT_EQ(plan->axes[0].values, (std::vector<std::string>{"0.2", "0.3"}));
  EXPECT_EQ(plan->axes[1].key, "profile");
  EXPECT_EQ(plan->axes[1].values, (std::vector<std::string>{"trapezoidal", "scurve"}));
  const std::pair<const char*, const char*> runs[] = {
      {"0.2", "trapezoidal"}, {"0.2", "scurve"}, {"0.3", "trapezoidal"}, {"0.3", "scurve"}};
  ASSERT_EQ(plan->runs.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(plan->runs[i].id, "r000" + std::to_string(i));
    EXPECT_EQ(plan->runs[i].values[0], runs[i].first) << i;
    EXPECT_EQ(plan->runs[i].profile, runs[i].second) << i;
    auto run = scenario_of(*plan, plan->runs[i]);
    ASSERT_TRUE(run) << run.error().message;
    EXPECT_EQ(run->hold, std::stod(runs[i].first));
  }
}

TEST(SweepPlanTest, CompareSweepPlanRefusesBadValuesFirst) {
  const Scenario s = scara();
  // the second value is bad: the error names the key, the value and the rule
  auto bad = sweep_plan_of(s, parse_sweep("hold=0.2,-1").value(), {"trapezoidal"});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("[hold = -1]"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("hold: -1 must not be negative"), std::string::npos) << bad.error().message;
  // `profile` is the profile axis, not a key to override
  auto profile = sweep_plan_of(s, parse_sweep("profile={type: scurve}").value(), {"trapezoidal"});
  ASSERT_FALSE(profile);
  EXPECT_EQ(profile.error().message,
            "--sweep = 'profile=...': the profiles are chosen with --profiles (sweep a key inside it: profile.jmax)");
  auto none = sweep_plan_of(s, parse_sweep("hold=0.2").value(), {});
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().message, "--profiles: no profile named");
}

}  // namespace
}  // namespace trajsim::sim

namespace trajsim::sim {
namespace {

TEST(SweepPlanTest, ShippedSweepFilesLoadAndEveryRunIsAScenario) {
  // every scenarios/sweeps/*.yaml reads (each value checked against the base scenario alone),
  // its grid's size is the product of its axes, and its runs' scenarios (all their values at
  // once) parse: a sweep that fails only when it runs is caught here. At most about 40 runs a
  // file (every k-th and the last): the die bonder's 2280 under the sanitizers cost a minute
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/scenarios/sweeps")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    auto plan = load_sweep(e.path().string());
    ASSERT_TRUE(plan) << plan.error().message;
    std::size_t product = 1;
    for (const auto& a : plan->axes) product *= a.values.size();
    EXPECT_EQ(plan->runs.size(), product) << e.path();
    const std::size_t n = plan->runs.size(), step = std::max<std::size_t>(1, n / 40);
    std::vector<std::size_t> picked;
    for (std::size_t i = 0; i < n; i += step) picked.push_back(i);
    if (picked.back() != n - 1) picked.push_back(n - 1);
    for (std::size_t i : picked) {
      auto s = scenario_of(*plan, plan->runs[i]);
      ASSERT_TRUE(s) << e.path() << " " << plan->runs[i].id << ": " << s.error().message;
    }
  }
  EXPECT_GE(files, 6u);  // die_bonder_map, jerk_sweep, the two strain-wave maps and payload sweeps
}

// found by fuzz/fuzz_sweep.cpp: a shipped sweep file with a NUL byte put in a list, which
// yaml-cpp reports as "unknown escape character" quoting a line break; the message stays one
// line, the break written as \n (io/text.hpp one_line), as in every parser message
TEST(SweepPlanTest, AYamlErrorQuotingALineBreakIsOneLine) {
  std::ifstream in(source_dir() + "/fuzz/regressions/fuzz_sweep/escape_newline_in_message", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  auto plan = parse_sweep_plan(text, "s.yaml", source_dir() + "/scenarios/sweeps");
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().message.find('\n'), std::string::npos) << plan.error().message;
  EXPECT_NE(plan.error().message.find("unknown escape character: \\n"), std::string::npos) << plan.error().message;
  auto scenario = parse_scenario(text, "s.yaml");
  ASSERT_FALSE(scenario);
  EXPECT_EQ(scenario.error().message.find('\n'), std::string::npos) << scenario.error().message;
}

}  // namespace
}  // namespace trajsim::sim
