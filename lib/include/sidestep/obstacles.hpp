// Obstacles and the signed clearance of a point (docs/algorithm.md section 5).
//
// Clearance is the least signed distance from a point to any obstacle surface, negative inside.
// Ellipsoids use the paper's model by default: the bounding sphere of radius max(semi-axes)
// ("represented only by their major semi-axis"). EllipsoidModel::exact uses the exact distance
// to the ellipsoid's surface (ellipsoid_distance.hpp); spheres are the same under both.
#pragma once

#include <cmath>
#include <limits>

#include "sidestep/ellipsoid_distance.hpp"
#include "sidestep/status.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

enum class ObstacleShape : std::uint8_t { sphere, ellipsoid };
enum class EllipsoidModel : std::uint8_t { bounding_sphere, exact };

constexpr const char* to_string(EllipsoidModel m) {
  return m == EllipsoidModel::bounding_sphere ? "bounding_sphere" : "exact";
}

template <typename Scalar>
struct Obstacle {
  ObstacleShape shape = ObstacleShape::sphere;
  Vec3<Scalar> center = Vec3<Scalar>::Zero();
  Vec3<Scalar> semi_axes = Vec3<Scalar>::Zero();  // sphere: all three equal the radius
  Mat3<Scalar> rotation = Mat3<Scalar>::Identity();  // ellipsoid axes in the base frame

  static Obstacle sphere(const Vec3<Scalar>& c, Scalar r) {
    Obstacle o;
    o.shape = ObstacleShape::sphere;
    o.center = c;
    o.semi_axes = Vec3<Scalar>::Constant(r);
    return o;
  }

  // rpy = (roll, pitch, yaw) in radians, rotation = Rz(yaw) Ry(pitch) Rx(roll).
  static Obstacle ellipsoid(const Vec3<Scalar>& c, const Vec3<Scalar>& semi,
                            const Vec3<Scalar>& rpy) {
    Obstacle o;
    o.shape = ObstacleShape::ellipsoid;
    o.center = c;
    o.semi_axes = semi;
    o.rotation = rotation_from_rpy(rpy);
    return o;
  }

  // The same obstacle in another scalar type (the rotation converted, not recomputed).
  template <typename T>
  Obstacle<T> cast() const {
    Obstacle<T> o;
    o.shape = shape;
    o.center = center.template cast<T>();
    o.semi_axes = semi_axes.template cast<T>();
    o.rotation = rotation.template cast<T>();
    return o;
  }

  // Radius of the sphere that stands in for this obstacle (the bounding-sphere model).
  Scalar bounding_radius() const { return semi_axes.maxCoeff(); }

  bool valid() const {
    return center.allFinite() && semi_axes.allFinite() && rotation.allFinite() &&
           semi_axes.minCoeff() >= Scalar(0);
  }
};

// Result of a clearance query: the distance, its gradient with respect to the point, and which
// obstacle is closest (-1 when the set is empty).
template <typename Scalar>
struct ClearanceValue {
  Scalar distance;
  Vec3<Scalar> gradient;
  int obstacle;
};

template <typename Scalar, int MaxObstacles>
class ObstacleSet {
 public:
  static constexpr int kMaxObstacles = MaxObstacles;

  Status add(const Obstacle<Scalar>& o) {
    if (count_ >= MaxObstacles) return Status::capacity_exceeded;
    if (!o.valid() || (model_ == EllipsoidModel::exact && !exact_ready(o))) return Status::invalid_obstacle;
    obstacles_[count_++] = o;
    return Status::ok;
  }
  void clear() { count_ = 0; }
  // Keeps obstacles [0, count) and drops the later ones (e.g. those added for a refused replan);
  // a count at or above size() keeps them all. invalid_value for a negative count.
  Status truncate(int count) {
    if (count < 0) return Status::invalid_value;
    if (count < count_) count_ = count;
    return Status::ok;
  }

  // The exact model needs every ellipsoid's semi-axes > 0 (a flat one has no inside to sign
  // the distance by): invalid_obstacle names one that has not, and the model stays as it was.
  Status set_model(EllipsoidModel m) {
    if (m == EllipsoidModel::exact)
      for (int i = 0; i < count_; ++i)
        if (!exact_ready(obstacles_[i])) return Status::invalid_obstacle;
    model_ = m;
    return Status::ok;
  }

  int size() const { return count_; }
  const Obstacle<Scalar>& operator[](int i) const { return obstacles_[i]; }
  EllipsoidModel model() const { return model_; }

  // True when obstacle i's distance is the exact one to an ellipsoid (not a sphere's).
  bool exact_ellipsoid(int i) const {
    return model_ == EllipsoidModel::exact && obstacles_[i].shape == ObstacleShape::ellipsoid;
  }

  // Signed distance of x to obstacle i's surface under the current model.
  Scalar distance_to(int i, const Vec3<Scalar>& x) const {
    const Obstacle<Scalar>& o = obstacles_[i];
    if (exact_ellipsoid(i)) return ellipsoid_distance(o.center, o.semi_axes, o.rotation, x).distance;
    return (x - o.center).norm() - o.bounding_radius();
  }

  // Signed distance to obstacle i and its gradient (the outward normal; +z at a sphere's
  // centre).
  ClearanceValue<Scalar> distance_gradient(int i, const Vec3<Scalar>& x) const {
    const Obstacle<Scalar>& o = obstacles_[i];
    if (exact_ellipsoid(i)) {
      const EllipsoidDistance<Scalar> e = ellipsoid_distance(o.center, o.semi_axes, o.rotation, x);
      return {e.distance, e.gradient, i};
    }
    const Vec3<Scalar> r = x - o.center;
    const Scalar len = r.norm();
    return {len - o.bounding_radius(),
            len > Scalar(0) ? Vec3<Scalar>(r / len) : Vec3<Scalar>::UnitZ(), i};
  }

  // Least signed distance to any obstacle (+infinity for an empty set).
  Scalar clearance(const Vec3<Scalar>& x) const {
    Scalar best = std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < count_; ++i) {
      const Scalar d = distance_to(i, x);
      if (d < best) best = d;
    }
    return best;
  }

  // Least signed distance and its gradient. The gradient is the outward unit normal of the
  // closest obstacle at x; at a sphere's exact centre it is undefined and +z is returned.
  ClearanceValue<Scalar> clearance_gradient(const Vec3<Scalar>& x) const {
    ClearanceValue<Scalar> out{std::numeric_limits<Scalar>::infinity(), Vec3<Scalar>::Zero(), -1};
    for (int i = 0; i < count_; ++i) {
      const ClearanceValue<Scalar> c = distance_gradient(i, x);
      if (c.distance < out.distance) out = c;
    }
    return out;
  }

 private:
  static bool exact_ready(const Obstacle<Scalar>& o) {
    return o.shape == ObstacleShape::sphere || o.semi_axes.minCoeff() > Scalar(0);
  }

  Obstacle<Scalar> obstacles_[static_cast<std::size_t>(MaxObstacles)];
  int count_ = 0;
  EllipsoidModel model_ = EllipsoidModel::bounding_sphere;
};

}  // namespace sidestep
