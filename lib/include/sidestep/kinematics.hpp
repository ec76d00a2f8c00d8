// Forward kinematics and the analytic position Jacobian (docs/algorithm.md section 4).
//
// One walk along the chain keeps the running rotation as three column vectors and applies each
// elementary rotation as two column mixes, with the twist's cos/sin precomputed in Robot: a joint
// costs one sin/cos pair and a handful of 3-vector operations, no 4x4 products. The twists of
// real arms (0, +-pi/2, pi) are column swaps, and zero lengths are skipped.
// Jacobian column i is z_i x (p_tip - p_i), where z_i is joint i's axis and p_i a point on it.
#pragma once

#include <cmath>

#include "sidestep/joint_rotor.hpp"
#include "sidestep/robot.hpp"
#include "sidestep/sincos.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

// Every frame of one configuration: what link collisions and the Jacobian need.
template <typename Scalar, int MaxJoints>
struct Frames {
  Vec3<Scalar> axis[static_cast<std::size_t>(MaxJoints)];        // unit axis of joint i, in the base frame
  Vec3<Scalar> axis_point[static_cast<std::size_t>(MaxJoints)];  // a point on that axis
  Vec3<Scalar> origin[static_cast<std::size_t>(MaxJoints) + 1];  // origin[0]: base; origin[i]: frame i (after joint i)
  Mat3<Scalar> tip_rotation;           // orientation of the last frame
  Vec3<Scalar> tip;                    // tool point in the base frame
};

namespace detail {

// RotX(alpha) applied to the frame axes (u, v) = (y, z): u' = ca u + sa v, v' = ca v - sa u. For
// the twists of real arms it is a swap with a sign.
template <typename Scalar, int MaxJoints>
SIDESTEP_ALWAYS_INLINE void rotate_x(const Robot<Scalar, MaxJoints>& robot, int i, const Vec3<Scalar>& u,
              const Vec3<Scalar>& v, Vec3<Scalar>& u_out, Vec3<Scalar>& v_out) {
  switch (robot.twist(i)) {
    case Twist::zero: u_out = u; v_out = v; return;
    case Twist::plus_half_pi: u_out = v; v_out = -u; return;
    case Twist::minus_half_pi: u_out = -v; v_out = u; return;
    case Twist::pi: u_out = -u; v_out = -v; return;
    case Twist::general: break;
  }
  const Scalar ca = robot.cos_alpha(i), sa = robot.sin_alpha(i);
  u_out = ca * u + sa * v;
  v_out = ca * v - sa * u;
}

// The sin and cos walk_chain turns joint i by, of theta = q_i + offset_i: by sincos here, or
// the pairs a JointRotor filled beforehand (JointRotor::Held, joint_rotor.hpp), with the same
// call.
struct DirectAngles {
  template <typename Scalar>
  SIDESTEP_ALWAYS_INLINE void operator()(int, Scalar theta, Scalar& s, Scalar& c) const {
    sincos(theta, s, c);
  }
};

// (R's type is not deduced, so that callers may pass nullptr; std::type_identity is C++20.)
template <typename T>
struct NonDeduced {
  using type = T;
};

// Walks the chain. visit(i, axis, point_on_axis, frame_origin_after_joint) is called per joint;
// returns the tip. *R receives the last frame's rotation; R may be null when the caller does not
// need it (then no matrix is formed). TipOnly: the caller needs the tip, the axes and the origins
// but not R; where the tool point lies on the last joint's axis (Robot::tip_ignores_last_angle,
// true of the presets) that joint's sin/cos and rotation are then skipped, one joint in six or
// seven, and R is left unset. The tip is the same to the bit: R tool = c0 0 + c1 0 + c2 t_z is
// c2 t_z whatever the skipped columns would hold.
// walk < joints: only the first `walk` joints are visited (what a body near the base reads),
// and the return value and R mean nothing. angles(i, theta, s, c) gives each joint's sin/cos
// (DirectAngles, or JointRotor::Held), for the joints the walk turns, in order.
template <bool TipOnly = false, typename Scalar, int MaxJoints, typename Visit,
          typename Angles = DirectAngles>
SIDESTEP_ALWAYS_INLINE Vec3<Scalar> walk_chain(const Robot<Scalar, MaxJoints>& robot,
                        const JointVector<Scalar, MaxJoints>& q,
                        typename NonDeduced<Mat3<Scalar>>::type* R, Visit&& visit,
                        int walk = MaxJoints, const Angles& angles = Angles()) {
  Vec3<Scalar> c0(Scalar(1), Scalar(0), Scalar(0));
  Vec3<Scalar> c1(Scalar(0), Scalar(1), Scalar(0));
  Vec3<Scalar> c2(Scalar(0), Scalar(0), Scalar(1));
  Vec3<Scalar> p = Vec3<Scalar>::Zero();
  const int joints = robot.joints();
  const int n = walk < joints ? walk : joints;
  // The joint whose angle is skipped (-1: none): at it the walk takes the axis and the origin
  // and returns the tip.
  const int free_joint = TipOnly && robot.tip_ignores_last_angle() ? joints - 1 : -1;
  if (robot.convention() == DhConvention::modified) {
    for (int i = 0; i < n; ++i) {
      const DhJoint<Scalar>& jt = robot.joint(i);
      if (jt.a != Scalar(0)) p += jt.a * c0;         // TransX(a_{i-1}) along the old x
      Vec3<Scalar> y, z;
      rotate_x(robot, i, c1, c2, y, z);              // RotX(alpha_{i-1})
      if (jt.d != Scalar(0)) p += jt.d * z;          // TransZ(d_i) along the new z
      if (i == free_joint) {                         // the tool on z_n: RotZ(theta_n) moves nothing
        visit(i, z, p, p);
        return p + z * robot.tool().z();
      }
      const Scalar th = q[i] + jt.offset;
      Scalar st, ct;
      angles(i, th, st, ct);
      const Vec3<Scalar> x = ct * c0 + st * y;       // RotZ(theta_i)
      c1 = ct * y - st * c0;
      c0 = x;
      c2 = z;
      visit(i, c2, p, p);
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const DhJoint<Scalar>& jt = robot.joint(i);
      const Vec3<Scalar> axis = c2;                  // joint i turns about z_{i-1} ...
      const Vec3<Scalar> on_axis = p;                // ... through origin_{i-1}
      if (i == free_joint) {  // a_n = 0, alpha_n 0 or pi, the tool on z_n = +-z_{n-1}
        if (jt.d != Scalar(0)) p += jt.d * c2;
        visit(i, axis, on_axis, p);
        return p + (robot.twist(i) == Twist::pi ? Vec3<Scalar>(-c2) : c2) * robot.tool().z();
      }
      const Scalar th = q[i] + jt.offset;
      Scalar st, ct;
      angles(i, th, st, ct);
      const Vec3<Scalar> x = ct * c0 + st * c1;      // RotZ(theta_i)
      const Vec3<Scalar> y = ct * c1 - st * c0;
      if (jt.d != Scalar(0)) p += jt.d * c2;         // TransZ(d_i)
      if (jt.a != Scalar(0)) p += jt.a * x;          // TransX(a_i)
      c0 = x;
      const Vec3<Scalar> z = c2;
      rotate_x(robot, i, y, z, c1, c2);              // RotX(alpha_i)
      visit(i, axis, on_axis, p);
    }
  }
  if (n < joints) return p;
  if (R != nullptr) {
    R->col(0) = c0;
    R->col(1) = c1;
    R->col(2) = c2;
  }
  // p + R tool, column by column, whether or not R is formed (so every walk gives the same tip).
  // One short statement a column: GCC left the constructor of the whole expression out of line
  // once several walks were instantiated, and the walk's vectors then lived in memory (the
  // Cortex-M7's frame of tip_jacobian doubled, 232 -> 472 bytes). The sums are the same.
  const Vec3<Scalar>& tool = robot.tool();
  Vec3<Scalar> offset = c0 * tool.x();
  offset += c1 * tool.y();
  offset += c2 * tool.z();
  return p + offset;
}

}  // namespace detail

// Tip position only.
template <typename Scalar, int MaxJoints>
Vec3<Scalar> tip_position(const Robot<Scalar, MaxJoints>& robot,
                          const JointVector<Scalar, MaxJoints>& q) {
  return detail::walk_chain<true>(robot, q, nullptr,
                                  [](int, const Vec3<Scalar>&, const Vec3<Scalar>&,
                                     const Vec3<Scalar>&) {});
}
// The same with the joints' sin/cos from angles (JointRotor::Held: joint_rotor.hpp).
template <typename Scalar, int MaxJoints, typename Angles>
Vec3<Scalar> tip_position(const Robot<Scalar, MaxJoints>& robot,
                          const JointVector<Scalar, MaxJoints>& q, const Angles& angles) {
  return detail::walk_chain<true>(robot, q, nullptr,
                                  [](int, const Vec3<Scalar>&, const Vec3<Scalar>&,
                                     const Vec3<Scalar>&) {},
                                  MaxJoints, angles);
}

namespace detail {
// Every frame origin and joint axis of q into out, and the tip; *R: the tip's rotation (null,
// or unset with TipOnly: see walk_chain).
template <bool TipOnly, typename Scalar, int MaxJoints>
void fill_frames(const Robot<Scalar, MaxJoints>& robot, const JointVector<Scalar, MaxJoints>& q,
                 Frames<Scalar, MaxJoints>& out, typename NonDeduced<Mat3<Scalar>>::type* R,
                 int walk = MaxJoints) {
  out.origin[0].setZero();
  out.tip = walk_chain<TipOnly>(robot, q, R,
                                [&out](int i, const Vec3<Scalar>& axis, const Vec3<Scalar>& on_axis,
                                       const Vec3<Scalar>& origin) {
                                  out.axis[i] = axis;
                                  out.axis_point[i] = on_axis;
                                  out.origin[i + 1] = origin;
                                },
                                walk);
}

// J's columns, which hold the joint axes z_i, into the Jacobian's: z_i x (tip - point[i]), with
// point[i] on axis i; times column_scale[i] * common where column_scale is given (see
// tip_jacobian). The branch is outside the loops: inside, it cost the Cortex-M7 0.6 % more
// instructions.
template <typename Scalar, int MaxJoints>
SIDESTEP_ALWAYS_INLINE void axes_to_jacobian(PositionJacobian<Scalar, MaxJoints>& J, int n,
                                             const Vec3<Scalar>& tip, const Vec3<Scalar>* point,
                                             const Scalar* column_scale, Scalar common) {
  if (column_scale == nullptr) {
    for (int i = 0; i < n; ++i) {
      const Vec3<Scalar> axis = J.col(i);
      J.col(i) = axis.cross(tip - point[i]);
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    const Vec3<Scalar> axis = J.col(i);
    J.col(i) = axis.cross(tip - point[i]) * (column_scale[i] * common);
  }
}
}  // namespace detail

// Every frame origin, every joint axis, and the tip.
template <typename Scalar, int MaxJoints>
void forward_kinematics(const Robot<Scalar, MaxJoints>& robot,
                        const JointVector<Scalar, MaxJoints>& q, Frames<Scalar, MaxJoints>& out) {
  detail::fill_frames<false>(robot, q, out, &out.tip_rotation);
}

// The same without the tip's rotation (left unset): what a body's distance and its gradient
// read, for one sin/cos less where the tool lies on the last joint's axis. through: the last
// pose point needed (ArmPose numbering: origin[0 .. joints], then the tip); a point before the
// tip needs only the joints up to it, so the frames after it (and the tip) are left unset.
template <typename Scalar, int MaxJoints>
void chain_points(const Robot<Scalar, MaxJoints>& robot, const JointVector<Scalar, MaxJoints>& q,
                  Frames<Scalar, MaxJoints>& out, int through = MaxJoints + 1) {
  detail::fill_frames<true>(robot, q, out, nullptr, through);
}

// Tip position and its 3 x n position Jacobian d tip / d q. on_axis: room for a point on each
// joint's axis (robot.joints() of them), kept until the tip is known; the overload below keeps
// it on the stack, the planner's window problem passes its own (the bottom of plan()'s deepest
// call chain).
// column_scale (optional): column i comes out times column_scale[i] * common, the chain rule of
// a caller whose joints move as q_i = q0_i + column_scale[i] common rho_i (the window problem's
// d tip / d rho), in the same pass and to the bit what scaling J afterwards gives.
// angles: the joints' sin/cos (detail::DirectAngles, or JointRotor::Held: joint_rotor.hpp).
template <typename Scalar, int MaxJoints, typename Angles = detail::DirectAngles>
void tip_jacobian(const Robot<Scalar, MaxJoints>& robot, const JointVector<Scalar, MaxJoints>& q,
                  Vec3<Scalar>& tip, PositionJacobian<Scalar, MaxJoints>& J,
                  Vec3<Scalar>* on_axis, const Scalar* column_scale = nullptr,
                  Scalar common = Scalar(1), const Angles& angles = Angles()) {
  // The axes wait in J's own columns until the tip is known.
  const int n = robot.joints();
  J.resize(3, n);
  tip = detail::walk_chain<true>(robot, q, nullptr,
                                 [&](int i, const Vec3<Scalar>& z, const Vec3<Scalar>& p,
                                     const Vec3<Scalar>&) {
                             J.col(i) = z;
                             on_axis[i] = p;
                           },
                           MaxJoints, angles);
  detail::axes_to_jacobian(J, n, tip, on_axis, column_scale, common);
}
template <typename Scalar, int MaxJoints>
void tip_jacobian(const Robot<Scalar, MaxJoints>& robot, const JointVector<Scalar, MaxJoints>& q,
                  Vec3<Scalar>& tip, PositionJacobian<Scalar, MaxJoints>& J) {
  Vec3<Scalar> on_axis[static_cast<std::size_t>(MaxJoints)];
  // The joints' sin/cos filled first, as the planner's walks do: one compiled walk serves both.
  JointRotor<Scalar, MaxJoints> angles;
  angles.direct(robot, q);
  tip_jacobian(robot, q, tip, J, on_axis, static_cast<const Scalar*>(nullptr), Scalar(1),
               angles.held());
}

}  // namespace sidestep
