// Obstacles and clearance (docs/algorithm.md 5): signed distances, the bounding-sphere model of an
// ellipsoid, and the clearance gradient against finite differences.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

using Set = ObstacleSet<double, O>;

TEST(Obstacles, SignedDistanceToSpheres) {
  Set s;
  ASSERT_EQ(s.add(Obstacle<double>::sphere({0, 0, 0}, 0.5)), Status::ok);
  ASSERT_EQ(s.add(Obstacle<double>::sphere({2, 0, 0}, 0.25)), Status::ok);
  EXPECT_NEAR(s.clearance({0, 0, 1.5}), 1.0, 1e-15);
  EXPECT_NEAR(s.clearance({0.1, 0, 0}), -0.4, 1e-15);  // inside: negative
  EXPECT_NEAR(s.clearance({1.5, 0, 0}), 0.25, 1e-15);  // the second sphere is nearer
  EXPECT_EQ(s.clearance_gradient({1.5, 0, 0}).obstacle, 1);
}

TEST(Obstacles, EllipsoidUsesItsBoundingSphereByDefault) {
  Set s;
  const Vec3<double> rpy(0.3, -0.2, 0.8);
  ASSERT_EQ(s.add(Obstacle<double>::ellipsoid({1, 1, 1}, {0.06, 0.036, 0.024}, rpy)), Status::ok);
  EXPECT_EQ(s.model(), EllipsoidModel::bounding_sphere);
  EXPECT_NEAR(s.clearance({1, 1, 2}), 1.0 - 0.06, 1e-15);
  // The exact model: the true surface distance, here along the semi-axis 0.06 (no rotation needed
  // to see it: the point lies on the body x axis).
  ASSERT_EQ(s.set_model(EllipsoidModel::exact), Status::ok);
  const Vec3<double> along = Vec3<double>(1, 1, 1) + s[0].rotation.col(1) * 0.5;
  EXPECT_NEAR(s.clearance(along), 0.5 - 0.036, 1e-13);
  EXPECT_NEAR(s.clearance({1, 1, 2}), ellipsoid_distance(s[0].center, s[0].semi_axes, s[0].rotation,
                                                         Vec3<double>(1, 1, 2)).distance, 0.0);
  EXPECT_GT(s.clearance({1, 1, 2}), 1.0 - 0.06);  // never nearer than the bounding sphere
  // A flat ellipsoid has no inside to sign by: refused under the exact model, either way round.
  Set flat;
  ASSERT_EQ(flat.add(Obstacle<double>::ellipsoid({0, 0, 0}, {0.1, 0.05, 0.0}, rpy)), Status::ok);
  EXPECT_EQ(flat.set_model(EllipsoidModel::exact), Status::invalid_obstacle);
  EXPECT_EQ(flat.model(), EllipsoidModel::bounding_sphere);
  flat.clear();
  ASSERT_EQ(flat.set_model(EllipsoidModel::exact), Status::ok);
  EXPECT_EQ(flat.add(Obstacle<double>::ellipsoid({0, 0, 0}, {0.1, 0.05, 0.0}, rpy)), Status::invalid_obstacle);
  ASSERT_EQ(s.set_model(EllipsoidModel::bounding_sphere), Status::ok);
  // The rotation from rpy is proper and orthonormal.
  const Mat3<double> R = s[0].rotation;
  EXPECT_LT((R.transpose() * R - Mat3<double>::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  // Rz(yaw) Ry(pitch) Rx(roll): the first column is (cy cp, sy cp, -sp).
  EXPECT_NEAR(R(2, 0), -std::sin(-0.2), 1e-15);
  EXPECT_NEAR(R(0, 0), std::cos(0.8) * std::cos(-0.2), 1e-15);
}

// Obstacle::cast converts the geometry (the rotation is converted, not recomputed).
TEST(Obstacles, CastKeepsTheGeometry) {
  const Obstacle<double> e = Obstacle<double>::ellipsoid({0.1, 0.2, 0.3}, {0.05, 0.03, 0.02}, {0.1, 0.2, 0.5});
  const Obstacle<float> f = e.cast<float>();
  EXPECT_EQ(f.shape, ObstacleShape::ellipsoid);
  EXPECT_EQ(f.center, e.center.cast<float>());
  EXPECT_EQ(f.semi_axes, e.semi_axes.cast<float>());
  EXPECT_EQ(f.rotation, e.rotation.cast<float>());
  EXPECT_FLOAT_EQ(f.bounding_radius(), 0.05f);
}

TEST(Obstacles, ClearanceGradientMatchesFiniteDifferences) {
  Rng rng(41);
  for (int trial = 0; trial < 200; ++trial) {
    Set s;
    const int m = rng.integer(1, O);
    for (int i = 0; i < m; ++i) {
      if (rng.integer(0, 1))
        EXPECT_EQ(s.add(Obstacle<double>::sphere(rng.vec3(-1, 1), rng.uniform(0.01, 0.3))), Status::ok);
      else
        EXPECT_EQ(s.add(Obstacle<double>::ellipsoid(rng.vec3(-1, 1), rng.vec3(0.01, 0.3), rng.vec3(-3, 3))), Status::ok);
    }
    const Vec3<double> x = rng.vec3(-1.5, 1.5);
    const ClearanceValue<double> c = s.clearance_gradient(x);
    EXPECT_NEAR(c.distance, s.clearance(x), 1e-15);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-7;
      Vec3<double> xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      // Where two obstacles tie the minimum is not differentiable; skip those rare points.
      const double fd = (s.clearance(xp) - s.clearance(xm)) / (2 * h);
      Vec3<double> e = Vec3<double>::Zero();
      e[k] = 1;
      if (std::abs(s.clearance(xp) + s.clearance(xm) - 2 * c.distance) > 1e-9) continue;
      EXPECT_NEAR(c.gradient.dot(e), fd, 1e-6);
    }
  }
}

TEST(Obstacles, RejectsBadGeometryAndOverflow) {
  Set s;
  EXPECT_EQ(s.add(Obstacle<double>::sphere({0, 0, 0}, -0.1)), Status::invalid_obstacle);
  EXPECT_EQ(s.add(Obstacle<double>::sphere({std::nan(""), 0, 0}, 0.1)), Status::invalid_obstacle);
  for (int i = 0; i < O; ++i) EXPECT_EQ(s.add(Obstacle<double>::sphere({0, 0, 0}, 0.1)), Status::ok);
  EXPECT_EQ(s.add(Obstacle<double>::sphere({0, 0, 0}, 0.1)), Status::capacity_exceeded);
  Set empty;
  EXPECT_TRUE(std::isinf(empty.clearance({0, 0, 0})));
  EXPECT_EQ(empty.clearance_gradient({0, 0, 0}).obstacle, -1);
}

TEST(Obstacles, TruncateKeepsTheFirstAndRefusesANegativeCount) {
  Set s;
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(s.add(Obstacle<double>::sphere({0.1 * i, 0, 0}, 0.1)), Status::ok);
  EXPECT_EQ(s.truncate(-1), Status::invalid_value);
  EXPECT_EQ(s.size(), 3);
  EXPECT_EQ(s.truncate(5), Status::ok);  // more than there are: all kept
  EXPECT_EQ(s.size(), 3);
  EXPECT_EQ(s.truncate(2), Status::ok);
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(s[1].center.x(), 0.1);
  EXPECT_EQ(s.truncate(0), Status::ok);
  EXPECT_EQ(s.size(), 0);
}

}  // namespace
}  // namespace sidestep::test
