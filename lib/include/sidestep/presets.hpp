// Robot presets (docs/algorithm.md section 10) and published tables used in tests and scenarios.
#pragma once

#include <cstring>

#include "sidestep/robot.hpp"

namespace sidestep {

namespace detail {
template <typename Scalar>
constexpr Scalar deg(double d) {
  return static_cast<Scalar>(d * 3.141592653589793238462643383279502884 / 180.0);
}
template <typename Scalar>
constexpr Scalar rad(double r) {
  return static_cast<Scalar>(r);
}
// A preset's table is a constant of this file: configuring it cannot fail (a test configures
// every preset and checks the status), so the status is asserted rather than returned.
template <typename Scalar, int MaxJoints>
Robot<Scalar, MaxJoints> preset(DhConvention convention, const DhJoint<Scalar>* table, int count,
                                const Vec3<Scalar>& tool = Vec3<Scalar>::Zero()) {
  Robot<Scalar, MaxJoints> r;
  const Status st = r.configure(convention, table, count, tool);
  SIDESTEP_ASSERT(st == Status::ok);
  (void)st;
  return r;
}
}  // namespace detail

// MELFA RV-1A reconstructed in Craig's convention (erratum E2). Tool: origin of frame 6.
// At q = (0, 0, pi/2, 0, 0, 0) the tip is at (0.232, 0, 0.640).
template <typename Scalar, int MaxJoints>
Robot<Scalar, MaxJoints> melfa_rv1a() {
  static_assert(MaxJoints >= 6, "melfa_rv1a has 6 joints");
  using detail::deg;
  using detail::rad;
  constexpr double hp = 1.5707963267948966;
  constexpr double pi = 3.141592653589793;
  const DhJoint<Scalar> t[6] = {
      {rad<Scalar>(0), rad<Scalar>(0), rad<Scalar>(0.300), rad<Scalar>(0), deg<Scalar>(-150),
       deg<Scalar>(150)},
      {rad<Scalar>(-hp), rad<Scalar>(0), rad<Scalar>(0), rad<Scalar>(-hp), deg<Scalar>(-60),
       deg<Scalar>(120)},
      {rad<Scalar>(0), rad<Scalar>(0.250), rad<Scalar>(0), rad<Scalar>(-hp), deg<Scalar>(60),
       deg<Scalar>(155)},
      {rad<Scalar>(-hp), rad<Scalar>(0.090), rad<Scalar>(0.160), rad<Scalar>(0),
       deg<Scalar>(-160), deg<Scalar>(160)},
      {rad<Scalar>(hp), rad<Scalar>(0), rad<Scalar>(0), rad<Scalar>(0), deg<Scalar>(-90),
       deg<Scalar>(90)},
      {rad<Scalar>(-hp), rad<Scalar>(0), rad<Scalar>(0.072), rad<Scalar>(pi), deg<Scalar>(-200),
       deg<Scalar>(200)},
  };
  return detail::preset<Scalar, MaxJoints>(DhConvention::modified, t, 6);
}

// Table 1 of the paper exactly as printed (Craig convention, no offsets, no limits). All axes
// are parallel: the tip stays on z = -0.062 for every q. Kept for the record, not for planning.
template <typename Scalar, int MaxJoints>
Robot<Scalar, MaxJoints> melfa_rv1a_as_printed() {
  static_assert(MaxJoints >= 6, "melfa_rv1a_as_printed has 6 joints");
  using detail::rad;
  constexpr double pi = 3.141592653589793;
  const double alpha[6] = {pi, 0, pi, pi, pi, 0};
  const double a[6] = {0, 0.250, 0.090, 0, 0, 0};
  const double d[6] = {0.150, 0, 0.043, 0.117, 0.072, 0.090};
  DhJoint<Scalar> t[6];
  for (int i = 0; i < 6; ++i) {
    t[i].alpha = rad<Scalar>(alpha[i]);
    t[i].a = rad<Scalar>(a[i]);
    t[i].d = rad<Scalar>(d[i]);
  }
  return detail::preset<Scalar, MaxJoints>(DhConvention::modified, t, 6);
}

// Universal Robots UR5e, standard DH as published by the manufacturer (metres, radians).
template <typename Scalar, int MaxJoints>
Robot<Scalar, MaxJoints> ur5e() {
  static_assert(MaxJoints >= 6, "ur5e has 6 joints");
  using detail::rad;
  constexpr double hp = 1.5707963267948966;
  const double alpha[6] = {hp, 0, 0, hp, -hp, 0};
  const double a[6] = {0, -0.425, -0.3922, 0, 0, 0};
  const double d[6] = {0.1625, 0, 0, 0.1333, 0.0997, 0.0996};
  DhJoint<Scalar> t[6];
  for (int i = 0; i < 6; ++i) {
    t[i].alpha = rad<Scalar>(alpha[i]);
    t[i].a = rad<Scalar>(a[i]);
    t[i].d = rad<Scalar>(d[i]);
    // +-2 pi on every joint but the elbow, which its own link limits to +-pi.
    const double limit = i == 2 ? 3.141592653589793 : 2 * 3.141592653589793;
    t[i].lower = rad<Scalar>(-limit);
    t[i].upper = rad<Scalar>(limit);
  }
  return detail::preset<Scalar, MaxJoints>(DhConvention::standard, t, 6);
}

// Franka Emika Panda, modified DH as published by the manufacturer; tool = flange (d = 0.107).
template <typename Scalar, int MaxJoints>
Robot<Scalar, MaxJoints> panda() {
  static_assert(MaxJoints >= 7, "panda has 7 joints");
  using detail::rad;
  constexpr double hp = 1.5707963267948966;
  const double alpha[7] = {0, -hp, hp, hp, -hp, hp, hp};
  const double a[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double lo[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double hi[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  DhJoint<Scalar> t[7];
  for (int i = 0; i < 7; ++i) {
    t[i].alpha = rad<Scalar>(alpha[i]);
    t[i].a = rad<Scalar>(a[i]);
    t[i].d = rad<Scalar>(d[i]);
    t[i].lower = rad<Scalar>(lo[i]);
    t[i].upper = rad<Scalar>(hi[i]);
  }
  return detail::preset<Scalar, MaxJoints>(DhConvention::modified, t, 7,
                                           Vec3<Scalar>(Scalar(0), Scalar(0), Scalar(0.107)));
}

}  // namespace sidestep
