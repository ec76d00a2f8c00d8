// 02: a goal given as a tool pose and drive limits instead of a duration. The inverse kinematics
// turns the pose into joint angles (within the joint limits, from the start posture); the
// planner then chooses the shortest duration whose avoiding motion keeps every joint within
// 0.5 rad/s and 0.2 rad/s^2.
#include <cstdio>

#include "sidestep/sidestep.hpp"

int main() {
  using Planner = sidestep::Planner<double>;
  using sidestep::Status;
  // The RV-1A with the same drive limits on every joint.
  const sidestep::Robot<double, sidestep::kMaxJoints> arm =
      sidestep::melfa_rv1a<double, sidestep::kMaxJoints>();
  sidestep::DhJoint<double> rows[sidestep::kMaxJoints];
  for (int j = 0; j < arm.joints(); ++j) {
    rows[j] = arm.joint(j);
    rows[j].max_velocity = 0.5;
    rows[j].max_acceleration = 0.2;
  }
  sidestep::Robot<double, sidestep::kMaxJoints> robot;
  if (robot.configure(arm.convention(), rows, arm.joints(), arm.tool()) != Status::ok) return 1;

  Planner::Vector start(6), goal(6);
  start << 1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823;
  sidestep::IkTarget<double> target;  // tool point and last-frame orientation (rpy)
  target.position = {0.146314, -0.10741, 0.598026};
  target.has_orientation = true;
  target.orientation = sidestep::rotation_from_rpy<double>({-1.972799, 1.237351, -2.808217});
  const sidestep::IkResult<double> ik =
      sidestep::inverse_kinematics(robot, target, start, sidestep::IkSettings<double>{}, goal);
  std::printf("inverse kinematics: %s after %d iterations, error %.2e m\n",
              sidestep::to_string(ik.status), ik.iterations, ik.position_error);
  if (ik.status != Status::ok) return 1;

  Planner planner;
  if (planner.configure(robot, {}) != Status::ok) return 1;
  if (planner.obstacles().add(sidestep::Obstacle<double>::sphere({0.1957, 0.1401, 0.5738}, 0.0561)) !=
      Status::ok)
    return 1;
  const Status status = planner.plan(start, goal);  // no duration: chosen from the limits
  const sidestep::DurationChoice<double>& d = planner.duration_choice();
  std::printf("status %s: T = %.3f s (the motion without avoidance needs %.3f s; joint %d's %s "
              "binds there), %d plans, path %.4f m\n",
              sidestep::to_string(status), d.duration, d.unavoided.duration, d.unavoided.joint + 1,
              sidestep::to_string(d.unavoided.limit), d.plans, planner.statistics().optimised_length);
  return status == Status::ok ? 0 : 1;
}
