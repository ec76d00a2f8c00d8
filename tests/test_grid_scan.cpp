// The scan of a trajectory on the sample grid (grid_scan.hpp) skips body distances where a
// lower bound from the previous sample already clears every figure that decides anything. The
// independent fact here is a brute-force scan: every sample's exact clearance (arm_clearance on
// its pose) and each interval's certificate from those exact ends. Seeded random trajectories
// of the presets, with and without link capsules, spheres and exact ellipsoids, N = 401 to 3001.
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

using Bodies = ArmBodies<double, J>;
using Pose = ArmPose<double, J>;
using Set = ObstacleSet<double, O>;
using Certifier = TrajectoryCertifier<double, J, W, O>;

// The clearance bound the scan relies on: no body's clearance drops by more than the largest
// displacement of the pose points the bodies are made of.
TEST(GridScan, BodyDisplacementBoundsTheChangeOfClearance) {
  Rng rng(3301);
  int near_tight = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const bool links = trial % 2 == 0;
    const RobotD robot = links ? with_link_radius(preset(trial), rng.uniform(0.0, 0.06)) : preset(trial);
    const int n = robot.joints();
    Bodies bodies;
    ASSERT_EQ(bodies.configure(robot, links, 0.1, 0.1), Status::ok);
    const Vec q0 = rng.vector(n, -2.0, 2.0);
    const Vec step = rng.vector(n, -1.0, 1.0);  // one draw a statement (Rng::offset says why)
    const Vec q1 = q0 + step * std::pow(10.0, rng.uniform(-4.0, 0.0));
    Pose p0, p1;
    body_pose(robot, bodies, q0, p0);
    body_pose(robot, bodies, q1, p1);
    Set set;
    if (trial % 3 == 0) {
      ASSERT_EQ(set.set_model(EllipsoidModel::exact), Status::ok);
    }
    for (int m = 0; m < 1 + trial % 3; ++m) {
      const Vec3<double> c = p0.tip() + rng.vec3(-0.3, 0.3);
      if (trial % 3 == 0) {
        const Vec3<double> semi = rng.vec3_in({0.03, 0.02, 0.01}, {0.12, 0.08, 0.05});
        const Vec3<double> angles = rng.vec3(-3, 3);
        ASSERT_EQ(set.add(Obstacle<double>::ellipsoid(c, semi, angles)), Status::ok);
      } else {
        ASSERT_EQ(set.add(Obstacle<double>::sphere(c, rng.uniform(0.02, 0.1))), Status::ok);
      }
    }
    const double c0 = arm_clearance(set, bodies, p0).distance;
    const double c1 = arm_clearance(set, bodies, p1).distance;
    const double moved = body_displacement(bodies, p0, p1);
    EXPECT_GE(c1, c0 - moved - 1e-12) << "trial " << trial;
    EXPECT_GE(c0, c1 - moved - 1e-12) << "trial " << trial;  // and back
    if (c0 - c1 > 0.5 * moved) ++near_tight;
  }
  // The bound is not vacuous: often the clearance does fall by a good part of it.
  EXPECT_GT(near_tight, 20);
}

struct Case {
  RobotD robot;
  Bodies bodies;
  Set obstacles;
  TrajD traj;
  int samples = 0;
};

// A random motion with one or two windows and one to three obstacles near its path (some of
// them far from most of it), link capsules on every other case, exact ellipsoids on every third.
Case random_case(Rng& rng, int i) {
  Case c;
  const bool links = i % 2 == 0;
  c.robot = links ? with_link_radius(preset(i), rng.uniform(0.02, 0.06)) : preset(i);
  const int n = c.robot.joints();
  EXPECT_EQ(c.bodies.configure(c.robot, links, 0.1, 0.1), Status::ok);
  Vec start, goal;
  random_ends(rng, c.robot, 0.1, 2.5, start, goal);
  EXPECT_EQ(c.traj.configure(start, goal, 15.0), Status::ok);
  // A random window starting in [earliest, latest], one draw a statement (Rng::offset says why).
  const auto add_window = [&](double earliest, double latest) {
    const double start_time = rng.uniform(earliest, latest);
    const double length = rng.uniform(2.0, 4.0);
    const Vec amplitudes = rng.vector(n, -0.6, 0.6);
    EXPECT_EQ(c.traj.add_window(start_time, length, amplitudes), Status::ok);
  };
  add_window(1.0, 5.0);
  if (i % 4 == 1) add_window(9.5, 11.0);
  if (i % 3 == 0) {
    EXPECT_EQ(c.obstacles.set_model(EllipsoidModel::exact), Status::ok);
  }
  for (int m = 0; m < 1 + i % 3; ++m) {
    const Vec3<double> x = tip_position(c.robot, c.traj.position(rng.uniform(0.0, 15.0)));
    const Vec3<double> centre = x + rng.offset(0.05, 0.25);
    if (i % 3 == 0) {
      const Vec3<double> semi = rng.vec3_in({0.03, 0.02, 0.01}, {0.1, 0.06, 0.04});
      const Vec3<double> angles = rng.vec3(-3, 3);
      EXPECT_EQ(c.obstacles.add(Obstacle<double>::ellipsoid(centre, semi, angles)), Status::ok);
    } else {
      EXPECT_EQ(c.obstacles.add(Obstacle<double>::sphere(centre, rng.uniform(0.02, 0.08))), Status::ok);
    }
  }
  const int grids[4] = {401, 751, 1501, 3001};
  c.samples = grids[i % 4];
  return c;
}

// Every figure that decides anything is what the brute-force scan gives: each block's least
// clearance to the bit, which side of a every sample's clearance lies on,
// whether every interval is certified, and the segments; a skipped sample's figure is a lower
// bound, and an interval's certified figure never above the brute-force one. A block scanned on
// its own (the planner's last check) sees the same figures as the whole scan.
TEST(GridScan, SkippedDistancesChangeNoFigureThatDecides) {
  Rng rng(3302);
  long samples_total = 0, skipped = 0;
  for (int i = 0; i < 96; ++i) {
    const auto c = std::make_unique<Case>(random_case(rng, i));
    const double a = 0.1;
    const auto ws = std::make_unique<ScanWorkspace<double, J>>();
    const Certifier certifier(c->robot, c->obstacles, c->bodies, c->traj, a, ws->certificate);
    const SampleGrid<double> grid{c->samples, c->traj.duration()};
    std::vector<GridPoint<double>> scanned;
    scan_grid(c->robot, c->obstacles, c->bodies, c->traj, certifier, grid, 0, grid.samples, *ws,
              [&](const GridPoint<double>& p) { scanned.push_back(p); });
    ASSERT_EQ(static_cast<int>(scanned.size()), grid.samples);
    // Brute force: at every sample the exact clearance, and what an unskipped scan computes
    // there (exact ellipsoids exact below 2 a, a bound above, as the scan asks arm_clearance).
    // The poses are walked as the scan walks them, the joints' sin/cos turned on from sample to
    // sample and taken afresh at every block's last sample (joint_rotor.hpp), so that the
    // figures can be compared to the bit; each pose is within 1e-12 m of the direct FK's.
    const int block = scan_block_size(grid.samples);
    std::vector<Pose> poses(static_cast<std::size_t>(grid.samples));
    std::vector<double> exact(static_cast<std::size_t>(grid.samples));
    std::vector<double> unskipped(static_cast<std::size_t>(grid.samples));
    JointRotor<double, J> rotor;
    for (int k = 0; k < grid.samples; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      if ((k + 1) % block == 0) rotor.reset();
      const Vec q = c->traj.position(grid.time(k));
      body_pose(c->robot, c->bodies, q, poses[uk], rotor);
      Pose direct;
      body_pose(c->robot, c->bodies, q, direct);
      const int first = c->bodies.links() ? 0 : direct.joints + 1;
      for (int j = first; j <= direct.joints + 1; ++j)
        ASSERT_LT((poses[uk].point[j] - direct.point[j]).norm(), 1e-12) << "case " << i << " sample " << k;
      exact[uk] = arm_clearance(c->obstacles, c->bodies, poses[uk]).distance;
      unskipped[uk] = arm_clearance(c->obstacles, c->bodies, poses[uk], 2 * a).distance;
    }
    double block_scan = std::numeric_limits<double>::infinity(), block_unskipped = block_scan;
    for (int k = 0; k < grid.samples; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const GridPoint<double>& p = scanned[uk];
      ++samples_total;
      if (p.clearance != unskipped[uk]) ++skipped;
      EXPECT_LE(p.clearance, exact[uk] + 1e-12) << "case " << i << " sample " << k;
      EXPECT_EQ(p.clearance < a, exact[uk] < a) << "case " << i << " sample " << k;
      EXPECT_EQ(p.x, poses[uk].tip());
      block_scan = std::min(block_scan, p.clearance);
      block_unskipped = std::min(block_unskipped, unskipped[uk]);
      if (k > 0) {
        EXPECT_EQ(p.segment, (poses[uk].tip() - poses[uk - 1].tip()).norm());
        double observed = std::numeric_limits<double>::infinity();
        const double unskipped_certified =
            certifier.interval(grid.time(k - 1), poses[uk - 1], unskipped[uk - 1], grid.time(k),
                               poses[uk], unskipped[uk], observed);
        const double exact_certified = certifier.interval(grid.time(k - 1), poses[uk - 1], exact[uk - 1],
                                                          grid.time(k), poses[uk], exact[uk], observed);
        EXPECT_EQ(p.certified >= a, unskipped_certified >= a) << "case " << i << " interval " << k;
        EXPECT_LE(p.certified, exact_certified + 1e-12) << "case " << i << " interval " << k;
        if (p.clearance == unskipped[uk] && scanned[uk - 1].clearance == unskipped[uk - 1]) {
          EXPECT_EQ(p.certified, unskipped_certified) << "case " << i << " interval " << k;
        }
      }
      if ((k + 1) % block == 0 || k == grid.samples - 1) {
        // A block's least clearance is evaluated, not skipped (where it is exact at all).
        if (block_unskipped < 2 * a) {
          EXPECT_EQ(block_scan, block_unskipped) << "case " << i << " block ending " << k;
        }
        block_scan = block_unskipped = std::numeric_limits<double>::infinity();
      }
    }
    // One block on its own, as the planner's last check scans it.
    const int b = rng.integer(1, (grid.samples - 1) / block);
    const int k0 = b * block, k1 = std::min(grid.samples, k0 + block);
    int k = k0;
    scan_grid(c->robot, c->obstacles, c->bodies, c->traj, certifier, grid, k0, k1, *ws,
              [&](const GridPoint<double>& p) {
                const GridPoint<double>& whole = scanned[static_cast<std::size_t>(k)];
                EXPECT_EQ(p.k, k);
                EXPECT_EQ(p.clearance, whole.clearance) << "case " << i << " sample " << k;
                EXPECT_EQ(p.certified, whole.certified) << "case " << i << " sample " << k;
                EXPECT_EQ(p.segment, whole.segment) << "case " << i << " sample " << k;
                ++k;
              });
    EXPECT_EQ(k, k1);
  }
  // The skip does its work: many distances are not computed.
  std::printf("scan: %ld of %ld sample clearances skipped (%.1f %%)\n", skipped, samples_total,
              100.0 * static_cast<double>(skipped) / static_cast<double>(samples_total));
  EXPECT_GT(skipped, samples_total / 10);
}

// The window problem's full-grid check skips distances the same way: its least clearance, its
// worst sample and its verdict are a brute-force check's.
TEST(GridScan, WindowCheckAgreesWithBruteForce) {
  Rng rng(3303);
  int checked = 0, infeasible = 0;
  for (int i = 0; i < 60; ++i) {
    const bool links = i % 2 == 0;
    const RobotD robot = links ? with_link_radius(preset(i), rng.uniform(0.02, 0.05)) : preset(i);
    const int n = robot.joints();
    Vec start, goal;
    random_ends(rng, robot, 0.1, 2.5, start, goal);
    TrajD pre;
    ASSERT_EQ(pre.configure(start, goal, 15.0), Status::ok);
    PlannerSettings<double> s;
    s.samples = (i % 4 == 0) ? 401 : (i % 4 == 1) ? 751 : (i % 4 == 2) ? 1501 : 3001;
    s.link_collisions = links;
    auto planner = std::make_unique<Planner<double>>();
    ASSERT_EQ(planner->configure(robot, s), Status::ok);
    for (int m = 0; m < 1 + i % 2; ++m) {
      const Vec3<double> x = tip_position(robot, pre.position(rng.uniform(5.0, 10.0)));
      const Vec3<double> centre = x + rng.offset(0.0, 0.08);
      ASSERT_EQ(planner->obstacles().add(Obstacle<double>::sphere(centre, rng.uniform(0.02, 0.06))),
                Status::ok);
    }
    (void)planner->plan(start, goal, 15.0);
    if (planner->trajectory().window_count() == 0) continue;
    Planner<double>::Problem p;
    planner->window_problem(0, p, s.coarse_samples);
    for (int trial = 0; trial < 4; ++trial) {
      const Vec rho = trial == 0 ? Vec(planner->trajectory().window(0).rho) : rng.vector(n, -0.5, 0.5);
      const WindowCheck<double> check = p.verify(p.clamp(rho));
      double least = std::numeric_limits<double>::infinity();
      int worst = -1;
      for (int k = p.first_sample(); k <= p.last_sample(); ++k) {
        const double ck = p.sample_clearance(k, p.clamp(rho), nullptr);
        if (ck < least) {
          least = ck;
          worst = k;
        }
      }
      ++checked;
      EXPECT_EQ(check.min_clearance, least) << "case " << i << " trial " << trial;
      EXPECT_EQ(check.worst_sample, worst) << "case " << i << " trial " << trial;
      EXPECT_EQ(check.feasible, !(least < s.clearance)) << "case " << i << " trial " << trial;
      if (!check.feasible) ++infeasible;
    }
  }
  EXPECT_GT(checked, 60);
  EXPECT_GT(infeasible, 0);
}

}  // namespace
}  // namespace sidestep::test
