// Every category of bad input at the C++ API (issue #13 item 1), one test each: a named status,
// never undefined behaviour (the sanitizer run covers that), never an ok plan that breaks a
// constraint, and the planner as good as new afterwards (a known plan after the refusal is the
// same bit for bit as a fresh planner's). The loader's side of each category (exit 2 naming the
// key) is in test_host_sim_loader.cpp, the C API's in test_c_api_bad_input.cpp; the fuzzers
// (fuzz/) and the random stress (test_stress.cpp) go through the same space at random.
#include <limits>
#include <memory>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

using PlannerD = Planner<double>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// paper_like (plan_paper_like, test_support.hpp) is the known plan a reused planner must
// reproduce; its numbers are used for the bad inputs too.
struct Known {
  fixture::PaperLike pl;
  static Status plan(PlannerD& p) { return plan_paper_like(p); }
};

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(known_.plan(*fresh_), Status::ok);
    ASSERT_EQ(known_.plan(*planner_), Status::ok);
  }
  // The planner after a refusal: configured again, it plans the known scenario bit for bit.
  void expect_reusable() {
    ASSERT_EQ(known_.plan(*planner_), Status::ok);
    expect_same_windows(planner_->trajectory(), fresh_->trajectory(), 0);
    EXPECT_EQ(planner_->statistics().evaluations, fresh_->statistics().evaluations);
  }
  // An ok plan keeps a at every sample (tip and links) and every rate is finite.
  void expect_ok_plan_is_safe() {
    const auto& traj = planner_->trajectory();
    const int N = planner_->settings().samples;
    for (int k = 0; k < N; ++k) {
      const auto s = traj.sample(traj.duration() * k / (N - 1));
      ASSERT_TRUE(s.q.allFinite() && s.qd.allFinite() && s.qdd.allFinite());
      ArmPose<double, J> pose;
      arm_pose(planner_->robot(), s.q, pose);
      EXPECT_GE(arm_clearance(planner_->obstacles(), planner_->bodies(), pose).distance,
                planner_->settings().clearance);
    }
  }
  Status configure_rv1a(const PlannerSettings<double>& s = {}) {
    return planner_->configure(melfa_rv1a<double, J>(), s);
  }
  Known known_;
  std::unique_ptr<PlannerD> fresh_ = std::make_unique<PlannerD>();
  std::unique_ptr<PlannerD> planner_ = std::make_unique<PlannerD>();
};

TEST_F(BadInput, NotFiniteNumbersInTheRobot) {
  const RobotD rv1a = melfa_rv1a<double, J>();
  for (int field = 0; field < 9; ++field) {
    for (const double bad : {kNaN, kInf, -kInf}) {
      DhJoint<double> rows[J];
      for (int j = 0; j < 6; ++j) rows[j] = rv1a.joint(j);
      double* f[9] = {&rows[2].alpha, &rows[2].a, &rows[2].d, &rows[2].offset, &rows[2].lower,
                      &rows[2].upper, &rows[2].max_velocity, &rows[2].max_acceleration,
                      &rows[2].link_radius};
      *f[field] = bad;
      RobotD r;
      const Status st = r.configure(rv1a.convention(), rows, 6, rv1a.tool());
      // Infinite limits are "no limit" (the default); a radius must be finite (-1: none).
      const bool no_limit = (field == 4 && bad == -kInf) || (field == 5 && bad == kInf) ||
                            ((field == 6 || field == 7) && bad == kInf);
      if (no_limit) {
        EXPECT_EQ(st, Status::ok) << field;
      } else {
        EXPECT_TRUE(st == Status::invalid_value || st == Status::invalid_limits)
            << "field " << field << " value " << bad << ": " << to_string(st);
      }
    }
  }
  RobotD r;
  DhJoint<double> rows[J];
  for (int j = 0; j < 6; ++j) rows[j] = rv1a.joint(j);
  EXPECT_EQ(r.configure(rv1a.convention(), rows, 6, Vec3<double>(0, kNaN, 0)), Status::invalid_value);
  expect_reusable();
}

TEST_F(BadInput, NotFiniteNumbersInTheMotion) {
  ASSERT_EQ(configure_rv1a(), Status::ok);
  Vec start = known_.pl.start, goal = known_.pl.goal;
  for (const double bad : {kNaN, kInf, -kInf}) {
    Vec s = start, g = goal;
    s[3] = bad;
    EXPECT_EQ(planner_->plan(s, goal, 15.0), Status::invalid_value);
    g[0] = bad;
    EXPECT_EQ(planner_->plan(start, g, 15.0), Status::invalid_value);
    EXPECT_EQ(planner_->plan(start, goal, bad), Status::invalid_duration);
    EXPECT_EQ(planner_->replan(bad), Status::invalid_value);
  }
  expect_reusable();
}

TEST_F(BadInput, NotFiniteNumbersInTheObstacles) {
  ObstacleSet<double, O> set;
  for (const double bad : {kNaN, kInf, -kInf}) {
    EXPECT_EQ(set.add(Obstacle<double>::sphere(Vec3<double>(bad, 0, 0), 0.1)), Status::invalid_obstacle);
    EXPECT_EQ(set.add(Obstacle<double>::sphere(Vec3<double>(0, 0, 0), bad)), Status::invalid_obstacle);
    EXPECT_EQ(set.add(Obstacle<double>::ellipsoid(Vec3<double>(0, 0, 0), Vec3<double>(0.1, bad, 0.1),
                                                  Vec3<double>::Zero())),
              Status::invalid_obstacle);
    EXPECT_EQ(set.add(Obstacle<double>::ellipsoid(Vec3<double>(0, 0, 0), Vec3<double>(0.1, 0.1, 0.1),
                                                  Vec3<double>(0, 0, bad))),
              Status::invalid_obstacle);
  }
  EXPECT_EQ(set.add(Obstacle<double>::sphere(Vec3<double>(0, 0, 0), -0.1)), Status::invalid_obstacle);
  EXPECT_EQ(set.size(), 0);  // nothing refused was kept
  expect_reusable();
}

TEST_F(BadInput, NotFiniteOrOutOfRangeSettings) {
  for (int field = 0; field < 6; ++field) {
    for (const double bad : {kNaN, kInf, -1.0}) {
      PlannerSettings<double> s;
      double* f[6] = {&s.clearance, &s.window, &s.rho_max, &s.joint_motion_weight,
                      &s.step_tolerance, &s.objective_tolerance};
      *f[field] = bad;
      const Status st = configure_rv1a(s);
      // Infinite weights and tolerances are numbers a planner can still run with; NaN and
      // negative ones are refused, and so is an infinite clearance, window or rho_max.
      if (bad == kInf && field >= 3) continue;
      EXPECT_EQ(st, Status::invalid_value) << "field " << field << " value " << bad;
    }
  }
  PlannerSettings<double> s;
  s.link_clearance = kNaN;
  EXPECT_EQ(configure_rv1a(s), Status::invalid_value);
  // A links' clearance without link collisions would do nothing: refused, not ignored (a
  // negative one is the default, "the same as a").
  for (const double v : {0.0, 0.05}) {
    s.link_clearance = v;
    EXPECT_EQ(configure_rv1a(s), Status::invalid_value) << v;
  }
  s.link_clearance = -1.0;
  EXPECT_EQ(configure_rv1a(s), Status::ok);
  expect_reusable();
}

TEST_F(BadInput, DurationAtOrBelowZero) {
  ASSERT_EQ(configure_rv1a(), Status::ok);
  for (const double T : {0.0, -1.0, -1e-300, std::numeric_limits<double>::denorm_min()})
    EXPECT_NE(planner_->plan(known_.pl.start, known_.pl.goal, T), Status::ok) << T;
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 0.0), Status::invalid_duration);
  expect_reusable();
}

TEST_F(BadInput, StartOrGoalOutsideTheJointLimits) {
  ASSERT_EQ(configure_rv1a(), Status::ok);
  Vec s = known_.pl.start, g = known_.pl.goal;
  s[1] = planner_->robot().joint(1).upper + 0.01;
  EXPECT_EQ(planner_->plan(s, known_.pl.goal, 15.0), Status::start_outside_limits);
  g[4] = planner_->robot().joint(4).lower - 0.01;
  EXPECT_EQ(planner_->plan(known_.pl.start, g, 15.0), Status::goal_outside_limits);
  expect_reusable();
}

TEST_F(BadInput, StartOrGoalInsideTheClearanceShellOfTipOrLink) {
  ASSERT_EQ(configure_rv1a(), Status::ok);
  const Vec3<double> start_tip = tip_position(planner_->robot(), known_.pl.start);
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(start_tip + Vec3<double>(0, 0, 0.05), 0.02)),
            Status::ok);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::start_in_collision);
  planner_->obstacles().clear();
  const Vec3<double> goal_tip = tip_position(planner_->robot(), known_.pl.goal);
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(goal_tip, 0.01)), Status::ok);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::goal_in_collision);
  // A link: capsules on every link, a sphere on the forearm's axis at the start only.
  PlannerSettings<double> s;
  s.link_collisions = true;
  ASSERT_EQ(planner_->configure(with_link_radius(melfa_rv1a<double, J>(), 0.03), s), Status::ok);
  ArmPose<double, J> pose;
  arm_pose(planner_->robot(), known_.pl.start, pose);
  planner_->obstacles().clear();
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(0.5 * (pose.point[2] + pose.point[3]), 0.01)),
            Status::ok);
  EXPECT_GE(planner_->obstacles()[0].center.norm(), 0.0);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::start_in_collision);
  expect_reusable();
}

TEST_F(BadInput, ZeroLengthMotion) {
  ASSERT_EQ(configure_rv1a(), Status::ok);
  ASSERT_EQ(planner_->obstacles().add(known_.pl.sphere()), Status::ok);
  // Standing still far from the sphere: ok, nothing to avoid, and it stands still.
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.start, 15.0), Status::ok);
  EXPECT_EQ(planner_->trajectory().window_count(), 0);
  EXPECT_EQ(planner_->statistics().optimised_length, 0.0);
  expect_ok_plan_is_safe();
  // A chosen duration for a motion that does not move: nothing bounds T.
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.start), Status::invalid_duration);
  expect_reusable();
}

TEST_F(BadInput, MoreJointsObstaclesOrWindowsThanTheCapacity) {
  DhJoint<double> rows[J + 1];
  RobotD r;
  EXPECT_EQ(r.configure(DhConvention::standard, rows, J + 1), Status::invalid_joint_count);
  EXPECT_EQ(r.configure(DhConvention::standard, rows, 0), Status::invalid_joint_count);
  ASSERT_EQ(configure_rv1a(), Status::ok);
  Vec seven(J);
  seven.setZero();
  EXPECT_EQ(planner_->plan(seven, seven, 15.0), Status::invalid_joint_count);
  planner_->obstacles().clear();
  for (int i = 0; i < O; ++i)
    ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(Vec3<double>(5.0 + i, 0, 0), 0.01)), Status::ok);
  EXPECT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(Vec3<double>(9, 9, 9), 0.01)),
            Status::capacity_exceeded);
  TrajD traj;
  ASSERT_EQ(traj.configure(known_.pl.start, known_.pl.goal, 15.0), Status::ok);
  for (int w = 0; w < W; ++w) ASSERT_EQ(traj.add_window(0.5 + 3.0 * w, 2.0, Vec::Zero(6)), Status::ok);
  EXPECT_EQ(traj.add_window(13.0, 1.0, Vec::Zero(6)), Status::capacity_exceeded);
  // More hazards than windows: five spheres along the path, far enough apart not to merge.
  planner_->obstacles().clear();
  PlannerSettings<double> s;
  s.window = 1.0;
  s.clearance = 0.02;
  ASSERT_EQ(configure_rv1a(s), Status::ok);
  TrajD pre;
  ASSERT_EQ(pre.configure(known_.pl.start, known_.pl.goal, 15.0), Status::ok);
  for (const double t : {4.0, 5.6, 7.2, 8.8, 10.4})
    ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(
                  tip_position(planner_->robot(), pre.position(t)) + Vec3<double>(0, 0, 0.01), 0.005)),
              Status::ok);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::capacity_exceeded);
  EXPECT_EQ(planner_->placement().count, W);  // the first four were placed, the fifth did not fit
  expect_reusable();
}

TEST_F(BadInput, DegenerateRobots) {
  // Every length zero: the tool point sits at the base whatever the joints do.
  DhJoint<double> rows[J];
  RobotD flat;
  ASSERT_EQ(flat.configure(DhConvention::modified, rows, 6), Status::ok);
  ASSERT_EQ(planner_->configure(flat, PlannerSettings<double>{}), Status::ok);
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(Vec3<double>(0.5, 0, 0), 0.05)), Status::ok);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::ok);
  EXPECT_EQ(planner_->statistics().optimised_length, 0.0);
  planner_->obstacles().clear();
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(Vec3<double>(0.05, 0, 0), 0.01)), Status::ok);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::start_in_collision);
  // Coincident frames with link capsules: zero-length capsules are points, still checked.
  PlannerSettings<double> s;
  s.link_collisions = true;
  ASSERT_EQ(planner_->configure(with_link_radius(flat, 0.02), s), Status::ok);
  planner_->obstacles().clear();
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(Vec3<double>(0.5, 0, 0), 0.05)), Status::ok);
  const Status st = planner_->plan(known_.pl.start, known_.pl.goal, 15.0);
  EXPECT_EQ(st, Status::ok) << to_string(st);
  if (st == Status::ok) expect_ok_plan_is_safe();
  expect_reusable();
}

TEST_F(BadInput, AnObstacleThatSwallowsTheWorkspace) {
  ASSERT_EQ(configure_rv1a(), Status::ok);
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(Vec3<double>::Zero(), 100.0)), Status::ok);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::start_in_collision);
  planner_->obstacles().clear();
  ASSERT_EQ(planner_->obstacles().add(Obstacle<double>::sphere(Vec3<double>::Zero(), 1e300)), Status::ok);
  EXPECT_EQ(planner_->plan(known_.pl.start, known_.pl.goal, 15.0), Status::start_in_collision);
  expect_reusable();
}

TEST_F(BadInput, AWindowLongerThanTheMotion) {
  PlannerSettings<double> s;
  s.window = 100.0;  // T = 15 s
  ASSERT_EQ(configure_rv1a(s), Status::ok);
  ASSERT_EQ(planner_->obstacles().add(known_.pl.sphere()), Status::ok);
  const Status st = planner_->plan(known_.pl.start, known_.pl.goal, 15.0);
  EXPECT_TRUE(st == Status::ok || st == Status::no_feasible_solution) << to_string(st);
  if (st == Status::ok) {
    expect_ok_plan_is_safe();
    for (int w = 0; w < planner_->trajectory().window_count(); ++w) {
      EXPECT_GE(planner_->trajectory().window(w).start, 0.0);
      EXPECT_LE(planner_->trajectory().window(w).end(), 15.0);
    }
  }
  TrajD traj;
  ASSERT_EQ(traj.configure(known_.pl.start, known_.pl.goal, 15.0), Status::ok);
  EXPECT_EQ(traj.add_window(0.0, 100.0, Vec::Zero(6)), Status::invalid_window);
  expect_reusable();
}

TEST_F(BadInput, SampleTimesOutsideTheMotion) {
  const auto& traj = fresh_->trajectory();
  const double T = traj.duration();
  for (const double t : {-1e300, -1.0, -kInf, T + 1e-9, T + 1.0, kInf, 1e300}) {
    const auto s = traj.sample(t);
    EXPECT_TRUE(s.q.allFinite()) << t;
    EXPECT_EQ(s.q, t < 0 ? traj.sample(0.0).q : traj.sample(T).q) << t;
    EXPECT_TRUE(s.qd.isZero() && s.qdd.isZero()) << t;
  }
  // NaN time: a defined state (the start, at rest), not garbage.
  const auto s = traj.sample(kNaN);
  EXPECT_TRUE(s.q.allFinite() && s.qd.allFinite() && s.qdd.allFinite());
}

}  // namespace
}  // namespace sidestep::test
