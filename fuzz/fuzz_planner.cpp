// libFuzzer target: the planner fed fuzzed numbers: a robot (a preset or fuzzed DH rows with
// limits, rate limits and link radii), start, goal, duration, obstacles and settings, any of
// them NaN, infinite, huge or negative. Every outcome must be a named status; every ok plan is
// checked on its own grid: finite, clear of every obstacle (tip and links) at every sample,
// within the joint and rate limits, and its certified clearance at least a. A replan with one
// more obstacle follows; refused, it must leave the motion as it was. Violations abort.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include "fuzz_support.hpp"
#include "sidestep/sidestep.hpp"


namespace {

using namespace sidestep;
using PlannerD = Planner<double>;
using Vec = PlannerD::Vector;
using fuzz::named;
constexpr auto number = fuzz::hostile_number;

Robot<double, kMaxJoints> fuzz_robot(FuzzedDataProvider& in, bool& ok) {
  Robot<double, kMaxJoints> robot;
  const int kind = in.ConsumeIntegralInRange<int>(0, 3);
  if (kind == 0) return melfa_rv1a<double, kMaxJoints>();
  if (kind == 1) return ur5e<double, kMaxJoints>();
  const int n = in.ConsumeIntegralInRange<int>(0, kMaxJoints + 1);
  DhJoint<double> rows[kMaxJoints + 1];
  for (int j = 0; j < n; ++j) {
    rows[j].alpha = number(in, -3.2, 3.2);
    rows[j].a = number(in, 0.0, 0.5);
    rows[j].d = number(in, 0.0, 0.5);
    rows[j].offset = number(in, -3.2, 3.2);
    if (in.ConsumeBool()) {
      rows[j].lower = number(in, -3.2, 0.0);
      rows[j].upper = number(in, 0.0, 3.2);
    }
    if (in.ConsumeBool()) {
      rows[j].max_velocity = number(in, 0.01, 5.0);
      rows[j].max_acceleration = number(in, 0.01, 5.0);
    }
    if (in.ConsumeBool()) rows[j].link_radius = number(in, 0.0, 0.1);
  }
  const Vec3<double> tool(number(in, 0, 0.2), number(in, 0, 0.2), number(in, 0, 0.2));
  const DhConvention conv = in.ConsumeBool() ? DhConvention::standard : DhConvention::modified;
  const Status st = robot.configure(conv, rows, n > kMaxJoints ? kMaxJoints + 1 : n, tool);
  SIDESTEP_FUZZ_REQUIRE(named(st));
  ok = st == Status::ok;
  return robot;
}

PlannerSettings<double> fuzz_settings(FuzzedDataProvider& in) {
  PlannerSettings<double> s;
  // Small grids and budgets: the fuzzer wants many executions, and the caps are the point.
  s.samples = in.ConsumeIntegralInRange<int>(-2, 301);
  s.clearance = number(in, 0.0, 0.2);
  s.window = number(in, 0.1, 8.0);
  s.rho_max = number(in, 0.1, 4.0);
  s.amplitude = in.ConsumeBool() ? Amplitude::relative : Amplitude::absolute;
  s.window_policy = in.ConsumeBool() ? WindowPolicy::centred : WindowPolicy::on_entry;
  s.ellipsoid_model = in.ConsumeBool() ? EllipsoidModel::exact : EllipsoidModel::bounding_sphere;
  s.joint_motion_weight = number(in, 0.0, 0.01);
  s.link_collisions = in.ConsumeBool();
  s.link_clearance = in.ConsumeBool() ? -1.0 : number(in, 0.0, 0.2);
  s.coarse_samples = in.ConsumeIntegralInRange<int>(-1, 64);
  s.max_starts = in.ConsumeIntegralInRange<int>(-1, 17);
  s.probe_iterations = in.ConsumeIntegralInRange<int>(-1, 6);
  s.probe_samples = in.ConsumeIntegralInRange<int>(-1, 40);
  s.finalists = in.ConsumeIntegralInRange<int>(-1, 3);
  s.max_iterations = in.ConsumeIntegralInRange<int>(-1, 30);
  s.max_evaluations = in.ConsumeIntegralInRange<int>(-1, 120);
  s.max_repairs = in.ConsumeIntegralInRange<int>(-1, 3);
  s.step_tolerance = number(in, 1e-9, 1e-3);
  s.objective_tolerance = number(in, 0.0, 1e-3);
  s.duration_growth_steps = in.ConsumeIntegralInRange<int>(-1, 3);
  s.duration_refine_steps = in.ConsumeIntegralInRange<int>(-1, 2);
  return s;
}

void check_ok(const PlannerD& p) {
  const auto& traj = p.trajectory();
  const double T = traj.duration();
  SIDESTEP_FUZZ_REQUIRE(std::isfinite(T) && T > 0.0);
  const double a = p.settings().clearance;
  const int N = p.settings().samples;
  SIDESTEP_FUZZ_REQUIRE(p.statistics().certified_clearance >= a);
  SIDESTEP_FUZZ_REQUIRE(p.statistics().evaluations <= p.worst_case_evaluations());
  for (int k = 0; k < N; ++k) {
    const JointState<double, kMaxJoints> st = traj.sample(T * k / (N - 1));
    SIDESTEP_FUZZ_REQUIRE(st.q.allFinite() && st.qd.allFinite() && st.qdd.allFinite());
    for (int j = 0; j < p.robot().joints(); ++j) {
      const DhJoint<double>& jt = p.robot().joint(j);
      SIDESTEP_FUZZ_REQUIRE(st.q[j] >= jt.lower - 1e-12 && st.q[j] <= jt.upper + 1e-12);
      SIDESTEP_FUZZ_REQUIRE(std::abs(st.qd[j]) <= jt.max_velocity * (1 + 1e-9));
      SIDESTEP_FUZZ_REQUIRE(std::abs(st.qdd[j]) <= jt.max_acceleration * (1 + 1e-9));
    }
    ArmPose<double, kMaxJoints> pose;
    arm_pose(p.robot(), st.q, pose);
    SIDESTEP_FUZZ_REQUIRE(arm_clearance(p.obstacles(), p.bodies(), pose).distance >= a);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  static auto planner = std::make_unique<PlannerD>();
  bool robot_ok = false;
  const Robot<double, kMaxJoints> robot = fuzz_robot(in, robot_ok);
  if (!robot_ok) return 0;
  const Status sc = planner->configure(robot, fuzz_settings(in));
  SIDESTEP_FUZZ_REQUIRE(named(sc));
  if (sc != Status::ok) return 0;
  planner->obstacles().clear();
  const int obstacles = in.ConsumeIntegralInRange<int>(0, kMaxObstacles + 1);
  for (int i = 0; i < obstacles; ++i) {
    const Vec3<double> c(number(in, -0.8, 0.8), number(in, -0.8, 0.8), number(in, -0.2, 1.0));
    const Status so = in.ConsumeBool()
                          ? planner->obstacles().add(Obstacle<double>::sphere(c, number(in, 0, 0.2)))
                          : planner->obstacles().add(Obstacle<double>::ellipsoid(
                                c, Vec3<double>(number(in, 0, 0.2), number(in, 0, 0.2), number(in, 0, 0.2)),
                                Vec3<double>(number(in, -4, 4), number(in, -4, 4), number(in, -4, 4))));
    SIDESTEP_FUZZ_REQUIRE(named(so));
  }
  const int n = robot.joints();
  Vec start(n), goal(n);
  for (int j = 0; j < n; ++j) {
    start[j] = number(in, -3.0, 3.0);
    goal[j] = number(in, -3.0, 3.0);
  }
  const bool chosen = in.ConsumeBool();
  const Status st = chosen ? planner->plan(start, goal) : planner->plan(start, goal, number(in, 0.5, 20.0));
  SIDESTEP_FUZZ_REQUIRE(named(st));
  if (st != Status::ok) return 0;
  check_ok(*planner);
  // A replan with one more obstacle: refused, it leaves the motion bit for bit.
  const Trajectory<double, kMaxJoints, kMaxWindows> before = planner->trajectory();
  const Vec3<double> c(number(in, -0.8, 0.8), number(in, -0.8, 0.8), number(in, -0.2, 1.0));
  SIDESTEP_FUZZ_REQUIRE(named(planner->obstacles().add(Obstacle<double>::sphere(c, number(in, 0, 0.2)))));
  const Status rs = planner->replan(number(in, 0.0, before.duration()));
  SIDESTEP_FUZZ_REQUIRE(named(rs));
  if (rs == Status::ok) {
    check_ok(*planner);
  } else {
    SIDESTEP_FUZZ_REQUIRE(planner->trajectory().window_count() == before.window_count());
    for (int w = 0; w < before.window_count(); ++w)
      SIDESTEP_FUZZ_REQUIRE(planner->trajectory().window(w).rho == before.window(w).rho);
  }
  return 0;
}
