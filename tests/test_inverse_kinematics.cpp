// Inverse kinematics (inverse_kinematics.hpp, docs/algorithm.md section 13) against forward
// kinematics, the independent fact: random postures of every preset give reachable targets, and
// each answer is checked by FK (to the tolerance) and against the limits. Targets beyond the
// arm's reach must come back unreachable; bad input is refused before any work.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

struct Arm {
  const char* name;
  RobotD robot;
};

Vec random_posture(Rng& rng, const RobotD& robot) {
  Vec q(robot.joints());
  for (int j = 0; j < robot.joints(); ++j) {
    const double lo = std::max(robot.joint(j).lower, -kPi<double>);
    const double hi = std::min(robot.joint(j).upper, kPi<double>);
    q[j] = rng.uniform(lo, hi);
  }
  return q;
}

// Seeded random reachable targets on every preset, from an unrelated random seed posture: the
// share solved (each one checked by FK and the limits) and the iterations it took.
void solves_random_targets(bool with_orientation, double min_share) {
  const Arm arms[] = {{"melfa_rv1a", melfa_rv1a<double, J>()},
                      {"ur5e", ur5e<double, J>()},
                      {"panda", panda<double, J>()}};
  Rng rng(with_orientation ? 811 : 809);
  const IkSettings<double> settings;
  for (const Arm& arm : arms) {
    const int cases = 200;
    int solved = 0;
    long iterations = 0, attempts = 0;
    for (int c = 0; c < cases; ++c) {
      const Vec truth = random_posture(rng, arm.robot);
      Frames<double, J> f;
      forward_kinematics(arm.robot, truth, f);
      IkTarget<double> target;
      target.position = f.tip;
      target.has_orientation = with_orientation;
      target.orientation = f.tip_rotation;
      Vec q;
      const IkResult<double> r =
          inverse_kinematics(arm.robot, target, random_posture(rng, arm.robot), settings, q);
      ASSERT_TRUE(r.status == Status::ok || r.status == Status::unreachable) << to_string(r.status);
      ASSERT_EQ(q.size(), arm.robot.joints());
      EXPECT_TRUE(arm.robot.within_limits(q)) << arm.name << " " << c;
      EXPECT_LE(r.iterations, settings.attempts * settings.max_iterations);
      if (r.status != Status::ok) continue;
      ++solved;
      iterations += r.iterations;
      attempts += r.attempts;
      Frames<double, J> g;
      forward_kinematics(arm.robot, q, g);
      EXPECT_LE((g.tip - target.position).norm(), settings.position_tolerance) << arm.name << " " << c;
      EXPECT_NEAR((g.tip - target.position).norm(), r.position_error, 1e-15);
      if (with_orientation) {
        const Eigen::AngleAxisd turn(target.orientation * g.tip_rotation.transpose());
        EXPECT_LE(std::abs(turn.angle()), 1.01 * settings.orientation_tolerance) << arm.name << " " << c;
      }
    }
    std::printf("ik %s%s: %d of %d solved, mean %.1f iterations and %.2f attempts per solve\n",
                arm.name, with_orientation ? " (position and orientation)" : " (position)", solved,
                cases, solved ? double(iterations) / solved : 0.0, solved ? double(attempts) / solved : 0.0);
    EXPECT_GE(solved, static_cast<int>(min_share * cases)) << arm.name;
  }
}

TEST(InverseKinematics, SolvesRandomReachablePositionsOnEveryPreset) { solves_random_targets(false, 0.99); }

TEST(InverseKinematics, SolvesRandomReachablePosesOnEveryPreset) { solves_random_targets(true, 0.95); }

// Beyond the reach (the sum of every link length and the tool, from the base) nothing gets
// there: unreachable, with the error of the best posture reported.
TEST(InverseKinematics, TargetsBeyondTheReachAreUnreachable) {
  const Arm arms[] = {{"melfa_rv1a", melfa_rv1a<double, J>()},
                      {"ur5e", ur5e<double, J>()},
                      {"panda", panda<double, J>()}};
  Rng rng(17);
  for (const Arm& arm : arms) {
    double reach = arm.robot.tool().norm();
    for (int j = 0; j < arm.robot.joints(); ++j)
      reach += std::abs(arm.robot.joint(j).a) + std::abs(arm.robot.joint(j).d);
    for (int c = 0; c < 5; ++c) {
      IkTarget<double> target;
      target.position = rng.vec3(-1, 1).normalized() * (1.2 * reach);
      Vec q;
      const IkResult<double> r =
          inverse_kinematics(arm.robot, target, random_posture(rng, arm.robot), IkSettings<double>{}, q);
      EXPECT_EQ(r.status, Status::unreachable) << arm.name;
      EXPECT_GT(r.position_error, 0.1 * reach) << arm.name;
      EXPECT_TRUE(arm.robot.within_limits(q)) << arm.name;
      EXPECT_EQ(r.attempts, IkSettings<double>{}.attempts);
    }
  }
}

// A target the arm reaches only outside its limits: a one-joint arm limited to [0, 0.5] cannot
// reach the point at angle 1.
TEST(InverseKinematics, TheLimitsAreRespected) {
  DhJoint<double> row;
  row.a = 0.0;
  row.lower = 0.0;
  row.upper = 0.5;
  RobotD arm;
  ASSERT_EQ(arm.configure(DhConvention::standard, &row, 1, Vec3<double>(1, 0, 0)), Status::ok);
  IkTarget<double> target;
  Vec seed(1), q;
  seed << 0.25;
  target.position = Vec3<double>(std::cos(1.0), std::sin(1.0), 0);
  EXPECT_EQ(inverse_kinematics(arm, target, seed, IkSettings<double>{}, q).status, Status::unreachable);
  EXPECT_DOUBLE_EQ(q[0], 0.5);  // the best posture: at the limit nearest the target
  target.position = Vec3<double>(std::cos(0.3), std::sin(0.3), 0);
  const IkResult<double> r = inverse_kinematics(arm, target, seed, IkSettings<double>{}, q);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(q[0], 0.3, 1e-6);
}

TEST(InverseKinematics, DeterministicForAGivenSeed) {
  const RobotD robot = panda<double, J>();
  Rng rng(5);
  const Vec truth = random_posture(rng, robot);
  IkTarget<double> target;
  target.position = tip_position(robot, truth);
  const Vec seed = random_posture(rng, robot);
  Vec q1, q2;
  const IkResult<double> a = inverse_kinematics(robot, target, seed, IkSettings<double>{}, q1);
  const IkResult<double> b = inverse_kinematics(robot, target, seed, IkSettings<double>{}, q2);
  EXPECT_EQ(a.status, Status::ok);
  EXPECT_EQ(a.iterations, b.iterations);
  for (int j = 0; j < robot.joints(); ++j) EXPECT_EQ(q1[j], q2[j]);
}

TEST(InverseKinematics, RefusesBadInput) {
  const RobotD robot = ur5e<double, J>();
  IkTarget<double> target;
  target.position = Vec3<double>(0.3, 0.2, 0.4);
  Vec q;
  EXPECT_EQ(inverse_kinematics(robot, target, Vec(Vec::Zero(5)), IkSettings<double>{}, q).status,
            Status::invalid_joint_count);
  target.position.x() = std::nan("");
  EXPECT_EQ(inverse_kinematics(robot, target, Vec(Vec::Zero(6)), IkSettings<double>{}, q).status,
            Status::invalid_value);
  // An orientation needs six joints.
  DhJoint<double> rows[3];
  rows[1].a = 0.3;
  rows[2].a = 0.3;
  RobotD planar;
  ASSERT_EQ(planar.configure(DhConvention::modified, rows, 3), Status::ok);
  IkTarget<double> posed;
  posed.position = Vec3<double>(0.3, 0.1, 0);
  posed.has_orientation = true;
  EXPECT_EQ(inverse_kinematics(planar, posed, Vec(Vec::Zero(3)), IkSettings<double>{}, q).status,
            Status::invalid_value);
  posed.has_orientation = false;
  EXPECT_EQ(inverse_kinematics(planar, posed, Vec(Vec::Zero(3)), IkSettings<double>{}, q).status, Status::ok);
}

}  // namespace
}  // namespace sidestep::test
