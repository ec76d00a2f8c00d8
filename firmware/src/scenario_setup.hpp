// Turns the constexpr data of a scenario header (`host_sim header SCENARIO.json`, namespace
// sidestep_scenario) into library objects in Scalar. Every double is converted with
// static_cast<Scalar>, exactly as host_sim converts the loaded scenario for its own
// Planner<float> run, so float builds start from the same numbers as the host's float figures.
#pragma once

#include <type_traits>

#include "sidestep/planner.hpp"

#ifndef SIDESTEP_FIRMWARE_SCENARIO_HEADER
#  define SIDESTEP_FIRMWARE_SCENARIO_HEADER "paper_like.hpp"
#endif
#include SIDESTEP_FIRMWARE_SCENARIO_HEADER

namespace sidestep::firmware {

namespace scenario = ::sidestep_scenario;

// static_cast that is no cast when the types agree (-Wuseless-cast in the double build).
template <typename Scalar>
constexpr Scalar to_scalar(double v) {
  if constexpr (std::is_same_v<Scalar, double>) {
    return v;
  } else {
    return static_cast<Scalar>(v);
  }
}

template <typename Scalar>
Vec3<Scalar> vec3(const double (&v)[3]) {
  return Vec3<Scalar>(to_scalar<Scalar>(v[0]), to_scalar<Scalar>(v[1]), to_scalar<Scalar>(v[2]));
}

template <typename Scalar, int MaxJoints>
JointVector<Scalar, MaxJoints> joints(const double (&v)[scenario::kJoints]) {
  JointVector<Scalar, MaxJoints> q(scenario::kJoints);
  for (int i = 0; i < scenario::kJoints; ++i) q[i] = to_scalar<Scalar>(v[i]);
  return q;
}

template <typename Scalar, int MaxJoints>
Status make_robot(Robot<Scalar, MaxJoints>& robot) {
  static_assert(scenario::kJoints <= MaxJoints, "the scenario has more joints than the capacity");
  DhJoint<Scalar> rows[scenario::kJoints];
  for (int i = 0; i < scenario::kJoints; ++i) {
    const scenario::DhRow& r = scenario::kDh[i];
    rows[i] = {to_scalar<Scalar>(r.alpha),  to_scalar<Scalar>(r.a),
               to_scalar<Scalar>(r.d),      to_scalar<Scalar>(r.offset),
               to_scalar<Scalar>(r.lower),  to_scalar<Scalar>(r.upper)};
  }
  return robot.configure(scenario::kConvention, rows, scenario::kJoints,
                         vec3<Scalar>(scenario::kTool));
}

template <typename Scalar>
PlannerSettings<Scalar> make_settings() {
  PlannerSettings<Scalar> s;  // budget: the library's defaults, as on the host
  s.clearance = to_scalar<Scalar>(scenario::kClearance);
  s.window = to_scalar<Scalar>(scenario::kWindow);
  s.samples = scenario::kSamples;
  s.rho_max = to_scalar<Scalar>(scenario::kRhoMax);
  s.amplitude = scenario::kAmplitude;
  s.window_policy = scenario::kWindowPolicy;
  s.ellipsoid_model = scenario::kEllipsoidModel;
  s.joint_motion_weight = to_scalar<Scalar>(scenario::kJointMotionWeight);
  return s;
}

template <typename Scalar>
Obstacle<Scalar> make_obstacle(const scenario::ObstacleRow& row) {
  Obstacle<Scalar> o =
      row.shape == ObstacleShape::sphere
          ? Obstacle<Scalar>::sphere(vec3<Scalar>(row.center), to_scalar<Scalar>(row.semi_axes[0]))
          : Obstacle<Scalar>::ellipsoid(vec3<Scalar>(row.center), vec3<Scalar>(row.semi_axes),
                                        vec3<Scalar>(row.rpy));
  return o;
}

// Configures the planner with the scenario's robot, settings and obstacles (every obstacle known
// at t = 0, as in host_sim run).
template <typename Scalar, int J, int W, int O>
Status configure_planner(Planner<Scalar, J, W, O>& planner) {
  Robot<Scalar, J> robot;
  Status s = make_robot(robot);
  if (s != Status::ok) return s;
  s = planner.configure(robot, make_settings<Scalar>());
  if (s != Status::ok) return s;
  planner.obstacles().clear();
  for (int i = 0; i < scenario::kObstacleCount; ++i) {
    s = planner.obstacles().add(make_obstacle<Scalar>(scenario::kObstacles[i]));
    if (s != Status::ok) return s;
  }
  return Status::ok;
}

}  // namespace sidestep::firmware
