// The avoidance bump B(u) (docs/algorithm.md section 2; the paper's eqs. 4-8 corrected by
// erratum E1).
//
// Two cycloidal halves on u in [0, 4] with B(2) = 2:
//   rise  0 <= u <= 2:  B = u - sin(pi u)/pi,     B' = 1 - cos(pi u),  B'' =  pi sin(pi u)
//   fall  2 <= u <= 4:  B = 4 - u + sin(pi u)/pi, B' = cos(pi u) - 1,  B'' = -pi sin(pi u)
// B, B', B'' are continuous everywhere; B''' = +-pi^2 cos(pi u) jumps at u = 0, 2, 4.
#pragma once

#include <cmath>

#include "sidestep/profile.hpp"
#include "sidestep/sincos.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

inline constexpr double kBumpLength = 4.0;  // u runs over [0, 4]
inline constexpr double kBumpPeak = 2.0;    // B(2)

// At u exactly 2 the fall branch is used; at u = 0 the rise branch. Jerk is one-sided there.
template <typename Scalar>
ShapeValue<Scalar> bump(Scalar u) {
  if (!(u >= Scalar(0)) || u >= Scalar(4)) return {Scalar(0), Scalar(0), Scalar(0), Scalar(0)};
  const Scalar pi = kPi<Scalar>;
  Scalar s, c;
  sincos(pi * u, s, c);
  if (u < Scalar(2)) return {u - s / pi, Scalar(1) - c, pi * s, pi * pi * c};
  return {Scalar(4) - u + s / pi, c - Scalar(1), -pi * s, -pi * pi * c};
}

// B(u) alone, the same to the bit as bump(u).value, for half the trigonometry: what the
// trajectory's position and the window problem read at every sample.
template <typename Scalar>
Scalar bump_value(Scalar u) {
  if (!(u >= Scalar(0)) || u >= Scalar(4)) return Scalar(0);
  const Scalar pi = kPi<Scalar>;
  const Scalar s = sine(pi * u);
  return u < Scalar(2) ? u - s / pi : Scalar(4) - u + s / pi;
}

}  // namespace sidestep
