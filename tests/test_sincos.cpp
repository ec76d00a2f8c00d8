// The library's polynomial sin/cos pair (used on bare-metal targets) against the C library's,
// over joint-angle ranges and beyond.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

TEST(Sincos, MatchesTheCLibraryToAnUlpOrTwo) {
  Rng rng(81);
  double worst = 0;
  float worst_f = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = rng.uniform(-50.0, 50.0);
    double s, c;
    polynomial_sincos(x, s, c);
    worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    const float xf = static_cast<float>(x);
    float sf, cf;
    polynomial_sincos(xf, sf, cf);
    worst_f = std::max({worst_f, std::abs(sf - std::sin(xf)), std::abs(cf - std::cos(xf))});
  }
  EXPECT_LT(worst, 3e-16);
  EXPECT_LT(worst_f, 2.5e-7f);
}

TEST(Sincos, QuadrantsExactPointsAndFallback) {
  for (int q = -8; q <= 8; ++q) {
    const double x = q * kPi<double> / 2;
    double s, c;
    polynomial_sincos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 1e-15) << q;
    EXPECT_NEAR(c, std::cos(x), 1e-15) << q;
  }
  double s, c;
  polynomial_sincos(1e7, s, c);  // outside the reduced range: the C library answers
  EXPECT_EQ(s, std::sin(1e7));
  EXPECT_EQ(c, std::cos(1e7));
  polynomial_sincos(std::nan(""), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

// The sine alone is polynomial_sincos's sine to the bit (the bump's value reads it, and plans
// must not depend on which of the two a caller used), in every quadrant and at the fallback.
TEST(Sincos, SineAloneIsTheSameToTheBit) {
  Rng rng(82);
  for (int k = 0; k < 100000; ++k) {
    const double x = k % 10 == 0 ? rng.uniform(-2e5, 2e5) : rng.uniform(-20.0, 20.0);
    double s, c;
    polynomial_sincos(x, s, c);
    ASSERT_EQ(polynomial_sin(x), s) << x;
    const float xf = static_cast<float>(x);
    float sf, cf;
    polynomial_sincos(xf, sf, cf);
    ASSERT_EQ(polynomial_sin(xf), sf) << xf;
  }
  EXPECT_TRUE(std::isnan(polynomial_sin(std::nan(""))));
}

}  // namespace
}  // namespace sidestep::test
