// The 3-4-5 point-to-point profile S(tau) (docs/algorithm.md section 1, paper eqs. 1-3).
#pragma once

namespace sidestep {

// Value and derivatives with respect to the argument of a one-dimensional shape function.
template <typename Scalar>
struct ShapeValue {
  Scalar value;
  Scalar d1;
  Scalar d2;
  Scalar d3;
};

// S(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1]; held at 0 before and 1 after, where every
// derivative is zero (S is C2 at both ends, so holding is continuous up to the acceleration).
template <typename Scalar>
constexpr ShapeValue<Scalar> profile345(Scalar tau) {
  if (tau <= Scalar(0)) return {Scalar(0), Scalar(0), Scalar(0), Scalar(0)};
  if (tau >= Scalar(1)) return {Scalar(1), Scalar(0), Scalar(0), Scalar(0)};
  const Scalar t2 = tau * tau;
  const Scalar t3 = t2 * tau;
  // Horner forms of the polynomial and its derivatives.
  return {t3 * (Scalar(10) + tau * (Scalar(-15) + Scalar(6) * tau)),
          t2 * (Scalar(30) + tau * (Scalar(-60) + Scalar(30) * tau)),
          tau * (Scalar(60) + tau * (Scalar(-180) + Scalar(120) * tau)),
          Scalar(60) + tau * (Scalar(-360) + Scalar(360) * tau)};
}

}  // namespace sidestep
