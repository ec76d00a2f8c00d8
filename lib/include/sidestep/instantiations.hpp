// The default-capacity instantiations that the static library carries (lib/src/instantiations_*.cpp
// defines them). Declared extern here so that a user's translation unit calls the library's
// compiled copies instead of compiling its own: the firmware image then measures the library's
// code whatever the including file looks like, and users' builds compile less. arm_clearance is
// among them because plan() calls it on its deepest chain: a copy compiled in a user's file (the
// firmware's servo-loop check calls it) is the one the linker may keep, with that file's
// inlining (Cortex-M7: 176 bytes of frame there, 160 in the library's).
#pragma once

#include "sidestep/planner.hpp"

// PREFIX is `extern template` (this header) or `template` (the library's definitions). Neither it
// (keywords) nor S (a type in a template argument list) can be parenthesised, hence the NOLINT.
// NOLINTBEGIN(bugprone-macro-parentheses)
#define SIDESTEP_DEFAULT_INSTANTIATIONS(PREFIX, S)                                           \
  PREFIX class Trajectory<S, kMaxJoints, kMaxWindows>;                                      \
  PREFIX class Robot<S, kMaxJoints>;                                                        \
  PREFIX class ObstacleSet<S, kMaxObstacles>;                                               \
  PREFIX class Planner<S>;                                                                  \
  PREFIX Vec3<S> tip_position<S, kMaxJoints>(const Robot<S, kMaxJoints>&,                   \
                                             const JointVector<S, kMaxJoints>&);            \
  PREFIX void forward_kinematics<S, kMaxJoints>(                                            \
      const Robot<S, kMaxJoints>&, const JointVector<S, kMaxJoints>&, Frames<S, kMaxJoints>&); \
  PREFIX void tip_jacobian<S, kMaxJoints>(const Robot<S, kMaxJoints>&,                      \
                                          const JointVector<S, kMaxJoints>&, Vec3<S>&,      \
                                          PositionJacobian<S, kMaxJoints>&);                \
  PREFIX ArmClearance<S> arm_clearance<S, kMaxJoints, kMaxObstacles>(                       \
      const ObstacleSet<S, kMaxObstacles>&, const ArmBodies<S, kMaxJoints>&,                 \
      const ArmPose<S, kMaxJoints>&, S);
// NOLINTEND(bugprone-macro-parentheses)

#ifndef SIDESTEP_DEFINING_INSTANTIATIONS
namespace sidestep {
SIDESTEP_DEFAULT_INSTANTIATIONS(extern template, float)
SIDESTEP_DEFAULT_INSTANTIATIONS(extern template, double)
}  // namespace sidestep
#endif
