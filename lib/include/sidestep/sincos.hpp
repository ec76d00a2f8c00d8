// sin and cos of one angle together, by Cody-Waite reduction to [-pi/4, pi/4] and Taylor
// polynomials: within an ulp of the C library's for |x| <= 1e5 rad, and much cheaper on a
// Cortex-M, where newlib's sin and cos cost ~90 instructions each and GCC does not merge them.
// The platform profile can switch to the C library's (SIDESTEP_POLYNOMIAL_SINCOS, platform.hpp).
// Kinematics spends most of its time here.
#pragma once

#include <cmath>

#include "sidestep/platform.hpp"

namespace sidestep {

namespace detail {

// pi/2 split into parts whose products with a small integer are exact (Cody-Waite).
template <typename Scalar>
struct HalfPi;
template <>
struct HalfPi<double> {
  static constexpr double p1 = 1.5707963267341256e+00;   // 33 significant bits
  static constexpr double p2 = 6.07710050630396597660e-11;  // next 33 bits
  static constexpr double p3 = 2.02226624879595063154e-21;  // the rest
};
template <>
struct HalfPi<float> {
  static constexpr float p1 = 1.5703125f;                // 8 bits
  static constexpr float p2 = 4.83751296997070312500e-04f;
  static constexpr float p3 = 7.54978995489188216337e-08f;
};

// Taylor series on |r| <= pi/4: truncation error below 5e-17 (double), 2e-9 (float).
inline double sin_reduced(double r) {
  const double z = r * r;
  return r + r * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 +
         z * (-1.0 / 39916800 + z * (1.0 / 6227020800 + z * (-1.0 / 1307674368000.0)))))));
}
inline double cos_reduced(double r) {
  const double z = r * r;
  return 1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 +
         z * (-1.0 / 3628800 + z * (1.0 / 479001600 + z * (-1.0 / 87178291200.0 +
         z * (1.0 / 20922789888000.0))))))));
}
inline float sin_reduced(float r) {
  const float z = r * r;
  return r + r * z * (-1.0f / 6 + z * (1.0f / 120 + z * (-1.0f / 5040 + z * (1.0f / 362880))));
}
inline float cos_reduced(float r) {
  const float z = r * r;
  return 1.0f + z * (-0.5f + z * (1.0f / 24 + z * (-1.0f / 720 + z * (1.0f / 40320))));
}

// x = n pi/2 + r with |r| <= pi/4 (|x| <= 1e5).
template <typename Scalar>
inline Scalar reduce_quadrant(Scalar x, int& n) {
  // Nearest quadrant by an integer conversion (std::floor is a library call on baseline x86-64
  // and on soft targets).
  const Scalar q = x * Scalar(0.63661977236758134308);  // x / (pi/2)
  n = static_cast<int>(q + (q >= Scalar(0) ? Scalar(0.5) : Scalar(-0.5)));
  const Scalar k = static_cast<Scalar>(n);
  return ((x - k * HalfPi<Scalar>::p1) - k * HalfPi<Scalar>::p2) - k * HalfPi<Scalar>::p3;
}

}  // namespace detail

template <typename Scalar>
inline void polynomial_sincos(Scalar x, Scalar& s, Scalar& c) {
  if (!(std::abs(x) <= Scalar(1e5))) {  // far outside any joint range (or NaN): the C library
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  int n = 0;
  const Scalar r = detail::reduce_quadrant(x, n);
  const Scalar sr = detail::sin_reduced(r), cr = detail::cos_reduced(r);
  switch (static_cast<unsigned>(n) & 3u) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

// The sine alone, the same to the bit as polynomial_sincos's: one polynomial instead of two
// (the bump's value needs no cosine). Out of line: inlined into every caller of the bump's value
// it cost the Cortex-M7 image 3.1 KB of .text for no fewer instructions (16.16 M on paper_like,
// against 16.08 M so).
template <typename Scalar>
SIDESTEP_NOINLINE Scalar polynomial_sin(Scalar x) {
  if (!(std::abs(x) <= Scalar(1e5))) return std::sin(x);
  int n = 0;
  const Scalar r = detail::reduce_quadrant(x, n);
  switch (static_cast<unsigned>(n) & 3u) {
    case 0: return detail::sin_reduced(r);
    case 1: return detail::cos_reduced(r);
    case 2: return -detail::sin_reduced(r);
    default: return -detail::cos_reduced(r);
  }
}

// What kinematics and the bump call.
template <typename Scalar>
inline void sincos(Scalar x, Scalar& s, Scalar& c) {
#if SIDESTEP_POLYNOMIAL_SINCOS
  polynomial_sincos(x, s, c);
#else
  s = std::sin(x);
  c = std::cos(x);
#endif
}

// What the bump's value calls: the sine of the same pair sincos() gives.
template <typename Scalar>
inline Scalar sine(Scalar x) {
#if SIDESTEP_POLYNOMIAL_SINCOS
  return polynomial_sin(x);
#else
  return std::sin(x);
#endif
}

}  // namespace sidestep
