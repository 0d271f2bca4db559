// pareto: the time/jerk optima of a path scenario over jerk weights, against the scenario's
// own plan, and the two tables' exact text.
#include "trajsim/campaign/pareto.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "trajsim/campaign/run_scenario.hpp"

namespace trajsim::sim {
namespace {

using trajsim::testing::source_dir;

TEST(ParetoTest, DefaultWeightsStartAtTheMinimumTime) {
  EXPECT_EQ(default_pareto_weights(), (std::vector<double>{0, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1}));
}

TEST(ParetoTest, TheScenariosWeightGivesTheScenariosOwnOptimum) {
  // omega_ur5: W_T = 1, W_J = 0.001, vmax 1, amax 4, jmax 30 per joint
  const Scenario s = load_scenario(source_dir() + "/scenarios/omega_ur5.yaml").value();
  auto rows = pareto_scenario(s, {0.0, 0.001});
  ASSERT_TRUE(rows) << rows.error().message;
  ASSERT_EQ(rows->size(), 2u);
  // the row of W_J = 0.001 is the optimum plan_path finds for the scenario (same problem,
  // same deterministic solver: the same bits), its sums and maxima over the joints
  const Robot robot = Robot::load(s.robot).value();
  const PathPlan plan = plan_path(s, robot, "bspline5").value();
  const ParetoRow& own = (*rows)[1];
  EXPECT_EQ(own.weight_time, 1.0);
  EXPECT_EQ(own.weight_jerk, 0.001);
  EXPECT_EQ(own.execution_time, plan.optimum.execution_time);
  double jerk_integral = 0, max_jerk = 0, max_velocity = 0;
  for (double x : plan.optimum.jerk_integral) jerk_integral += x;
  for (const auto& p : plan.optimum.peaks)
    max_jerk = std::max(max_jerk, p.jerk), max_velocity = std::max(max_velocity, p.velocity);
  EXPECT_EQ(own.jerk_integral, jerk_integral);
  EXPECT_EQ(own.max_jerk, max_jerk);
  EXPECT_EQ(own.max_velocity, max_velocity);
  EXPECT_EQ(own.iterations, plan.optimum.iterations);
  EXPECT_EQ(own.status, plan.optimum.status);
  // the measured optimum of the scenario (run_scenario_test): 3.4675 s within 1 %
  EXPECT_NEAR(own.execution_time, 3.4675, 0.035);
  // W_J = 0: the bound-limited minimum time, shorter and jerkier; some joint's jerk rides
  // the jmax bound (30 rad/s^3, to the optimizer's tolerance), and no bound is exceeded
  const ParetoRow& fastest = (*rows)[0];
  EXPECT_EQ(fastest.weight_jerk, 0.0);
  EXPECT_LT(fastest.execution_time, own.execution_time);
  EXPECT_GT(fastest.jerk_integral, own.jerk_integral);
  EXPECT_NEAR(fastest.max_jerk, 30.0, 1e-3);
  EXPECT_LE(fastest.max_velocity, 1.0 + 1e-9);
}

TEST(ParetoTest, APointToPointScenarioIsAnErrorNamingIt) {
  const std::string file = source_dir() + "/scenarios/scara_p2p.yaml";
  const Scenario s = load_scenario(file).value();
  auto rows = pareto_scenario(s, {0.0});
  ASSERT_FALSE(rows);
  EXPECT_EQ(rows.error().message, s.path + ": the Pareto sweep needs a path scenario (a `path:` block)");
  EXPECT_NE(rows.error().message.find("scara_p2p.yaml"), std::string::npos) << rows.error().message;
}

TEST(ParetoTest, ABadWeightIsAnErrorNamingTheWeight) {
  const Scenario s = load_scenario(source_dir() + "/scenarios/omega_ur5.yaml").value();
  auto rows = pareto_scenario(s, {-1.0});
  ASSERT_FALSE(rows);
  EXPECT_EQ(rows.error().message,
            s.path + ": Pareto sweep, W_J = -1: weights.jerk = -1: must be non-negative and finite");
}

// one hand-made row, printed: the CSV at %.9g (solve time %.6f), the Markdown rounded per column
ParetoRow sample_row() {
  ParetoRow r;
  r.weight_time = 1;
  r.weight_jerk = 0.001;
  r.execution_time = 3.4675;
  r.jerk_integral = 123.456;
  r.max_jerk = 15.99;
  r.max_velocity = 0.875;
  r.iterations = 42;
  r.solve_time = 0.1234567;
  r.status = "XTOL_REACHED";
  return r;
}

TEST(ParetoTest, CsvIsAHeaderAndOneRowPerWeight) {
  EXPECT_EQ(pareto_csv({sample_row()}),
            "weight_time [1/s],weight_jerk [s^5/rad^2],execution_time [s],jerk_integral [rad^2/s^5],max_jerk [rad/s^3],"
            "max_velocity [rad/s],iterations,solve_time [s],status\n"
            "1,0.001,3.4675,123.456,15.99,0.875,42,0.123457,XTOL_REACHED\n");
  EXPECT_EQ(pareto_csv({}),
            "weight_time [1/s],weight_jerk [s^5/rad^2],execution_time [s],jerk_integral [rad^2/s^5],max_jerk [rad/s^3],"
            "max_velocity [rad/s],iterations,solve_time [s],status\n");
}

TEST(ParetoTest, MarkdownRoundsPerColumn) {
  const std::string md = pareto_markdown("omega_ur5", {sample_row()});
  EXPECT_EQ(md.rfind("# omega_ur5: time/jerk trade-off of the bspline5 optimum\n\n", 0), 0u) << md;
  // %.3g, %.3g, %.4f, %.5g (123.456 -> 123.46), %.4g, %.4g, the count, %.3f (0.1234567 -> 0.123)
  EXPECT_NE(md.find("\n| 1 | 0.001 | 3.4675 | 123.46 | 15.99 | 0.875 | 42 | 0.123 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("|---:|---:|---:|---:|---:|---:|---:|---:|\n"), std::string::npos);
  EXPECT_NE(md.find("W_J = 0 is the minimum time"), std::string::npos);
}

}  // namespace
}  // namespace trajsim::sim
