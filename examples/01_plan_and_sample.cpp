// 01: plan the paper-like motion past one sphere, then sample it as a 1 kHz servo loop would.
#include <cstdio>

#include "sidestep/sidestep.hpp"

int main() {
  using Planner = sidestep::Planner<double>;
  Planner planner;
  if (planner.configure(sidestep::melfa_rv1a<double, sidestep::kMaxJoints>(), {}) !=
      sidestep::Status::ok)
    return 1;
  if (planner.obstacles().add(sidestep::Obstacle<double>::sphere({0.1957, 0.1401, 0.5738}, 0.0561)) !=
      sidestep::Status::ok)
    return 1;
  Planner::Vector start(6), goal(6);
  start << 1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823;
  goal << -0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599;
  const sidestep::Status status = planner.plan(start, goal, 15.0);
  const auto& stats = planner.statistics();
  std::printf("status %s, %d window(s), path %.4f m (pre-designed %.4f m), least clearance %.4f m\n",
              sidestep::to_string(status), stats.windows, stats.optimised_length,
              stats.predesigned_length, stats.min_clearance);
  if (status != sidestep::Status::ok) return 1;
  double peak_acc = 0;
  for (int tick = 0; tick <= 15000; ++tick) {  // 1 kHz over the whole motion
    const auto s = planner.trajectory().sample(1e-3 * tick);
    peak_acc = std::max(peak_acc, s.qdd.cwiseAbs().maxCoeff());
  }
  std::printf("peak joint acceleration %.4f rad/s^2\n", peak_acc);
  return 0;
}
