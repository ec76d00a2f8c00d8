// Whole-arm clearance (arm_bodies.hpp): the capsules sit where the frames are, their distances
// agree with dense sampling of their axes, every analytic gradient agrees with central
// differences, the certificate holds for capsules, and the planner keeps every capsule clear
// where a tip-only plan would not (a link-only collision), on a grid 50 times finer than its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "link_only_fixture.hpp"
#include "test_support.hpp"

namespace sidestep::test {
namespace {

using Bodies = ArmBodies<double, J>;
using Pose = ArmPose<double, J>;
using Set = ObstacleSet<double, O>;
using PlannerD = Planner<double>;

Set random_obstacle(Rng& rng, const Vec3<double>& near, bool ellipsoid) {
  Set set;
  const Vec3<double> c = near + rng.offset(0.0, 0.15);
  if (ellipsoid) {
    EXPECT_EQ(set.set_model(EllipsoidModel::exact), Status::ok);
    const Vec3<double> semi = rng.vec3_in({0.03, 0.02, 0.01}, {0.12, 0.08, 0.05});
    const Vec3<double> angles = rng.vec3(-3, 3);
    EXPECT_EQ(set.add(Obstacle<double>::ellipsoid(c, semi, angles)), Status::ok);
  } else {
    EXPECT_EQ(set.add(Obstacle<double>::sphere(c, rng.uniform(0.02, 0.1))), Status::ok);
  }
  return set;
}

// A random 15 s motion of n joints with one random window: what the certificate tests sweep.
TrajD one_window_trajectory(Rng& rng, int n) {
  TrajD traj;
  const Vec start = rng.vector(n, -1.5, 1.5);  // one draw a statement (Rng::offset says why)
  const Vec goal = rng.vector(n, -1.5, 1.5);
  EXPECT_EQ(traj.configure(start, goal, 15.0), Status::ok);
  const double window_start = rng.uniform(2, 8);
  const double window_length = rng.uniform(2, 4);
  const Vec amplitudes = rng.vector(n, -0.5, 0.5);
  EXPECT_EQ(traj.add_window(window_start, window_length, amplitudes), Status::ok);
  return traj;
}

// Least distance over the capsule's axis by dense sampling (the independent fact).
double dense_capsule(const Set& set, const Vec3<double>& a, const Vec3<double>& b, double radius) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 4000; ++i) best = std::min(best, set.distance_to(0, a + (b - a) * (i / 4000.0)));
  return best - radius;
}

TEST(ArmBodies, CapsulesRunBetweenTheFramesTheFormatNames) {
  const RobotD robot = with_link_radius(melfa_rv1a<double, J>(), 0.05, 0b101001u);  // joints 0, 3, 5
  Bodies bodies;
  ASSERT_EQ(bodies.configure(robot, true, 0.1, 0.12), Status::ok);
  ASSERT_EQ(bodies.capsules(), 3);
  EXPECT_EQ(bodies.count(), 4);
  // Joint j's capsule from frame j+1's origin to frame j+2's; the last ends at the tool point.
  EXPECT_EQ(bodies.capsule(0).from, 1);
  EXPECT_EQ(bodies.capsule(0).to, 2);
  EXPECT_EQ(bodies.capsule(1).joint, 3);
  EXPECT_EQ(bodies.capsule(2).from, 6);
  EXPECT_EQ(bodies.capsule(2).to, 7);  // n + 1: the tool point
  // The radius is inflated by link_clearance - clearance, so every body compares with a.
  EXPECT_DOUBLE_EQ(bodies.capsule(0).radius, 0.05 + 0.02);
  EXPECT_EQ(bodies.joint_of(0), -1);
  // Asked for and impossible: named, not ignored.
  Bodies none;
  EXPECT_EQ(none.configure(melfa_rv1a<double, J>(), true, 0.1, 0.1), Status::no_link_capsules);
  EXPECT_EQ(none.configure(robot, false, 0.1, 0.1), Status::ok);
  EXPECT_EQ(none.count(), 1);
  PlannerD planner;
  PlannerSettings<double> s;
  s.link_collisions = true;
  EXPECT_EQ(planner.configure(melfa_rv1a<double, J>(), s), Status::no_link_capsules);
  s.link_clearance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner.configure(robot, s), Status::invalid_value);
}

TEST(ArmBodies, PoseIsTheFramesOriginsAndTheTip) {
  Rng rng(7101);
  for (int trial = 0; trial < 60; ++trial) {
    const RobotD robot = trial < 30 ? preset(trial)
                                    : random_robot(rng, trial % 2 ? DhConvention::standard
                                                                  : DhConvention::modified,
                                                   rng.integer(3, 7));
    const int n = robot.joints();
    const Vec q = rng.vector(n, -3, 3);
    Frames<double, J> f;
    forward_kinematics(robot, q, f);
    Pose p, pj;
    arm_pose(robot, q, p);
    PositionJacobian<double, J> G(3, n), Jt(3, n);
    arm_pose_jacobian(robot, q, pj, G);
    Vec3<double> tip;
    tip_jacobian(robot, q, tip, Jt);
    for (int i = 0; i <= n; ++i) {
      EXPECT_EQ(p.point[i], f.origin[i]);
      EXPECT_EQ(pj.point[i], f.origin[i]);
    }
    EXPECT_EQ(p.tip(), f.tip);
    EXPECT_EQ(pj.tip(), tip);
    EXPECT_LT((G - Jt).norm(), 1e-15);
    // Scaled in the same pass (the window problem's d tip / d rho): to the bit G scaled.
    const Vec scale = rng.vector(n, -2, 2);
    const double common = rng.uniform(0, 2);
    Pose ps;
    PositionJacobian<double, J> Gs(3, n);
    arm_pose_jacobian(robot, q, ps, Gs, scale.data(), common);
    EXPECT_EQ(ps.tip(), pj.tip());
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(Vec3<double>(Gs.col(i)), Vec3<double>(G.col(i) * (scale[i] * common)));
  }
}

TEST(ArmBodies, DistancesAndGradientsAgainstDenseSamplingAndDifferences) {
  Rng rng(7102);
  double worst_distance = 0, worst_gradient = 0, worst_point = 0;
  for (int trial = 0; trial < 120; ++trial) {
    // One draw a statement (Rng::offset says why).
    const RobotD arm = trial % 4 == 3 ? random_robot(rng, DhConvention::standard, 6) : preset(trial);
    const RobotD robot = with_link_radius(arm, rng.uniform(0.0, 0.06));
    const int n = robot.joints();
    Bodies bodies;
    ASSERT_EQ(bodies.configure(robot, true, 0.1, rng.uniform(0.05, 0.15)), Status::ok);
    const Vec q = rng.vector(n, -2, 2);
    Frames<double, J> f;
    forward_kinematics(robot, q, f);
    const int b = rng.integer(1, bodies.count() - 1);
    const auto& c = bodies.capsule(b - 1);
    const Vec3<double> A = frame_point(f, n, c.from), B = frame_point(f, n, c.to);
    const Set set = random_obstacle(rng, 0.5 * (A + B), trial % 2 == 1);
    Pose p;
    arm_pose(robot, q, p);
    const BodyDistance<double> d = body_distance(set, 0, bodies, b, p);
    const double dense = dense_capsule(set, A, B, c.radius);
    EXPECT_LE(d.distance, dense + 1e-12);
    // The axis inside an exact ellipsoid: the signed distance is still convex along it but has
    // kinks (two surface points equally near), where the sampling is first order only and the
    // distance has no gradient. The planner's constraints live outside.
    const bool outside = d.distance + c.radius > 1e-3 || trial % 2 == 0;
    if (!outside) {
      EXPECT_NEAR(d.distance, dense, 1e-3 * (B - A).norm());
      continue;
    }
    worst_distance = std::max(worst_distance, std::abs(d.distance - dense));
    // The sampling's resolution: 2e-6, but where the axis passes near a sphere's centre the
    // distance along it, sqrt(delta^2 + e^2) with delta the axis' least distance to the centre
    // and e the way along from there, bends sharply, and the closest of the 4,001 samples
    // (spacing h) lies up to e = h / 2 away. With delta_s the least sampled distance to the
    // centre, the true least is at least sqrt(delta_s^2 - h^2 / 4): the sampling alone bounds
    // its miss, whatever the library says (at most h / 2, the distance being 1-Lipschitz).
    const double h = (B - A).norm() / 4000.0;
    const double delta_s = dense + c.radius + set[0].semi_axes.x();
    const double miss = delta_s - std::sqrt(std::max(0.0, delta_s * delta_s - 0.25 * h * h));
    const double resolution = trial % 2 == 0 ? std::max(2e-6, miss) : 2e-6;
    EXPECT_NEAR(d.distance, dense, resolution) << "trial " << trial;
    Vec g;
    Vec3<double> x;
    PositionJacobian<double, J> G;
    const double value = body_distance_gradient(set, 0, bodies, b, f, n, g, &x, &G);
    EXPECT_NEAR(value, d.distance, 1e-12);
    for (int j = 0; j < n; ++j) {
      const auto at = [&](double v) {
        Vec qq = q;
        qq[j] = v;
        Pose pp;
        arm_pose(robot, qq, pp);
        return body_distance(set, 0, bodies, b, pp).distance;
      };
      const double fd = central_difference(at, q[j], 1e-6);
      worst_gradient = std::max(worst_gradient, std::abs(g[j] - fd));
      EXPECT_NEAR(g[j], fd, 1e-6) << "trial " << trial << " joint " << j;
      // The closest point's Jacobian: the axis point at the same s, moved by joint j.
      const auto point = [&](double v) {
        Vec qq = q;
        qq[j] = v;
        Frames<double, J> ff;
        forward_kinematics(robot, qq, ff);
        return Vec3<double>(frame_point(ff, n, c.from) + d.s * (frame_point(ff, n, c.to) - frame_point(ff, n, c.from)));
      };
      const Vec3<double> fdp = (point(q[j] + 1e-6) - point(q[j] - 1e-6)) / 2e-6;
      worst_point = std::max(worst_point, (G.col(j) - fdp).norm());
      EXPECT_LT((G.col(j) - fdp).norm(), 1e-6);
    }
    EXPECT_LT((x - (A + d.s * (B - A))).norm(), 1e-15);
  }
  std::printf("capsules: |distance - dense| max %.2e m, gradient vs differences max %.2e, point %.2e\n",
              worst_distance, worst_gradient, worst_point);
}

// The certificate for capsules: never above the dense least clearance over the interval.
TEST(ArmBodies, CertificateHoldsForCapsules) {
  Rng rng(7103);
  int below_ends = 0, tightened = 0;
  const auto ws = std::make_unique<CertificateWorkspace<double, J>>();
  for (int trial = 0; trial < 300; ++trial) {
    const RobotD robot = with_link_radius(preset(trial), rng.uniform(0.0, 0.06));
    const int n = robot.joints();
    Bodies bodies;
    ASSERT_EQ(bodies.configure(robot, true, 0.1, 0.1), Status::ok);
    const TrajD traj = one_window_trajectory(rng, n);
    const int samples = std::vector<int>{101, 401, 1501}[static_cast<std::size_t>(trial % 3)];
    const double dt = 15.0 / (samples - 1), t0 = rng.uniform(0.0, 15.0 - dt), t1 = t0 + dt;
    Pose p0, p1, pm;
    arm_pose(robot, traj.position(t0), p0);
    arm_pose(robot, traj.position(t1), p1);
    arm_pose(robot, traj.position(0.5 * (t0 + t1)), pm);
    // An obstacle beside a random capsule's middle at the interval's midpoint.
    const auto& c = bodies.capsule(rng.integer(0, bodies.capsules() - 1));
    const Set set = random_obstacle(rng, 0.5 * (pm.point[c.from] + pm.point[c.to]), trial % 2 == 1);
    double dense = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i) {
      Pose p;
      arm_pose(robot, traj.position(t0 + dt * i / 200.0), p);
      dense = std::min(dense, arm_clearance(set, bodies, p).distance);
    }
    const double bound = certified_interval_clearance(set, bodies, p0, p1, dt,
                                                      tip_bounds(traj, joint_reach(robot), t0, t1));
    EXPECT_LE(bound, dense + 1e-12) << "trial " << trial;
    if (bound < std::min(arm_clearance(set, bodies, p0).distance, arm_clearance(set, bodies, p1).distance))
      ++below_ends;
    // Halved, with every body's bounds from its points' exact motion at the pieces' ends: still
    // never above the dense minimum, and never below the loose bound.
    const double target = dense - 1e-9;
    const double c0 = arm_clearance(set, bodies, p0, 2 * target).distance;
    const double c1 = arm_clearance(set, bodies, p1, 2 * target).distance;
    double observed = std::min(c0, c1);
    const double halved = certify_interval(robot, set, bodies, traj, joint_reach(robot), t0, p0, c0,
                                           t1, p1, c1, target, kCertificateDepth, observed, *ws);
    EXPECT_LE(halved, dense + 1e-12) << "trial " << trial;
    EXPECT_GE(halved, bound - 1e-12) << "trial " << trial;
    if (halved > bound + 1e-9) ++tightened;
  }
  EXPECT_GT(below_ends, 0);
  std::printf("capsule certificate: %d of 300 intervals tightened by the halving and the exact "
              "motion\n", tightened);
  EXPECT_GT(tightened, 30);
}

// The exact motion of every pose point (arm_motion: the frame origins a capsule runs between, and
// the tip) against central differences of arm_pose along random trajectories.
TEST(ArmBodies, ArmMotionMatchesFiniteDifferences) {
  Rng rng(7104);
  JointState<double, J> state;
  Frames<double, J> frames;
  ArmMotion<double, J> motion;
  for (int trial = 0; trial < 100; ++trial) {
    const RobotD robot = with_link_radius(preset(trial), 0.04);
    const int n = robot.joints();
    Bodies bodies;
    ASSERT_EQ(bodies.configure(robot, true, 0.1, 0.1), Status::ok);
    const TrajD traj = one_window_trajectory(rng, n);
    const double t = rng.uniform(0.5, 14.5), h = 1e-4;
    arm_motion(robot, bodies, traj, t, state, frames, motion);
    Pose pm, p0, pp;
    arm_pose(robot, traj.position(t - h), pm);
    arm_pose(robot, traj.position(t), p0);
    arm_pose(robot, traj.position(t + h), pp);
    for (int k = 0; k <= n + 1; ++k) {
      const double speed = ((pp.point[k] - pm.point[k]) / (2 * h)).norm();
      const double acc = ((pp.point[k] - 2 * p0.point[k] + pm.point[k]) / (h * h)).norm();
      EXPECT_NEAR(motion.point[k].speed, speed, 1e-6 + 1e-6 * speed) << "trial " << trial << " point " << k;
      EXPECT_NEAR(motion.point[k].acceleration, acc, 2e-4 + 1e-4 * acc) << "trial " << trial << " point " << k;
    }
  }
}

// A sweep where the tool point passes clear but a link capsule does not.
struct LinkOnlyCase {
  RobotD robot;
  Vec start, goal;
  double duration = 10.0;
  Obstacle<double> obstacle;
};

// Searches seeded random motions of a preset for one whose tip keeps 1.2 a from a sphere put at
// a link's middle at mid-motion, while that capsule comes closer than a.
bool find_link_only_case(Rng& rng, int preset_index, LinkOnlyCase& out) {
  const RobotD robot = with_link_radius(preset(preset_index), 0.04);
  const int n = robot.joints();
  for (int attempt = 0; attempt < 200; ++attempt) {
    Vec start, goal;
    random_ends(rng, robot, 0.2, 2.0, start, goal);
    TrajD traj;
    if (traj.configure(start, goal, 10.0) != Status::ok) continue;
    Pose pm;
    arm_pose(robot, traj.position(5.0), pm);
    // Links 1 .. n-3: the upper and fore arm (the last ones are short wrist links).
    const int j = rng.integer(1, std::max(1, n - 3));
    const Vec3<double> mid = 0.5 * (pm.point[j + 1] + pm.point[j + 2]);
    if ((pm.point[j + 2] - pm.point[j + 1]).norm() < 0.15) continue;
    const Vec3<double> axis = (pm.point[j + 2] - pm.point[j + 1]).normalized();
    const Vec3<double> side = axis.unitOrthogonal();
    const double radius = rng.uniform(0.03, 0.06);
    const Obstacle<double> o = Obstacle<double>::sphere(mid + side * (radius + 0.04 + 0.05), radius);
    Set set;
    EXPECT_EQ(set.add(o), Status::ok);
    Bodies bodies;
    EXPECT_EQ(bodies.configure(robot, true, 0.1, 0.1), Status::ok);
    // The tip keeps 1.2 a; the arm is in the shell for less than 2 s (a link that lingers by an
    // obstacle for longer is more than one bump per joint can push aside: such motions are often
    // infeasible for NLopt too, see test_parity's whole-arm suite).
    double tip_least = std::numeric_limits<double>::infinity();
    int inside = 0;
    for (int k = 0; k <= 400; ++k) {
      Pose pk;
      arm_pose(robot, traj.position(10.0 * k / 400), pk);
      tip_least = std::min(tip_least, set.clearance(pk.tip()));
      inside += arm_clearance(set, bodies, pk).distance < 0.1;
    }
    Pose p0, p1;
    arm_pose(robot, start, p0);
    arm_pose(robot, goal, p1);
    if (tip_least < 0.12 || inside == 0 || inside * 10.0 / 400 > 2.0 ||
        arm_clearance(set, bodies, p0).distance < 0.12 || arm_clearance(set, bodies, p1).distance < 0.12)
      continue;
    out = {robot, start, goal, 10.0, o};
    return true;
  }
  return false;
}

TEST(ArmBodies, PlannerKeepsEveryCapsuleClearOnAFinerGrid) {
  Rng rng(7104);
  int cases = 0, ok = 0, tip_only_blind = 0;
  for (int trial = 0; trial < 12; ++trial) {
    LinkOnlyCase c;
    if (!find_link_only_case(rng, trial, c)) continue;
    ++cases;
    const int samples = std::vector<int>{401, 751, 1501}[static_cast<std::size_t>((trial / 3) % 3)];
    PlannerSettings<double> s;
    s.samples = samples;
    // Tip only: nothing is in the way of the tip, so nothing is done.
    auto tip_only = std::make_unique<PlannerD>();
    ASSERT_EQ(tip_only->configure(c.robot, s), Status::ok);
    ASSERT_EQ(tip_only->obstacles().add(c.obstacle), Status::ok);
    ASSERT_EQ(tip_only->plan(c.start, c.goal, c.duration), Status::ok);
    if (tip_only->statistics().windows == 0) ++tip_only_blind;
    // Whole arm.
    s.link_collisions = true;
    auto planner = std::make_unique<PlannerD>();
    ASSERT_EQ(planner->configure(c.robot, s), Status::ok);
    ASSERT_EQ(planner->obstacles().add(c.obstacle), Status::ok);
    const Status st = planner->plan(c.start, c.goal, c.duration);
    EXPECT_LT(planner->statistics().predesigned_min_clearance, 0.1);  // a link hits at first
    EXPECT_GE(planner->statistics().windows, 1);
    std::printf("link-only %d (N %d): %s, windows %d, predesigned %.4f m, optimised %.4f m, length %.4f -> %.4f m\n",
                trial, samples, to_string(st), planner->statistics().windows,
                planner->statistics().predesigned_min_clearance, planner->statistics().min_clearance,
                planner->statistics().predesigned_length, planner->statistics().optimised_length);
    if (st != Status::ok) continue;
    ++ok;
    // Every body on a grid 50 times finer than the plan's: never below a.
    double dense = std::numeric_limits<double>::infinity();
    const int fine = 50 * (samples - 1);
    for (int k = 0; k <= fine; ++k) {
      Pose p;
      arm_pose(c.robot, planner->trajectory().position(c.duration * k / fine), p);
      dense = std::min(dense, arm_clearance(planner->obstacles(), planner->bodies(), p).distance);
    }
    EXPECT_GE(dense, 0.1 - 1e-9) << "trial " << trial;
    EXPECT_GE(planner->statistics().certified_clearance, 0.1);
    EXPECT_LE(planner->statistics().certified_clearance, dense + 1e-12);
  }
  EXPECT_GE(cases, 8);
  EXPECT_EQ(tip_only_blind, cases);  // the scenarios are link-only collisions
  EXPECT_GE(ok, cases - 1);
}

// The window problem's linearised capsule constraints (the dip of a body's distance over three
// samples) against central differences of the dip itself, on link_only: with capsules among the
// constraint sites, the gradient of the objective too.
TEST(ArmBodies, WindowProblemCapsuleGradientsMatchFiniteDifferences) {
  const fixture::LinkOnly s;
  auto planner = std::make_unique<PlannerD>();
  ASSERT_EQ(planner->configure(fixture::LinkOnly::robot(), fixture::LinkOnly::settings()), Status::ok);
  ASSERT_EQ(planner->obstacles().add(s.sphere()), Status::ok);
  ASSERT_EQ(planner->plan(s.start, s.goal, s.duration), Status::ok);
  Rng rng(7106);
  int capsule_sites = 0;
  for (int coarse : {0, 40}) {
    PlannerD::Problem p;
    planner->window_problem(0, p, coarse);
    for (int trial = 0; trial < 4; ++trial) {
      const Vec rho = p.clamp(rng.vector(6, -0.2, 0.2));
      PlannerD::Problem::Evaluation e;
      PlannerD::Problem::Matrix curvature;
      p.evaluate(rho, e, &curvature);
      for (int j = 0; j < 6; ++j) {
        const double h = 1e-6;
        Vec rp = rho, rm = rho;
        rp[j] += h;
        rm[j] -= h;
        PlannerD::Problem::Evaluation ep, em;
        p.evaluate(rp, ep);
        p.evaluate(rm, em);
        EXPECT_NEAR(e.gradient[j], (ep.objective - em.objective) / (2 * h), 1e-6);
        for (int i = 0; i < e.constraints; ++i) {
          const ConstraintSite& c = e.site[i];
          if (c.body > 0 && j == 0) ++capsule_sites;
          const double fd = (p.dip(c.sample, c.obstacle, c.body, rp, nullptr) -
                             p.dip(c.sample, c.obstacle, c.body, rm, nullptr)) / (2 * h);
          EXPECT_NEAR(e.constraint_gradient[i][j], fd, 1e-6) << "constraint " << i << " body " << c.body;
        }
      }
    }
  }
  EXPECT_GT(capsule_sites, 0);  // capsules were among the constraints
}

TEST(ArmBodies, AnEndWithALinkInsideTheShellIsACollision) {
  Rng rng(7105);
  const RobotD robot = with_link_radius(melfa_rv1a<double, J>(), 0.04);
  const int n = robot.joints();
  Vec start, goal;
  random_ends(rng, robot, 0.1, 1.0, start, goal);
  Pose p;
  arm_pose(robot, start, p);
  PlannerSettings<double> s;
  s.link_collisions = true;
  PlannerD planner;
  ASSERT_EQ(planner.configure(robot, s), Status::ok);
  // A sphere inside the longest capsule's shell at the start, the tip clear of it.
  int longest = 1;
  for (int f = 1; f < n; ++f)
    if ((p.point[f + 1] - p.point[f]).norm() > (p.point[longest + 1] - p.point[longest]).norm()) longest = f;
  const Vec3<double> mid = 0.5 * (p.point[longest] + p.point[longest + 1]);
  const Vec3<double> side = (p.point[longest + 1] - p.point[longest]).normalized().unitOrthogonal();
  const Obstacle<double> o = Obstacle<double>::sphere(mid + side * 0.12, 0.03);
  ASSERT_EQ(planner.obstacles().add(o), Status::ok);
  ASSERT_GT(planner.obstacles().clearance(p.tip()), 0.1);
  EXPECT_EQ(planner.plan(start, goal, 10.0), Status::start_in_collision);
  s.link_collisions = false;  // the tip alone is clear
  ASSERT_EQ(planner.configure(robot, s), Status::ok);
  EXPECT_NE(planner.plan(start, goal, 10.0), Status::start_in_collision);
}

}  // namespace
}  // namespace sidestep::test
