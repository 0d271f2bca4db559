// parallel_sweep: run_sweep and merge_sweeps on the smallest grid worth splitting (2 profiles x
// 3 jerk limits of the SCARA move): the tables are the same bytes for 1 or 2 workers and for
// two shards merged; --resume skips complete runs; a cancelled sweep writes no table; the
// Markdown table's best cycle; and `compare --sweep` (compare_sweep) on the smallest sweep, one
// profile by two holds, with its comparison per value.
#include "trajsim/campaign/parallel_sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/tiny_sweep.hpp"
#include "trajsim/campaign/compare.hpp"

namespace trajsim::sim {
namespace {

namespace fs = std::filesystem;
using trajsim::testing::read;
using trajsim::testing::expect_same_tables;
using trajsim::testing::source_dir;

fs::path temp(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("trajsim_parallel_sweep_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// the tiny sweep in dir (support/tiny_sweep.hpp: the SCARA move with a 0.1 s hold, profiles x
// jmax, 6 runs), loaded; `own_robot`: its own copy of the model, dir/scara.xml
SweepPlan tiny_sweep(const fs::path& dir, bool own_robot = false) {
  auto plan = load_sweep(trajsim::testing::write_tiny_sweep(dir, 0.1, own_robot));
  EXPECT_TRUE(plan) << plan.error().message;
  return std::move(plan).value();
}

// a finished sweep in dir/out (dir = temp(name)): its plan and the options that ran it
struct Finished {
  fs::path dir;
  SweepPlan plan;
  SweepOptions options;
};
Finished finished_sweep(const std::string& name, bool own_robot = false) {
  Finished f;
  f.dir = temp(name);
  f.plan = tiny_sweep(f.dir, own_robot);
  f.options.out_dir = (f.dir / "out").string();
  EXPECT_TRUE(run_sweep(f.plan, f.options));
  return f;
}

// the plan's two shards, run into dir/shard0 and dir/shard1; their directories
std::vector<std::string> run_two_shards(const SweepPlan& plan, const fs::path& dir) {
  std::vector<std::string> shard_dirs;
  for (size_t k = 0; k < 2; ++k) {
    SweepOptions o;
    o.out_dir = (dir / ("shard" + std::to_string(k))).string();
    o.shard = Shard{k, 2};
    auto r = run_sweep(plan, o);
    EXPECT_TRUE(r) << r.error().message;
    if (r) {
      EXPECT_EQ(r->selected, 3u);  // runs k, k + 2, k + 4
      EXPECT_EQ(r->executed, 3u);
    }
    shard_dirs.push_back(o.out_dir);
  }
  return shard_dirs;
}

TEST(ParallelSweepTest, OneAndTwoWorkersGiveByteIdenticalTables) {
  const fs::path dir = temp("jobs");
  const SweepPlan plan = tiny_sweep(dir);
  ASSERT_EQ(plan.runs.size(), 6u);
  SweepOptions one;
  one.out_dir = (dir / "one").string();
  std::vector<SweepProgress> seen;
  one.progress = [&](const SweepProgress& p) { seen.push_back(p); };
  auto a = run_sweep(plan, one);
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->selected, 6u);
  EXPECT_EQ(a->executed, 6u);
  EXPECT_EQ(a->skipped, 0u);
  EXPECT_EQ(a->failed, 0u);
  EXPECT_FALSE(a->interrupted);
  // one call per run, counting up to the runs pending
  ASSERT_EQ(seen.size(), 6u);
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].done, i + 1);
    EXPECT_EQ(seen[i].pending, 6u);
    EXPECT_FALSE(seen[i].last.empty());
  }
  SweepOptions two;
  two.out_dir = (dir / "two").string();
  two.jobs = 2;
  auto b = run_sweep(plan, two);
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->executed, 6u);
  expect_same_tables(dir / "one", dir / "two");
  // one row per run: a header and 6 lines
  const std::string csv = read(dir / "one" / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7) << csv;
  for (const auto& run : plan.runs) EXPECT_TRUE(fs::exists(dir / "one" / "runs" / run.id / "summary.json")) << run.id;
}

TEST(ParallelSweepTest, TwoShardsMergedAreTheUnshardedSweep) {
  const fs::path dir = temp("shards");
  const SweepPlan plan = tiny_sweep(dir);
  SweepOptions whole;
  whole.out_dir = (dir / "whole").string();
  ASSERT_TRUE(run_sweep(plan, whole));
  const std::vector<std::string> shard_dirs = run_two_shards(plan, dir);
  auto m = merge_sweeps(shard_dirs, (dir / "merged").string());
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->runs, 6u);
  EXPECT_EQ(m->failed, 0u);
  expect_same_tables(dir / "whole", dir / "merged");
  // one shard alone is not the whole sweep: an error naming the missing run
  auto half = merge_sweeps({shard_dirs[0]}, (dir / "half").string());
  ASSERT_FALSE(half);
  EXPECT_NE(half.error().message.find("r0001"), std::string::npos) << half.error().message;
}

// --resume of a finished sweep (its table already written): `executed` runs again, `skipped`
// are adopted, and the table comes out the same bytes
void expect_resume(const SweepPlan& plan, SweepOptions o, std::size_t executed, std::size_t skipped) {
  const fs::path table = fs::path(o.out_dir) / "sweep.csv";
  const std::string csv = read(table);
  o.resume = true;
  auto again = run_sweep(plan, o);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->executed, executed);
  EXPECT_EQ(again->skipped, skipped);
  EXPECT_EQ(read(table), csv);
}

TEST(ParallelSweepTest, ResumeSkipsCompleteRuns) {
  const auto [dir, plan, o] = finished_sweep("resume");
  expect_resume(plan, o, 0, 6);
}

// #16 class 6: a run is adopted by --resume only when its run.h5 is the one its summary.json
// records and the summary is this plan's run. Four runs spoiled four ways are run again; the
// table is the same bytes as before.
TEST(ParallelSweepTest, ResumeRerunsRunsThatAreNotWholeOrNotThisPlans) {
  const auto [dir, plan, o] = finished_sweep("resume_verify");
  const fs::path runs = dir / "out" / "runs";
  // r0000: run.h5 truncated to half
  fs::resize_file(runs / "r0000" / "run.h5", fs::file_size(runs / "r0000" / "run.h5") / 2);
  // r0001: run.h5 empty
  fs::resize_file(runs / "r0001" / "run.h5", 0);
  // r0002: another run's pair in its place (a whole pair, but not this run's)
  for (const char* f : {"run.h5", "summary.json"}) {
    fs::copy_file(runs / "r0005" / f, runs / "r0002" / f, fs::copy_options::overwrite_existing);
  }
  // r0003: a summary.json without its record (hand-made, or from an older trajsim)
  {
    std::string text = read(runs / "r0003" / "summary.json");
    const auto at = text.find(",\n  \"record\"");
    ASSERT_NE(at, std::string::npos) << text;
    text = text.substr(0, at) + "\n}\n";
    std::ofstream(runs / "r0003" / "summary.json") << text;
  }
  expect_resume(plan, o, 4, 2);
}

TEST(ParallelSweepTest, ResumeRefusesRunsWithoutAPlanAndAnotherSweeps) {
  auto [dir, plan, o] = finished_sweep("resume_foreign");
  // another sweep's plan: its grid differs
  const std::string stored = read(dir / "out" / "plan.json");
  std::string other = stored;
  other.replace(other.find("\"300\""), 5, "\"400\"");
  std::ofstream(dir / "out" / "plan.json") << other;
  o.resume = true;
  auto foreign = run_sweep(plan, o);
  ASSERT_FALSE(foreign);
  EXPECT_NE(foreign.error().message.find("another sweep"), std::string::npos) << foreign.error().message;
  EXPECT_NE(foreign.error().message.find("grid differs"), std::string::npos) << foreign.error().message;
  // a plan of an older trajsim (no robots' digests): its runs cannot be verified
  auto older = nlohmann::ordered_json::parse(stored);
  older.erase("robots_model_sha256");
  std::ofstream(dir / "out" / "plan.json") << older.dump(2);
  auto old_plan = run_sweep(plan, o);
  ASSERT_FALSE(old_plan);
  EXPECT_NE(old_plan.error().message.find("written by an older trajsim"), std::string::npos)
      << old_plan.error().message;
  // no plan at all, runs present: whose runs they are is unknown
  fs::remove(dir / "out" / "plan.json");
  auto orphans = run_sweep(plan, o);
  ASSERT_FALSE(orphans);
  EXPECT_NE(orphans.error().message.find("no plan.json"), std::string::npos) << orphans.error().message;
}

TEST(ParallelSweepTest, ResumeNoticesAnEditedRobotFile) {
  auto [dir, plan, o] = finished_sweep("resume_robot", true);
  // a comment changes nothing the physics uses: the runs still stand
  std::string xml = read(dir / "scara.xml");
  std::ofstream(dir / "scara.xml") << xml + "\n<!-- edited -->\n";
  o.resume = true;
  auto same = run_sweep(load_sweep((dir / "tiny_sweep.yaml").string()).value(), o);
  ASSERT_TRUE(same) << same.error().message;
  EXPECT_EQ(same->skipped, 6u);
  // a link mass does
  const std::string mass = "mass=\"6.0\"";
  ASSERT_NE(xml.find(mass), std::string::npos);
  xml.replace(xml.find(mass), mass.size(), "mass=\"6.5\"");
  std::ofstream(dir / "scara.xml") << xml;
  auto edited = run_sweep(load_sweep((dir / "tiny_sweep.yaml").string()).value(), o);
  ASSERT_FALSE(edited);
  EXPECT_NE(edited.error().message.find("robot's model changed"), std::string::npos) << edited.error().message;
}

TEST(ParallelSweepTest, MergeRefusesATruncatedRunAndAnotherSweepsDirectory) {
  const fs::path dir = temp("merge_verify");
  const SweepPlan plan = tiny_sweep(dir);
  const std::vector<std::string> shard_dirs = run_two_shards(plan, dir);
  // a re-merge into its own output: allowed, the same bytes
  ASSERT_TRUE(merge_sweeps(shard_dirs, (dir / "merged").string()));
  const std::string csv = read(dir / "merged" / "sweep.csv");
  auto again = merge_sweeps(shard_dirs, (dir / "merged").string());
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(read(dir / "merged" / "sweep.csv"), csv);
  // another sweep's directory is not merged into
  fs::create_directories(dir / "other");
  SweepOptions whole;
  whole.out_dir = (dir / "other").string();
  fs::create_directories(dir / "other_inputs");
  const SweepPlan other = tiny_sweep(dir / "other_inputs", true);
  ASSERT_TRUE(run_sweep(other, whole));
  auto into_other = merge_sweeps(shard_dirs, (dir / "other").string());
  ASSERT_FALSE(into_other);
  EXPECT_NE(into_other.error().message.find("another sweep"), std::string::npos) << into_other.error().message;
  // a truncated run in a shard is named, with why
  const fs::path h5 = fs::path(shard_dirs[1]) / "runs" / "r0003" / "run.h5";
  fs::resize_file(h5, fs::file_size(h5) - 1);
  auto m = merge_sweeps(shard_dirs, (dir / "merged2").string());
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("r0003"), std::string::npos) << m.error().message;
  EXPECT_NE(m.error().message.find("truncated or replaced"), std::string::npos) << m.error().message;
}

TEST(ParallelSweepTest, AnInterruptedMergeKeepsTheTableItWouldReplace) {
  const auto [dir, plan, o] = finished_sweep("merge_cancel");
  ASSERT_TRUE(merge_sweeps({o.out_dir}, (dir / "merged").string()));
  const std::string csv = read(dir / "merged" / "sweep.csv");
  const std::atomic<bool> cancel{true};  // the signal came before the first run was linked
  auto m = merge_sweeps({o.out_dir}, (dir / "merged").string(), &cancel);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, kInterrupted);
  EXPECT_EQ(read(dir / "merged" / "sweep.csv"), csv) << "the complete table was removed before its replacement";
  for (const auto& e : fs::recursive_directory_iterator(dir / "merged")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

// #16 class 5: a stored plan obeys the sweep's run limit before its grid is expanded
TEST(ParallelSweepTest, AForgedPlanOfTenBillionRunsIsRefusedUnexpanded) {
  const fs::path dir = temp("forged_plan");
  const SweepPlan plan = tiny_sweep(dir);
  SweepOptions o;
  o.out_dir = (dir / "out").string();
  o.shard = Shard{0, 2};
  ASSERT_TRUE(run_sweep(plan, o));
  auto j = nlohmann::ordered_json::parse(read(dir / "out" / "plan.json"));
  std::vector<std::string> hundred;
  for (int i = 0; i < 100; ++i) hundred.push_back(std::to_string(i));
  j["grid"] = nlohmann::ordered_json::array();
  for (const char* key : {"a", "b", "c", "d", "e"}) j["grid"].push_back({{"key", key}, {"values", hundred}});
  j["runs"] = 10000000000ull;
  std::ofstream(dir / "out" / "plan.json") << j.dump(2);
  auto m = merge_sweeps({o.out_dir}, (dir / "merged").string());
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("its grid has 1e+10 runs; a sweep has at most 1000000"), std::string::npos)
      << m.error().message;
}

TEST(ParallelSweepTest, ACancelledSweepWritesNoTable) {
  const fs::path dir = temp("cancel");
  const SweepPlan plan = tiny_sweep(dir);
  const std::atomic<bool> cancel{true};  // set before the first run starts
  SweepOptions o;
  o.out_dir = (dir / "out").string();
  o.cancel = &cancel;
  auto r = run_sweep(plan, o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->interrupted);
  EXPECT_EQ(r->executed, 0u);
  for (const char* f : {"sweep.csv", "sweep.json", "sweep.md"}) EXPECT_FALSE(fs::exists(dir / "out" / f)) << f;
}

TEST(ParallelSweepTest, MarkdownMarksTheBestCycleAmongTheOkRuns) {
  // by hand: jmax "a" runs quintic (cycle 1.5 + 0.2 = 1.7 s) and scurve (1.4 + 0.2 = 1.6 s, the
  // best); "b" runs quintic, not settled (no cycle), and scurve, failed: its 1.1 s is not
  // marked, and its error follows the table
  const std::vector<SweepAxis> axes = {{"profile.jmax", 0, {"a", "b"}}, {"profile", 0, {"quintic", "scurve"}}};
  const auto runs = expand_grid(axes, "quintic");
  auto row = [&](std::size_t i, double move, std::optional<double> settle, bool ok) {
    SweepRow r;
    r.run = runs[i];
    r.parsed.profile = runs[i].profile;
    r.parsed.ok = ok;
    if (!ok) r.parsed.error = "t = 0.5 s: boom";
    r.parsed.duration = move;
    r.parsed.settling.time = settle;
    r.parsed.settling.settled = settle.has_value();
    r.parsed.settling.residual_pp = 0.0001;  // 0.1 mm
    r.parsed.tracking.tool_max = 0.002;      // 2 mm
    return r;
  };
  const std::vector<SweepRow> rows = {row(0, 1.5, 0.2, true), row(1, 1.4, 0.2, true), row(2, 1.5, std::nullopt, true),
                                      row(3, 1.0, 0.1, false)};
  EXPECT_EQ(
      sweep_table_markdown("hand", "scene", axes, rows),
      "# hand (scene): 4 runs\n\n"
      "| run | profile.jmax | profile | ok | move [s] | settling [s] | cycle [s] | residual p-p [mm] | tool max err [mm] | peak torque / limit |\n"
      "|---|---|---|---|---:|---:|---:|---:|---:|---:|\n"
      "| r0000 | a | quintic | yes | 1.5000 | 0.2000 | 1.7000 | 0.1 | 2 | 0.00 |\n"
      "| r0001 | a | scurve **(best)** | yes | 1.4000 | 0.2000 | 1.6000 | 0.1 | 2 | 0.00 |\n"
      "| r0002 | b | quintic | yes | 1.5000 | not settled | — | 0.1 | 2 | 0.00 |\n"
      "| r0003 | b | scurve | FAILED | 1.0000 | 0.1000 | 1.1000 | 0.1 | 2 | 0.00 |\n"
      "\nr0003 failed: t = 0.5 s: boom\n");
}

TEST(ParallelSweepTest, CompareSweepRunsOneComparisonPerValueFromTheSweepsRuns) {
  // the smallest `compare --sweep`: one profile, hold = 0.2 and 0.3 (the move is the same; only
  // the simulated hold after it differs)
  const Scenario s = load_scenario(source_dir() + "/scenarios/scara_p2p.yaml").value();
  const SweepSpec spec = parse_sweep("hold=0.2,0.3").value();
  const fs::path out = temp("compare");
  SweepOptions o;
  o.out_dir = out.string();
  std::vector<std::string> labels;
  o.progress = [&](const SweepProgress& p) {
    labels.push_back(std::to_string(p.done) + "/" + std::to_string(p.pending) + " " + p.last);
  };
  auto r = compare_sweep(s, spec, {"trapezoidal"}, o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(labels, (std::vector<std::string>{"1/2 r0000 trapezoidal hold=0.2", "2/2 r0001 trapezoidal hold=0.3"}));
  EXPECT_EQ(r->sweep.executed, 2u);
  ASSERT_EQ(r->sweep.rows.size(), 2u);
  ASSERT_EQ(r->comparisons.size(), 2u);
  // one comparison per value, as `compare --out DIR/hold=V` writes it, its runs the sweep's own
  for (size_t i = 0; i < 2; ++i) {
    const fs::path dir = out / ("hold=" + spec.values[i]);
    const Comparison& c = r->comparisons[i];
    EXPECT_EQ(c.scenario, s.name);
    ASSERT_EQ(c.rows.size(), 1u);
    EXPECT_TRUE(c.rows[0].summary.ok);
    EXPECT_EQ(read(dir / "comparison.csv"), comparison_csv(c));
    EXPECT_EQ(read(dir / "comparison.md"), comparison_markdown(c));
    EXPECT_EQ(read(dir / "comparison.json"), comparison_json(c).dump(2) + "\n");
    const fs::path run = out / "runs" / r->sweep.rows[i].run.id;
    for (const char* f : {"run.h5", "summary.json"}) {
      ASSERT_TRUE(fs::exists(dir / "trapezoidal" / f)) << dir / "trapezoidal" / f;
      EXPECT_TRUE(fs::equivalent(dir / "trapezoidal" / f, run / f)) << f << ": not the sweep's run, linked";
    }
  }
  // the hold does not change the move
  EXPECT_EQ(r->comparisons[0].rows[0].move_time, r->comparisons[1].rows[0].move_time);
  // the table is the sweep's: one row per run, the key's column, the profile's
  const std::string csv = read(out / "sweep.csv");
  EXPECT_EQ(csv, sweep_csv(r->plan.axes, r->sweep.rows));
  EXPECT_EQ(csv.rfind("run,hold,profile,ok,move_time [s],", 0), 0u) << csv;
  EXPECT_NE(csv.find("\nr0001,0.3,trapezoidal,true,"), std::string::npos) << csv;
  EXPECT_EQ(read(out / "sweep.md"), sweep_table_markdown(r->plan.name, s.name, r->plan.axes, r->sweep.rows));
  EXPECT_TRUE(fs::exists(out / "sweep.json"));
  EXPECT_TRUE(fs::exists(out / "plan.json"));

  // a bad value, or a profile that does not plan, fails before anything is written
  const fs::path bad_out = fs::path(::testing::TempDir()) / "trajsim_parallel_sweep_compare_bad";
  fs::remove_all(bad_out);
  SweepOptions b;
  b.out_dir = bad_out.string();
  auto bad = compare_sweep(s, parse_sweep("hold=0.2,-1").value(), {"trapezoidal"}, b);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("hold: -1 must not be negative"), std::string::npos) << bad.error().message;
  auto unknown = compare_sweep(s, spec, {"nonesuch"}, b);
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find(": run r0000 (nonesuch hold=0.2): "), std::string::npos)
      << unknown.error().message;
  EXPECT_FALSE(fs::exists(bad_out));
}

}  // namespace
}  // namespace trajsim::sim
