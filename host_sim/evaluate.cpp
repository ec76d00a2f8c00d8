#include "evaluate.hpp"

#include <cmath>
#include <limits>

namespace host_sim {

namespace {

template <typename PieceAt>
SampledTrajectory sample_with(const RobotD& robot, double T, int joints, PieceAt piece_at,
                              const ObstacleSetD& obstacles, int samples) {
  SampledTrajectory out;
  out.joints = joints;
  const std::size_t n = samples > 0 ? static_cast<std::size_t>(samples) : 0;
  out.t.reserve(n);
  out.q.reserve(n);
  out.qd.reserve(n);
  out.qdd.reserve(n);
  out.qddd.reserve(n);
  out.tip.reserve(n);
  out.clearance.reserve(n);
  const double last = samples > 1 ? static_cast<double>(samples - 1) : 1.0;
  const sidestep::ArmBodies<double, kMaxJoints> capsules = physical_capsules(robot);
  TrajectoryD::State state;
  for (int k = 0; k < samples; ++k) {
    // The last sample is T exactly, so the goal is sampled as such.
    const double t = k == samples - 1 ? T : T * static_cast<double>(k) / last;
    piece_at(t).sample(t, state);
    const Vec3d x = sidestep::tip_position(robot, state.q);
    out.t.push_back(t);
    out.q.push_back(state.q);
    out.qd.push_back(state.qd);
    out.qdd.push_back(state.qdd);
    out.qddd.push_back(state.qddd);
    out.tip.push_back(x);
    out.clearance.push_back(obstacles.clearance(x));
    if (!capsules.links()) continue;
    sidestep::ArmPose<double, kMaxJoints> pose;
    sidestep::arm_pose(robot, state.q, pose);
    double least = std::numeric_limits<double>::infinity();
    int joint = -1;
    for (int b = 1; b < capsules.count(); ++b)
      for (int m = 0; m < obstacles.size(); ++m) {
        const double d = sidestep::body_distance(obstacles, m, capsules, b, pose).distance;
        if (d < least) {
          least = d;
          joint = capsules.joint_of(b);
        }
      }
    out.link_clearance.push_back(least);
    out.link_joint.push_back(joint);
    out.pose.push_back(pose);
  }
  return out;
}

}  // namespace

SampledTrajectory sample_piecewise(const RobotD& robot, const std::vector<TimedTrajectory>& pieces,
                                   const ObstacleSetD& obstacles, int samples) {
  const auto piece_at = [&](double t) -> const TrajectoryD& {
    std::size_t i = 0;
    while (i + 1 < pieces.size() && pieces[i + 1].from <= t) ++i;
    return pieces[i].traj;
  };
  return sample_with(robot, pieces.front().traj.duration(), pieces.front().traj.joints(), piece_at,
                     obstacles, samples);
}

SampledTrajectory sample_trajectory(const RobotD& robot, const TrajectoryD& traj,
                                    const ObstacleSetD& obstacles, int samples) {
  return sample_with(robot, traj.duration(), traj.joints(),
                     [&](double) -> const TrajectoryD& { return traj; }, obstacles, samples);
}

double path_length(const std::vector<Vec3d>& tip) {
  double p = 0.0;
  for (std::size_t k = 1; k < tip.size(); ++k) p += (tip[k] - tip[k - 1]).norm();
  return p;
}

namespace {
LeastClearance least_of(const std::vector<double>& c) {
  LeastClearance out{std::numeric_limits<double>::infinity(), -1};
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (out.index < 0 || c[k] < out.value) {
      out.value = c[k];
      out.index = static_cast<long>(k);
    }
  }
  return out;
}
}  // namespace

LeastClearance least_clearance(const SampledTrajectory& s) { return least_of(s.clearance); }
LeastClearance least_link_clearance(const SampledTrajectory& s) { return least_of(s.link_clearance); }

sidestep::ArmBodies<double, kMaxJoints> physical_capsules(const RobotD& robot) {
  sidestep::ArmBodies<double, kMaxJoints> b;
  // Clearance and link clearance equal: no inflation, the capsules' own radii. A robot without
  // a radius leaves the tool point alone (no_link_capsules is not an error here).
  (void)b.configure(robot, true, 0.0, 0.0);
  return b;
}

Peaks peaks(const SampledTrajectory& s) {
  const std::size_t n = s.joints > 0 ? static_cast<std::size_t>(s.joints) : 0;
  Peaks out{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
            std::vector<double>(n, 0.0)};
  for (std::size_t k = 0; k < s.size(); ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      const int i = static_cast<int>(j);
      out.velocity[j] = std::fmax(out.velocity[j], std::fabs(s.qd[k][i]));
      out.acceleration[j] = std::fmax(out.acceleration[j], std::fabs(s.qdd[k][i]));
      out.jerk[j] = std::fmax(out.jerk[j], std::fabs(s.qddd[k][i]));
    }
  }
  return out;
}

}  // namespace host_sim
