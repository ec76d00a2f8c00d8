// The signed distance from a segment to an obstacle (docs/algorithm.md section 5): the geometry
// of a link capsule, whose clearance is this distance less the link's radius.
//
// Sphere: the closest point of the segment to the centre, in closed form. Exact ellipsoid: the
// signed distance to a convex set is convex, so along the segment A + s (B - A) it is a convex
// function of s whose derivative grad d . (B - A) only grows; the minimiser is the root of that
// derivative, found by a safeguarded regula falsi within a bracket that always shrinks
// (bounded work: at most kSegmentIterations distance evaluations). Bounding-sphere model: a
// sphere.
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

// Evaluations of the search along the segment for ellipsoids: regula falsi stops after a handful
// where the derivative is smooth; 48 bound the worst case.
inline constexpr int kSegmentIterations = 48;

// The closest point of segment A B to point c (as A + s (B - A)) and its distance: the sphere
// case, without the gradients (the scans and the optimiser's plain distances need none).
template <typename Scalar>
struct SegmentPoint {
  Scalar s = Scalar(0);
  Vec3<Scalar> offset = Vec3<Scalar>::Zero();  // A + s (B - A) - c
  Scalar distance = Scalar(0);                 // |offset|
};
template <typename Scalar>
SegmentPoint<Scalar> segment_point(const Vec3<Scalar>& a, const Vec3<Scalar>& ab,
                                   const Vec3<Scalar>& c) {
  const Scalar len2 = ab.squaredNorm();
  Scalar s = len2 > Scalar(0) ? (c - a).dot(ab) / len2 : Scalar(0);
  s = s < Scalar(0) ? Scalar(0) : (s > Scalar(1) ? Scalar(1) : s);
  SegmentPoint<Scalar> out;
  out.s = s;
  out.offset = a + s * ab - c;
  out.distance = out.offset.norm();
  return out;
}

namespace detail {
template <typename Scalar>
Scalar segment_ellipsoid_search(const Obstacle<Scalar>& o, const Vec3<Scalar>& a,
                                const Vec3<Scalar>& b, Scalar& s_out, Vec3<Scalar>* gradient);

// segment_distance() for an exact ellipsoid: the search below, and the gradients at its end.
template <typename Scalar>
SIDESTEP_ALWAYS_INLINE SegmentDistance<Scalar> segment_ellipsoid_distance(
    const Obstacle<Scalar>& o, const Vec3<Scalar>& a, const Vec3<Scalar>& b) {
  SegmentDistance<Scalar> out;
  Vec3<Scalar> gradient;
  out.distance = segment_ellipsoid_search(o, a, b, out.s, &gradient);
  out.grad_a = (Scalar(1) - out.s) * gradient;
  out.grad_b = out.s * gradient;
  return out;
}

// segment_distance() for a sphere (and the bounding-sphere model): the closed form. Out of line,
// as the ellipsoid's search: the caller's frame holds neither's locals (a capsule's distance with
// its gradients is on plan()'s deepest chains).
template <typename Scalar>
SIDESTEP_NOINLINE SegmentDistance<Scalar> segment_sphere_distance(const Obstacle<Scalar>& o,
                                                                  const Vec3<Scalar>& a,
                                                                  const Vec3<Scalar>& b) {
  const SegmentPoint<Scalar> sp = segment_point(a, Vec3<Scalar>(b - a), o.center);
  const Scalar len = sp.distance;
  const Vec3<Scalar> n = len > Scalar(0) ? Vec3<Scalar>(sp.offset / len) : Vec3<Scalar>::UnitZ();
  SegmentDistance<Scalar> out;
  out.distance = len - o.bounding_radius();
  out.s = sp.s;
  out.grad_a = (Scalar(1) - sp.s) * n;
  out.grad_b = sp.s * n;
  return out;
}
}  // namespace detail

template <typename Scalar, int MaxObstacles>
SIDESTEP_ALWAYS_INLINE SegmentDistance<Scalar> segment_distance(
    const ObstacleSet<Scalar, MaxObstacles>& obstacles, int m, const Vec3<Scalar>& a,
    const Vec3<Scalar>& b) {
  const Obstacle<Scalar>& o = obstacles[m];
  return obstacles.exact_ellipsoid(m) ? detail::segment_ellipsoid_distance(o, a, b)
                                      : detail::segment_sphere_distance(o, a, b);
}

namespace detail {
// The least signed distance of segment a b to ellipsoid o: returned, with where it is (s_out:
// the point a + s_out (b - a)) and the distance's gradient there (when asked). Out of line:
// with the sphere's closed form in one frame, link_only's plan() stack on the Cortex-M7 was
// 2,212 bytes; and it returns no gradients to a caller that needs none (the scans' distances),
// whose frame then holds none. The ends and the search evaluate the distance at one call site,
// where it is inlined (detail::ellipsoid_distance_at): its own frame under this one was 216
// bytes of the deepest chains (Cortex-M7).
template <typename Scalar>
SIDESTEP_NOINLINE Scalar segment_ellipsoid_search(const Obstacle<Scalar>& o, const Vec3<Scalar>& a,
                                                  const Vec3<Scalar>& b, Scalar& s_out,
                                                  Vec3<Scalar>* gradient) {
  const Vec3<Scalar> ab = b - a;
  const Scalar len2 = ab.squaredNorm();
  // Each point's root starts from the last one's: the search's points are near each other.
  Scalar root = Scalar(0);
  // Evaluation 0 is at s = 0 and 1 at s = 1: the derivative at the ends decides whether the
  // minimum is at one of them. The rest are the search's: regula falsi with the Illinois rule
  // on the derivative g(s) = grad d . (B - A), which grows along the segment, superlinear where
  // g is smooth; a point too near an end of the bracket is replaced by its midpoint, so the
  // bracket keeps shrinking where g has kinks (inside the ellipsoid). At most
  // kSegmentIterations evaluations of it.
  EllipsoidDistance<Scalar> e;
  Scalar s = Scalar(0);
  Scalar lo = Scalar(0), hi = Scalar(1), g_lo = Scalar(0), g_hi = Scalar(0);
  int side = 0;  // which end moved last: -1 lo, +1 hi
  // s to 16 sqrt(eps) (2.4e-7 in double): the distance is stationary at s*, so its error is
  // of the order of the square of that times the segment's length and the curvature, and
  // the gradients' of that itself.
  const Scalar tol = Scalar(16) * std::sqrt(std::numeric_limits<Scalar>::epsilon());
  const Scalar g_tol = tol * std::sqrt(len2);  // |g| this small: the minimum is found
  for (int call = 0; call < kSegmentIterations + 2; ++call) {
    const int i = call - 2;  // the search's iteration
    Scalar step = Scalar(0);
    if (call == 1) {
      s = Scalar(1);
    } else if (call >= 2) {
      Scalar next = lo - g_lo * (hi - lo) / (g_hi - g_lo);
      const Scalar width = hi - lo;
      if (!(next > lo + Scalar(1e-3) * width && next < hi - Scalar(1e-3) * width))
        next = Scalar(0.5) * (lo + hi);
      step = std::abs(next - s);
      s = next;
    }
    detail::ellipsoid_distance_at(o.center, o.semi_axes, o.rotation, Vec3<Scalar>(a + s * ab),
                                  &root, e);
    const Scalar g = e.gradient.dot(ab);
    if (call == 0) {  // rising from the start: the minimum is there
      if (!(g < Scalar(0))) break;
      g_lo = g;
      continue;
    }
    if (call == 1) {  // still falling at the end: the minimum is there
      if (g <= Scalar(0)) break;
      g_hi = g;
      s = Scalar(0.5);  // where the search's first step is measured from
      continue;
    }
    if (g < Scalar(0)) {
      lo = s;
      g_lo = g;
      if (side == -1) g_hi *= Scalar(0.5);
      side = -1;
    } else if (g > Scalar(0)) {
      hi = s;
      g_hi = g;
      if (side == 1) g_lo *= Scalar(0.5);
      side = 1;
    } else {
      break;
    }
    // Inside the ellipsoid the distance has kinks (two surface points equally near) where
    // it is not stationary: there s is refined to rounding.
    const Scalar t = e.distance < Scalar(0) ? Scalar(64) * std::numeric_limits<Scalar>::epsilon() : tol;
    if (hi - lo <= t || std::abs(g) <= g_tol * (t / tol) || (i > 0 && step <= Scalar(0.1) * t)) break;
  }
  s_out = s;
  if (gradient) *gradient = e.gradient;
  return e.distance;
}
}  // namespace detail

}  // namespace sidestep
