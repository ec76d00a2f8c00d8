// The modified trajectory (docs/algorithm.md 3): derivatives against finite differences, C2 at
// every window edge and apex, the expected jerk jumps, holding outside [0, T], and its status
// codes.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

TrajD random_trajectory(Rng& rng, int joints, Amplitude mode, int windows) {
  TrajD traj;
  const double T = rng.uniform(5.0, 20.0);
  EXPECT_EQ(traj.configure(rng.vector(joints, -2, 2), rng.vector(joints, -2, 2), T, mode), Status::ok);
  for (int w = 0; w < windows; ++w) {
    const double dur = rng.uniform(0.5, T / 2);
    const double start = rng.uniform(0.0, T - dur);
    EXPECT_EQ(traj.add_window(start, dur, rng.vector(joints, -1.5, 1.5)), Status::ok);
  }
  return traj;
}

// True when t lies within e of a point where some derivative is discontinuous by design.
bool near_joint(const TrajD& traj, double t, double e) {
  for (int w = 0; w < traj.window_count(); ++w) {
    const auto& win = traj.window(w);
    for (double k : {0.0, 0.5, 1.0})
      if (std::abs(t - (win.start + k * win.duration)) < e) return true;
  }
  return t < e || std::abs(t - traj.duration()) < e;
}

TEST(Trajectory, DerivativesMatchFiniteDifferences) {
  Rng rng(21);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = rng.integer(1, J);
    const Amplitude mode = trial % 2 ? Amplitude::absolute : Amplitude::relative;
    const TrajD traj = random_trajectory(rng, n, mode, rng.integer(0, W));
    for (int k = 0; k < 20; ++k) {
      const double t = rng.uniform(0.0, traj.duration());
      if (near_joint(traj, t, 1e-3)) continue;
      const double h = 1e-6;
      const auto s = traj.sample(t);
      const auto lo = traj.sample(t - h);
      const auto hi = traj.sample(t + h);
      for (int j = 0; j < n; ++j) {
        EXPECT_NEAR(s.qd[j], (hi.q[j] - lo.q[j]) / (2 * h), 1e-6 * (1 + std::abs(s.qd[j])));
        EXPECT_NEAR(s.qdd[j], (hi.qd[j] - lo.qd[j]) / (2 * h), 1e-5 * (1 + std::abs(s.qdd[j])));
        EXPECT_NEAR(s.qddd[j], (hi.qdd[j] - lo.qdd[j]) / (2 * h), 1e-4 * (1 + std::abs(s.qddd[j])));
      }
      EXPECT_LT((traj.position(t) - s.q).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
}

TEST(Trajectory, IsC2AtWindowEdgesAndApexWithTheExpectedJerkJump) {
  Rng rng(22);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = rng.integer(1, J);
    TrajD traj;
    const double T = 15.0;
    EXPECT_EQ(traj.configure(rng.vector(n, -2, 2), rng.vector(n, -2, 2), T,
                   trial % 2 ? Amplitude::absolute : Amplitude::relative), Status::ok);
    const double tw = rng.uniform(0.5, 6.0), dur = rng.uniform(1.0, 8.0);
    ASSERT_EQ(traj.add_window(tw, dur, rng.vector(n, -2, 2)), Status::ok);
    const auto& win = traj.window(0);
    const double k3 = std::pow(4.0 / dur, 3) * kPi<double> * kPi<double>;
    const double jump[3] = {k3, -2 * k3, k3};  // B''' jumps at u = 0, 2, 4 times (du/dt)^3
    for (int e = 0; e < 3; ++e) {
      const double t = tw + 0.5 * e * dur;
      const double eps = 1e-9;
      const auto lo = traj.sample(t - eps);
      const auto hi = traj.sample(t + eps);
      // Extrapolate each side to t itself with its own next derivative, then compare.
      for (int j = 0; j < n; ++j) {
        EXPECT_NEAR(lo.q[j] + eps * lo.qd[j], hi.q[j] - eps * hi.qd[j], 1e-12);
        EXPECT_NEAR(lo.qd[j] + eps * lo.qdd[j], hi.qd[j] - eps * hi.qdd[j], 1e-11);
        EXPECT_NEAR(lo.qdd[j] + eps * lo.qddd[j], hi.qdd[j] - eps * hi.qddd[j], 1e-9);
        EXPECT_NEAR(hi.qddd[j] - lo.qddd[j], win.amplitude[j] * jump[e], 1e-5 * (1 + std::abs(k3)));
      }
    }
  }
}

TEST(Trajectory, RelativeAmplitudeScalesByDisplacementAbsoluteDoesNot) {
  Vec start(3), goal(3), rho(3);
  start << 0.0, 1.0, 2.0;
  goal << 1.0, 1.0, 0.0;  // joint 2 does not move
  rho << 0.5, 0.5, 0.5;
  TrajD rel, abs_;
  EXPECT_EQ(rel.configure(start, goal, 10.0, Amplitude::relative), Status::ok);
  EXPECT_EQ(abs_.configure(start, goal, 10.0, Amplitude::absolute), Status::ok);
  EXPECT_EQ(rel.add_window(2.0, 4.0, rho), Status::ok);
  EXPECT_EQ(abs_.add_window(2.0, 4.0, rho), Status::ok);
  // At the apex (t = 4) B = 2 and S(0.4) is known.
  const double s = profile345(0.4).value;
  EXPECT_NEAR(rel.sample(4.0).q[0], 0.0 + 1.0 * s + 1.0 * 0.5 * 2, 1e-14);
  EXPECT_NEAR(rel.sample(4.0).q[1], 1.0, 1e-14);  // D = 0: relative amplitude cannot move it
  EXPECT_NEAR(rel.sample(4.0).q[2], 2.0 - 2.0 * s - 2.0 * 0.5 * 2, 1e-14);
  EXPECT_NEAR(abs_.sample(4.0).q[1], 1.0 + 0.5 * 2, 1e-14);
  EXPECT_NEAR(abs_.sample(4.0).q[2], 2.0 - 2.0 * s + 0.5 * 2, 1e-14);
}

TEST(Trajectory, HoldsStartAndGoalOutsideTheMotion) {
  Rng rng(23);
  const TrajD traj = random_trajectory(rng, 6, Amplitude::relative, 2);
  for (double t : {-5.0, -1e-9, 0.0}) {
    const auto s = traj.sample(t);
    EXPECT_EQ(s.q, traj.start()) << t;
    EXPECT_EQ(s.qd.norm(), 0.0);
    EXPECT_EQ(s.qdd.norm(), 0.0);
  }
  for (double t : {traj.duration(), traj.duration() + 1e-9, traj.duration() + 100.0}) {
    const auto s = traj.sample(t);
    EXPECT_EQ(s.q, traj.goal()) << t;
    EXPECT_EQ(s.qd.norm(), 0.0);
  }
}

TEST(Trajectory, RejectsBadInputWithNamedStatus) {
  TrajD traj;
  Vec a = Vec::Zero(6), b = Vec::Ones(6), c = Vec::Ones(5);
  EXPECT_EQ(traj.configure(a, c, 1.0), Status::invalid_joint_count);
  EXPECT_EQ(traj.configure(a, b, 0.0), Status::invalid_duration);
  EXPECT_EQ(traj.configure(a, b, -1.0), Status::invalid_duration);
  EXPECT_EQ(traj.configure(a, b, std::nan("")), Status::invalid_duration);
  Vec bad = b;
  bad[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(traj.configure(a, bad, 1.0), Status::invalid_value);
  // Finite ends whose motion overflows: rates past the largest double (found by fuzzing: an ok
  // plan that sampled infinite accelerations).
  Vec huge = a;
  huge[0] = -8.67e307;
  EXPECT_EQ(traj.configure(huge, a, 0.5), Status::invalid_value);
  EXPECT_EQ(traj.configure(a, b, 1e-110), Status::invalid_value);
  ASSERT_EQ(traj.configure(huge, a, 1e120), Status::ok);  // slow enough: every rate is a number
  EXPECT_TRUE(traj.sample(0.3e120).qdd.allFinite());
  ASSERT_EQ(traj.configure(a, b, 10.0), Status::ok);
  EXPECT_EQ(traj.add_window(-1.0, 4.0, a), Status::invalid_window);
  EXPECT_EQ(traj.add_window(8.0, 4.0, a), Status::invalid_window);
  EXPECT_EQ(traj.add_window(1.0, 0.0, a), Status::invalid_window);
  EXPECT_EQ(traj.add_window(1.0, 4.0, c), Status::invalid_joint_count);
  EXPECT_EQ(traj.add_window(1.0, 4.0, bad), Status::invalid_value);
  for (int w = 0; w < W; ++w) EXPECT_EQ(traj.add_window(1.0, 4.0, a), Status::ok);
  EXPECT_EQ(traj.add_window(1.0, 4.0, a), Status::capacity_exceeded);
  EXPECT_EQ(traj.window_count(), W);
}

TEST(Trajectory, FloatTracksDouble) {
  Rng rng(24);
  const TrajD d = random_trajectory(rng, 6, Amplitude::relative, 2);
  Trajectory<float, J, W> f;
  EXPECT_EQ(f.configure(d.start().cast<float>(), d.goal().cast<float>(), static_cast<float>(d.duration())), Status::ok);
  for (int w = 0; w < d.window_count(); ++w)
    EXPECT_EQ(f.add_window(static_cast<float>(d.window(w).start), static_cast<float>(d.window(w).duration),
                 d.window(w).rho.cast<float>()), Status::ok);
  for (int k = 0; k <= 100; ++k) {
    const double t = d.duration() * k / 100.0;
    EXPECT_LT((f.sample(static_cast<float>(t)).q.cast<double>() - d.sample(t).q).cwiseAbs().maxCoeff(), 1e-5);
  }
}

}  // namespace
}  // namespace sidestep::test
