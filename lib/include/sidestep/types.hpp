// Vector and matrix types: Eigen with storage fixed at compile time.
//
// Joint-space quantities use Eigen's "dynamic size, fixed maximum" matrices: the storage is an
// inline array of MaxJoints elements (no heap, ever), while the size is the robot's joint count
// chosen at run time. Cartesian quantities are plain fixed 3-vectors.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace sidestep {

template <typename Scalar>
using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

template <typename Scalar>
using Mat3 = Eigen::Matrix<Scalar, 3, 3>;

template <typename Scalar, int MaxJoints>
using JointVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, MaxJoints, 1>;

// Position Jacobian of the tip: 3 rows, one column per joint.
template <typename Scalar, int MaxJoints>
using PositionJacobian = Eigen::Matrix<Scalar, 3, Eigen::Dynamic, Eigen::ColMajor, 3, MaxJoints>;

// static_cast between scalar types that is no cast at all when they agree (-Wuseless-cast): the
// cast<T>() of settings, robots and obstacles use it, so float on a target converts exactly
// what the host used.
template <typename To, typename From>
constexpr To convert(From v) {
  if constexpr (std::is_same_v<To, From>) {
    return v;
  } else {
    return static_cast<To>(v);
  }
}

// The library's one orientation convention (obstacles and tool poses): rpy = (roll, pitch,
// yaw) in radians, R = Rz(yaw) Ry(pitch) Rx(roll); the columns are the body axes in the base
// frame.
template <typename Scalar>
Mat3<Scalar> rotation_from_rpy(const Vec3<Scalar>& rpy) {
  using std::cos;
  using std::sin;
  const Scalar cr = cos(rpy[0]), sr = sin(rpy[0]);
  const Scalar cp = cos(rpy[1]), sp = sin(rpy[1]);
  const Scalar cy = cos(rpy[2]), sy = sin(rpy[2]);
  Mat3<Scalar> R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

template <typename Scalar>
inline constexpr Scalar kPi = Scalar(3.141592653589793238462643383279502884L);

}  // namespace sidestep
