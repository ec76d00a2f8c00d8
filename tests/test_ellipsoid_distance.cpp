// The exact point-to-ellipsoid distance (ellipsoid_distance.hpp) against a slow independent
// method: the nearest of a dense grid of surface points, refined by repeated local grids. Random
// points far away, near the surface on both sides, inside, on and near the axes, for ellipsoids
// from spheres to nearly degenerate ones; the gradient against central differences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

// min over the surface of |y - p(u, v)|, p = (a cos v cos u, b cos v sin u, c sin v): a 360 x 180
// grid, then from each of its 12 best points 30 rounds of an 11 x 11 grid around the best so
// far, each 3 times finer (a flattened ellipsoid makes the distance very anisotropic in (u, v),
// so one seed and a fast zoom can stall).
double slow_polar(const Vec3<double>& semi, const Vec3<double>& y) {
  const auto dist = [&](double u, double v) {
    const Vec3<double> p(semi[0] * std::cos(v) * std::cos(u), semi[1] * std::cos(v) * std::sin(u),
                         semi[2] * std::sin(v));
    return (y - p).norm();
  };
  const int nu = 360, nv = 180, seeds = 12;
  double seed_d[seeds], seed_u[seeds], seed_v[seeds];
  for (int i = 0; i < seeds; ++i) seed_d[i] = 1e300;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j <= nv; ++j) {
      const double u = -kPi<double> + 2 * kPi<double> * i / nu;
      const double v = -kPi<double> / 2 + kPi<double> * j / nv;
      const double d = dist(u, v);
      int worst = 0;
      for (int s = 1; s < seeds; ++s)
        if (seed_d[s] > seed_d[worst]) worst = s;
      if (d < seed_d[worst]) {
        seed_d[worst] = d;
        seed_u[worst] = u;
        seed_v[worst] = v;
      }
    }
  double best = 1e300;
  for (int s = 0; s < seeds; ++s) {
    double bu = seed_u[s], bv = seed_v[s], bd = seed_d[s];
    double su = 2 * kPi<double> / nu, sv = kPi<double> / nv;
    for (int round = 0; round < 30; ++round) {
      const double cu = bu, cv = bv;
      for (int i = -5; i <= 5; ++i)
        for (int j = -5; j <= 5; ++j) {
          const double u = cu + su * i / 2.5, v = cv + sv * j / 2.5;
          const double d = dist(u, v);
          if (d < bd) {
            bd = d;
            bu = u;
            bv = v;
          }
        }
      su /= 3;
      sv /= 3;
    }
    if (bd < best) best = bd;
  }
  return best;
}

// The parametrisation is singular at its poles (v = +-pi/2), where a grid in u collapses: the
// least over the three choices of the polar axis.
double slow_unsigned_distance(const Vec3<double>& semi, const Vec3<double>& y) {
  double best = 1e300;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    best = std::min(best, slow_polar(Vec3<double>(semi[b], semi[c], semi[a]), Vec3<double>(y[b], y[c], y[a])));
  }
  return best;
}

struct Shape {
  Vec3<double> semi;
  const char* name;
};

TEST(EllipsoidDistance, MatchesASlowIndependentMethod) {
  const Shape shapes[] = {{{0.3, 0.2, 0.1}, "general"},
                          {{0.1, 0.1, 0.1}, "sphere"},
                          {{0.2, 0.2, 0.05}, "oblate"},
                          {{0.05, 0.05, 0.3}, "prolate"},
                          {{0.1, 0.1 * (1 + 1e-9), 0.1 * (1 - 1e-9)}, "nearly a sphere"},
                          {{0.25, 0.0501, 0.05}, "nearly degenerate pair"},
                          {{0.3, 0.2, 0.002}, "flat"}};
  Rng rng(2718);
  Rng nearby(2719);  // its own stream: the points of rng stay those the slow method was checked on
  double worst = 0;
  int cases = 0;
  for (const Shape& sh : shapes) {
    const Vec3<double> c = rng.vec3(-0.5, 0.5);
    const Mat3<double> R = rotation_from_rpy(rng.vec3(-3, 3));
    for (int k = 0; k < 40; ++k) {
      Vec3<double> y;  // in the ellipsoid's frame
      const int kind = k % 5;
      if (kind == 0) {  // far away
        y = rng.vec3(-1, 1).normalized() * rng.uniform(0.5, 3.0);
      } else if (kind == 1 || kind == 2) {  // near the surface, outside / inside
        const Vec3<double> dir = rng.vec3(-1, 1).normalized();
        const Vec3<double> on = sh.semi.cwiseProduct(dir);  // on the surface: |dir| = 1
        const Vec3<double> n = on.cwiseQuotient(sh.semi.cwiseProduct(sh.semi)).normalized();
        y = on + n * (kind == 1 ? 1 : -1) * rng.uniform(1e-9, 1e-3) * sh.semi.minCoeff();
      } else if (kind == 3) {  // inside, anywhere
        y = rng.vec3(-1, 1).cwiseProduct(sh.semi) * 0.57;
      } else {  // on or next to the axes
        y = rng.vec3(-1, 1) * rng.uniform(0.01, 0.6);
        const int a = rng.integer(0, 2), b = (a + 1 + rng.integer(0, 1)) % 3;
        y[a] = rng.integer(0, 1) ? 0.0 : 1e-12;
        if (k % 10 == 4) y[b] = 0.0;
      }
      const Vec3<double> x = c + R * y;
      const EllipsoidDistance<double> e = ellipsoid_distance(c, sh.semi, R, x);
      const double level = y.cwiseQuotient(sh.semi).squaredNorm();
      const double slow = slow_unsigned_distance(sh.semi, y);
      const double err = std::abs(std::abs(e.distance) - slow);
      worst = std::max(worst, err);
      ++cases;
      EXPECT_LE(err, 1e-9) << sh.name << " case " << k << " y " << y.transpose()
                           << " exact - slow " << std::abs(e.distance) - slow;
      if (level > 1 + 1e-12) {
        EXPECT_GT(e.distance, 0) << sh.name << " " << k;
      }
      if (level < 1 - 1e-12) {
        EXPECT_LT(e.distance, 0) << sh.name << " " << k;
      }
      // The closest point is on the surface and at the distance reported.
      const Vec3<double> p = R.transpose() * (e.closest - c);
      EXPECT_NEAR(p.cwiseQuotient(sh.semi).squaredNorm(), 1.0, 1e-9) << sh.name << " " << k;
      EXPECT_NEAR((x - e.closest).norm(), std::abs(e.distance), 1e-12) << sh.name << " " << k;
      EXPECT_NEAR(e.gradient.norm(), 1.0, 1e-12);
      // Started from another point's root (the searches along a capsule carry it from point to
      // point), near and far: the same distance, and as accurate.
      for (const double spread : {1e-6, 1e-2, 1.0}) {
        double root = 0.0;
        (void)ellipsoid_distance(c, sh.semi, R, Vec3<double>(x + nearby.vec3(-1, 1) * spread), &root);
        const EllipsoidDistance<double> g = ellipsoid_distance(c, sh.semi, R, x, &root);
        EXPECT_NEAR(g.distance, e.distance, 1e-12) << sh.name << " case " << k << " spread " << spread;
        EXPECT_LE(std::abs(std::abs(g.distance) - slow), 1e-9) << sh.name << " case " << k;
      }
      // Never nearer than the bounding sphere says (the ellipsoid lies inside it).
      EXPECT_GE(e.distance, y.norm() - sh.semi.maxCoeff() - 1e-12) << sh.name << " " << k;
    }
  }
  std::printf("exact ellipsoid distance: %d points, worst difference to the slow method %.2e m\n",
              cases, worst);
}

// Outside, and inside away from the medial set, the distance is smooth: its gradient against
// central differences.
TEST(EllipsoidDistance, GradientMatchesCentralDifferences) {
  Rng rng(31);
  for (int k = 0; k < 200; ++k) {
    const Vec3<double> semi(rng.uniform(0.02, 0.3), rng.uniform(0.02, 0.3), rng.uniform(0.02, 0.3));
    const Vec3<double> c = rng.vec3(-0.5, 0.5);
    const Mat3<double> R = rotation_from_rpy(rng.vec3(-3, 3));
    const Vec3<double> dir = rng.vec3(-1, 1).normalized();
    // Outside at 1 mm to 1 m, or inside within a tenth of the smallest semi-axis of the surface.
    const Vec3<double> on = semi.cwiseProduct(dir);  // on the surface: |dir| = 1
    const Vec3<double> n = on.cwiseQuotient(semi.cwiseProduct(semi)).normalized();
    const double off = k % 2 == 0 ? rng.uniform(1e-3, 1.0) : -rng.uniform(0.0, 0.1) * semi.minCoeff();
    const Vec3<double> x = c + R * (on + off * n);
    const EllipsoidDistance<double> e = ellipsoid_distance(c, semi, R, x);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      Vec3<double> a = x, b = x;
      a[i] += h;
      b[i] -= h;
      const double fd = (ellipsoid_distance(c, semi, R, a).distance -
                         ellipsoid_distance(c, semi, R, b).distance) / (2 * h);
      EXPECT_NEAR(e.gradient[i], fd, 1e-6) << k << " " << i;
    }
  }
}

// A sphere is an ellipsoid with equal axes: the exact distance is |x - c| - r.
TEST(EllipsoidDistance, SphereIsTheClosedForm) {
  Rng rng(4);
  for (int k = 0; k < 100; ++k) {
    const double r = rng.uniform(0.01, 0.5);
    const Vec3<double> c = rng.vec3(-1, 1), x = rng.vec3(-2, 2);
    const EllipsoidDistance<double> e =
        ellipsoid_distance(c, Vec3<double>(Vec3<double>::Constant(r)), rotation_from_rpy(rng.vec3(-3, 3)), x);
    EXPECT_NEAR(e.distance, (x - c).norm() - r, 1e-13);
  }
}

}  // namespace
}  // namespace sidestep::test
