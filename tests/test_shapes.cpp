// The 3-4-5 profile S and the corrected bump B (docs/algorithm.md 1-2): values, derivatives against
// finite differences, continuity, and the jerk jumps the design accepts.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

TEST(Profile345, EndpointsAndPeaks) {
  EXPECT_EQ(profile345(0.0).value, 0.0);
  EXPECT_EQ(profile345(1.0).value, 1.0);
  EXPECT_NEAR(profile345(0.5).value, 0.5, 1e-15);
  // Peak velocity 1.875 at tau = 1/2; peak |acceleration| 5.7735 at tau = 1/2 -+ sqrt(3)/6.
  EXPECT_NEAR(profile345(0.5).d1, 1.875, 1e-14);
  EXPECT_NEAR(profile345(0.5 - std::sqrt(3.0) / 6).d2, 5.7735, 1e-4);
  for (double tau : {-1.0, 0.0, 1.0, 2.0}) {
    EXPECT_NEAR(profile345(tau).d1, 0.0, 1e-14);
    EXPECT_NEAR(profile345(tau).d2, 0.0, 1e-13);
  }
}

TEST(Profile345, DerivativesMatchFiniteDifferences) {
  Rng rng(11);
  for (int k = 0; k < 200; ++k) {
    const double tau = rng.uniform(0.01, 0.99);
    const double h = 1e-6;
    EXPECT_NEAR(profile345(tau).d1, central_difference([](double x) { return profile345(x).value; }, tau, h), 1e-7);
    EXPECT_NEAR(profile345(tau).d2, central_difference([](double x) { return profile345(x).d1; }, tau, h), 1e-6);
    EXPECT_NEAR(profile345(tau).d3, central_difference([](double x) { return profile345(x).d2; }, tau, h), 1e-6);
  }
}

TEST(Bump, ShapeAndPeak) {
  EXPECT_EQ(bump(0.0).value, 0.0);
  EXPECT_NEAR(bump(2.0).value, 2.0, 1e-15);
  EXPECT_NEAR(bump(4.0 - 1e-12).value, 0.0, 1e-11);
  EXPECT_EQ(bump(-0.5).value, 0.0);
  EXPECT_EQ(bump(4.5).value, 0.0);
  // B >= 0 and symmetric about the apex.
  Rng rng(5);
  for (int k = 0; k < 100; ++k) {
    const double u = rng.uniform(0.0, 2.0);
    EXPECT_GE(bump(u).value, 0.0);
    EXPECT_NEAR(bump(u).value, bump(4.0 - u).value, 1e-12);
  }
}

// bump_value (what position() and the window problem read) is bump().value to the bit, on both
// branches, at the ends and outside [0, 4].
TEST(Bump, ValueAloneIsTheSameToTheBit) {
  Rng rng(6);
  for (int k = 0; k < 20000; ++k) {
    const double u = rng.uniform(-0.5, 4.5);
    ASSERT_EQ(bump_value(u), bump(u).value) << u;
    const float uf = static_cast<float>(u);
    ASSERT_EQ(bump_value(uf), bump(uf).value) << uf;
  }
  for (const double u : {0.0, 2.0, 4.0, -0.0, std::nan("")}) EXPECT_EQ(bump_value(u), bump(u).value) << u;
}

TEST(Bump, DerivativesMatchFiniteDifferences) {
  Rng rng(12);
  for (int k = 0; k < 400; ++k) {
    double u = rng.uniform(0.0, 4.0);
    if (std::abs(u - 2.0) < 1e-3 || u < 1e-3 || u > 4 - 1e-3) u += 0.01;  // stay off the joints
    const double h = 1e-6;
    EXPECT_NEAR(bump(u).d1, central_difference([](double x) { return bump(x).value; }, u, h), 1e-7) << u;
    EXPECT_NEAR(bump(u).d2, central_difference([](double x) { return bump(x).d1; }, u, h), 1e-6) << u;
    EXPECT_NEAR(bump(u).d3, central_difference([](double x) { return bump(x).d2; }, u, h), 1e-5) << u;
  }
}

TEST(Bump, IsC2AtEveryJointAndJerkJumpsAsDesigned) {
  const double e = 1e-9;
  const double pi2 = kPi<double> * kPi<double>;
  for (double u : {0.0, 2.0, 4.0}) {
    const ShapeValue<double> lo = bump(u - e);
    const ShapeValue<double> hi = bump(u + e);
    EXPECT_NEAR(lo.value, hi.value, 1e-8) << u;
    EXPECT_NEAR(lo.d1, hi.d1, 1e-8) << u;
    EXPECT_NEAR(lo.d2, hi.d2, 1e-7) << u;
  }
  // B''' = +-pi^2 cos(pi u): 0 -> pi^2 at u = 0, pi^2 -> -pi^2 at the apex, -pi^2 -> 0 at u = 4.
  EXPECT_NEAR(bump(e).d3 - bump(-e).d3, pi2, 1e-6);
  EXPECT_NEAR(bump(2 + e).d3 - bump(2 - e).d3, -2 * pi2, 1e-6);
  EXPECT_NEAR(bump(4 + e).d3 - bump(4 - e).d3, pi2, 1e-6);
}

TEST(Bump, FloatAgreesWithDouble) {
  Rng rng(13);
  for (int k = 0; k < 100; ++k) {
    const double u = rng.uniform(0.0, 4.0);
    const ShapeValue<float> f = bump(static_cast<float>(u));
    const ShapeValue<double> d = bump(static_cast<double>(static_cast<float>(u)));
    EXPECT_NEAR(f.value, d.value, 2e-6);
    EXPECT_NEAR(f.d1, d.d1, 2e-6);
    EXPECT_NEAR(f.d2, d.d2, 1e-5);
  }
}

}  // namespace
}  // namespace sidestep::test
