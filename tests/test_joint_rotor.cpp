// The joints' sin/cos carried from sample to sample (joint_rotor.hpp) against the C library's
// sin and cos of every angle, along seeded random walks of every preset and of random arms: steps
// from 1e-7 rad to past kMaxStep (both series and the fallback), 3,000 turns of a pair without a
// fresh sincos (the planner's walks are at most ceil(N / 32) or 40), and the tool point the
// kinematics computes from them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

int turned_joints(const RobotD& robot) {
  return robot.joints() - (robot.tip_ignores_last_angle() ? 1 : 0);
}

TEST(JointRotor, StaysWithin1e12OfTheCLibraryOver3000Steps) {
  Rng rng(4401);
  double worst = 0, worst_tip = 0;
  long turned_pairs = 0, not_sincos = 0;
  for (int walk = 0; walk < 24; ++walk) {
    const RobotD robot =
        walk % 4 == 3 ? random_robot(rng, walk % 8 == 3 ? DhConvention::modified : DhConvention::standard, 6)
                      : preset(walk);
    const int n = robot.joints();
    const int turned = turned_joints(robot);
    // Half the walks never jump: each pair is turned 3,000 times from its first sincos.
    const bool jumps = walk % 2 == 1;
    JointRotor<double, J> rotor;
    Vec q = rng.vector(n, -3.0, 3.0);
    for (int step = 0; step < 3000; ++step) {
      rotor.turn(robot, q);
      const auto held = rotor.held();
      for (int j = 0; j < turned; ++j) {
        double s = 0, c = 0, es = 0, ec = 0;
        held(j, 0.0, s, c);
        const double theta = q[j] + robot.joint(j).offset;
        worst = std::max({worst, std::abs(s - std::sin(theta)), std::abs(c - std::cos(theta))});
        // The series did the turning (a rotor that always fell back would match sincos).
        sincos(theta, es, ec);
        if (step > 0) ++turned_pairs;
        if (s != es || c != ec) ++not_sincos;
      }
      const Vec3<double> tip = tip_position(robot, q, held);
      worst_tip = std::max(worst_tip, (tip - tip_position(robot, q)).norm());
      // The next sample: a full-grid step (below 1/16), a coarse one (up to 1/4), now and then
      // a jump past it.
      for (int j = 0; j < n; ++j) {
        const double r = rng.uniform(0.0, 1.0);
        const double size = jumps && r < 0.01 ? rng.uniform(0.3, 2.0)
                            : r < 0.2           ? rng.uniform(0.0625, 0.25)
                                                : std::pow(10.0, rng.uniform(-7.0, -1.25));
        const double d = rng.uniform(0.0, 1.0) < 0.5 ? -size : size;
        q[j] += d;
        if (std::abs(q[j]) > 6.0) q[j] -= 2 * d;  // stay within joint-like ranges
      }
    }
  }
  std::printf("rotor: worst sin/cos error %.2e, worst tip error %.2e m; %ld of %ld turned pairs "
              "differ from sincos in their last bits\n",
              worst, worst_tip, not_sincos, turned_pairs);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_tip, 1e-12);
  EXPECT_GT(not_sincos, turned_pairs / 4);
}

// A fresh start, a jump and direct() are sincos itself, to the bit; so is float at every sample.
TEST(JointRotor, FreshStartsJumpsAndFloatAreSincosToTheBit) {
  Rng rng(4402);
  for (int trial = 0; trial < 300; ++trial) {
    const RobotD robot = preset(trial);
    const int n = robot.joints();
    const int turned = turned_joints(robot);
    JointRotor<double, J> rotor;
    const Vec q = rng.vector(n, -3.0, 3.0);
    const Vec jumped = q + Vec::Constant(n, trial % 2 == 0 ? 0.3 : -0.3);
    for (int pass = 0; pass < 3; ++pass) {
      const Vec& at = pass == 1 ? jumped : q;
      if (pass == 2) {
        rotor.direct(robot, at);
      } else {
        if (pass == 0) rotor.reset();
        rotor.turn(robot, at);
      }
      for (int j = 0; j < turned; ++j) {
        double s = 0, c = 0, es = 0, ec = 0;
        rotor.held()(j, 0.0, s, c);
        sincos(at[j] + robot.joint(j).offset, es, ec);
        ASSERT_EQ(s, es) << "trial " << trial << " pass " << pass << " joint " << j;
        ASSERT_EQ(c, ec) << "trial " << trial << " pass " << pass << " joint " << j;
      }
    }
    // direct() forgets the walk: a small step after it is sincos too (from `jumped`, the angles
    // held before it, the step would otherwise be turned).
    rotor.turn(robot, jumped);
    rotor.direct(robot, q);
    const Vec next = jumped + Vec::Constant(n, 1e-3);
    rotor.turn(robot, next);
    for (int j = 0; j < turned; ++j) {
      double s = 0, c = 0, es = 0, ec = 0;
      rotor.held()(j, 0.0, s, c);
      sincos(next[j] + robot.joint(j).offset, es, ec);
      EXPECT_EQ(s, es) << "trial " << trial << " joint " << j;
      EXPECT_EQ(c, ec) << "trial " << trial << " joint " << j;
    }

    Robot<float, J> robot_f;
    ASSERT_EQ(robot.cast_into(robot_f), Status::ok);
    JointRotor<float, J> rotor_f;
    Eigen::Matrix<float, Eigen::Dynamic, 1, 0, J, 1> qf = q.cast<float>();
    for (int step = 0; step < 20; ++step) {
      rotor_f.turn(robot_f, qf);
      for (int j = 0; j < turned; ++j) {
        float sf = 0, cf = 0, esf = 0, ecf = 0;
        rotor_f.held()(j, 0.0f, sf, cf);
        sincos(qf[j] + robot_f.joint(j).offset, esf, ecf);
        ASSERT_EQ(sf, esf);
        ASSERT_EQ(cf, ecf);
      }
      qf.array() += 0.01f;
    }
  }
}

}  // namespace
}  // namespace sidestep::test
