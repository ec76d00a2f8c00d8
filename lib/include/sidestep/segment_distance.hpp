// The signed distance from a segment to an obstacle (docs/algorithm.md section 5): the geometry
// of a link capsule, whose clearance is this distance less the link's radius.
//
// Sphere: the closest point of the segment to the centre, in closed form. Exact ellipsoid: the
// signed distance to a convex set is convex, so along the segment A + s (B - A) it is a convex
// function of s whose derivative grad d . (B - A) only grows; the minimiser is found by
// bisection on the derivative's sign, a fixed number of halvings (bounded work, no tolerance
// loop). Bounding-sphere model: a sphere.
//
// Gradients by the envelope theorem: at the minimiser s*, d distance / dA = (1 - s*) n and
// d distance / dB = s* n, with n the obstacle's outward unit normal at the closest point.
#pragma once

#include <cmath>

#include "sidestep/ellipsoid_distance.hpp"
#include "sidestep/obstacles.hpp"

namespace sidestep {

template <typename Scalar>
struct SegmentDistance {
  Scalar distance = Scalar(0);  // signed: negative when the segment enters the obstacle
  Scalar s = Scalar(0);         // where along the segment: the point A + s (B - A)
  Vec3<Scalar> grad_a = Vec3<Scalar>::Zero();  // d distance / d A
  Vec3<Scalar> grad_b = Vec3<Scalar>::Zero();  // d distance / d B
};

// Halvings of the bisection for ellipsoids: s to 2^-48 of the segment (the distance, stationary
// at s*, to far below that).
inline constexpr int kSegmentBisections = 48;

template <typename Scalar, int MaxObstacles>
SegmentDistance<Scalar> segment_distance(const ObstacleSet<Scalar, MaxObstacles>& obstacles, int m,
                                         const Vec3<Scalar>& a, const Vec3<Scalar>& b) {
  const Obstacle<Scalar>& o = obstacles[m];
  const Vec3<Scalar> ab = b - a;
  const Scalar len2 = ab.squaredNorm();
  SegmentDistance<Scalar> out;
  if (!obstacles.exact_ellipsoid(m)) {
    Scalar s = len2 > Scalar(0) ? (o.center - a).dot(ab) / len2 : Scalar(0);
    s = s < Scalar(0) ? Scalar(0) : (s > Scalar(1) ? Scalar(1) : s);
    const Vec3<Scalar> r = a + s * ab - o.center;
    const Scalar len = r.norm();
    const Vec3<Scalar> n = len > Scalar(0) ? Vec3<Scalar>(r / len) : Vec3<Scalar>::UnitZ();
    out.distance = len - o.bounding_radius();
    out.s = s;
    out.grad_a = (Scalar(1) - s) * n;
    out.grad_b = s * n;
    return out;
  }
  const auto at = [&](Scalar s) { return ellipsoid_distance(o.center, o.semi_axes, o.rotation, Vec3<Scalar>(a + s * ab)); };
  Scalar lo = Scalar(0), hi = Scalar(1);
  // The derivative at the ends decides whether the minimum is at one of them.
  EllipsoidDistance<Scalar> e = at(Scalar(0));
  Scalar s = Scalar(0);
  if (e.gradient.dot(ab) < Scalar(0)) {
    const EllipsoidDistance<Scalar> end = at(Scalar(1));
    if (end.gradient.dot(ab) <= Scalar(0)) {
      e = end;
      s = Scalar(1);
    } else {
      for (int i = 0; i < kSegmentBisections; ++i) {
        const Scalar mid = Scalar(0.5) * (lo + hi);
        (at(mid).gradient.dot(ab) < Scalar(0) ? lo : hi) = mid;
      }
      s = Scalar(0.5) * (lo + hi);
      e = at(s);
    }
  }
  out.distance = e.distance;
  out.s = s;
  out.grad_a = (Scalar(1) - s) * e.gradient;
  out.grad_b = s * e.gradient;
  return out;
}

}  // namespace sidestep
