// Revolute serial arms described by Denavit-Hartenberg parameters (docs/algorithm.md section 4).
//
//   modified (Craig):   T_{i-1,i} = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)
//   standard (classic): T_{i-1,i} = RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i)
//
// theta_i = q_i + offset_i. In the modified convention row i holds alpha_{i-1} and a_{i-1}; in
// the standard one it holds alpha_i and a_i: each table is stored exactly as published.
#pragma once

#include <cmath>
#include <limits>

#include "sidestep/status.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

enum class DhConvention : std::uint8_t { modified, standard };

// The twists real arms have: 0, +-pi/2 and pi make RotX a swap of two axes (with a sign), which
// kinematics applies without arithmetic.
enum class Twist : std::uint8_t { general, zero, plus_half_pi, minus_half_pi, pi };

constexpr const char* to_string(DhConvention c) {
  return c == DhConvention::modified ? "modified" : "standard";
}

template <typename Scalar>
struct DhJoint {
  Scalar alpha = Scalar(0);
  Scalar a = Scalar(0);
  Scalar d = Scalar(0);
  Scalar offset = Scalar(0);
  Scalar lower = -std::numeric_limits<Scalar>::infinity();  // no limit by default
  Scalar upper = std::numeric_limits<Scalar>::infinity();
  // The drive's limits on |q'| (rad/s) and |q''| (rad/s^2); infinity: none.
  Scalar max_velocity = std::numeric_limits<Scalar>::infinity();
  Scalar max_acceleration = std::numeric_limits<Scalar>::infinity();
  // Radius (m) of the capsule around the link after this joint: from this joint's frame origin
  // to the next frame's (the last joint's ends at the tool point). Negative: the link is not
  // checked. Used only with link collisions on (ProblemSettings::link_collisions).
  Scalar link_radius = Scalar(-1);
};

template <typename Scalar, int MaxJoints>
class Robot {
 public:
  using Vector = JointVector<Scalar, MaxJoints>;
  static constexpr int kMaxJoints = MaxJoints;

  Robot() = default;

  // Builds the robot from a DH table; returns a status instead of failing later in kinematics.
  Status configure(DhConvention convention, const DhJoint<Scalar>* joints, int count,
                   const Vec3<Scalar>& tool = Vec3<Scalar>::Zero()) {
    if (count < 1 || count > MaxJoints) return Status::invalid_joint_count;
    if (!tool.allFinite()) return Status::invalid_value;
    for (int i = 0; i < count; ++i) {
      const DhJoint<Scalar>& j = joints[i];
      if (!std::isfinite(j.alpha) || !std::isfinite(j.a) || !std::isfinite(j.d) ||
          !std::isfinite(j.offset) || std::isnan(j.lower) || std::isnan(j.upper) ||
          !std::isfinite(j.link_radius))
        return Status::invalid_value;
      if (j.lower > j.upper) return Status::invalid_limits;
      if (!(j.max_velocity > Scalar(0)) || !(j.max_acceleration > Scalar(0)))
        return Status::invalid_limits;  // NaN, zero or negative
    }
    convention_ = convention;
    count_ = count;
    tool_ = tool;
    rate_limited_ = false;
    for (int i = 0; i < count; ++i) {
      joints_[i] = joints[i];
      rate_limited_ = rate_limited_ || has_rate_limits(i);
      cos_alpha_[i] = std::cos(joints[i].alpha);
      sin_alpha_[i] = std::sin(joints[i].alpha);
      // Twists of real arms are multiples of pi/2: snap the rounding noise of cos(pi/2) to an
      // exact zero so the printed tables' symmetries (planar tips, exact zeros) survive.
      if (std::abs(cos_alpha_[i]) < Scalar(8) * std::numeric_limits<Scalar>::epsilon())
        cos_alpha_[i] = Scalar(0);
      if (std::abs(sin_alpha_[i]) < Scalar(8) * std::numeric_limits<Scalar>::epsilon())
        sin_alpha_[i] = Scalar(0);
      const Scalar ca = cos_alpha_[i], sa = sin_alpha_[i];
      const Scalar tol = Scalar(8) * std::numeric_limits<Scalar>::epsilon();
      twist_[i] = sa == Scalar(0) && std::abs(ca - Scalar(1)) < tol   ? Twist::zero
                  : sa == Scalar(0) && std::abs(ca + Scalar(1)) < tol ? Twist::pi
                  : ca == Scalar(0) && std::abs(sa - Scalar(1)) < tol ? Twist::plus_half_pi
                  : ca == Scalar(0) && std::abs(sa + Scalar(1)) < tol ? Twist::minus_half_pi
                                                                      : Twist::general;
    }
    // The tool point on the last joint's axis: the last angle turns the tool about the point
    // itself, so tip-only kinematics can skip that joint's sin/cos (kinematics.hpp). Modified
    // DH: the tool on z_n. Standard DH: no a_n (which swings with the angle), and a twist alpha_n
    // that keeps z_n on the joint's axis.
    const Twist last = twist_[count - 1];
    tip_ignores_last_angle_ =
        tool_.x() == Scalar(0) && tool_.y() == Scalar(0) &&
        (convention == DhConvention::modified ||
         (joints[count - 1].a == Scalar(0) && (last == Twist::zero || last == Twist::pi)));
    return Status::ok;
  }

  int joints() const { return count_; }
  DhConvention convention() const { return convention_; }
  const DhJoint<Scalar>& joint(int i) const { return joints_[i]; }
  const Vec3<Scalar>& tool() const { return tool_; }
  Scalar cos_alpha(int i) const { return cos_alpha_[i]; }
  Scalar sin_alpha(int i) const { return sin_alpha_[i]; }
  Twist twist(int i) const { return twist_[i]; }

  bool has_limits(int i) const {
    return std::isfinite(joints_[i].lower) || std::isfinite(joints_[i].upper);
  }

  bool has_rate_limits(int i) const {
    return std::isfinite(joints_[i].max_velocity) || std::isfinite(joints_[i].max_acceleration);
  }
  bool rate_limited() const { return rate_limited_; }  // some joint has a rate limit
  // The tip does not depend on the last joint's angle (the tool point lies on its axis).
  bool tip_ignores_last_angle() const { return tip_ignores_last_angle_; }

  // The link after joint i has a capsule (link_radius >= 0).
  bool has_capsule(int i) const { return joints_[i].link_radius >= Scalar(0); }

  // True when every joint's |q'| and |q''| are within its limits.
  bool within_rate_limits(const Vector& qd, const Vector& qdd) const {
    for (int i = 0; i < count_; ++i)
      if (!(std::abs(qd[i]) <= joints_[i].max_velocity) ||
          !(std::abs(qdd[i]) <= joints_[i].max_acceleration))
        return false;
    return true;
  }

  // True when every joint of q is within [lower, upper] (q must have joints() entries).
  bool within_limits(const Vector& q) const {
    for (int i = 0; i < count_; ++i)
      if (!(q[i] >= joints_[i].lower && q[i] <= joints_[i].upper)) return false;
    return true;
  }

  // The same robot in another scalar type: the DH table converted, then configured again (a
  // table that configured in one type configures in the other; the status says if not).
  template <typename T>
  Status cast_into(Robot<T, MaxJoints>& out) const {
    DhJoint<T> rows[static_cast<std::size_t>(MaxJoints)];
    for (int i = 0; i < count_; ++i) {
      const DhJoint<Scalar>& j = joints_[i];
      rows[i] = {convert<T>(j.alpha),  convert<T>(j.a),     convert<T>(j.d),
                 convert<T>(j.offset), convert<T>(j.lower), convert<T>(j.upper),
                 convert<T>(j.max_velocity), convert<T>(j.max_acceleration),
                 convert<T>(j.link_radius)};
    }
    return out.configure(convention_, rows, count_, tool_.template cast<T>());
  }

  Vector lower() const {
    Vector v(count_);
    for (int i = 0; i < count_; ++i) v[i] = joints_[i].lower;
    return v;
  }
  Vector upper() const {
    Vector v(count_);
    for (int i = 0; i < count_; ++i) v[i] = joints_[i].upper;
    return v;
  }

 private:
  DhConvention convention_ = DhConvention::modified;
  int count_ = 0;
  DhJoint<Scalar> joints_[static_cast<std::size_t>(MaxJoints)] = {};
  Scalar cos_alpha_[static_cast<std::size_t>(MaxJoints)] = {};
  Scalar sin_alpha_[static_cast<std::size_t>(MaxJoints)] = {};
  Twist twist_[static_cast<std::size_t>(MaxJoints)] = {};
  Vec3<Scalar> tool_ = Vec3<Scalar>::Zero();
  bool rate_limited_ = false;
  bool tip_ignores_last_angle_ = false;
};

}  // namespace sidestep
