// The scan of a trajectory on the N-sample grid (docs/algorithm.md sections 6, 7 and 11).
//
// At each sample: the tip point, the least clearance of the arm's bodies (the tip, and with link
// collisions the link capsules) and the joint-limit check (position, and velocity
// and acceleration when the robot has rate limits); for the interval that
// ends there: its segment length and its certified clearance (certificate.hpp). Window placement,
// the planner's last check and measure() all read the motion through this one loop and fold
// what each needs, so the three agree sample for sample on the same trajectory.
#pragma once

#include <limits>
#include <utility>

#include "sidestep/arm_bodies.hpp"
#include "sidestep/certificate.hpp"
#include "sidestep/kinematics.hpp"
#include "sidestep/obstacles.hpp"
#include "sidestep/sample_grid.hpp"
#include "sidestep/trajectory.hpp"

namespace sidestep {

template <typename Scalar>
struct GridPoint {
  int k = 0;                                // sample index
  Scalar t = Scalar(0);                     // t_k
  Vec3<Scalar> x = Vec3<Scalar>::Zero();    // tip point
  Scalar clearance = Scalar(0);             // least over the bodies (ArmBodies) at t_k; with
                                            // exact ellipsoids a lower bound where above 2 a
  bool within_limits = true;                // q, q', q'' at t_k keep the joint's limits
  // The interval [t_{k-1}, t_k]; none at sample 0.
  bool has_interval = false;
  Scalar segment = Scalar(0);               // |x_k - x_{k-1}|
  Scalar previous_clearance = Scalar(0);    // at t_{k-1}
  Scalar certified = Scalar(0);             // <= the clearance at every instant of the interval
  Scalar observed = Scalar(0);              // >= its least clearance: the least the certificate
                                            // evaluated (the ends, and halving points)
};

namespace detail {
// q(t), and in within whether q' and q'' keep the robot's rate limits. Out of line: its
// JointState would otherwise sit in the scan's frame, under the FK on plan()'s deepest chain.
template <typename Scalar, int MaxJoints, int MaxWindows>
SIDESTEP_NOINLINE JointVector<Scalar, MaxJoints> position_within_rate_limits(
    const Robot<Scalar, MaxJoints>& robot, const Trajectory<Scalar, MaxJoints, MaxWindows>& traj,
    Scalar t, bool& within) {
  JointState<Scalar, MaxJoints> state;
  traj.sample(t, state);
  within = robot.within_rate_limits(state.qd, state.qdd);
  return state.q;
}
}  // namespace detail

// Visits samples [k0, k1) of traj in order; the interval ending at k0 is included when k0 > 0
// (sample k0 - 1 is evaluated again for it). visit(const GridPoint&) folds each one.
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles, typename Visit>
void scan_grid(const Robot<Scalar, MaxJoints>& robot,
               const ObstacleSet<Scalar, MaxObstacles>& obstacles,
               const ArmBodies<Scalar, MaxJoints>& bodies,
               const Trajectory<Scalar, MaxJoints, MaxWindows>& traj,
               const TrajectoryCertifier<Scalar, MaxJoints, MaxWindows, MaxObstacles>& certifier,
               const SampleGrid<Scalar>& grid, int k0, int k1, Visit&& visit) {
  GridPoint<Scalar> p;
  // Exact ellipsoids: exact below twice the clearance, a lower bound above (arm_clearance).
  const Scalar exact_below = Scalar(2) * certifier.target();
  // The poses of the interval's two ends (the certificate needs both).
  ArmPose<Scalar, MaxJoints> poses[2];
  int now = 0;
  if (k0 > 0) {
    p.k = k0 - 1;
    p.t = grid.time(k0 - 1);
    body_pose(robot, bodies, traj.position(p.t), poses[now]);
    p.x = poses[now].tip();
    p.clearance = arm_clearance(obstacles, bodies, poses[now], exact_below).distance;
  }
  const bool rates = robot.rate_limited();
  for (int k = k0; k < k1; ++k) {
    const Scalar t = grid.time(k);
    // With rate limits, sample() gives q with q' and q'' (the same q as position()).
    bool within = true;
    const JointVector<Scalar, MaxJoints> q =
        rates ? detail::position_within_rate_limits(robot, traj, t, within) : traj.position(t);
    const int next = 1 - now;
    body_pose(robot, bodies, q, poses[next]);
    const Vec3<Scalar>& x = poses[next].tip();
    const Scalar c = arm_clearance(obstacles, bodies, poses[next], exact_below).distance;
    p.has_interval = k > 0;
    if (p.has_interval) {
      p.segment = (x - p.x).norm();
      p.previous_clearance = p.clearance;
      p.observed = std::numeric_limits<Scalar>::infinity();
      p.certified = certifier.interval(p.t, poses[now], p.clearance, t, poses[next], c, p.observed);
    }
    now = next;
    p.k = k;
    p.t = t;
    p.x = x;
    p.clearance = c;
    p.within_limits = within && robot.within_limits(q);
    visit(std::as_const(p));
  }
}

}  // namespace sidestep
