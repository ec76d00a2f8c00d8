// The exact signed distance from a point to an ellipsoid's surface (docs/algorithm.md section 5),
// for EllipsoidModel::exact.
//
// In the ellipsoid's own frame, with semi-axes e_i > 0 and the point y, the closest surface
// point is p_i = e_i^2 y_i / (e_i^2 + t) where t is the root of
//     F(t) = sum_i (e_i y_i / (e_i^2 + t))^2 - 1
// on t > -e_min^2 (the Lagrange condition of min |p - y|^2 on the surface). F falls strictly
// there, so the root is unique, and it is bracketed by
//     e_min y_min - e_min^2 <= t <= |(e_i y_i)| - e_min^2
// (y folded into the first octant, y_min its coordinate along the smallest axis): a bounded,
// safeguarded Newton iteration finds it to rounding. When y has no component along the
// smallest axis the pole does not bound F, and the closest point may leave the plane of the
// other axes (a point inside, near the centre of a flattened ellipsoid): the candidate off the
// plane is tried first, then the problem in the plane, one dimension down (the same solver).
//
// The gradient of the signed distance is the outward unit normal at p, normalize(p_i / e_i^2),
// which is defined for points inside, outside and on the surface alike.
#pragma once

#include <cmath>
#include <limits>

#include "sidestep/platform.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

namespace detail {

// The root of F(t) = sum_{i<k} (e_i z_i / (e_i^2 + t))^2 - 1 with e sorted descending,
// z_i >= 0 and z_{k-1} > 0 (so F -> +infinity at the pole -e_{k-1}^2), returned as
// u = e_{k-1}^2 + t > 0, the distance to the pole: with e_i^2 + t = u + (e_i^2 - e_{k-1}^2) no
// cancellation spoils x_{k-1} = e_{k-1}^2 z_{k-1} / u when the point lies next to the plane
// z_{k-1} = 0 (u is then tiny, but representable). Newton runs on h(u) = 1 / sqrt(F + 1) - 1
// rather than on F: h has the same root, is increasing and concave (a power mean of exponent -2
// of the (e_i^2 + t) / (e_i z_i)), and is linear when one term dominates, so Newton from the
// bracket's left end moves monotonically to the root, and fast even next to the pole where F
// itself is hopeless (from the right, one step lands left of the root). Left of the root a
// step that does not move right is rounding at the root and ends the iteration; a step out of
// the bracket is replaced by bisection; at most 64 iterations.
//
// guess (> 0, inside the bracket): where to start instead of the bracket's left end, e.g. the
// root of a nearby point (the searches along a capsule's axis evaluate a run of them). Right of
// the root the first step lands left of it (h is concave, its tangent lies above it), and from
// there the iteration goes on as from the left end, so the root is the same to rounding; a
// guess next to it saves most of the iterations.
// Inline (into ellipsoid_closest): a leaf frame of its own under it cost 104 bytes of plan()'s
// deepest chain on the Cortex-M7.
template <typename Scalar>
SIDESTEP_ALWAYS_INLINE Scalar ellipsoid_root(const Scalar* e, const Scalar* z, int k,
                                             Scalar guess = Scalar(0)) {
  const Scalar emin2 = e[k - 1] * e[k - 1];
  Scalar norm = Scalar(0);
  for (int i = 0; i < k; ++i) norm += (e[i] * z[i]) * (e[i] * z[i]);
  Scalar lo = e[k - 1] * z[k - 1];  // F >= 0 here: the last term alone is 1
  Scalar hi = std::sqrt(norm);      // F <= 0 here: every denominator >= |(e_i z_i)|
  Scalar u = guess > lo && guess < hi ? guess : lo;
  Scalar last_step = Scalar(0);  // the last Newton step (0: none yet)
  for (int it = 0; it < 64; ++it) {
    Scalar phi = Scalar(0), dphi = Scalar(0);  // F + 1 and its derivative
    for (int i = 0; i < k; ++i) {
      const Scalar inv = Scalar(1) / (u + (e[i] * e[i] - emin2));
      const Scalar r = e[i] * z[i] * inv;
      phi += r * r;
      dphi -= Scalar(2) * r * r * inv;
    }
    if (phi > Scalar(1)) {
      lo = u;
    } else if (phi < Scalar(1)) {
      hi = u;
    } else {
      return u;
    }
    const Scalar root = std::sqrt(phi);
    const Scalar h = Scalar(1) / root - Scalar(1);
    const Scalar dh = Scalar(-0.5) * dphi / (phi * root);
    Scalar next = dh > Scalar(0) ? u - h / dh : Scalar(0.5) * (lo + hi);
    // Left of the root Newton only moves right: a step back (or none) is rounding at the root.
    if (phi > Scalar(1) && !(next > u)) return u;
    const bool newton = next > lo && next < hi;
    if (!newton) next = Scalar(0.5) * (lo + hi);  // rounding far away: bisect
    if (next == u) return u;
    // Where Newton has turned quadratic, e_{n+1} ~ C e_n^2 with C ~ step_n / step_{n-1}^2 read
    // off the last two steps: when the error that predicts after this step is below the
    // rounding of u, the iteration that would only confirm it is saved. (A small step alone
    // says nothing: where h bends sharply, next to the pole, Newton creeps.)
    const Scalar step = std::abs(next - u);
    if (newton && last_step > Scalar(0)) {
      const Scalar q = step / last_step;
      if (step * q * q <= std::numeric_limits<Scalar>::epsilon() * next) return next;
    }
    last_step = newton ? step : Scalar(0);
    u = next;
  }
  return u;
}

// Closest point x (first octant) of the ellipsoid with semi-axes e (descending, > 0) to z
// (first octant), in k <= 3 dimensions. root (optional, k = 3 only): in, a guess for
// ellipsoid_root (0: none); out, its root when it was solved for (else left as it was).
template <typename Scalar>
void ellipsoid_closest(const Scalar* e, const Scalar* z, int k, Scalar* x, Scalar* root = nullptr) {
  if (z[k - 1] > Scalar(0)) {
    const Scalar u = ellipsoid_root(e, z, k, root ? *root : Scalar(0));
    if (root) *root = u;
    const Scalar emin2 = e[k - 1] * e[k - 1];
    for (int i = 0; i < k; ++i) x[i] = e[i] * e[i] * z[i] / (u + (e[i] * e[i] - emin2));
    return;
  }
  if (k == 1) {  // a point on the one axis: the end on its side
    x[0] = e[0];
    return;
  }
  // No component along the smallest axis: at t = -e_min^2 the closest point may sit off the
  // plane of the others (then x_{k-1} > 0 closes the constraint), else it is in that plane.
  const Scalar emin2 = e[k - 1] * e[k - 1];
  Scalar rest = Scalar(1);
  bool off_plane = true;
  for (int i = 0; i < k - 1; ++i) {
    const Scalar denom = e[i] * e[i] - emin2;
    if (!(e[i] * z[i] < denom)) {
      off_plane = false;
      break;
    }
    x[i] = e[i] * e[i] * z[i] / denom;
    rest -= (x[i] / e[i]) * (x[i] / e[i]);
  }
  if (off_plane && rest > Scalar(0)) {
    x[k - 1] = e[k - 1] * std::sqrt(rest);
    return;
  }
  x[k - 1] = Scalar(0);
  ellipsoid_closest(e, z, k - 1, x);
}

}  // namespace detail

template <typename Scalar>
struct EllipsoidDistance {
  Scalar distance = Scalar(0);           // signed: negative inside
  Vec3<Scalar> gradient = Vec3<Scalar>::UnitZ();  // d distance / d x: the outward unit normal at p
  Vec3<Scalar> closest = Vec3<Scalar>::Zero();    // p, the closest surface point
};

namespace detail {
// ellipsoid_distance() into out (every field written). Inline: the search along a capsule's
// axis (segment_distance.hpp) evaluates it at one call site in its own frame.
template <typename Scalar>
SIDESTEP_ALWAYS_INLINE void ellipsoid_distance_at(const Vec3<Scalar>& c, const Vec3<Scalar>& semi,
                                                  const Mat3<Scalar>& rotation,
                                                  const Vec3<Scalar>& x, Scalar* root,
                                                  EllipsoidDistance<Scalar>& out) {
  const Vec3<Scalar> y = rotation.transpose() * (x - c);
  // Fold into the first octant and sort the axes by length, descending.
  int order[3] = {0, 1, 2};
  for (int i = 0; i < 2; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (semi[order[j]] > semi[order[i]]) {
        const int s = order[i];
        order[i] = order[j];
        order[j] = s;
      }
  Scalar e[3], z[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = semi[order[i]];
    z[i] = std::abs(y[order[i]]);
  }
  // The closest point p (sorted axes, first octant) and then the normal are formed where the
  // result keeps them (p in the gradient's place until the closest point is unfolded), then
  // turned into the base frame: no copies of them in this frame.
  Scalar* const p = out.gradient.data();
  ellipsoid_closest(e, z, 3, p, root);
  Vec3<Scalar>& closest = out.closest;
  for (int i = 0; i < 3; ++i) {
    const int a = order[i];
    closest[a] = (y[a] < Scalar(0) ? Scalar(-1) : Scalar(1)) * p[i];
  }
  Vec3<Scalar>& normal = out.gradient;
  Scalar level = Scalar(0);
  for (int i = 0; i < 3; ++i) {
    const int a = order[i];
    normal[a] = closest[a] / (e[i] * e[i]);
    level += (y[a] / e[i]) * (y[a] / e[i]);
  }
  const Scalar d = (y - closest).norm();
  out.distance = level < Scalar(1) ? -d : d;
  const Scalar nn = normal.norm();
  if (nn > Scalar(0)) {
    normal /= nn;
  } else {
    normal = Vec3<Scalar>::UnitZ();
  }
  out.gradient = rotation * normal;  // a product: Eigen evaluates it before it assigns
  out.closest = rotation * closest + c;
}
}  // namespace detail

// Signed distance from x to the ellipsoid with centre c, semi-axes `semi` (all > 0) and axes
// the columns of `rotation`, in the base frame. root (optional): the secular equation's root
// carried from one call to the next along a run of nearby points (ellipsoid_closest); start it
// at 0.
template <typename Scalar>
EllipsoidDistance<Scalar> ellipsoid_distance(const Vec3<Scalar>& c, const Vec3<Scalar>& semi,
                                             const Mat3<Scalar>& rotation, const Vec3<Scalar>& x,
                                             Scalar* root = nullptr) {
  EllipsoidDistance<Scalar> out;
  detail::ellipsoid_distance_at(c, semi, rotation, x, root, out);
  return out;
}

}  // namespace sidestep
