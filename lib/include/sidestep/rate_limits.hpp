// Joint velocity and acceleration limits against the pre-designed motion (docs/algorithm.md
// section 12).
//
// q0_j(t) = qI_j + D_j S(t / T) peaks at |q0_j'| = 15/8 |D_j| / T (at t = T / 2) and
// |q0_j''| = 10 / sqrt(3) |D_j| / T^2 (at tau = 1/2 -+ sqrt(3)/6): the exact maxima of S' and
// S'' over [0, 1]. So the shortest duration the pre-designed motion allows is known in closed
// form, and a given duration either keeps every limit at every instant or breaks one.
#pragma once

#include <cmath>
#include <cstdint>

#include "sidestep/robot.hpp"

namespace sidestep {

enum class RateLimit : std::uint8_t { none, velocity, acceleration };

constexpr const char* to_string(RateLimit r) {
  return r == RateLimit::velocity ? "velocity" : r == RateLimit::acceleration ? "acceleration" : "none";
}

inline constexpr double kPeakVelocityFactor = 15.0 / 8.0;                  // max S'
inline constexpr double kPeakAccelerationFactor = 5.773502691896258;      // max |S''| = 10/sqrt(3)

// The shortest T for which the pre-designed motion from start to goal keeps every rate limit,
// and which joint and limit bind there (a duration T keeps them at every instant exactly when
// T >= this). duration 0 (joint -1, none) when nothing limits it: no joint that moves has a rate
// limit.
template <typename Scalar>
struct ShortestDuration {
  Scalar duration = Scalar(0);
  int joint = -1;
  RateLimit limit = RateLimit::none;
};

template <typename Scalar, int MaxJoints>
ShortestDuration<Scalar> shortest_duration(const Robot<Scalar, MaxJoints>& robot,
                                           const JointVector<Scalar, MaxJoints>& start,
                                           const JointVector<Scalar, MaxJoints>& goal) {
  ShortestDuration<Scalar> out;
  for (int j = 0; j < robot.joints(); ++j) {
    const Scalar d = std::abs(goal[j] - start[j]);
    if (!(d > Scalar(0))) continue;
    const Scalar tv = Scalar(kPeakVelocityFactor) * d / robot.joint(j).max_velocity;
    const Scalar ta = std::sqrt(Scalar(kPeakAccelerationFactor) * d / robot.joint(j).max_acceleration);
    if (tv > out.duration) out = {tv, j, RateLimit::velocity};
    if (ta > out.duration) out = {ta, j, RateLimit::acceleration};
  }
  return out;
}

// How the duration of the last plan was found. A plan given its duration reports it with
// chosen = false; Planner::plan(start, goal) searches for the shortest T that plans ok, from
// unavoided.duration (the motion without avoidance) upwards.
template <typename Scalar>
struct DurationChoice {
  bool chosen = false;                   // the planner chose T (no duration was given)
  Scalar duration = Scalar(0);           // the T planned (ok: the shortest found; otherwise the last tried)
  ShortestDuration<Scalar> unavoided;    // T0, and the joint and limit that bind there (chosen only)
  int plans = 0;                         // plans the search ran
};

}  // namespace sidestep
