// Turns the constexpr data of a scenario header (`host_sim header SCENARIO.json`, namespace
// sidestep_scenario) into library objects in Scalar. Every double is converted with
// static_cast<Scalar>, exactly as host_sim converts the loaded scenario for its own
// Planner<float> run, so float builds start from the same numbers as the host's float figures.
#pragma once


#include "sidestep/planner.hpp"

#ifndef SIDESTEP_FIRMWARE_SCENARIO_HEADER
#  define SIDESTEP_FIRMWARE_SCENARIO_HEADER "paper_like.hpp"
#endif
#include SIDESTEP_FIRMWARE_SCENARIO_HEADER

namespace sidestep::firmware {

namespace scenario = ::sidestep_scenario;

template <typename Scalar>
Vec3<Scalar> vec3(const double (&v)[3]) {
  return Vec3<Scalar>(convert<Scalar>(v[0]), convert<Scalar>(v[1]), convert<Scalar>(v[2]));
}

template <typename Scalar, int MaxJoints>
JointVector<Scalar, MaxJoints> joints(const double (&v)[scenario::kJoints]) {
  JointVector<Scalar, MaxJoints> q(scenario::kJoints);
  for (int i = 0; i < scenario::kJoints; ++i) q[i] = convert<Scalar>(v[i]);
  return q;
}

// The robot, settings and obstacles are built in double from the header (as host_sim loads
// them) and converted with the library's cast: the host's float reference does the same.
template <typename Scalar, int MaxJoints>
Status make_robot(Robot<Scalar, MaxJoints>& robot) {
  static_assert(scenario::kJoints <= MaxJoints, "the scenario has more joints than the capacity");
  DhJoint<double> rows[scenario::kJoints];
  for (int i = 0; i < scenario::kJoints; ++i) {
    const scenario::DhRow& r = scenario::kDh[i];
    rows[i] = {r.alpha, r.a,     r.d,           r.offset,          r.lower,
               r.upper, r.max_velocity, r.max_acceleration, r.link_radius};
  }
  Robot<double, MaxJoints> table;
  const Status s = table.configure(scenario::kConvention, rows, scenario::kJoints,
                                   vec3<double>(scenario::kTool));
  if (s != Status::ok) return s;
  return table.cast_into(robot);
}

template <typename Scalar>
PlannerSettings<Scalar> make_settings() {
  const ProblemSettings<double> problem{scenario::kClearance,     scenario::kWindow,
                                        scenario::kSamples,       scenario::kRhoMax,
                                        scenario::kAmplitude,     scenario::kWindowPolicy,
                                        scenario::kEllipsoidModel, scenario::kJointMotionWeight,
                                        scenario::kLinkCollisions, scenario::kLinkClearance};
  return PlannerSettings<Scalar>(problem.cast<Scalar>());  // budget: the library's defaults
}

template <typename Scalar>
Obstacle<Scalar> make_obstacle(const scenario::ObstacleRow& row) {
  const Obstacle<double> o =
      row.shape == ObstacleShape::sphere
          ? Obstacle<double>::sphere(vec3<double>(row.center), row.semi_axes[0])
          : Obstacle<double>::ellipsoid(vec3<double>(row.center), vec3<double>(row.semi_axes),
                                        vec3<double>(row.rpy));
  return o.cast<Scalar>();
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
