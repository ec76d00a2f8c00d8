// Planning-path code must never touch the heap: sampling, kinematics and clearance are run
// inside a counting region that fails on any allocation. The guard is itself tested first, so a
// broken counter cannot make this suite pass vacuously.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "heap_guard.hpp"
#include "link_only_fixture.hpp"
#include "paper_like_fixture.hpp"
#include "test_support.hpp"

namespace sidestep::test {
namespace {

TEST(NoHeap, TheCounterSeesAllocations) {
  HeapCounter::start();
  std::vector<int>* v = new std::vector<int>(100);
  delete v;
  EXPECT_GE(HeapCounter::stop(), 2u);
#if defined(SIDESTEP_SANITIZED) || defined(__GLIBC__)
  // The C allocator is counted wherever it can be: through ASan's hooks in the sanitizer build
  // (whichever compiler builds it), by interposing glibc's malloc elsewhere on Linux.
  EXPECT_TRUE(HeapCounter::malloc_interposed());
#endif
  if (HeapCounter::malloc_interposed()) {
    HeapCounter::start();
    void* volatile p = std::malloc(64);
    std::free(p);
    EXPECT_EQ(HeapCounter::stop(), 1u);
  }
}

TEST(NoHeap, SamplingKinematicsAndClearance) {
  Rng rng(51);
  const RobotD robot = melfa_rv1a<double, J>();
  ObstacleSet<double, O> obstacles;
  EXPECT_EQ(obstacles.add(Obstacle<double>::sphere({0.2, 0.1, 0.5}, 0.05)), Status::ok);
  EXPECT_EQ(obstacles.add(Obstacle<double>::ellipsoid({0.1, 0.2, 0.3}, {0.05, 0.03, 0.02}, {0, 0, 0.5})), Status::ok);
  const Vec start = rng.vector(6, -1, 1), goal = rng.vector(6, -1, 1), rho = rng.vector(6, -1, 1);
  double sink = 0;

  HeapCounter::start();
  TrajD traj;
  EXPECT_EQ(traj.configure(start, goal, 15.0), Status::ok);
  EXPECT_EQ(traj.add_window(4.0, 5.0, rho), Status::ok);
  for (int k = 0; k <= 1500; ++k) {
    const double t = 0.01 * k;
    const TrajD::State s = traj.sample(t);
    Vec3<double> tip;
    PositionJacobian<double, J> jac;
    tip_jacobian(robot, s.q, tip, jac);
    Frames<double, J> frames;
    forward_kinematics(robot, s.q, frames);
    const ClearanceValue<double> c = obstacles.clearance_gradient(tip);
    sink += c.distance + jac(0, 0) + frames.origin[3].x() + s.qddd[0] + traj.position(t)[1];
  }
  traj.set_rho(0, -rho);
  const std::size_t allocations = HeapCounter::stop();

  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoHeap, PlanningAndTheBaseline) {
  // paper_like: one window, the whole optimiser, the full-grid checks and the baseline.
  const fixture::PaperLike s;
  const Vec start = s.start, goal = s.goal;
  Planner<double> planner;
  EXPECT_EQ(planner.configure(melfa_rv1a<double, J>(), PlannerSettings<double>{}), Status::ok);
  EXPECT_EQ(planner.obstacles().add(s.sphere()), Status::ok);
  HeapCounter::start();
  const Status st = planner.plan(start, goal, s.duration);
  Planner<double>::Problem p;
  planner.window_problem(0, p);
  const auto base = uniform_baseline(p, 2.0);
  const std::size_t allocations = HeapCounter::stop();
  EXPECT_EQ(st, Status::ok);
  EXPECT_TRUE(base.feasible);
  EXPECT_EQ(allocations, 0u);

  Planner<float> pf;
  EXPECT_EQ(pf.configure(melfa_rv1a<float, J>(), PlannerSettings<float>{}), Status::ok);
  EXPECT_EQ(pf.obstacles().add(Obstacle<float>::sphere(s.centre.cast<float>(), static_cast<float>(s.radius))),
            Status::ok);
  HeapCounter::start();
  EXPECT_EQ(pf.plan(start.cast<float>(), goal.cast<float>(), static_cast<float>(s.duration)), Status::ok);
  EXPECT_EQ(HeapCounter::stop(), 0u);
}

// Whole arm: link capsules against a sphere (link_only) and against an exact ellipsoid, in
// double and float, with the sampling of the result.
TEST(NoHeap, WholeArmPlanning) {
  const fixture::LinkOnly s;
  for (const bool exact : {false, true}) {
    PlannerSettings<double> settings;
    settings.link_collisions = true;
    settings.samples = 401;
    if (exact) settings.ellipsoid_model = EllipsoidModel::exact;
    Planner<double> planner;
    EXPECT_EQ(planner.configure(fixture::LinkOnly::robot(), settings), Status::ok);
    const Obstacle<double> o =
        exact ? Obstacle<double>::ellipsoid(s.centre, Vec3<double>(0.05, 0.035, 0.025), Vec3<double>(0.3, 0.2, 0.1))
              : s.sphere();
    EXPECT_EQ(planner.obstacles().add(o), Status::ok);
    HeapCounter::start();
    const Status st = planner.plan(s.start, s.goal, s.duration);
    JointState<double, J> state;
    planner.trajectory().sample(0.5 * s.duration, state);
    const std::size_t allocations = HeapCounter::stop();
    EXPECT_EQ(st, Status::ok) << (exact ? "exact" : "sphere");
    EXPECT_EQ(allocations, 0u);
  }
  PlannerSettings<float> settings;
  settings.link_collisions = true;
  settings.samples = 401;
  Planner<float> pf;
  EXPECT_EQ(pf.configure(fixture::LinkOnly::robot<float>(), settings), Status::ok);
  EXPECT_EQ(pf.obstacles().add(Obstacle<float>::sphere(s.centre.cast<float>(), static_cast<float>(s.radius))),
            Status::ok);
  HeapCounter::start();
  const Status st = pf.plan(s.start.cast<float>(), s.goal.cast<float>(), static_cast<float>(s.duration));
  EXPECT_EQ(HeapCounter::stop(), 0u);
  EXPECT_EQ(st, Status::ok);
}

// The duration search (several plans) and the inverse kinematics (position and full pose).
TEST(NoHeap, DurationSearchAndInverseKinematics) {
  const fixture::PaperLike s;
  DhJoint<double> rows[J];
  const RobotD arm = melfa_rv1a<double, J>();
  for (int j = 0; j < arm.joints(); ++j) {
    rows[j] = arm.joint(j);
    rows[j].max_velocity = 0.5;
    rows[j].max_acceleration = 0.2;
  }
  RobotD limited;
  ASSERT_EQ(limited.configure(arm.convention(), rows, arm.joints(), arm.tool()), Status::ok);
  Planner<double> planner;
  ASSERT_EQ(planner.configure(limited, PlannerSettings<double>{}), Status::ok);
  ASSERT_EQ(planner.obstacles().add(s.sphere()), Status::ok);
  Frames<double, J> f;
  forward_kinematics(arm, s.goal, f);
  IkTarget<double> target;
  target.position = f.tip;
  Vec q;
  HeapCounter::start();
  const Status st = planner.plan(s.start, s.goal);
  const IkResult<double> point = inverse_kinematics(arm, target, s.start, IkSettings<double>{}, q);
  target.has_orientation = true;
  target.orientation = f.tip_rotation;
  const IkResult<double> pose = inverse_kinematics(arm, target, s.start, IkSettings<double>{}, q);
  const std::size_t allocations = HeapCounter::stop();
  EXPECT_EQ(st, Status::ok);
  EXPECT_GT(planner.duration_choice().plans, 1);  // the search ran
  EXPECT_EQ(point.status, Status::ok);
  EXPECT_EQ(pose.status, Status::ok);
  EXPECT_EQ(allocations, 0u);
}

TEST(NoHeap, FloatVariant) {
  const Robot<float, J> robot = melfa_rv1a<float, J>();
  JointVector<float, J> start = JointVector<float, J>::Zero(6), goal = JointVector<float, J>::Ones(6);
  float sink = 0;
  HeapCounter::start();
  Trajectory<float, J, W> traj;
  EXPECT_EQ(traj.configure(start, goal, 15.0f), Status::ok);
  EXPECT_EQ(traj.add_window(4.0f, 4.0f, goal), Status::ok);
  for (int k = 0; k <= 1500; ++k) {
    Vec3<float> tip;
    PositionJacobian<float, J> jac;
    tip_jacobian(robot, traj.sample(0.01f * static_cast<float>(k)).q, tip, jac);
    sink += tip.x();
  }
  EXPECT_EQ(HeapCounter::stop(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace sidestep::test
