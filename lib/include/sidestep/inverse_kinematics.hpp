// Inverse kinematics (docs/algorithm.md section 13): joint angles that put the tool point at a
// given position and, for arms of six or more joints, optionally the last frame at a given
// orientation. For a controller given a Cartesian start or goal instead of joint angles.
//
// Damped least squares (Levenberg-Marquardt) on the position error and the orientation error's
// rotation vector, with the joint limits as a box: a step that would leave the box is clamped,
// and a joint the clamp stops is frozen for the rest of that step so the others make up for it.
// Bounded: at most settings.attempts attempts of settings.max_iterations iterations each, the
// first from the caller's seed, the others from fixed pseudo-random postures within the limits
// (a local minimum of the error, or a limit in the way, from one seed is not one from all).
// Deterministic for a given seed; allocation-free.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "sidestep/cholesky.hpp"
#include "sidestep/kinematics.hpp"

namespace sidestep {

template <typename Scalar>
struct IkTarget {
  Vec3<Scalar> position = Vec3<Scalar>::Zero();  // the tool point in the base frame (m)
  bool has_orientation = false;                   // six or more joints only
  Mat3<Scalar> orientation = Mat3<Scalar>::Identity();  // the last frame's axes in the base frame
};

template <typename Scalar>
struct IkSettings {
  int attempts = 16;         // the seed, then pseudo-random postures within the limits
  int max_iterations = 100;  // per attempt (a refused step counts)
  Scalar position_tolerance = Scalar(1e-6);     // m
  Scalar orientation_tolerance = Scalar(1e-6);  // rad
  Scalar max_step = Scalar(0.25);               // rad per joint per iteration
};

template <typename Scalar>
struct IkResult {
  Status status = Status::unreachable;
  int attempts = 0;    // attempts started
  int iterations = 0;  // over every attempt: the work done, bounded by attempts x max_iterations
  Scalar position_error = std::numeric_limits<Scalar>::infinity();  // of the returned q (m)
  Scalar orientation_error = Scalar(0);                             // rad (0 without a target)
};

namespace detail {

// The rotation vector (axis times angle, |angle| <= pi) of R, by its quaternion: well defined
// near the identity, where the solver ends.
template <typename Scalar>
Vec3<Scalar> rotation_vector(const Mat3<Scalar>& R) {
  Eigen::Quaternion<Scalar> e(R);
  if (e.w() < Scalar(0)) e.coeffs() = -e.coeffs();
  const Vec3<Scalar> v = e.vec();
  const Scalar s = v.norm();
  if (!(s > Scalar(0))) return Scalar(2) * v;
  return v * (Scalar(2) * std::atan2(s, e.w()) / s);
}

}  // namespace detail

// Solves for q (resized to the robot's joints). ok: q is within the limits and reaches the
// target within the tolerances. unreachable: no attempt got there; q is the best posture found.
// invalid_joint_count (seed size), invalid_value (a non-finite target or seed, or an orientation
// for an arm of fewer than six joints) before any work.
template <typename Scalar, int MaxJoints>
IkResult<Scalar> inverse_kinematics(const Robot<Scalar, MaxJoints>& robot,
                                    const IkTarget<Scalar>& target,
                                    const JointVector<Scalar, MaxJoints>& seed,
                                    const IkSettings<Scalar>& settings,
                                    JointVector<Scalar, MaxJoints>& q) {
  using Vector = JointVector<Scalar, MaxJoints>;
  using Rows = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
  using Jacobian = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, MaxJoints>;
  IkResult<Scalar> out;
  const int n = robot.joints();
  if (n < 1 || seed.size() != n) {
    out.status = Status::invalid_joint_count;
    return out;
  }
  if (!seed.allFinite() || !target.position.allFinite() ||
      (target.has_orientation && (n < 6 || !target.orientation.allFinite()))) {
    out.status = Status::invalid_value;
    return out;
  }
  const int m = target.has_orientation ? 6 : 3;
  const auto clamp = [&robot, n](Vector& v) {
    for (int j = 0; j < n; ++j) {
      if (v[j] < robot.joint(j).lower) v[j] = robot.joint(j).lower;
      if (v[j] > robot.joint(j).upper) v[j] = robot.joint(j).upper;
    }
  };
  // The error at v: position rows, then the rotation vector that turns the frame onto the
  // target's (both shrink by J dq to first order).
  Frames<Scalar, MaxJoints> f;
  const auto error = [&](const Vector& v, Rows& e) {
    forward_kinematics(robot, v, f);
    e.resize(m);
    e.template head<3>() = target.position - f.tip;
    if (m == 6) e.template tail<3>() = detail::rotation_vector<Scalar>(target.orientation * f.tip_rotation.transpose());
  };
  const auto converged = [&](const Rows& e) {
    return e.template head<3>().norm() <= settings.position_tolerance &&
           (m == 3 || e.template tail<3>().norm() <= settings.orientation_tolerance);
  };
  Vector best = seed;
  clamp(best);
  Scalar best_norm = std::numeric_limits<Scalar>::infinity();
  std::uint32_t state = 20261218u;  // the restarts' fixed sequence
  Rows e, trial_e, y;
  Jacobian J;
  Vector trial;
  for (int attempt = 0; attempt < settings.attempts; ++attempt) {
    ++out.attempts;
    Vector v = seed;
    if (attempt > 0) {
      for (int j = 0; j < n; ++j) {
        state = state * 1664525u + 1013904223u;
        const Scalar u = Scalar(state >> 8) / Scalar(1u << 24);
        const Scalar lo = std::isfinite(robot.joint(j).lower) ? robot.joint(j).lower : -kPi<Scalar>;
        const Scalar hi = std::isfinite(robot.joint(j).upper) ? robot.joint(j).upper : kPi<Scalar>;
        v[j] = lo + u * (hi - lo);
      }
    }
    clamp(v);
    error(v, e);
    Scalar norm = e.norm();
    Scalar damping = Scalar(1e-3);  // lambda, in metres (and radians) of error
    for (int it = 0; it < settings.max_iterations && !converged(e); ++it) {
      ++out.iterations;
      // J at v: d tip / d q_i = z_i x (tip - p_i), and the frame turns about z_i.
      J.resize(m, n);
      for (int i = 0; i < n; ++i) {
        J.col(i).template head<3>() = f.axis[i].cross(f.tip - f.axis_point[i]);
        if (m == 6) J.col(i).template tail<3>() = f.axis[i];
      }
      // dq = J^T (J J^T + lambda^2 I)^-1 e over the joints the box leaves free; a joint the
      // clamp would stop is frozen and the step solved again (at most n times).
      bool frozen[static_cast<std::size_t>(MaxJoints)] = {};
      Vector dq(n);
      for (int pass = 0; pass <= n; ++pass) {
        Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6> A(m, m);
        A.setZero();
        for (int i = 0; i < n; ++i)
          if (!frozen[i]) A.noalias() += J.col(i) * J.col(i).transpose();
        A.diagonal().array() += damping * damping;
        Cholesky<Scalar, 6> llt;
        if (!llt.factor(A)) break;  // not finite: the attempt cannot go on
        y = llt.solve(e);
        bool stopped = false;
        for (int i = 0; i < n; ++i) {
          dq[i] = frozen[i] ? Scalar(0) : J.col(i).dot(y);
          const Scalar to = v[i] + dq[i];
          if (!frozen[i] && (to < robot.joint(i).lower || to > robot.joint(i).upper) &&
              (v[i] <= robot.joint(i).lower || v[i] >= robot.joint(i).upper)) {
            frozen[i] = true;  // already at the limit it pushes against
            stopped = true;
          }
        }
        if (!stopped) break;
      }
      const Scalar largest = dq.cwiseAbs().maxCoeff();
      if (largest > settings.max_step) dq *= settings.max_step / largest;
      trial = v + dq;
      clamp(trial);
      error(trial, trial_e);
      const Scalar trial_norm = trial_e.norm();
      if (trial_norm < norm) {  // accepted: trust the linear model more
        v = trial;
        e = trial_e;
        norm = trial_norm;
        damping = damping / Scalar(3) > Scalar(1e-9) ? damping / Scalar(3) : Scalar(1e-9);
      } else {  // refused: damp harder, from the same point (f is the trial's: redo v's)
        damping *= Scalar(8);
        if (damping > Scalar(1e3)) break;  // stuck: a local minimum of the error or a limit
        error(v, e);
      }
    }
    if (converged(e)) {
      out.status = Status::ok;
      best = v;
      break;
    }
    if (norm < best_norm) {
      best_norm = norm;
      best = v;
    }
  }
  q = best;
  Rows final_e;
  error(q, final_e);
  out.position_error = final_e.template head<3>().norm();
  out.orientation_error = m == 6 ? final_e.template tail<3>().norm() : Scalar(0);
  return out;
}

}  // namespace sidestep
