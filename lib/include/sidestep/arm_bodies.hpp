// The parts of the arm that keep clearance (docs/algorithm.md section 5): the tool point always,
// and with link collisions every link capsule.
//
// Body 0 is the tool point. Body 1 + i is capsule i: the segment between two points of the arm's
// pose (frame origins, or the tool point) swept by a ball of the link's radius. Joint j's capsule
// (DhJoint::link_radius >= 0) runs from frame j+1's origin to frame j+2's, the last joint's to the
// tool point (frames counted as in Frames: origin[0] is the base, origin[i] the frame after joint
// i-1 in 0-based joints); the base link below frame 1 is never checked.
//
// Every body's clearance is compared with the one clearance a: a capsule's radius is inflated by
// link_clearance - a, so "capsule clearance >= link_clearance" reads "inflated clearance >= a",
// and the constraints, the scan and the certificate treat all bodies alike.
//
// Gradients with respect to q: a point f of the pose moves with joint i (when i < f) at
// z_i x (p_f - p_i); a capsule's distance has the gradients grad_a and grad_b with respect to its
// two ends (segment_distance.hpp, by the envelope theorem), so
//     d distance / d q_i = grad_a . (z_i x (A - p_i)) + grad_b . (z_i x (B - p_i)).
#pragma once

#include <cmath>
#include <limits>

#include "sidestep/kinematics.hpp"
#include "sidestep/segment_distance.hpp"

namespace sidestep {

template <typename Scalar, int MaxJoints>
class ArmBodies;

// The points of one configuration the bodies are made of: the frame origins 0 .. n and the tool
// point (index n + 1).
template <typename Scalar, int MaxJoints>
struct ArmPose {
  static constexpr int kPoints = MaxJoints + 2;
  Vec3<Scalar> point[static_cast<std::size_t>(kPoints)];
  int joints = 0;
  const Vec3<Scalar>& tip() const { return point[joints + 1]; }
};

// angles: the joints' sin/cos (as tip_jacobian's).
template <typename Scalar, int MaxJoints, typename Angles = detail::DirectAngles>
void arm_pose(const Robot<Scalar, MaxJoints>& robot, const JointVector<Scalar, MaxJoints>& q,
              ArmPose<Scalar, MaxJoints>& out, const Angles& angles = Angles()) {
  const int n = robot.joints();
  out.joints = n;
  out.point[0].setZero();
  out.point[n + 1] = detail::walk_chain<true>(
      robot, q, nullptr,
      [&out](int i, const Vec3<Scalar>&, const Vec3<Scalar>&, const Vec3<Scalar>& origin) {
        out.point[i + 1] = origin;
      },
      MaxJoints, angles);
}

// What `bodies` read of the pose: every point with link capsules, the tool point alone without
// (the frame origins are then left as they were; tip_position does less work than arm_pose).
template <typename Scalar, int MaxJoints>
void body_pose(const Robot<Scalar, MaxJoints>& robot, const ArmBodies<Scalar, MaxJoints>& bodies,
               const JointVector<Scalar, MaxJoints>& q, ArmPose<Scalar, MaxJoints>& out) {
  if (bodies.links()) {
    arm_pose(robot, q, out);
    return;
  }
  out.joints = robot.joints();
  out.point[out.joints + 1] = tip_position(robot, q);
}
// The same for the next sample of a walk over consecutive samples: rotor turns the joints'
// sin/cos on from the sample before (joint_rotor.hpp).
template <typename Scalar, int MaxJoints>
void body_pose(const Robot<Scalar, MaxJoints>& robot, const ArmBodies<Scalar, MaxJoints>& bodies,
               const JointVector<Scalar, MaxJoints>& q, ArmPose<Scalar, MaxJoints>& out,
               JointRotor<Scalar, MaxJoints>& rotor) {
  rotor.turn(robot, q);
  if (bodies.links()) {
    arm_pose(robot, q, out, rotor.held());
    return;
  }
  out.joints = robot.joints();
  out.point[out.joints + 1] = tip_position(robot, q, rotor.held());
}

// The pose and the tip's 3 x n position Jacobian, in one walk along the chain. column_scale
// and common as tip_jacobian's (kinematics.hpp).
template <typename Scalar, int MaxJoints, typename Angles = detail::DirectAngles>
void arm_pose_jacobian(const Robot<Scalar, MaxJoints>& robot,
                       const JointVector<Scalar, MaxJoints>& q, ArmPose<Scalar, MaxJoints>& out,
                       PositionJacobian<Scalar, MaxJoints>& J, const Scalar* column_scale = nullptr,
                       Scalar common = Scalar(1), const Angles& angles = Angles()) {
  const int n = robot.joints();
  out.joints = n;
  out.point[0].setZero();
  J.resize(3, n);
  // The axes wait in J's columns until the tip is known. The point on joint i's axis is a frame
  // origin the pose keeps anyway: frame i's (modified DH: the axis is z_i) or frame i-1's
  // (standard DH: z_{i-1}), as walk_chain passes it.
  const Vec3<Scalar> tip = detail::walk_chain<true>(
      robot, q, nullptr,
      [&](int i, const Vec3<Scalar>& z, const Vec3<Scalar>&, const Vec3<Scalar>& origin) {
        J.col(i) = z;
        out.point[i + 1] = origin;
      },
      MaxJoints, angles);
  out.point[n + 1] = tip;
  const int on_axis = robot.convention() == DhConvention::modified ? 1 : 0;
  detail::axes_to_jacobian(J, n, tip, out.point + on_axis, column_scale, common);
}

// Pose point f of a full FK result (the same numbering as ArmPose).
template <typename Scalar, int MaxJoints>
const Vec3<Scalar>& frame_point(const Frames<Scalar, MaxJoints>& f, int joints, int index) {
  return index <= joints ? f.origin[index] : f.tip;
}

// The distance of a body to one obstacle and where it is closest: the tool point itself, or the
// capsule's axis point A + s (B - A).
template <typename Scalar>
struct BodyDistance {
  Scalar distance = Scalar(0);  // signed, less the (inflated) radius
  Scalar s = Scalar(0);         // along the capsule's axis; 0 for the tool point
};

template <typename Scalar, int MaxJoints>
class ArmBodies {
 public:
  static constexpr int kMaxBodies = MaxJoints + 1;

  struct Capsule {
    int from = 0, to = 0;      // pose points of the axis' ends
    int joint = 0;             // the joint whose link it is
    Scalar radius = Scalar(0); // inflated: link_radius + link_clearance - clearance
  };

  // The tool point only, or with link_collisions every capsule the robot has (no_link_capsules
  // when it has none: a check asked for must not be a silent no-op).
  Status configure(const Robot<Scalar, MaxJoints>& robot, bool link_collisions,
                   Scalar clearance, Scalar link_clearance) {
    capsules_ = 0;
    if (!link_collisions) return Status::ok;
    if (!std::isfinite(link_clearance) || link_clearance < Scalar(0)) return Status::invalid_value;
    const int n = robot.joints();
    for (int j = 0; j < n; ++j) {
      if (!robot.has_capsule(j)) continue;
      Capsule& c = capsule_[capsules_++];
      c.from = j + 1;
      c.to = j + 2;  // n + 1 for the last joint: the tool point
      c.joint = j;
      c.radius = robot.joint(j).link_radius + link_clearance - clearance;
    }
    if (capsules_ == 0) return Status::no_link_capsules;
    return Status::ok;
  }

  int count() const { return 1 + capsules_; }  // bodies: the tool point and the capsules
  int capsules() const { return capsules_; }
  bool links() const { return capsules_ > 0; }
  const Capsule& capsule(int i) const { return capsule_[i]; }
  // Body b's (inflated) radius: 0 for the tool point.
  Scalar radius(int b) const { return b == 0 ? Scalar(0) : capsule_[b - 1].radius; }
  // The joint a capsule body belongs to (-1 for the tool point).
  int joint_of(int b) const { return b == 0 ? -1 : capsule_[b - 1].joint; }

 private:
  Capsule capsule_[static_cast<std::size_t>(MaxJoints)];
  int capsules_ = 0;
};

// Body b's distance to obstacle m at pose p. Inline: a frame of its own sat between its
// callers' (the scans', the certificate's, the full-grid check's, the window problem's capsule
// distance) and the ellipsoid's search, and took the Cortex-M7's static worst plan() stack to
// 2,080 bytes.
template <typename Scalar, int MaxJoints, int MaxObstacles>
SIDESTEP_ALWAYS_INLINE BodyDistance<Scalar> body_distance(
    const ObstacleSet<Scalar, MaxObstacles>& obstacles, int m,
    const ArmBodies<Scalar, MaxJoints>& bodies, int b, const ArmPose<Scalar, MaxJoints>& p) {
  if (b == 0) return {obstacles.distance_to(m, p.tip()), Scalar(0)};
  const typename ArmBodies<Scalar, MaxJoints>::Capsule& c = bodies.capsule(b - 1);
  if (!obstacles.exact_ellipsoid(m)) {  // the same figures as segment_distance's, without its gradients
    const Vec3<Scalar>& A = p.point[c.from];
    const SegmentPoint<Scalar> sp = segment_point(A, Vec3<Scalar>(p.point[c.to] - A), obstacles[m].center);
    return {sp.distance - obstacles[m].bounding_radius() - c.radius, sp.s};
  }
  // The ellipsoid's search directly, without gradients: segment_distance()'s frame and its
  // result would sit under it.
  Scalar s = Scalar(0);
  const Scalar d = detail::segment_ellipsoid_search<Scalar>(obstacles[m], p.point[c.from],
                                                           p.point[c.to], s, nullptr);
  return {d - c.radius, s};
}

// A lower bound on body b's distance to obstacle m that costs no iteration: the distance itself
// for a sphere (or the bounding-sphere model), and for an exact ellipsoid the distance to its
// bounding sphere (radius e_max), which is at most e_max - e_min below the exact one (the
// ellipsoid lies between the spheres of radii e_min and e_max).
template <typename Scalar, int MaxJoints, int MaxObstacles>
Scalar body_distance_bound(const ObstacleSet<Scalar, MaxObstacles>& obstacles, int m,
                           const ArmBodies<Scalar, MaxJoints>& bodies, int b,
                           const ArmPose<Scalar, MaxJoints>& p) {
  const Obstacle<Scalar>& o = obstacles[m];
  if (b == 0) return (p.tip() - o.center).norm() - o.bounding_radius();
  const typename ArmBodies<Scalar, MaxJoints>::Capsule& c = bodies.capsule(b - 1);
  const Vec3<Scalar>& A = p.point[c.from];
  return segment_point(A, Vec3<Scalar>(p.point[c.to] - A), o.center).distance - o.bounding_radius() -
         c.radius;
}

// How far any point of any body can have moved from pose p0 to pose p1: the largest
// displacement of the pose points the bodies are made of (the tool point alone without link
// capsules). A capsule's axis points are convex combinations of its two ends, so none moves
// further than the farther end, and the (signed) distance to a convex obstacle is 1-Lipschitz
// in the point: every body's clearance at p1 is at least its clearance at p0 less this. The
// scans use it to skip the distances where the arm is far from every obstacle.
template <typename Scalar, int MaxJoints>
Scalar body_displacement(const ArmBodies<Scalar, MaxJoints>& bodies,
                         const ArmPose<Scalar, MaxJoints>& p0, const ArmPose<Scalar, MaxJoints>& p1) {
  const int tip = p0.joints + 1;
  Scalar d2 = (p1.point[tip] - p0.point[tip]).squaredNorm();
  for (int i = 0; i < bodies.capsules(); ++i) {
    const int from = bodies.capsule(i).from;
    const Scalar e2 = (p1.point[from] - p0.point[from]).squaredNorm();
    if (e2 > d2) d2 = e2;
    const int to = bodies.capsule(i).to;
    const Scalar f2 = (p1.point[to] - p0.point[to]).squaredNorm();
    if (f2 > d2) d2 = f2;
  }
  return std::sqrt(d2);
}

// The clearance at pose p1 bounded from below by the one at the previous pose p0 (`previous`,
// evaluated or itself such a bound): previous less body_displacement, when that still clears
// skip_above and may stand in for the distances; -infinity when they must be computed.
template <typename Scalar, int MaxJoints>
Scalar clearance_from_previous(const ArmBodies<Scalar, MaxJoints>& bodies,
                               const ArmPose<Scalar, MaxJoints>& p0,
                               const ArmPose<Scalar, MaxJoints>& p1, Scalar previous,
                               Scalar skip_above) {
  if (previous >= skip_above) {
    const Scalar c = previous - body_displacement(bodies, p0, p1);
    if (c >= skip_above) return c;
  }
  return -std::numeric_limits<Scalar>::infinity();
}

// Whether skipping distances by body_displacement can pay: with one sphere the bound costs
// about what the distances do (a square root for the tool point; with capsules the arm rides
// near the one obstacle, the bound falls by the fastest point's motion every sample, and runs
// of skipped samples are short: link_only cost 1 % more on the Cortex-M7 with it). With several
// obstacles some are far from the arm most of the time, and exact ellipsoids are dear.
template <typename Scalar, int MaxJoints, int MaxObstacles>
bool skip_pays(const ObstacleSet<Scalar, MaxObstacles>& obstacles, const ArmBodies<Scalar, MaxJoints>&) {
  if (obstacles.size() > 1) return true;
  return obstacles.size() == 1 && obstacles.exact_ellipsoid(0);
}

// The least clearance over every body and obstacle at pose p, and which pair it is.
template <typename Scalar>
struct ArmClearance {
  Scalar distance = std::numeric_limits<Scalar>::infinity();
  int body = 0;
  int obstacle = -1;
};

// exact_below: an exact ellipsoid's distance is iterated for only where its cheap bound is below
// this and below the least found so far; elsewhere the bound stands in. So the result is exact
// whenever it is below exact_below, and a lower bound of at least exact_below otherwise (the
// scans pass twice the clearance: the figures that decide anything are below it).
template <typename Scalar, int MaxJoints, int MaxObstacles>
ArmClearance<Scalar> arm_clearance(const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                                   const ArmBodies<Scalar, MaxJoints>& bodies,
                                   const ArmPose<Scalar, MaxJoints>& p,
                                   Scalar exact_below = std::numeric_limits<Scalar>::infinity()) {
  ArmClearance<Scalar> out;
  for (int b = 0; b < bodies.count(); ++b)
    for (int m = 0; m < obstacles.size(); ++m) {
      Scalar d;
      if (obstacles.exact_ellipsoid(m)) {
        d = body_distance_bound(obstacles, m, bodies, b, p);
        if (!(d < out.distance)) continue;
        if (d < exact_below) d = body_distance(obstacles, m, bodies, b, p).distance;
      } else {
        d = body_distance(obstacles, m, bodies, b, p).distance;
      }
      if (d < out.distance) out = {d, b, m};
    }
  return out;
}

// Body b's distance to obstacle m at the configuration of frames f, with its gradient with
// respect to q (n entries) and the body's closest point with d point / d q (3 x n). Inline: its
// frame sat between the window problem's capsule distance and the ellipsoid's search, plan()'s
// deepest chain (Cortex-M7: 240 bytes).
template <typename Scalar, int MaxJoints, int MaxObstacles>
SIDESTEP_ALWAYS_INLINE Scalar body_distance_gradient(
    const ObstacleSet<Scalar, MaxObstacles>& obstacles, int m,
    const ArmBodies<Scalar, MaxJoints>& bodies, int b, const Frames<Scalar, MaxJoints>& f,
    int joints, JointVector<Scalar, MaxJoints>& gradient, Vec3<Scalar>* closest = nullptr,
    PositionJacobian<Scalar, MaxJoints>* closest_jacobian = nullptr) {
  const int n = joints;
  gradient.resize(n);
  if (closest_jacobian) closest_jacobian->resize(3, n);
  if (b == 0) {
    const ClearanceValue<Scalar> c = obstacles.distance_gradient(m, f.tip);
    for (int i = 0; i < n; ++i) {
      const Vec3<Scalar> col = f.axis[i].cross(f.tip - f.axis_point[i]);
      gradient[i] = c.gradient.dot(col);
      if (closest_jacobian) closest_jacobian->col(i) = col;
    }
    if (closest) *closest = f.tip;
    return c.distance;
  }
  const typename ArmBodies<Scalar, MaxJoints>::Capsule& c = bodies.capsule(b - 1);
  const Vec3<Scalar>& A = frame_point(f, n, c.from);
  const Vec3<Scalar>& B = frame_point(f, n, c.to);
  const SegmentDistance<Scalar> d = segment_distance(obstacles, m, A, B);
  for (int i = 0; i < n; ++i) {
    // Joint i moves pose point index only when i < index (the points before it are upstream).
    const Vec3<Scalar> ca = i < c.from ? f.axis[i].cross(A - f.axis_point[i]) : Vec3<Scalar>::Zero();
    const Vec3<Scalar> cb = i < c.to ? f.axis[i].cross(B - f.axis_point[i]) : Vec3<Scalar>::Zero();
    gradient[i] = d.grad_a.dot(ca) + d.grad_b.dot(cb);
    if (closest_jacobian) closest_jacobian->col(i) = (Scalar(1) - d.s) * ca + d.s * cb;
  }
  if (closest) *closest = A + d.s * (B - A);
  return d.distance - c.radius;
}

}  // namespace sidestep
