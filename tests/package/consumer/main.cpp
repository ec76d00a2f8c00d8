// The C++ consumer: plans one motion past a sphere and checks the version macros.
#include <cstdio>
#include <cstring>

#include <sidestep/sidestep.hpp>
#include <sidestep/version.hpp>

int main() {
  if (std::strcmp(SIDESTEP_VERSION_STRING, EXPECTED_VERSION) != 0) {
    std::printf("version %s, the package says %s\n", SIDESTEP_VERSION_STRING, EXPECTED_VERSION);
    return 1;
  }
  using Planner = sidestep::Planner<double>;
  static Planner planner;
  sidestep::PlannerSettings<double> settings;
  settings.samples = 301;
  if (planner.configure(sidestep::melfa_rv1a<double, sidestep::kMaxJoints>(), settings) !=
          sidestep::Status::ok ||
      planner.obstacles().add(sidestep::Obstacle<double>::sphere({0.1957, 0.1401, 0.5738}, 0.0561)) !=
          sidestep::Status::ok)
    return 1;
  Planner::Vector start(6), goal(6);
  start << 1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823;
  goal << -0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599;
  const sidestep::Status s = planner.plan(start, goal, 15.0);
  std::printf("consumer (C++): sidestep %s, plan %s, %d window(s)\n", SIDESTEP_VERSION_STRING,
              sidestep::to_string(s), planner.statistics().windows);
  return s == sidestep::Status::ok && planner.statistics().windows == 1 ? 0 : 1;
}
