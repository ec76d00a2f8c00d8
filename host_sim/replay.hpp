// Replay of recorded detections (docs/scenario-format.md section 7): the simulated control loop
// that hands each obstacle to the planner when it is detected and replans.
#pragma once

#include <optional>
#include <vector>

#include "evaluate.hpp"
#include "report.hpp"
#include "run.hpp"
#include "scenario.hpp"
#include "sidestep/planner.hpp"

namespace host_sim {

using PlannerD = sidestep::Planner<double>;

// Largest |old - new| of q, q', q'' accepted at a replan's switch (check replay.c2).
constexpr double kC2Tolerance = 1e-9;

// The simulated control loop of a replay: ticks t = i / rate_hz over [0, T]; each tick samples
// the trajectory being executed, then hands the obstacles detected by t to the planner and
// replans with new windows at or after t + budget.plan_us. A replan that does not succeed leaves
// the robot on the old trajectory (and the planner without the obstacles of that detection). pieces gets one
// entry per successful replan; run_status the first status that is not ok. Empty when the
// planner rejects an obstacle.
std::optional<Replay> replay_loop(const Scenario& s, sidestep::EllipsoidModel model,
                                  PlannerD& planner, sidestep::Status plan_status,
                                  std::vector<TimedTrajectory>& pieces,
                                  sidestep::Status& run_status, double& slowest_replan_us,
                                  const PlanClock& clock);

// What the robot did about each detection that was not avoided: the least clearance of the
// executed path to its obstacles, and when.
void add_missed_clearances(const Scenario& s, sidestep::EllipsoidModel model,
                           const SampledTrajectory& executed, Replay& replay);

}  // namespace host_sim
