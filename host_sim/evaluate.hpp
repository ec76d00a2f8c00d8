// Sampling a trajectory on the scenario's grid t_k = k T / (N - 1) (docs/algorithm.md section 6):
// joint states, tip positions, tip clearances, path length.
#pragma once

#include <vector>

#include "scenario.hpp"

namespace host_sim {

struct SampledTrajectory {
  int joints = 0;
  std::vector<double> t;
  std::vector<JointVec> q, qd, qdd, qddd;
  std::vector<Vec3d> tip;
  std::vector<double> clearance;  // of the tip; +inf without obstacles
  // When a joint has a link radius: the least clearance over the link capsules (from their own
  // radii; +inf without obstacles) and the joint whose capsule it is. Empty otherwise.
  std::vector<double> link_clearance;
  std::vector<int> link_joint;
  std::vector<sidestep::ArmPose<double, kMaxJoints>> pose;  // frame origins and tip (links only)

  std::size_t size() const { return t.size(); }
};

// Samples traj at N = samples points over [0, T].
SampledTrajectory sample_trajectory(const RobotD& robot, const TrajectoryD& traj,
                                    const ObstacleSetD& obstacles, int samples);

// One piece of an executed trajectory: `traj` is the one being executed from `from` on.
struct TimedTrajectory {
  double from = 0.0;
  TrajectoryD traj;
};

// Samples a piecewise trajectory on the same grid (T of the first piece): at t_k the last piece
// with from <= t_k. pieces must be non-empty and sorted by from.
SampledTrajectory sample_piecewise(const RobotD& robot, const std::vector<TimedTrajectory>& pieces,
                                   const ObstacleSetD& obstacles, int samples);

// p = sum_{k>=1} |x_k - x_{k-1}|.
double path_length(const std::vector<Vec3d>& tip);

// Least entry of the clearance column (+inf when empty or without obstacles) and its index
// (-1 when empty).
struct LeastClearance {
  double value;
  long index;
};
LeastClearance least_clearance(const SampledTrajectory& s);
// The same over the link_clearance column (index -1 when the robot has no link capsules).
LeastClearance least_link_clearance(const SampledTrajectory& s);

// The robot's link capsules at their own radii (count() == 1 when it has none).
sidestep::ArmBodies<double, kMaxJoints> physical_capsules(const RobotD& robot);

// Per-joint max |q'|, |q''|, |q'''| over the samples.
struct Peaks {
  std::vector<double> velocity, acceleration, jerk;
};
Peaks peaks(const SampledTrajectory& s);

}  // namespace host_sim
