// Explicit instantiations for the default capacities, so that the static library carries the
// code (and the firmware size report measures it) and users' builds compile less.
#include "sidestep/sidestep.hpp"

namespace sidestep {

#define SIDESTEP_INSTANTIATE(S)                                                             \
  template class Trajectory<S, kMaxJoints, kMaxWindows>;                                    \
  template class Robot<S, kMaxJoints>;                                                      \
  template class ObstacleSet<S, kMaxObstacles>;                                             \
  template Vec3<S> tip_position<S, kMaxJoints>(const Robot<S, kMaxJoints>&,                 \
                                               const JointVector<S, kMaxJoints>&);          \
  template void forward_kinematics<S, kMaxJoints>(                                          \
      const Robot<S, kMaxJoints>&, const JointVector<S, kMaxJoints>&, Frames<S, kMaxJoints>&); \
  template void tip_jacobian<S, kMaxJoints>(const Robot<S, kMaxJoints>&,                    \
                                            const JointVector<S, kMaxJoints>&, Vec3<S>&,    \
                                            PositionJacobian<S, kMaxJoints>&);

SIDESTEP_INSTANTIATE(float)
SIDESTEP_INSTANTIATE(double)

#undef SIDESTEP_INSTANTIATE

}  // namespace sidestep

namespace sidestep {
template class Planner<float>;
template class Planner<double>;
}  // namespace sidestep
