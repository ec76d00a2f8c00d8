// The sin and cos of the joint angles, carried from one sample of a motion to the next.
//
// Scans and the optimiser's coarse pass run the kinematics at consecutive samples of a smooth
// motion, where each joint turns by a small step d between one sample and the next. The rotor
// keeps (sin theta, cos theta) of each joint's last angle and turns the pair through d by the
// angle-addition formulas, with sin d and cos d from short Taylor series, instead of a
// range-reduced sincos (sincos.hpp). Steps larger than kMaxStep (a jump, or the first sample
// after reset()) take sincos. On the Cortex-M7 this took 6.8 % off paper_like's plan() (14.80 ->
// 13.79 M instructions for the same 124 evaluations); on x86-64, where GCC inlines the polynomial
// sincos into the walk, it does not pay (+1.3 %, docs/design.md).
//
// Accuracy (double): the short series (|d| <= 1/16) leave a truncation error of at most 4.1e-17
// in sin d and 2.6e-19 in cos d, the long ones (|d| <= 1/4) 2.4e-18 and 4.3e-20. d =
// theta_new - theta_old is exact where the two angles are within a factor two of each other
// (Sterbenz; near theta = 0 it is rounded by an ulp of d), so the pair's angle drifts from the
// true one by about an ulp a turn, plus the truncation (one-signed, but below 1e-18 a step at
// the full grid's steps). The longest walks are a scan block (ceil(N / 32) samples, 94 at
// N = 3001) and the coarse pass (40 samples by default); tests/test_joint_rotor.cpp walks
// 3,000 turns of one pair and measures 9e-15 against the 1e-9 m the planner's checks resolve.
// In float the same drift would be about 1e-4 rad, far above its other errors: there the rotor
// is sincos at every sample.
//
// The rotor fills its pairs before the chain is walked (turn(), or direct() for a lone sample),
// and the walk reads them (held()): the kinematics' loop stays a loop without calls, and one
// compiled walk serves the consecutive samples and the lone ones.
#pragma once

#include <algorithm>
#include <iterator>
#include <limits>

#include "sidestep/platform.hpp"
#include "sidestep/robot.hpp"
#include "sidestep/sincos.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

template <typename Scalar>
struct RotorSteps {
  static constexpr bool value = false;  // float: every angle by sincos
};
template <>
struct RotorSteps<double> {
  static constexpr bool value = true;
};

template <typename Scalar, int MaxJoints>
class JointRotor {
 public:
  static constexpr Scalar kMaxStep = Scalar(0.25);      // rad: the coarse pass's steps
  static constexpr Scalar kShortStep = Scalar(0.0625);  // rad: the full grid's, a shorter series

  JointRotor() { reset(); }

  // Forget every joint's angle: the next turn() takes sincos for each. A scan calls this
  // wherever a re-scan may start (grid_scan.hpp), so that both compute the same poses to the
  // bit. (A NaN angle makes every step "too large": no flags to test in the loop.)
  void reset() {
    std::fill(std::begin(theta_), std::end(theta_), std::numeric_limits<Scalar>::quiet_NaN());
  }

  // The pairs of theta_j = q_j + offset_j, for the joints a walk of the tool point turns
  // (walk_chain<true>: all but a last joint the tool point lies on): each turned from the pair
  // held where theta_j is within kMaxStep of the angle held, else by sincos.
  // Out of line: inlined, its series sat in the frames of plan()'s deepest chain.
  SIDESTEP_NOINLINE void turn(const Robot<Scalar, MaxJoints>& robot,
                              const JointVector<Scalar, MaxJoints>& q) {
    const int n = turned_joints(robot);
    for (int j = 0; j < n; ++j) {
      const Scalar theta = q[j] + robot.joint(j).offset;
      if constexpr (RotorSteps<Scalar>::value) {
        const Scalar d = theta - theta_[j];
        const Scalar z = d * d;
        if (z <= kShortStep * kShortStep) {
          const Scalar sd = d + d * z * (Scalar(-1.0 / 6) + z * (Scalar(1.0 / 120) +
                            z * Scalar(-1.0 / 5040)));
          const Scalar cd = Scalar(1) + z * (Scalar(-0.5) + z * (Scalar(1.0 / 24) +
                            z * (Scalar(-1.0 / 720) + z * Scalar(1.0 / 40320))));
          rotate(j, sd, cd);
        } else if (z <= kMaxStep * kMaxStep) {
          const Scalar sd = d + d * z * (Scalar(-1.0 / 6) + z * (Scalar(1.0 / 120) +
                            z * (Scalar(-1.0 / 5040) + z * (Scalar(1.0 / 362880) +
                            z * Scalar(-1.0 / 39916800)))));
          const Scalar cd = Scalar(1) + z * (Scalar(-0.5) + z * (Scalar(1.0 / 24) +
                            z * (Scalar(-1.0 / 720) + z * (Scalar(1.0 / 40320) +
                            z * (Scalar(-1.0 / 3628800) + z * Scalar(1.0 / 479001600))))));
          rotate(j, sd, cd);
        } else {
          sincos(theta, s_[j], c_[j]);
        }
        theta_[j] = theta;
      } else {
        sincos(theta, s_[j], c_[j]);
      }
    }
  }

  // The pairs of a sample that is not the next one of a walk: by sincos, and the walk's history
  // is forgotten.
  SIDESTEP_NOINLINE void direct(const Robot<Scalar, MaxJoints>& robot,
                                const JointVector<Scalar, MaxJoints>& q) {
    const int n = turned_joints(robot);
    for (int j = 0; j < n; ++j) sincos(q[j] + robot.joint(j).offset, s_[j], c_[j]);
    reset();
  }

  // What walk_chain reads, joint by joint: the pairs turn() or direct() filled.
  struct Held {
    const JointRotor* rotor;
    SIDESTEP_ALWAYS_INLINE void operator()(int i, Scalar, Scalar& s, Scalar& c) const {
      s = rotor->s_[i];
      c = rotor->c_[i];
    }
  };
  Held held() const { return Held{this}; }

 private:
  static int turned_joints(const Robot<Scalar, MaxJoints>& robot) {
    return robot.joints() - (robot.tip_ignores_last_angle() ? 1 : 0);
  }
  // sin(theta + d) = sin theta cos d + cos theta sin d; cos(theta + d) = cos theta cos d -
  // sin theta sin d.
  void rotate(int j, Scalar sd, Scalar cd) {
    const Scalar s = s_[j], c = c_[j];
    s_[j] = s * cd + c * sd;
    c_[j] = c * cd - s * sd;
  }

  Scalar theta_[static_cast<std::size_t>(MaxJoints)] = {};  // (NaN from the constructor on)
  Scalar s_[static_cast<std::size_t>(MaxJoints)] = {};
  Scalar c_[static_cast<std::size_t>(MaxJoints)] = {};
};

}  // namespace sidestep
