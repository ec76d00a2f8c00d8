// Clearance between the samples (certificate.hpp, docs/algorithm.md section 11): the tip speed
// and acceleration bounds against finite differences of dense forward kinematics, the interval
// certificate against dense evaluation on random intervals of random trajectories, and random
// plans at N = 101, 401 and 1501 re-evaluated on a 50x finer grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

// A random motion of a preset with one to three random windows and amplitudes.
TrajD random_trajectory(Rng& rng, const RobotD& robot) {
  const int n = robot.joints();
  TrajD traj;
  Vec start(n), goal(n);
  for (int j = 0; j < n; ++j) {
    start[j] = rng.uniform(-1.5, 1.5);
    goal[j] = rng.uniform(-1.5, 1.5);
  }
  EXPECT_EQ(traj.configure(start, goal, 15.0), Status::ok);
  const int windows = rng.integer(1, 3);
  double t = 0.5;
  for (int w = 0; w < windows; ++w) {
    const double d = rng.uniform(2.0, 4.0);
    if (t + d > 15.0) break;
    EXPECT_EQ(traj.add_window(t, d, rng.vector(n, -1.0, 1.0)), Status::ok);
    t += d + rng.uniform(0.0, 1.0);
  }
  return traj;
}

TEST(Certificate, TipBoundsHoldAgainstDenseFiniteDifferences) {
  Rng rng(1501);
  double worst_speed_ratio = 0.0, worst_acc_ratio = 0.0;
  std::vector<double> speed_looseness;
  for (int trial = 0; trial < 60; ++trial) {
    const RobotD robot = preset(trial);
    const TrajD traj = random_trajectory(rng, robot);
    const Vec reach = joint_reach(robot);
    const double t0 = rng.uniform(0.0, 14.5), dt = rng.uniform(0.005, 0.15);
    const TipBounds<double> b = tip_bounds(traj, reach, t0, t0 + dt);
    const double h = 1e-4;
    double max_speed = 0.0, max_acc = 0.0, max_jerk = 0.0;
    const auto x = [&](double t) { return tip_position(robot, traj.position(t)); };
    for (int i = 0; i <= 40; ++i) {
      const double t = t0 + dt * i / 40.0;
      const Vec3<double> xm = x(t - h), x0 = x(t), xp = x(t + h);
      max_speed = std::max(max_speed, ((xp - xm) / (2 * h)).norm());
      max_acc = std::max(max_acc, ((xp - 2 * x0 + xm) / (h * h)).norm());
      const double H = 1e-3;  // the third difference needs a wider step for its rounding
      max_jerk = std::max(max_jerk, ((x(t + 2 * H) - 2 * x(t + H) + 2 * x(t - H) - x(t - 2 * H)) /
                                     (2 * H * H * H)).norm());
    }
    EXPECT_LE(max_jerk, b.jerk * 1.01 + 1e-2) << "trial " << trial;
    // Bounds over [t0, t0 + dt]; the differences reach h beyond it, hence the small allowance.
    worst_speed_ratio = std::max(worst_speed_ratio, max_speed / (b.speed * 1.001 + 1e-6));
    worst_acc_ratio = std::max(worst_acc_ratio, max_acc / (b.acceleration * 1.001 + 1e-3));
    EXPECT_LE(max_speed, b.speed * 1.001 + 1e-6) << "trial " << trial;
    EXPECT_LE(max_acc, b.acceleration * 1.001 + 1e-3) << "trial " << trial;
    if (max_speed > 1e-3) speed_looseness.push_back(b.speed / max_speed);
  }
  std::sort(speed_looseness.begin(), speed_looseness.end());
  ASSERT_FALSE(speed_looseness.empty());
  const double median = speed_looseness[speed_looseness.size() / 2];
  std::printf("tip speed bound / dense maximum: median %.2f, max %.2f\n", median,
              speed_looseness.back());
  // Not loose by more than a stated factor: the triangle inequality over the joints costs a
  // few times the true speed, not orders of magnitude.
  EXPECT_LT(median, 6.0);
}

// The tip's exact speed and acceleration at an instant (tip_motion), which tighten the bounds
// where an interval is halved, against central differences of dense forward kinematics: every
// preset (both DH conventions), inside and outside the windows.
TEST(Certificate, TipMotionMatchesFiniteDifferences) {
  Rng rng(1503);
  JointState<double, J> state;
  Frames<double, J> frames;
  double worst_speed = 0.0, worst_acc = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const RobotD robot = preset(trial);
    const TrajD traj = random_trajectory(rng, robot);
    const double t = rng.uniform(0.05, 14.95), h = 1e-4;
    const PointMotion<double> m = tip_motion(robot, traj, t, state, frames);
    const Vec3<double> xm = tip_position(robot, traj.position(t - h));
    const Vec3<double> x0 = tip_position(robot, traj.position(t));
    const Vec3<double> xp = tip_position(robot, traj.position(t + h));
    const double speed = ((xp - xm) / (2 * h)).norm();
    const double acc = ((xp - 2 * x0 + xm) / (h * h)).norm();
    EXPECT_NEAR(m.speed, speed, 1e-6 + 1e-6 * speed) << "trial " << trial;
    EXPECT_NEAR(m.acceleration, acc, 2e-4 + 1e-4 * acc) << "trial " << trial;
    worst_speed = std::max(worst_speed, std::abs(m.speed - speed));
    worst_acc = std::max(worst_acc, std::abs(m.acceleration - acc));
  }
  std::printf("tip_motion against central differences: speed within %.2e m/s, acceleration "
              "within %.2e m/s^2\n", worst_speed, worst_acc);
}

TEST(Certificate, IntervalBoundNeverAboveTheDenseClearance) {
  Rng rng(1502);
  int certified_below_both_ends = 0, tried = 0, halvings = 0;
  double worst_observed_gap = 0.0;
  const auto midpoints = std::make_unique<CertificateWorkspace<double, J>>();
  JointState<double, J> state;
  Frames<double, J> frames;
  std::vector<double> slack_ratio;  // the tight bound's slack over the loose one's
  for (int trial = 0; trial < 400; ++trial) {
    const RobotD robot = preset(trial);
    const TrajD traj = random_trajectory(rng, robot);
    const Vec reach = joint_reach(robot);
    const int samples = std::vector<int>{101, 401, 1501, 3001}[static_cast<std::size_t>(trial % 4)];
    const double dt = 15.0 / (samples - 1);
    const double t0 = rng.uniform(0.0, 15.0 - dt), t1 = t0 + dt;
    const Vec3<double> x0 = tip_position(robot, traj.position(t0));
    const Vec3<double> x1 = tip_position(robot, traj.position(t1));
    // A sphere beside the interval's midpoint, at a distance where the dip matters.
    const Vec3<double> xm = tip_position(robot, traj.position(0.5 * (t0 + t1)));
    ObstacleSet<double, O> obstacles;
    // One draw a statement (Rng::offset says why).
    const double radius = rng.uniform(0.01, 0.08);
    const Vec3<double> direction = rng.vec3(-1, 1).normalized();
    const double gap = rng.uniform(0.0, 0.05);
    const Vec3<double> centre = xm + direction * (radius + gap);  // (not offset(): radius + gap)
    if (trial % 2 == 1) {  // an exact ellipsoid: the convex-distance curvature bound
      ASSERT_EQ(obstacles.set_model(EllipsoidModel::exact), Status::ok);
      const double second = rng.uniform(0.3, 1.0) * radius;
      const double third = rng.uniform(0.1, 1.0) * radius;
      const Vec3<double> semi(radius, second, third);
      EXPECT_EQ(obstacles.add(Obstacle<double>::ellipsoid(centre, semi, rng.vec3(-3, 3))), Status::ok);
    } else {
      EXPECT_EQ(obstacles.add(Obstacle<double>::sphere(centre, radius)), Status::ok);
    }
    // 400 steps: the grid holds every point the halving evaluates (multiples of dt / 16).
    double dense = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 400; ++i)
      dense = std::min(dense, obstacles.clearance(tip_position(robot, traj.position(t0 + dt * i / 400.0))));
    const ArmBodies<double, J> tip_only;
    ArmPose<double, J> p0, p1;
    arm_pose(robot, traj.position(t0), p0);
    arm_pose(robot, traj.position(t1), p1);
    const TipBounds<double> loose = tip_bounds(traj, reach, t0, t1);
    const double bound = certified_interval_clearance(obstacles, tip_only, p0, p1, dt, loose);
    // The tip's bounds from its exact motion at the ends (what the halving uses): still below the
    // dense minimum, never looser, and on most intervals much tighter.
    TipBounds<double> bounds[2] = {loose, loose};  // the tip's, every point's
    TipBounds<double>& tight = bounds[0];
    const PointMotion<double> m0 = tip_motion(robot, traj, t0, state, frames);
    const PointMotion<double> m1 = tip_motion(robot, traj, t1, state, frames);
    tight.speed = std::min(loose.speed, 0.5 * (m0.speed + m1.speed + loose.acceleration * dt));
    tight.acceleration =
        std::min(loose.acceleration, 0.5 * (m0.acceleration + m1.acceleration + loose.jerk * dt));
    const double tight_bound =
        certified_interval_clearance(obstacles, tip_only, p0, p1, dt,
                                     static_cast<const TipBounds<double>*>(bounds), true);
    EXPECT_LE(tight_bound, dense + 1e-12) << "trial " << trial;
    EXPECT_GE(tight_bound, bound - 1e-12) << "trial " << trial;
    if (bound < dense - 1e-9 && std::isfinite(bound) && std::isfinite(tight_bound))
      slack_ratio.push_back((dense - tight_bound) / (dense - bound));
    // A target just under the true minimum: the halving goes as deep as it may. observed starts
    // at the ends' clearance, as TrajectoryCertifier::interval starts it.
    const double target = dense - 1e-9;
    const double c0 = arm_clearance(obstacles, tip_only, p0, 2 * target).distance;
    const double c1 = arm_clearance(obstacles, tip_only, p1, 2 * target).distance;
    double observed = std::min(c0, c1);
    const double halved = certify_interval(robot, obstacles, tip_only, traj, reach, t0, p0, c0, t1,
                                           p1, c1, target, kCertificateDepth, observed, *midpoints);
    ++tried;
    // The workspace has kCertificateDepth levels: a deeper request is held to them.
    double deeper_observed = std::min(c0, c1);
    EXPECT_EQ(certify_interval(robot, obstacles, tip_only, traj, reach, t0, p0, c0, t1, p1, c1, target,
                               kCertificateDepth + 3, deeper_observed, *midpoints),
              halved);
    EXPECT_LE(bound, dense + 1e-12) << "trial " << trial;
    EXPECT_LE(halved, dense + 1e-12) << "trial " << trial;
    EXPECT_GE(halved, bound - 1e-12);  // halving only tightens
    // observed is a clearance the motion has (so >= the dense minimum) and, where the bound
    // needed the halving, it is the dense minimum up to the curvature over dt / 16. A sphere's
    // distance is always exact; an exact ellipsoid's is computed only below twice the target,
    // and elsewhere a lower bound of at least twice the target stands in, which is no lower
    // than the dense minimum only where twice the target is not. The planner's target is a >= 0
    // (its certifier's is the settings' clearance), which covers that. Here the target is the
    // dense minimum less 1e-9, and where the motion comes within 1e-9 of the obstacle or dips
    // inside it, twice that lies below it. (Found when the sanitizer build moved to Clang,
    // which evaluated this test's draws in another order and drew an interval inside an
    // ellipsoid.)
    if (trial % 2 == 0 || 2.0 * target >= dense) {
      EXPECT_GE(observed, dense - 1e-12) << "trial " << trial;
    }
    if (bound < dense - 1e-9) {
      ++halvings;
      worst_observed_gap = std::max(worst_observed_gap, (observed - dense) / (dense - bound));
    }
    if (bound < std::min(obstacles.clearance(x0), obstacles.clearance(x1))) ++certified_below_both_ends;
  }
  // The halving's points find the dip: observed is within 1/16 of the bound's own slack of it.
  EXPECT_GT(halvings, 100);
  EXPECT_LT(worst_observed_gap, 1.0 / 16.0);
  ASSERT_GT(slack_ratio.size(), 100u);
  std::sort(slack_ratio.begin(), slack_ratio.end());
  const double median_slack = slack_ratio[slack_ratio.size() / 2];
  std::printf("interval bound's slack, exact end motion against the loose bounds: median %.3f, "
              "max %.3f of %zu\n", median_slack, slack_ratio.back(), slack_ratio.size());
  EXPECT_LT(median_slack, 0.5);
  EXPECT_EQ(tried, 400);
  EXPECT_GT(certified_below_both_ends, 0);  // the cases that matter were exercised
}

// Random plans at low and high sample counts: every ok plan keeps a on a grid 50x finer than
// its own, and its certified clearance is below that dense minimum and at least a.
TEST(Certificate, OkPlansKeepTheClearanceOnAFiftyTimesFinerGrid) {
  Rng rng(1503);
  for (const int samples : {101, 401, 1501}) {
    int ok = 0, planned = 0;
    double least_dense = std::numeric_limits<double>::infinity();
    for (int trial = 0; trial < 12; ++trial) {
      const RobotD robot = preset(trial);
      const int n = robot.joints();
      PlannerSettings<double> settings;
      settings.samples = samples;
      const bool ellipsoid = trial % 2 == 1;  // exact-model ellipsoids on every other trial
      if (ellipsoid) settings.ellipsoid_model = EllipsoidModel::exact;
      auto planner = std::make_unique<Planner<double>>();
      ASSERT_EQ(planner->configure(robot, settings), Status::ok);
      Vec start(n), goal(n);
      random_ends(rng, robot, 0.1, std::numeric_limits<double>::infinity(), start, goal);
      TrajD pre;
      ASSERT_EQ(pre.configure(start, goal, 15.0), Status::ok);
      const Vec3<double> x = tip_position(robot, pre.position(rng.uniform(5.0, 10.0)));
      const Vec3<double> centre = x + rng.offset(0.0, 0.05);
      const double radius = rng.uniform(0.02, 0.06);
      ASSERT_EQ(planner->obstacles().add(
                    ellipsoid ? Obstacle<double>::ellipsoid(
                                    centre, Vec3<double>(radius, 0.6 * radius, 0.3 * radius), rng.vec3(-3, 3))
                              : Obstacle<double>::sphere(centre, radius)),
                Status::ok);
      const Status st = planner->plan(start, goal, 15.0);
      ++planned;
      if (st != Status::ok) continue;
      ++ok;
      const int fine = 50 * (samples - 1) + 1;
      double dense = std::numeric_limits<double>::infinity();
      for (int k = 0; k < fine; ++k)
        dense = std::min(dense, planner->obstacles().clearance(tip_position(
                                    robot, planner->trajectory().position(15.0 * k / (fine - 1)))));
      least_dense = std::min(least_dense, dense);
      EXPECT_GE(dense, settings.clearance) << "N " << samples << " trial " << trial;
      EXPECT_GE(planner->statistics().certified_clearance, settings.clearance);
      EXPECT_LE(planner->statistics().certified_clearance, dense + 1e-12);
    }
    EXPECT_GT(ok, 0) << "N " << samples;
    std::printf("N %d: %d of %d ok, least clearance on the 50x grid %.7f m\n", samples, ok, planned,
                least_dense);
  }
}

}  // namespace
}  // namespace sidestep::test
