// The recorded scenarios with a reference block (host_sim/scenarios/, docs/scenario-format.md
// section 9) against the figures of their independent reference solver: same windows, same
// pre-designed length, and an optimised path within 1 % of reference.optimised (or shorter),
// feasible at every sample.
#include <gtest/gtest.h>

#include <string>

#include "scenario.hpp"
#include "sidestep/sidestep.hpp"

namespace {

using sidestep::Status;

class SharedScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(SharedScenario, ReproducesTheReferenceFigures) {
  const std::string path = std::string(HOST_SIM_SCENARIO_DIR) + "/" + GetParam() + ".json";
  const host_sim::LoadResult loaded = host_sim::load_scenario(path);
  ASSERT_TRUE(loaded.ok) << loaded.error;
  const host_sim::Scenario& s = loaded.scenario;
  ASSERT_TRUE(s.has_reference());
  const sidestep::PlannerSettings<double> settings = host_sim::planner_settings(s);
  sidestep::Planner<double> planner;
  ASSERT_EQ(planner.configure(s.robot.robot, settings), Status::ok);
  for (const auto& o : s.obstacles) ASSERT_EQ(planner.obstacles().add(o), Status::ok);
  ASSERT_EQ(planner.plan(s.motion.start, s.motion.goal, s.motion.duration), Status::ok);

  const auto& ref = s.reference;
  const auto& st = planner.statistics();
  EXPECT_NEAR(st.predesigned_length, ref.at("predesigned").get<double>(), 1e-6);
  const auto& windows = ref.at("windows");
  ASSERT_EQ(planner.trajectory().window_count(), static_cast<int>(windows.size()));
  for (int w = 0; w < planner.trajectory().window_count(); ++w) {
    const auto& rw = windows.at(static_cast<std::size_t>(w));
    EXPECT_NEAR(planner.trajectory().window(w).start, rw.at("start").get<double>(), 1e-3);
    EXPECT_NEAR(planner.trajectory().window(w).duration, rw.at("duration").get<double>(), 1e-3);
  }
  const double reference = ref.at("optimised").get<double>();
  EXPECT_LE(st.optimised_length, reference * 1.01) << "reference " << reference;
  EXPECT_GE(st.min_clearance, s.avoidance.clearance);
  EXPECT_TRUE(planner.feasible());
  std::printf("%s: optimised %.6f, reference %.6f, gap %+.4f %%\n", GetParam(), st.optimised_length,
              reference, 100.0 * (st.optimised_length - reference) / reference);
}

INSTANTIATE_TEST_SUITE_P(Shared, SharedScenario,
                         ::testing::Values("paper_like", "sample_ellipsoid_9004_0",
                                           "sample_panda_9002_0", "sample_rv1a2_9003_0",
                                           "sample_ur5e_9001_0"));

}  // namespace
