// Clearance between the samples (docs/algorithm.md section 11): a rigorous lower bound on the
// clearance of the tip (and, with link collisions, of every link capsule) over every instant of a sample interval, from the clearances at its two ends
// and analytic bounds on how fast the tip can move and turn in between.
//
// For one obstacle m with centre c and (model) radius R, d(t) = |x(t) - c| - R is smooth while
// x != c, with
//     |d''| <= |x''| + |x'|^2 / |x - c|.
// For an exact ellipsoid d is the distance to a convex set: outside it, d is 1-Lipschitz and its
// Hessian has eigenvalues in [0, 1 / d] (the level set at distance d is the set's outer parallel
// surface, whose curvatures k / (1 + d k) are below 1 / d), so |d''| <= |x''| + |x'|^2 / d.
// If |d''| <= M on [t0, t1] (dt = t1 - t0), then d lies above the chord through its ends less
// M (t - t0)(t1 - t) / 2, so
//     d(t) >= min(d(t0), d(t1)) - M dt^2 / 8        for every t in [t0, t1],
// and the clearance min_m d_m obeys the same bound obstacle by obstacle.
//
// The tip bounds come from the joints'. For revolute joints the tip's lever arm about joint j
// is at most reach_j, the summed lengths of the links after it plus the tool offset, and
// |d^2 x / dq_i dq_j| <= reach_max(i, j) (the later joint's, the smaller), so
//     |x'|  <= sum_j reach_j |q'_j|
//     |x''| <= sum_j reach_j |q''_j| + sum_i sum_j reach_max(i,j) |q'_i| |q'_j|.
// The joints' bounds over [t0, t1] are analytic: D_j S'(tau) / T is unimodal in tau, its
// second derivative has known extrema, and a window's bump adds |A_j| (4 / T_w) max|B'| to the
// speed and |A_j| (4 / T_w)^2 max|B''| to the acceleration, both maxima over the interval's
// phases (|B'| = 1 - cos(pi u), |B''| = pi |sin(pi u)| on the rise and the fall alike).
// Over [t0, t1] the tip stays within |x'|max dt / 2 of one of the two ends, which bounds
// |x - c| from below.
//
// Those bounds hold over every configuration, so they are loose: on paper_like at N = 401 the
// curvature bound M was 10 to 60 times the true |d''| near the shell. Where an interval is halved,
// the tip's exact speed and acceleration at its two ends (tip_motion) tighten them, because the
// loose bounds of the next derivative limit how far either can move from its value at the nearer
// end:
//     |x'(t)|  <= (|x'(t0)|  + |x'(t1)|  + |x''|max dt) / 2,
//     |x''(t)| <= (|x''(t0)| + |x''(t1)| + |x'''|max dt) / 2,
// with |x'''| <= sum_j reach_j |q'''_j| + 3 sum_ij reach_max(i,j) |q''_i| |q'_j|
//              + sum_ijk reach_max(i,j,k) |q'_i| |q'_j| |q'_k| (a third derivative of the tip in
// the joints is at most the latest joint's lever arm, as the second is). The extra term shrinks
// with dt, so the halving's finest pieces see nearly the true curvature. A link capsule's bounds
// come the same way from its two axis ends, the frame origins it runs between (arm_motion): every
// axis point moves as a convex combination of them, so the larger end's figures bound it.
//
// Bounded work: O(joints x (windows + 1) + obstacles) per interval, no allocation; where the
// bound alone cannot certify an interval it is halved (certify_interval), a fixed number of
// levels at most.
#pragma once

#include <cmath>
#include <limits>

#include "sidestep/arm_bodies.hpp"
#include "sidestep/kinematics.hpp"
#include "sidestep/obstacles.hpp"
#include "sidestep/robot.hpp"
#include "sidestep/trajectory.hpp"

namespace sidestep {

// The lever arm of each joint: an upper bound on the distance from a point on its axis to the
// tool point, over every configuration.
template <typename Scalar, int MaxJoints>
JointVector<Scalar, MaxJoints> joint_reach(const Robot<Scalar, MaxJoints>& robot) {
  const int n = robot.joints();
  JointVector<Scalar, MaxJoints> reach(n);
  // Link k (as stored in joint k) moves the frame by a along one axis and d along a
  // perpendicular one: sqrt(a^2 + d^2). Modified DH: joint i's axis passes through frame i's
  // origin, after link i; standard DH: through frame i-1's origin, before link i.
  Scalar sum = robot.tool().norm();
  for (int k = n - 1; k >= 0; --k) {
    const Scalar link = std::sqrt(robot.joint(k).a * robot.joint(k).a +
                                  robot.joint(k).d * robot.joint(k).d);
    if (robot.convention() == DhConvention::standard) sum += link;
    reach[k] = sum;
    if (robot.convention() == DhConvention::modified) sum += link;
  }
  return reach;
}

namespace detail {

// max of S'(tau) = 30 tau^2 (1 - tau)^2 over [a, b] within [0, 1]: unimodal, peak at 1/2.
template <typename Scalar>
Scalar max_profile_d1(Scalar a, Scalar b) {
  const Scalar m = a > Scalar(0.5) ? a : (b < Scalar(0.5) ? b : Scalar(0.5));
  return profile345(m).d1;
}

// max of |S''(tau)| = |60 tau (1 - tau)(1 - 2 tau)| over [a, b]: at an end or at an extremum
// tau = 1/2 -+ sqrt(3)/6.
template <typename Scalar>
Scalar max_profile_d2(Scalar a, Scalar b) {
  Scalar m = std::abs(profile345(a).d2);
  const Scalar e = std::abs(profile345(b).d2);
  if (e > m) m = e;
  const Scalar r = Scalar(0.28867513459481287);  // sqrt(3) / 6
  for (const Scalar c : {Scalar(0.5) - r, Scalar(0.5) + r})
    if (c > a && c < b) {
      const Scalar v = std::abs(profile345(c).d2);
      if (v > m) m = v;
    }
  return m;
}

// max of |S'''(tau)| = |60 - 360 tau + 360 tau^2| over [a, b]: at an end or at tau = 1/2 (-30).
template <typename Scalar>
Scalar max_profile_d3(Scalar a, Scalar b) {
  const auto d3 = [](Scalar t) { return std::abs(Scalar(60) - Scalar(360) * t * (Scalar(1) - t)); };
  Scalar m = d3(a) > d3(b) ? d3(a) : d3(b);
  if (a < Scalar(0.5) && b > Scalar(0.5) && Scalar(30) > m) m = Scalar(30);
  return m;
}

// max of |B'(u)| = 1 - cos(pi u) and of |B''(u)| = pi |sin(pi u)| over [u0, u1] within [0, 4]
// (the same expressions on the rise and the fall): at an end, or 2 at an odd u, pi at a
// half-integer u inside the interval.
template <typename Scalar>
void max_bump_derivatives(Scalar u0, Scalar u1, Scalar& d1, Scalar& d2) {
  const Scalar pi = Scalar(3.14159265358979323846);
  u0 = u0 < Scalar(0) ? Scalar(0) : u0;
  u1 = u1 > Scalar(4) ? Scalar(4) : u1;
  Scalar s0, c0, s1, c1;
  sincos(pi * u0, s0, c0);
  sincos(pi * u1, s1, c1);
  d1 = Scalar(1) - (c0 < c1 ? c0 : c1);
  d2 = pi * (std::abs(s0) > std::abs(s1) ? std::abs(s0) : std::abs(s1));
  // An extremum inside: the floor of the scaled end differs from the start's.
  if (std::floor((u0 - Scalar(1)) / Scalar(2)) != std::floor((u1 - Scalar(1)) / Scalar(2))) d1 = Scalar(2);
  if (std::floor(u0 - Scalar(0.5)) != std::floor(u1 - Scalar(0.5))) d2 = pi;
}

}  // namespace detail

// Bounds on the tip's speed and acceleration over [t0, t1] of a trajectory.
template <typename Scalar>
struct TipBounds {
  Scalar speed = Scalar(0);         // >= |x'(t)|
  Scalar acceleration = Scalar(0);  // >= |x''(t)|
  Scalar jerk = Scalar(0);          // >= |x'''(t)|
};

template <typename Scalar, int MaxJoints, int MaxWindows>
TipBounds<Scalar> tip_bounds(const Trajectory<Scalar, MaxJoints, MaxWindows>& traj,
                             const JointVector<Scalar, MaxJoints>& reach, Scalar t0, Scalar t1) {
  const int n = traj.joints();
  const Scalar T = traj.duration();
  Scalar a = t0 / T, b = t1 / T;
  a = a < Scalar(0) ? Scalar(0) : (a > Scalar(1) ? Scalar(1) : a);
  b = b < Scalar(0) ? Scalar(0) : (b > Scalar(1) ? Scalar(1) : b);
  const Scalar s1 = detail::max_profile_d1(a, b) / T;
  const Scalar s2 = detail::max_profile_d2(a, b) / (T * T);
  const Scalar s3 = detail::max_profile_d3(a, b) / (T * T * T);
  const Scalar pi2 = Scalar(9.8696044010893586);  // max |B'''| = pi^2 |cos(pi u)|
  TipBounds<Scalar> out;
  // Each window's bump: the largest |B'| and |B''| over the interval's phases.
  Scalar bump_d1[static_cast<std::size_t>(MaxWindows)], bump_d2[static_cast<std::size_t>(MaxWindows)];
  for (int w = 0; w < traj.window_count(); ++w) {
    const Window<Scalar, MaxJoints>& win = traj.window(w);
    bump_d1[w] = bump_d2[w] = Scalar(0);
    if (t1 <= win.start || t0 >= win.end()) continue;
    detail::max_bump_derivatives(win.phase(t0), win.phase(t1), bump_d1[w], bump_d2[w]);
  }
  Scalar before = Scalar(0);        // sum of the speed bounds of the joints before j
  Scalar before_acc = Scalar(0);    // ... and of their acceleration bounds
  for (int j = 0; j < n; ++j) {
    const Scalar dj = std::abs(traj.delta()[j]);
    Scalar v = dj * s1, acc = dj * s2, jk = dj * s3;
    for (int w = 0; w < traj.window_count(); ++w) {
      const Window<Scalar, MaxJoints>& win = traj.window(w);
      if (t1 <= win.start || t0 >= win.end()) continue;  // B and its derivatives vanish there
      const Scalar rate = Scalar(4) / win.duration;
      const Scalar amp = std::abs(win.amplitude[j]);
      v += bump_d1[w] * amp * rate;
      acc += bump_d2[w] * amp * rate * rate;
      jk += pi2 * amp * rate * rate * rate;
    }
    out.speed += reach[j] * v;
    // The terms whose latest joint is j carry reach_j (reach decreases along the chain, but the
    // bound takes the later joint's either way): pairs sum_{max(i,k) = j} |q'_i| |q'_k| =
    // V_j^2 - V_{j-1}^2, triples V_j^3 - V_{j-1}^3 (V_j: the speed bounds summed up to j), mixed
    // pairs |q''_j| V_j + |q'_j| (the acceleration bounds before j).
    const Scalar upto = before + v;
    out.acceleration += reach[j] * (acc + v * (v + Scalar(2) * before));
    out.jerk += reach[j] * (jk + Scalar(3) * (acc * upto + before_acc * v) +
                            (upto * upto * upto - before * before * before));
    before = upto;
    before_acc += acc;
  }
  return out;
}

// A point's exact speed |x'| and acceleration |x''| at one instant.
template <typename Scalar>
struct PointMotion {
  Scalar speed = Scalar(0);
  Scalar acceleration = Scalar(0);
};

namespace detail {
// Point P carried by the joints before `joints`, with the chain's frames and the trajectory's
// state at one instant: P' = sum_j q'_j l_j with l_j = z_j x (P - p_j) (p_j a point on axis j),
// and P'' = sum_j q''_j l_j + sum_ij q'_i q'_j d^2 P / dq_i dq_j, where d^2 P / dq_i dq_j =
// z_i x l_j for i <= j: so P'' = sum_j (q''_j l_j + q'_j (2 w_j + q'_j z_j) x l_j), with
// w_j = sum_{i<j} q'_i z_i.
template <typename Scalar, int MaxJoints>
PointMotion<Scalar> point_motion(const Frames<Scalar, MaxJoints>& frames,
                               const JointState<Scalar, MaxJoints>& state, const Vec3<Scalar>& P,
                               int joints) {
  Vec3<Scalar> v = Vec3<Scalar>::Zero(), a = Vec3<Scalar>::Zero(), w = Vec3<Scalar>::Zero();
  for (int j = 0; j < joints; ++j) {
    const Vec3<Scalar>& z = frames.axis[j];
    const Vec3<Scalar> lever = z.cross(P - frames.axis_point[j]);
    const Scalar qd = state.qd[j];
    v += qd * lever;
    a += state.qdd[j] * lever + qd * (Scalar(2) * w + qd * z).cross(lever);
    w += qd * z;
  }
  PointMotion<Scalar> out;
  out.speed = v.norm();
  out.acceleration = a.norm();
  return out;
}
}  // namespace detail

// The tip's at time t, with the trajectory's state and the chain's frames written into the
// caller's (the scans' workspace).
template <typename Scalar, int MaxJoints, int MaxWindows>
PointMotion<Scalar> tip_motion(const Robot<Scalar, MaxJoints>& robot,
                             const Trajectory<Scalar, MaxJoints, MaxWindows>& traj, Scalar t,
                             JointState<Scalar, MaxJoints>& state, Frames<Scalar, MaxJoints>& frames) {
  traj.sample(t, state);
  chain_points(robot, state.q, frames);
  return detail::point_motion(frames, state, frames.tip, robot.joints());
}

// The exact motion of every point of the arm's pose (ArmPose numbering: the base, the frame
// origins, the tip) that the bodies read: the tip's alone without link capsules.
template <typename Scalar, int MaxJoints>
struct ArmMotion {
  PointMotion<Scalar> point[static_cast<std::size_t>(ArmPose<Scalar, MaxJoints>::kPoints)];
};

// Frame origin k (k = 1 .. joints) is placed by the joints before k (joint k - 1's axis passes
// through it under modified DH, where its term vanishes); the tip by all of them.
template <typename Scalar, int MaxJoints, int MaxWindows>
void arm_motion(const Robot<Scalar, MaxJoints>& robot, const ArmBodies<Scalar, MaxJoints>& bodies,
                const Trajectory<Scalar, MaxJoints, MaxWindows>& traj, Scalar t,
                JointState<Scalar, MaxJoints>& state, Frames<Scalar, MaxJoints>& frames,
                ArmMotion<Scalar, MaxJoints>& out) {
  const int n = robot.joints();
  out.point[n + 1] = tip_motion(robot, traj, t, state, frames);
  if (!bodies.links()) return;
  out.point[0] = PointMotion<Scalar>{};
  for (int k = 1; k <= n; ++k) out.point[k] = detail::point_motion(frames, state, frames.origin[k], k);
}

// The certified clearance over [t0, t1] (length dt) from the arm's poses p0, p1 at its ends: at
// most min over bodies and obstacles of min(d(t0), d(t1)) - M dt^2 / 8 (see the top of this
// file). -infinity when a body may reach an obstacle's centre (sphere) or its surface
// (ellipsoid) within the interval (no curvature bound there).
//
// A capsule's distance is the least over its axis points P(s) = A + s (B - A) of each point's
// distance. Each point obeys the tip's speed and acceleration bounds (the lever arm of any frame
// point about a joint is at most the tool point's: the links between them are a part of those
// after the joint), so each point's distance obeys the bound with M from those; taking the least
// over s on both sides keeps it, with min over s at the two ends, which is the capsule's distance
// there. The drift bound holds point by point too.
// Body b's points obey bounds[b] (per_body) or bounds[0] (one set for every body). The halving's come
// from the exact motion of the body's points at the ends and are tighter than the loose ones
// (see the top of this file). A pointer and a flag, because this frame lies at the bottom of
// plan()'s deepest chain (Cortex-M7).
template <typename Scalar, int MaxJoints, int MaxObstacles>
Scalar certified_interval_clearance(const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                                    const ArmBodies<Scalar, MaxJoints>& bodies,
                                    const ArmPose<Scalar, MaxJoints>& p0,
                                    const ArmPose<Scalar, MaxJoints>& p1, Scalar dt,
                                    const TipBounds<Scalar>* bounds, bool per_body) {
  Scalar out = std::numeric_limits<Scalar>::infinity();
  for (int body = 0; body < bodies.count(); ++body) {
    const TipBounds<Scalar>& bb = bounds[per_body ? body : 0];
    const Scalar drift = Scalar(0.5) * bb.speed * dt;  // every point is this close to an end's
    for (int m = 0; m < obstacles.size(); ++m) {
      // Sphere (and bounding-sphere model): the axis point's distance to the centre,
      // ends + lift, stays above low, and d = |x - c| - R has |d''| <= |x''| + |x'|^2 / |x - c|.
      const auto bound = [&](Scalar d0, Scalar d1, Scalar lift) {
        const Scalar ends = d0 < d1 ? d0 : d1;
        const Scalar low = ends + lift - drift;
        if (!(low > Scalar(0))) return -std::numeric_limits<Scalar>::infinity();
        const Scalar M = bb.acceleration + bb.speed * bb.speed / low;
        return ends - M * dt * dt / Scalar(8);
      };
      const Scalar sphere_lift = bodies.radius(body) + obstacles[m].bounding_radius();
      if (!obstacles.exact_ellipsoid(m)) {
        const Scalar v = bound(body_distance(obstacles, m, bodies, body, p0).distance,
                               body_distance(obstacles, m, bodies, body, p1).distance, sphere_lift);
        if (!(v > -std::numeric_limits<Scalar>::infinity())) return v;
        if (v < out) out = v;
        continue;
      }
      // Exact ellipsoid: its bounding sphere's distance is below it at every instant, so that
      // sphere's bound is a bound here too, and costs no iteration: the exact one is worked out
      // only where the sphere's could still be the least.
      const Scalar coarse = bound(body_distance_bound(obstacles, m, bodies, body, p0),
                                  body_distance_bound(obstacles, m, bodies, body, p1), sphere_lift);
      if (coarse >= out) continue;
      // The distance to a convex set is 1-Lipschitz and outside it its Hessian has eigenvalues
      // in [0, 1 / d]: |d''| <= |x''| + |x'|^2 / d, with d >= low on the interval.
      const Scalar exact = bound(body_distance(obstacles, m, bodies, body, p0).distance,
                                 body_distance(obstacles, m, bodies, body, p1).distance,
                                 bodies.radius(body));
      if (!(exact > -std::numeric_limits<Scalar>::infinity()) &&
          !(coarse > -std::numeric_limits<Scalar>::infinity()))
        return exact;
      const Scalar v = exact > coarse ? exact : coarse;  // both are lower bounds
      if (v < out) out = v;
    }
  }
  return out;
}

// The same with one set of bounds for every point (the tip's loose ones).
template <typename Scalar, int MaxJoints, int MaxObstacles>
Scalar certified_interval_clearance(const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                                    const ArmBodies<Scalar, MaxJoints>& bodies,
                                    const ArmPose<Scalar, MaxJoints>& p0,
                                    const ArmPose<Scalar, MaxJoints>& p1, Scalar dt,
                                    const TipBounds<Scalar>& b) {
  return certified_interval_clearance(obstacles, bodies, p0, p1, dt, &b, false);
}

// The certified clearance over [t0, t1] with the interval split in halves (one more FK per
// split) wherever the bound alone is below `target`, at most `depth` levels deep: the curvature
// term M dt^2 / 8 shrinks four-fold per level, so an interval whose true clearance clears the
// target by a little is still certified, at a cost only where the motion passes close to an
// obstacle. No work is spent where it cannot succeed (an end below the target). Bounded: at
// most 2^depth - 1 extra FK per interval.
//
// c0, c1: the clearances at t0, t1 (arm_clearance with exact ellipsoids exact below 2 target,
// as the scan computes them): each halving point's is computed once, for both halves.
// observed (lowered, never raised) receives the least clearance at the halving points; with
// the ends' (the caller's) it is an upper bound on the interval's true least clearance, and
// close to it (the halving goes down to the dip). Where the certificate fails, a - observed says how far the
// motion truly dips below a, while a - certified also counts the bound's own slack, which
// shrinks as the samples get denser but can be many times the dip (the planner's retry aims
// by the first).

// Levels of halving certify_interval may use (16 pieces: the curvature term / 256).
inline constexpr int kCertificateDepth = 4;

// One end of an interval the halving works on: its time, its clearance, its pose and the exact
// motion there of the points the bodies read (arm_motion).
template <typename Scalar, int MaxJoints>
struct IntervalEnd {
  Scalar t = Scalar(0);
  Scalar c = Scalar(0);
  const ArmPose<Scalar, MaxJoints>* pose = nullptr;
  ArmMotion<Scalar, MaxJoints> motion;
};

// The halving's midpoint poses, one per level (about 0.9 KB for double and 7 joints). The caller
// keeps them, so that the recursion's frames hold none: on the Cortex-M7 each level's pose was
// 224 of its 304 bytes, and the halving was plan()'s deepest stack (Planner keeps one inside
// itself, sharing its memory with the optimiser's working arrays).
// The arm's lever arms (joint_reach) are kept here too, for the same reason: TrajectoryCertifier
// lives in the frame of a scan's caller, under every halving.
// Each level's midpoint is kept with its pose (`middle[i]` names `midpoint[i]`): passed by
// pointer, the two ends of a level's halves are not held in registers its frame saves across
// the recursion (Cortex-M7: a level's frame 80 bytes with the times and clearances as
// arguments, 40 so).
// arm_motion's state and frames live here too (about 0.9 KB more for double and 7 joints, in the
// scans' half of the planner's scratch union, which the optimiser's half is larger than).
template <typename Scalar, int MaxJoints>
struct CertificateWorkspace {
  ArmPose<Scalar, MaxJoints> midpoint[static_cast<std::size_t>(kCertificateDepth)];
  IntervalEnd<Scalar, MaxJoints> middle[static_cast<std::size_t>(kCertificateDepth)];
  IntervalEnd<Scalar, MaxJoints> ends[2];
  JointVector<Scalar, MaxJoints> reach;
  JointState<Scalar, MaxJoints> state;
  Frames<Scalar, MaxJoints> frames;
  TipBounds<Scalar> bounds[static_cast<std::size_t>(MaxJoints) + 1];  // interval_bound's, a body each
};

namespace detail {
// What every level of certify_interval()'s halving shares, passed as one pointer: the recursion
// keeps a frame per level (kCertificateDepth + 1 of them at once on the stack), and a dozen
// arguments would be spilled to every one.
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
struct Halving {
  const Robot<Scalar, MaxJoints>& robot;
  const ObstacleSet<Scalar, MaxObstacles>& obstacles;
  const ArmBodies<Scalar, MaxJoints>& bodies;
  const Trajectory<Scalar, MaxJoints, MaxWindows>& traj;
  const JointVector<Scalar, MaxJoints>& reach;
  Scalar target;
  Scalar& observed;
  CertificateWorkspace<Scalar, MaxJoints>& ws;
};

// The two steps of a level besides the halving, out of line, so that the bound's TipBounds
// and the halving point's q do not sit in every level's frame.
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
SIDESTEP_NOINLINE Scalar interval_bound(const Halving<Scalar, MaxJoints, MaxWindows, MaxObstacles>& h,
                                        const IntervalEnd<Scalar, MaxJoints>& e0,
                                        const IntervalEnd<Scalar, MaxJoints>& e1) {
  // In the workspace, not this frame: it lies under certified_interval_clearance's.
  const Scalar dt = e1.t - e0.t;
  TipBounds<Scalar>* b = h.ws.bounds;
  const TipBounds<Scalar> loose = tip_bounds(h.traj, h.reach, e0.t, e1.t);
  // Each body's from its points' exact motion at the ends (see the top of this file): the tip's
  // own, a capsule's the larger of its two axis ends' (each axis point's motion is a convex
  // combination of theirs).
  const int tip = h.robot.joints() + 1;
  for (int body = 0; body < h.bodies.count(); ++body) {
    const int from = body == 0 ? tip : h.bodies.capsule(body - 1).from;
    const int to = body == 0 ? tip : h.bodies.capsule(body - 1).to;
    const auto larger = [](const PointMotion<Scalar>& x, const PointMotion<Scalar>& y) {
      return PointMotion<Scalar>{x.speed > y.speed ? x.speed : y.speed,
                               x.acceleration > y.acceleration ? x.acceleration : y.acceleration};
    };
    const PointMotion<Scalar> m0 = larger(e0.motion.point[from], e0.motion.point[to]);
    const PointMotion<Scalar> m1 = larger(e1.motion.point[from], e1.motion.point[to]);
    b[body] = loose;
    const Scalar speed = Scalar(0.5) * (m0.speed + m1.speed + loose.acceleration * dt);
    const Scalar acceleration = Scalar(0.5) * (m0.acceleration + m1.acceleration + loose.jerk * dt);
    if (speed < b[body].speed) b[body].speed = speed;
    if (acceleration < b[body].acceleration) b[body].acceleration = acceleration;
  }
  return certified_interval_clearance(h.obstacles, h.bodies, *e0.pose, *e1.pose, dt,
                                      static_cast<const TipBounds<Scalar>*>(b), true);
}
// The midpoint of [e0, e1] as level `level`'s end (CertificateWorkspace::middle and midpoint):
// its pose, its clearance (arm_clearance, exact below 2 target) and the arm's motion. The
// levels below use lower entries, so it stays intact for both halves.
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
SIDESTEP_NOINLINE const IntervalEnd<Scalar, MaxJoints>& midpoint_at(
    const Halving<Scalar, MaxJoints, MaxWindows, MaxObstacles>& h,
    const IntervalEnd<Scalar, MaxJoints>& e0, const IntervalEnd<Scalar, MaxJoints>& e1, int level) {
  IntervalEnd<Scalar, MaxJoints>& e = h.ws.middle[level];
  ArmPose<Scalar, MaxJoints>& pose = h.ws.midpoint[level];
  e.t = Scalar(0.5) * (e0.t + e1.t);
  arm_motion(h.robot, h.bodies, h.traj, e.t, h.ws.state, h.ws.frames, e.motion);
  // The pose from the same walk along the chain (arm_pose's points, to the bit): one FK.
  const int n = h.robot.joints();
  pose.joints = n;
  for (int i = 0; i <= n; ++i) pose.point[i] = h.ws.frames.origin[i];
  pose.point[n + 1] = h.ws.frames.tip;
  e.pose = &pose;
  e.c = arm_clearance(h.obstacles, h.bodies, pose, Scalar(2) * h.target).distance;
  if (e.c < h.observed) h.observed = e.c;
  return e;
}

// The interval's bound from the loose bounds alone; where that is below the target, the two ends
// with the arm's exact motion into CertificateWorkspace::ends, for the halving (where the loose
// bounds certify the interval already, the ends' motion is not needed). Out of line: inlined,
// its locals sat in the scan's frame, under the whole halving (Cortex-M7: 144 -> 184 bytes).
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
SIDESTEP_NOINLINE Scalar begin_halving(const Halving<Scalar, MaxJoints, MaxWindows, MaxObstacles>& h,
                                       Scalar t0, const ArmPose<Scalar, MaxJoints>& p0, Scalar c0,
                                       Scalar t1, const ArmPose<Scalar, MaxJoints>& p1, Scalar c1) {
  const Scalar loose = certified_interval_clearance(h.obstacles, h.bodies, p0, p1, t1 - t0,
                                                    tip_bounds(h.traj, h.reach, t0, t1));
  if (loose >= h.target) return loose;
  IntervalEnd<Scalar, MaxJoints>* e = h.ws.ends;
  e[0].t = t0;
  e[0].c = c0;
  e[0].pose = &p0;
  arm_motion(h.robot, h.bodies, h.traj, t0, h.ws.state, h.ws.frames, e[0].motion);
  e[1].t = t1;
  e[1].c = c1;
  e[1].pose = &p1;
  arm_motion(h.robot, h.bodies, h.traj, t1, h.ws.state, h.ws.frames, e[1].motion);
  return loose;
}

template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
Scalar halve(const Halving<Scalar, MaxJoints, MaxWindows, MaxObstacles>& h,
             const IntervalEnd<Scalar, MaxJoints>& e0, const IntervalEnd<Scalar, MaxJoints>& e1,
             int depth) {
  const Scalar c = interval_bound(h, e0, e1);
  if (c >= h.target || depth <= 0) return c;
  const Scalar ends = e0.c < e1.c ? e0.c : e1.c;
  if (!(ends > h.target)) return c;
  const IntervalEnd<Scalar, MaxJoints>& m = midpoint_at(h, e0, e1, depth - 1);
  const Scalar left = halve(h, e0, m, depth - 1);
  const Scalar right = halve(h, m, e1, depth - 1);
  const Scalar split = left < right ? left : right;
  return split > c ? split : c;  // both are lower bounds: the larger is the better one
}
}  // namespace detail

template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
Scalar certify_interval(const Robot<Scalar, MaxJoints>& robot,
                        const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                        const ArmBodies<Scalar, MaxJoints>& bodies,
                        const Trajectory<Scalar, MaxJoints, MaxWindows>& traj,
                        const JointVector<Scalar, MaxJoints>& reach, Scalar t0,
                        const ArmPose<Scalar, MaxJoints>& p0, Scalar c0, Scalar t1,
                        const ArmPose<Scalar, MaxJoints>& p1, Scalar c1, Scalar target,
                        int depth, Scalar& observed, CertificateWorkspace<Scalar, MaxJoints>& ws) {
  const detail::Halving<Scalar, MaxJoints, MaxWindows, MaxObstacles> h{
      robot, obstacles, bodies, traj, reach, target, observed, ws};
  const Scalar loose = detail::begin_halving(h, t0, p0, c0, t1, p1, c1);
  if (loose >= target) return loose;
  // The workspace holds kCertificateDepth levels: a deeper request is held to it.
  return detail::halve(h, ws.ends[0], ws.ends[1], depth < kCertificateDepth ? depth : kCertificateDepth);
}

// The scan of a whole trajectory, interval by interval. Most intervals pass far from every
// obstacle: there the first-order bound c(t) >= min(c0, c1) - |x'|max dt / 2 already clears the
// target, and the interval costs nothing more. The speed bound is the pre-designed motion's over
// the whole motion plus, per window, its bump's over the whole window, summed over the windows
// the interval meets: so an interval's bound depends only on the windows it meets, and a scan of
// the trajectory before a window was added certifies the intervals outside it exactly as a scan
// after (the planner's last check re-scans only what a new window changed).
template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
class TrajectoryCertifier {
 public:
  using Traj = Trajectory<Scalar, MaxJoints, MaxWindows>;
  // ws: the halving's poses (certify_interval), written by interval().
  TrajectoryCertifier(const Robot<Scalar, MaxJoints>& robot,
                      const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                      const ArmBodies<Scalar, MaxJoints>& bodies, const Traj& traj, Scalar target,
                      CertificateWorkspace<Scalar, MaxJoints>& ws)
      : robot_(robot), obstacles_(obstacles), bodies_(bodies), traj_(traj), ws_(&ws),
        reach_(ws.reach), target_(target) {
    ws.reach = joint_reach(robot);  // the robot's alone: certifiers sharing ws agree on it
    // |q'_j| <= |D_j| max S' / T + sum_w |A_wj| (4 / T_w) max|B'| with max|B'| = 2.
    const int n = traj.joints();
    const Scalar s1 = detail::max_profile_d1(Scalar(0), Scalar(1)) / traj.duration();
    predesigned_speed_ = Scalar(0);
    for (int j = 0; j < n; ++j) predesigned_speed_ += reach_[j] * std::abs(traj.delta()[j]) * s1;
    for (int w = 0; w < traj.window_count(); ++w) {
      const Window<Scalar, MaxJoints>& win = traj.window(w);
      window_speed_[w] = Scalar(0);
      for (int j = 0; j < n; ++j)
        window_speed_[w] += reach_[j] * std::abs(win.amplitude[j]) * Scalar(8) / win.duration;
    }
  }

  Scalar target() const { return target_; }

  // The speed bound of the first-order test on [t0, t1]: the pre-designed motion's and the
  // bumps' of the windows the interval meets. A scan may put a lower bound in place of an end's
  // clearance where it is at least target() + this times the interval's length (for both
  // intervals the end belongs to): the test passes then with its drift term twice over, as it
  // would with the exact figure (grid_scan.hpp).
  Scalar speed(Scalar t0, Scalar t1) const {
    Scalar v = predesigned_speed_;
    for (int w = 0; w < traj_.window_count(); ++w)
      if (t1 > traj_.window(w).start && t0 < traj_.window(w).end()) v += window_speed_[w];
    return v;
  }

  // [t0, t1] with the arm's poses p0, p1 at its ends and their clearances c0, c1 (over every
  // body; the tool point's alone without link collisions). observed: as certify_interval's.
  // Writes the workspace given at construction (p0 and p1 must not be in it).
  Scalar interval(Scalar t0, const ArmPose<Scalar, MaxJoints>& p0, Scalar c0, Scalar t1,
                  const ArmPose<Scalar, MaxJoints>& p1, Scalar c1, Scalar& observed) const {
    const Scalar v = speed(t0, t1);
    const Scalar ends = c0 < c1 ? c0 : c1;
    if (ends < observed) observed = ends;
    const Scalar first_order = ends - Scalar(0.5) * v * (t1 - t0);
    // An end below the target fails the interval whatever the bound: the first-order one is a
    // true lower bound too, and costs nothing more.
    if (first_order >= target_ || !(ends >= target_)) return first_order;
    return certify_interval(robot_, obstacles_, bodies_, traj_, reach_, t0, p0, c0, t1, p1, c1,
                            target_, kCertificateDepth, observed, *ws_);
  }

 private:
  const Robot<Scalar, MaxJoints>& robot_;
  const ObstacleSet<Scalar, MaxObstacles>& obstacles_;
  const ArmBodies<Scalar, MaxJoints>& bodies_;
  const Traj& traj_;
  CertificateWorkspace<Scalar, MaxJoints>* ws_;
  const JointVector<Scalar, MaxJoints>& reach_;  // ws_->reach
  Scalar target_;
  Scalar predesigned_speed_ = Scalar(0);  // >= the pre-designed motion's |x'|
  Scalar window_speed_[static_cast<std::size_t>(MaxWindows)] = {};  // >= each bump's share
};

}  // namespace sidestep
