// The segment-to-obstacle distance of link capsules (segment_distance.hpp) against a search of
// the segment by point distances alone (the independent fact), for spheres and exact
// ellipsoids, segments passing by, touching, entering and lying inside; the gradients with
// respect to both end points against central differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

using Set = ObstacleSet<double, O>;

// The least point distance along the segment from values alone: 1000 samples, then a ternary
// search (200 rounds) between the best sample's neighbours. The signed distance to a convex set
// is convex along a line but has kinks inside (where two surface points are equally near), so
// sampling alone is only first-order accurate there.
double dense_minimum(const Set& set, int m, const Vec3<double>& a, const Vec3<double>& b) {
  const auto f = [&](double s) { return set.distance_to(m, a + (b - a) * s); };
  const int n = 1000;
  int best = 0;
  for (int i = 1; i <= n; ++i)
    if (f(double(i) / n) < f(double(best) / n)) best = i;
  double lo = std::max(0.0, double(best - 1) / n), hi = std::min(1.0, double(best + 1) / n);
  for (int r = 0; r < 200; ++r) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    (f(m1) < f(m2) ? hi : lo) = f(m1) < f(m2) ? m2 : m1;
  }
  return std::min({f(0.0), f(1.0), f(0.5 * (lo + hi)), f(double(best) / n)});
}

Set random_obstacle(Rng& rng, bool ellipsoid) {
  Set set;
  if (ellipsoid) {
    EXPECT_EQ(set.set_model(EllipsoidModel::exact), Status::ok);
    EXPECT_EQ(set.add(Obstacle<double>::ellipsoid(
                  rng.vec3(-0.2, 0.2), Vec3<double>(rng.uniform(0.02, 0.2), rng.uniform(0.01, 0.1), rng.uniform(0.005, 0.05)),
                  rng.vec3(-3, 3))),
              Status::ok);
  } else {
    EXPECT_EQ(set.add(Obstacle<double>::sphere(rng.vec3(-0.2, 0.2), rng.uniform(0.01, 0.2))), Status::ok);
  }
  return set;
}

TEST(SegmentDistance, MatchesDenseSamplingOfTheSegment) {
  Rng rng(606);
  double worst = 0;
  for (int k = 0; k < 120; ++k) {
    const bool ellipsoid = k % 2 == 1;
    const Set set = random_obstacle(rng, ellipsoid);
    // Segments through a point near the obstacle, of 1 cm to 1 m; some degenerate to a point.
    const Vec3<double> through = set[0].center + rng.vec3(-1, 1).normalized() * rng.uniform(0.0, 0.3);
    const Vec3<double> dir = rng.vec3(-1, 1).normalized();
    const double len = k % 17 == 0 ? 0.0 : rng.uniform(0.01, 1.0);
    const double at = rng.uniform(-1.2, 0.2);  // where along it `through` lies
    const Vec3<double> a = through + dir * (at * len), b = a + dir * len;
    const SegmentDistance<double> d = segment_distance(set, 0, a, b);
    const double dense = dense_minimum(set, 0, a, b);
    worst = std::max(worst, std::abs(d.distance - dense));
    EXPECT_NEAR(d.distance, dense, 1e-9) << (ellipsoid ? "ellipsoid " : "sphere ") << k;
    EXPECT_LE(d.distance, dense + 1e-12) << k;  // a point of the segment is at least this close
    EXPECT_GE(d.s, 0.0);
    EXPECT_LE(d.s, 1.0);
    EXPECT_NEAR(set.distance_to(0, a + d.s * (b - a)), d.distance, 1e-15) << k;
  }
  std::printf("segment distance: 120 segments, worst difference to the value search %.2e m\n", worst);
}

TEST(SegmentDistance, GradientsMatchCentralDifferences) {
  Rng rng(607);
  for (int k = 0; k < 80; ++k) {
    const Set set = random_obstacle(rng, k % 2 == 1);
    // Outside the obstacle (where the distance is smooth), at 1 cm to 30 cm.
    const Vec3<double> dir = rng.vec3(-1, 1).normalized();
    const Vec3<double> side = dir.unitOrthogonal();
    const Vec3<double> mid = set[0].center + side * (set[0].bounding_radius() + rng.uniform(0.01, 0.3));
    const double len = rng.uniform(0.05, 0.8);
    const Vec3<double> a = mid - dir * (rng.uniform(0.1, 0.9) * len), b = a + dir * len;
    const SegmentDistance<double> d = segment_distance(set, 0, a, b);
    ASSERT_GT(d.distance, 0.0);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      Vec3<double> ap = a, am = a, bp = b, bm = b;
      ap[i] += h;
      am[i] -= h;
      bp[i] += h;
      bm[i] -= h;
      const double da = (segment_distance(set, 0, ap, b).distance - segment_distance(set, 0, am, b).distance) / (2 * h);
      const double db = (segment_distance(set, 0, a, bp).distance - segment_distance(set, 0, a, bm).distance) / (2 * h);
      EXPECT_NEAR(d.grad_a[i], da, 1e-6) << k << " " << i;
      EXPECT_NEAR(d.grad_b[i], db, 1e-6) << k << " " << i;
    }
  }
}

}  // namespace
}  // namespace sidestep::test
