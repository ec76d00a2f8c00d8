// DH kinematics (docs/algorithm.md 4, 10): poses computed by hand, the printed table's planar tip
// (erratum E2), and the analytic Jacobian against finite differences for both conventions.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

constexpr double kHalfPi = kPi<double> / 2;

Vec q6(double a, double b, double c, double d, double e, double f) {
  Vec q(6);
  q << a, b, c, d, e, f;
  return q;
}

void expect_tip(const RobotD& r, const Vec& q, const Vec3<double>& want) {
  const Vec3<double> got = tip_position(r, q);
  EXPECT_LT((got - want).norm(), 1e-12) << "got " << got.transpose() << " want " << want.transpose();
}

// Hand walk of the table in docs/algorithm.md 10 (see docs/kinematics.md for the frame-by-frame
// derivation): forearm horizontal; wrist pitched down; shoulder tipped forward.
TEST(Kinematics, MelfaRv1aPosesComputedByHand) {
  const RobotD r = melfa_rv1a<double, J>();
  expect_tip(r, q6(0, 0, kHalfPi, 0, 0, 0), {0.232, 0.0, 0.640});
  expect_tip(r, q6(kHalfPi, 0, kHalfPi, 0, 0, 0), {0.0, 0.232, 0.640});
  expect_tip(r, q6(0, 0, kHalfPi, 0, kHalfPi, 0), {0.160, 0.0, 0.568});
  expect_tip(r, q6(0, kHalfPi, kHalfPi, 0, 0, 0), {0.340, 0.0, 0.068});
  // Joint 6 spins about the tool axis and never moves the tool point (the tool is its origin).
  expect_tip(r, q6(0, 0, kHalfPi, 0, 0, 1.234), {0.232, 0.0, 0.640});
}

TEST(Kinematics, MelfaRv1aLimitsAreTheTabulatedOnes) {
  const RobotD r = melfa_rv1a<double, J>();
  ASSERT_EQ(r.joints(), 6);
  EXPECT_NEAR(r.joint(2).lower, 60 * kPi<double> / 180, 1e-15);
  EXPECT_NEAR(r.joint(2).upper, 155 * kPi<double> / 180, 1e-15);
  EXPECT_NEAR(r.joint(5).upper, 200 * kPi<double> / 180, 1e-15);
  EXPECT_TRUE(r.has_limits(0));
  EXPECT_FALSE(r.within_limits(q6(0, 0, 0, 0, 0, 0)));  // joint 3 lower limit is 60 deg
  EXPECT_TRUE(r.within_limits(q6(0, 0, kHalfPi, 0, 0, 0)));
}

TEST(Kinematics, Ur5eStandardDhPosesComputedByHand) {
  const RobotD r = ur5e<double, J>();
  EXPECT_EQ(r.convention(), DhConvention::standard);
  // Zero pose: the arm stretched along -x; flange at (-a2 - a3, -d4 - d6, d1 - d5).
  expect_tip(r, q6(0, 0, 0, 0, 0, 0), {-0.8172, -0.2329, 0.0628});
  // Base turned 90 deg, upper arm straight up.
  expect_tip(r, q6(kHalfPi, -kHalfPi, 0, 0, 0, 0), {0.2329, -0.0997, 0.9797});
}

TEST(Kinematics, PandaZeroPoseComputedByHand) {
  const RobotD r = panda<double, J>();
  Vec q = Vec::Zero(7);
  // x = a4 + a5 + a7, z = d1 + d3 + d5 - flange.
  expect_tip(r, q, {0.088, 0.0, 0.926});
}

TEST(Kinematics, AsPrintedTableKeepsTheTipOnOnePlane) {
  const RobotD r = melfa_rv1a_as_printed<double, J>();
  Rng rng(31);
  for (int k = 0; k < 500; ++k) {
    const Vec3<double> tip = tip_position(r, rng.vector(6, -kPi<double>, kPi<double>));
    EXPECT_NEAR(tip.z(), -0.062, 1e-12);
  }
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  Rng rng(32);
  for (DhConvention conv : {DhConvention::modified, DhConvention::standard}) {
    for (int n : {6, 7}) {
      for (int trial = 0; trial < 50; ++trial) {
        const RobotD r = random_robot(rng, conv, n);
        const Vec q = rng.vector(n, -kPi<double>, kPi<double>);
        Vec3<double> tip;
        PositionJacobian<double, J> Jac;
        tip_jacobian(r, q, tip, Jac);
        ASSERT_EQ(Jac.cols(), n);
        EXPECT_LT((tip - tip_position(r, q)).norm(), 1e-14);
        for (int i = 0; i < n; ++i) {
          const double h = 1e-6;
          Vec qp = q, qm = q;
          qp[i] += h;
          qm[i] -= h;
          const Vec3<double> fd = (tip_position(r, qp) - tip_position(r, qm)) / (2 * h);
          EXPECT_LT((Jac.col(i) - fd).norm(), 1e-8) << to_string(conv) << " n=" << n << " col " << i;
        }
      }
    }
  }
}

// The window problem's d tip / d rho: J's columns scaled in the same pass, to the bit what
// scaling them afterwards gives (the plans depend on it being the same sums).
TEST(Kinematics, ScaledJacobianIsTheJacobianWithItsColumnsScaled) {
  Rng rng(33);
  for (DhConvention conv : {DhConvention::modified, DhConvention::standard}) {
    for (int trial = 0; trial < 40; ++trial) {
      const RobotD r = random_robot(rng, conv, rng.integer(3, 7));
      const int n = r.joints();
      const Vec q = rng.vector(n, -kPi<double>, kPi<double>);
      const Vec scale = rng.vector(n, -2, 2);
      const double common = rng.uniform(0, 2);
      Vec3<double> tip, tip_scaled;
      PositionJacobian<double, J> Jac, scaled;
      tip_jacobian(r, q, tip, Jac);
      Vec3<double> on_axis[J];
      tip_jacobian(r, q, tip_scaled, scaled, on_axis, scale.data(), common);
      EXPECT_EQ(tip_scaled, tip);
      ASSERT_EQ(scaled.cols(), n);
      for (int i = 0; i < n; ++i) {
        const Vec3<double> expected = Jac.col(i) * (scale[i] * common);
        EXPECT_EQ(Vec3<double>(scaled.col(i)), expected) << to_string(conv) << " col " << i;
      }
    }
  }
}

TEST(Kinematics, FramesAgreeWithTipAndAreRigid) {
  Rng rng(33);
  for (DhConvention conv : {DhConvention::modified, DhConvention::standard}) {
    const RobotD r = random_robot(rng, conv, 7);
    const Vec q = rng.vector(7, -3, 3);
    Frames<double, J> f;
    forward_kinematics(r, q, f);
    EXPECT_LT((f.tip - tip_position(r, q)).norm(), 1e-14);
    EXPECT_LT((f.tip_rotation.transpose() * f.tip_rotation - Mat3<double>::Identity()).norm(), 1e-12);
    EXPECT_NEAR(f.tip_rotation.determinant(), 1.0, 1e-12);
    EXPECT_EQ(f.origin[0], Vec3<double>::Zero());
    EXPECT_LT((f.origin[7] + f.tip_rotation * r.tool() - f.tip).norm(), 1e-14);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(f.axis[i].norm(), 1.0, 1e-12);
    // Link lengths do not depend on q: |origin_i - origin_{i-1}| is fixed by a and d.
    const Vec q2 = rng.vector(7, -3, 3);
    Frames<double, J> g;
    forward_kinematics(r, q2, g);
    for (int i = 1; i <= 7; ++i)
      EXPECT_NEAR((f.origin[i] - f.origin[i - 1]).norm(), (g.origin[i] - g.origin[i - 1]).norm(), 1e-12);
  }
}

// Tip-only kinematics skips the last joint's sin/cos where the tool point lies on that joint's
// axis (Robot::tip_ignores_last_angle). Where it does, the tip, the Jacobian and the pose are the
// full walk's (forward_kinematics) to the bit and do not move with the last angle; where it does
// not (a tool off the axis, a standard a_n, a twist that tilts z_n), nothing is skipped.
TEST(Kinematics, TipOnlyWalkSkipsTheLastAngleOnlyWhereTheTipIgnoresIt) {
  EXPECT_TRUE((melfa_rv1a<double, J>().tip_ignores_last_angle()));
  EXPECT_TRUE((ur5e<double, J>().tip_ignores_last_angle()));
  EXPECT_TRUE((panda<double, J>().tip_ignores_last_angle()));
  Rng rng(34);
  int skipped = 0, kept = 0;
  for (DhConvention conv : {DhConvention::modified, DhConvention::standard}) {
    for (int trial = 0; trial < 200; ++trial) {
      const int n = rng.integer(1, J);
      const RobotD base = random_robot(rng, conv, n);
      DhJoint<double> t[J];
      for (int i = 0; i < n; ++i) t[i] = base.joint(i);
      // Half the robots get a tool on the last axis (and, standard, a_n = 0 and alpha_n 0 or pi).
      const int kind = rng.integer(0, 3);
      Vec3<double> tool = base.tool();
      bool expect_skip = false;
      if (kind > 0) {
        tool = Vec3<double>(0, 0, kind == 3 ? 0.0 : rng.uniform(-0.2, 0.2));
        expect_skip = true;
        if (conv == DhConvention::standard) {
          t[n - 1].a = kind == 2 ? 0.1 : 0.0;  // kind 2: an a_n that swings with the angle
          t[n - 1].alpha = rng.integer(0, 1) ? kPi<double> : (kind == 1 ? kHalfPi : 0.0);
          expect_skip = kind != 2 && t[n - 1].alpha != kHalfPi;
        }
      }
      RobotD r;
      ASSERT_EQ(r.configure(conv, t, n, tool), Status::ok);
      ASSERT_EQ(r.tip_ignores_last_angle(), expect_skip) << to_string(conv) << " kind " << kind;
      (expect_skip ? skipped : kept) += 1;
      const Vec q = rng.vector(n, -kPi<double>, kPi<double>);
      Frames<double, J> f;
      forward_kinematics(r, q, f);  // the full walk, never skipped
      Vec3<double> tip;
      PositionJacobian<double, J> Jac;
      tip_jacobian(r, q, tip, Jac);
      EXPECT_EQ(tip_position(r, q), f.tip);
      EXPECT_EQ(tip, f.tip);
      for (int i = 0; i < n; ++i) EXPECT_EQ(Jac.col(i), Vec3<double>(f.axis[i].cross(f.tip - f.axis_point[i])));
      ArmPose<double, J> pose;
      arm_pose(r, q, pose);
      EXPECT_EQ(pose.tip(), f.tip);
      for (int i = 0; i <= n; ++i) EXPECT_EQ(pose.point[i], f.origin[i]);
      // A walk through pose point `through` only: every point and axis up to it as the full walk.
      for (int through = 0; through <= n + 1; ++through) {
        Frames<double, J> g;
        chain_points(r, q, g, through);
        const int joints = through < n ? through : n;
        for (int i = 0; i <= joints; ++i) EXPECT_EQ(g.origin[i], f.origin[i]) << through << " " << i;
        for (int i = 0; i < joints; ++i) {
          EXPECT_EQ(g.axis[i], f.axis[i]) << through << " " << i;
          EXPECT_EQ(g.axis_point[i], f.axis_point[i]) << through << " " << i;
        }
        if (through == n + 1) {
          EXPECT_EQ(g.tip, f.tip);
        }
      }
      // The last angle moves the tip exactly when nothing is skipped (a random robot's tool
      // is off the axis, so it does move then).
      Vec q2 = q;
      q2[n - 1] += 1.0;
      if (expect_skip) {
        EXPECT_EQ(tip_position(r, q2), tip_position(r, q));
        Frames<double, J> g;
        forward_kinematics(r, q2, g);
        EXPECT_LT((g.tip - f.tip).norm(), 1e-15);
      } else {
        EXPECT_GT((tip_position(r, q2) - tip_position(r, q)).norm(), 1e-9);
      }
    }
  }
  EXPECT_GT(skipped, 100);
  EXPECT_GT(kept, 100);
}

TEST(Kinematics, FloatTracksDouble) {
  const RobotD rd = melfa_rv1a<double, J>();
  const Robot<float, J> rf = melfa_rv1a<float, J>();
  Rng rng(34);
  for (int k = 0; k < 100; ++k) {
    const Vec q = rng.vector(6, -2, 2);
    EXPECT_LT((tip_position(rf, Vec(q).cast<float>().eval()).cast<double>() - tip_position(rd, q)).norm(), 2e-6);
  }
}

// Every preset's table configures (the presets assert it; a release build would otherwise
// return an empty robot): the joint count and the convention are the tabulated ones, in both
// scalar types.
TEST(Kinematics, EveryPresetConfigures) {
  EXPECT_EQ((melfa_rv1a<double, J>().joints()), 6);
  EXPECT_EQ((melfa_rv1a_as_printed<double, J>().joints()), 6);
  EXPECT_EQ((ur5e<double, J>().joints()), 6);
  EXPECT_EQ((panda<double, J>().joints()), 7);
  EXPECT_EQ((melfa_rv1a<float, J>().joints()), 6);
  EXPECT_EQ((panda<float, J>().joints()), 7);
  EXPECT_EQ((ur5e<double, J>().convention()), DhConvention::standard);
  EXPECT_EQ((panda<double, J>().convention()), DhConvention::modified);
}

// Robot::cast_into converts the table and configures it again: the float arm puts the tip where
// the double one does, to float precision, for every preset.
TEST(Kinematics, CastRobotAgreesWithTheOriginal) {
  Rng rng(77);
  for (const RobotD& r : {melfa_rv1a<double, J>(), ur5e<double, J>(), panda<double, J>()}) {
    Robot<float, J> f;
    ASSERT_EQ(r.cast_into(f), Status::ok);
    ASSERT_EQ(f.joints(), r.joints());
    EXPECT_EQ(f.convention(), r.convention());
    for (int trial = 0; trial < 20; ++trial) {
      const Vec q = rng.vector(r.joints(), -2.0, 2.0);
      const Vec3<double> xd = tip_position(r, q);
      const Vec3<float> xf = tip_position(f, JointVector<float, J>(q.cast<float>()));
      EXPECT_LT((xf.cast<double>() - xd).norm(), 1e-5);
    }
  }
}

TEST(Kinematics, RobotRejectsBadTables) {
  RobotD r;
  DhJoint<double> t[J + 1];
  EXPECT_EQ(r.configure(DhConvention::modified, t, 0), Status::invalid_joint_count);
  EXPECT_EQ(r.configure(DhConvention::modified, t, J + 1), Status::invalid_joint_count);
  t[1].lower = 1.0;
  t[1].upper = -1.0;
  EXPECT_EQ(r.configure(DhConvention::modified, t, 3), Status::invalid_limits);
  t[1].upper = 2.0;
  t[2].d = std::nan("");
  EXPECT_EQ(r.configure(DhConvention::modified, t, 3), Status::invalid_value);
  t[2].d = 0.1;
  EXPECT_EQ(r.configure(DhConvention::standard, t, 3), Status::ok);
}

}  // namespace
}  // namespace sidestep::test
