// Two whole plans for valgrind's memcheck (ctest memcheck_plans): paper_like (6 joints, Craig DH)
// and a 7-joint Panda plan (modified DH), each then sampled over its whole duration. Exit 0 only
// when both plans are ok; memcheck fails the test on any invalid read or write, any use of an
// uninitialised value and any leak.
#include <cstdio>

#include "paper_like_fixture.hpp"
#include "sidestep/sidestep.hpp"

namespace {

using PlannerD = sidestep::Planner<double>;
using Vec = PlannerD::Vector;

int plan_and_sample(const char* name, const PlannerD::RobotType& robot, const Vec& start,
                    const Vec& goal, const sidestep::Obstacle<double>& obstacle) {
  static PlannerD planner;  // static: the planner's footprint is not a stack frame
  if (planner.configure(robot, sidestep::PlannerSettings<double>{}) != sidestep::Status::ok) return 1;
  planner.obstacles().clear();
  if (planner.obstacles().add(obstacle) != sidestep::Status::ok) return 1;
  const sidestep::Status st = planner.plan(start, goal, 15.0);
  double sum = 0.0;
  for (int i = 0; i <= 15000; ++i) sum += planner.trajectory().sample(i * 1e-3).q.sum();
  std::printf("%s: %s, %d windows, length %.6f m, clearance %.6f m (checksum %.6f)\n", name,
              sidestep::to_string(st), planner.statistics().windows,
              planner.statistics().optimised_length, planner.statistics().min_clearance, sum);
  return st == sidestep::Status::ok && planner.statistics().windows > 0 ? 0 : 1;
}

}  // namespace

int main() {
  const sidestep::fixture::PaperLike paper;
  int failures = plan_and_sample("paper_like", sidestep::melfa_rv1a<double, sidestep::kMaxJoints>(),
                                 paper.start, paper.goal, paper.sphere());
  Vec s7(7), g7(7);  // host_sim/scenarios/panda_sphere.json
  s7 << 1.7263, -0.483, -0.2344, -1.1529, -0.2839, 0.9251, 0.3808;
  g7 << 1.6555, 0.6192, -0.9834, -2.0324, 0.9634, 2.0453, -1.1923;
  failures += plan_and_sample("panda_sphere", sidestep::panda<double, sidestep::kMaxJoints>(), s7, g7,
                              sidestep::Obstacle<double>::sphere({0.2869, 0.4453, 0.4487}, 0.04));
  return failures == 0 ? 0 : 1;
}
