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

// Placement keeps its scan's figures in this many blocks of consecutive samples (windows.hpp),
// and the planner's last check re-scans only the blocks a window changed. The scan below skips
// distances from one sample to the next; it starts afresh at the last sample of every block,
// the sample a re-scan of the next block starts from, so that a block scanned on its own sees
// the figures a scan of the whole grid sees, to the bit.
inline constexpr int kScanBlocks = 32;
inline int scan_block_size(int samples) {
  const int size = (samples + kScanBlocks - 1) / kScanBlocks;
  return size < 1 ? 1 : size;
}

template <typename Scalar>
struct GridPoint {
  int k = 0;                                // sample index
  Scalar t = Scalar(0);                     // t_k
  Vec3<Scalar> x = Vec3<Scalar>::Zero();    // tip point
  Scalar clearance = Scalar(0);             // least over the bodies (ArmBodies) at t_k: exact
                                            // where it decides anything (see scan_grid), else
                                            // a lower bound (with exact ellipsoids above twice
                                            // the target, arm_clearance; a skipped distance)
  bool within_limits = true;                // q, q', q'' at t_k keep the joint's limits
  // The interval [t_{k-1}, t_k]; none at sample 0.
  bool has_interval = false;
  Scalar segment = Scalar(0);               // |x_k - x_{k-1}|
  Scalar previous_clearance = Scalar(0);    // at t_{k-1}
  Scalar certified = Scalar(0);             // <= the clearance at every instant of the interval
  Scalar observed = Scalar(0);              // >= its least clearance: the least the certificate
                                            // evaluated (the ends, and halving points), where
                                            // the ends are exact (below the skip floor)
};

// The poses a scan works in (about 1.3 KB for double and 7 joints): the two ends of its
// interval and the certificate's halving (the certifier of the scan is built on `certificate`);
// and the sample's configuration and figures, which would otherwise sit in the scan's frame
// under every halving. The caller keeps them: plan()'s stack holds none (Planner keeps one
// inside itself).
template <typename Scalar, int MaxJoints>
struct ScanWorkspace {
  ArmPose<Scalar, MaxJoints> ends[2];
  CertificateWorkspace<Scalar, MaxJoints> certificate;
  JointVector<Scalar, MaxJoints> q;
  GridPoint<Scalar> point;  // what the scan hands its visitor
  JointRotor<Scalar, MaxJoints> rotor;  // the joints' sin/cos, sample to sample
};

namespace detail {
// q(t) into q, and whether q' and q'' keep the robot's rate limits. Out of line: its
// JointState would otherwise sit in the scan's frame, under the FK on plan()'s deepest chain.
template <typename Scalar, int MaxJoints, int MaxWindows>
SIDESTEP_NOINLINE bool position_within_rate_limits(
    const Robot<Scalar, MaxJoints>& robot, const Trajectory<Scalar, MaxJoints, MaxWindows>& traj,
    Scalar t, JointVector<Scalar, MaxJoints>& q) {
  JointState<Scalar, MaxJoints> state;
  traj.sample(t, state);
  q = state.q;
  return robot.within_rate_limits(state.qd, state.qdd);
}
}  // namespace detail

// Visits samples [k0, k1) of traj in order; the interval ending at k0 is included when k0 > 0
// (sample k0 - 1 is evaluated again for it). visit(const GridPoint&) folds each one. ws: the
// scan's poses; certifier is built on ws.certificate (or on another workspace).
//
// The FK runs at every sample (the path length needs every tip), the distances need not. The
// clearance at the previous sample less how far any body point moved since (body_displacement)
// is a lower bound on the clearance here; where it is at least the least clearance evaluated
// so far in the block and at least the certifier's skip floor, it stands in for the clearance
// and the distances are not computed. So every figure that decides anything comes out as an
// exact evaluation would give it: the least clearance of each block is evaluated, never
// skipped (a skipped sample's bound is above it); a hazard or a check against a or the target
// sees the same side (a bound above the floor is above both); and an interval with a skipped
// end passes the certificate's first-order test as it would with the exact clearance (the
// floor leaves room for its drift term), only its certified figure can be lower, and never
// below the target. It is on only where it can pay (skip_pays: several obstacles, or an exact
// ellipsoid); then the distances to obstacles far from the arm are mostly skipped.
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles, typename Visit>
void scan_grid(const Robot<Scalar, MaxJoints>& robot,
               const ObstacleSet<Scalar, MaxObstacles>& obstacles,
               const ArmBodies<Scalar, MaxJoints>& bodies,
               const Trajectory<Scalar, MaxJoints, MaxWindows>& traj,
               const TrajectoryCertifier<Scalar, MaxJoints, MaxWindows, MaxObstacles>& certifier,
               const SampleGrid<Scalar>& grid, int k0, int k1,
               ScanWorkspace<Scalar, MaxJoints>& ws, Visit&& visit) {
  GridPoint<Scalar>& p = ws.point;
  p = GridPoint<Scalar>();
  // Exact ellipsoids: exact below twice the clearance, a lower bound above (arm_clearance).
  const Scalar exact_below = Scalar(2) * certifier.target();
  // The skip starts afresh at every block's last sample (see kScanBlocks).
  const int block = scan_block_size(grid.samples);
  const Scalar dt = grid.step();
  const bool skipping = skip_pays(obstacles, bodies);
  Scalar block_least = std::numeric_limits<Scalar>::infinity();  // evaluated, in this block
  Scalar speed_next = Scalar(-1);  // the certifier's speed over [t_k, t_k+1] (< 0: not known)
  // The poses of the interval's two ends (the certificate needs both).
  ArmPose<Scalar, MaxJoints>* poses = ws.ends;
  int now = 0;
  // The rotor, too, starts afresh at every block's last sample (and here), so that a block
  // scanned on its own computes every pose as the whole scan does.
  JointRotor<Scalar, MaxJoints>& rotor = ws.rotor;
  rotor.reset();
  if (k0 > 0) {
    p.k = k0 - 1;
    p.t = grid.time(k0 - 1);
    body_pose(robot, bodies, traj.position(p.t), poses[now], rotor);
    p.x = poses[now].tip();
    p.clearance = arm_clearance(obstacles, bodies, poses[now], exact_below).distance;
  }
  const bool rates = robot.rate_limited();
  for (int k = k0; k < k1; ++k) {
    const Scalar t = grid.time(k);
    // With rate limits, sample() gives q with q' and q'' (the same q as position()).
    bool within = true;
    JointVector<Scalar, MaxJoints>& q = ws.q;
    if (rates) {
      within = detail::position_within_rate_limits(robot, traj, t, q);
    } else {
      traj.position(t, q);
    }
    const int next = 1 - now;
    if ((k + 1) % block == 0) rotor.reset();
    body_pose(robot, bodies, q, poses[next], rotor);
    const Vec3<Scalar>& x = poses[next].tip();
    Scalar c;
    if (!skipping) {
      c = arm_clearance(obstacles, bodies, poses[next], exact_below).distance;
    } else {
      if (k % block == 0) block_least = std::numeric_limits<Scalar>::infinity();
      c = -std::numeric_limits<Scalar>::infinity();
      Scalar skip_above = block_least;
      // A block's last sample is where a re-scan of the next block starts: always evaluated.
      // Both intervals of any other sample lie in its block, so the floor depends on nothing
      // outside it.
      if (k > 0 && (k + 1) % block != 0 && p.clearance >= skip_above) {
        const Scalar v0 = speed_next >= Scalar(0) ? speed_next : certifier.speed(p.t, t);
        speed_next = certifier.speed(t, grid.time(k + 1));
        const Scalar floor = certifier.target() + (v0 > speed_next ? v0 : speed_next) * dt;
        if (floor > skip_above) skip_above = floor;
        c = clearance_from_previous(bodies, poses[now], poses[next], p.clearance, skip_above);
      } else {
        speed_next = Scalar(-1);
      }
      if (!(c >= skip_above)) {
        c = arm_clearance(obstacles, bodies, poses[next], exact_below).distance;
        if (c < block_least) block_least = c;
      }
    }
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
