// Joint velocity and acceleration limits (rate_limits.hpp, docs/algorithm.md section 12): the
// closed-form shortest duration against dense sampling of the pre-designed motion, the refusal
// of bad limits and of a duration too short for them, and plans on every preset robot whose
// every ok keeps |q'| and |q''| within the limits at every sample (while the same plans without
// the limits break them, so the check can fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "paper_like_fixture.hpp"
#include "test_support.hpp"

namespace sidestep::test {
namespace {

using PlannerD = Planner<double>;

// The same arm with the given rate limits on every joint.
RobotD with_rate_limits(const RobotD& robot, const Vec& velocity, const Vec& acceleration) {
  DhJoint<double> rows[J];
  for (int j = 0; j < robot.joints(); ++j) {
    rows[j] = robot.joint(j);
    rows[j].max_velocity = velocity[j];
    rows[j].max_acceleration = acceleration[j];
  }
  RobotD out;
  EXPECT_EQ(out.configure(robot.convention(), rows, robot.joints(), robot.tool()), Status::ok);
  return out;
}

// Largest |q'_j| / v_j and |q''_j| / a_j over the samples of traj (the ratio to the limit).
struct Peaks {
  double velocity = 0, acceleration = 0;
};
Peaks peak_ratios(const TrajD& traj, int samples, const Vec& velocity, const Vec& acceleration) {
  Peaks p;
  const SampleGrid<double> grid{samples, traj.duration()};
  for (int k = 0; k < samples; ++k) {
    const auto s = traj.sample(grid.time(k));
    for (int j = 0; j < traj.joints(); ++j) {
      p.velocity = std::max(p.velocity, std::abs(s.qd[j]) / velocity[j]);
      p.acceleration = std::max(p.acceleration, std::abs(s.qdd[j]) / acceleration[j]);
    }
  }
  return p;
}

// The pre-designed motion's own peaks |q0'| and |q0''| per joint, sampled densely.
void predesigned_peaks(const Vec& start, const Vec& goal, double T, Vec& v, Vec& a) {
  TrajD pre;
  ASSERT_EQ(pre.configure(start, goal, T), Status::ok);
  v = Vec::Zero(start.size());
  a = Vec::Zero(start.size());
  for (int k = 0; k <= 20000; ++k) {
    const auto s = pre.sample(T * k / 20000.0);
    v = v.cwiseMax(s.qd.cwiseAbs());
    a = a.cwiseMax(s.qdd.cwiseAbs());
  }
}

TEST(RateLimits, RobotRefusesBadLimits) {
  const RobotD robot = melfa_rv1a<double, J>();
  const Vec ok = Vec::Constant(6, 1.0);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    DhJoint<double> rows[J];
    for (int j = 0; j < 6; ++j) rows[j] = robot.joint(j);
    rows[3].max_velocity = bad;
    RobotD r;
    EXPECT_EQ(r.configure(robot.convention(), rows, 6, robot.tool()), Status::invalid_limits) << bad;
    rows[3].max_velocity = 1.0;
    rows[2].max_acceleration = bad;
    EXPECT_EQ(r.configure(robot.convention(), rows, 6, robot.tool()), Status::invalid_limits) << bad;
  }
  EXPECT_FALSE(robot.rate_limited());  // infinity: no limit
  EXPECT_TRUE(with_rate_limits(robot, ok, ok).rate_limited());
}

// shortest_duration() is the T at which the densely sampled pre-designed motion just touches its
// binding limit: within it at T, past it 0.1 % sooner.
TEST(RateLimits, ShortestDurationIsWhereThePredesignedMotionTouchesItsLimit) {
  Rng rng(71);
  const RobotD base = melfa_rv1a<double, J>();
  for (int trial = 0; trial < 40; ++trial) {
    Vec start(6), goal(6);
    for (int j = 0; j < 6; ++j) {
      const double lo = std::max(base.joint(j).lower + 0.05, -1.5);
      const double hi = std::min(base.joint(j).upper - 0.05, 1.5);
      start[j] = rng.uniform(lo, hi);
      goal[j] = rng.uniform(lo, hi);
    }
    const Vec vmax = rng.vector(6, 0.2, 3.0), amax = rng.vector(6, 0.2, 6.0);
    const RobotD robot = with_rate_limits(base, vmax, amax);
    const ShortestDuration<double> sd = shortest_duration(robot, start, goal);
    ASSERT_GT(sd.duration, 0.0);
    ASSERT_GE(sd.joint, 0);
    Vec v, a;
    predesigned_peaks(start, goal, sd.duration, v, a);
    const double ratio = std::max((v.array() / vmax.array()).maxCoeff(),
                                  (a.array() / amax.array()).maxCoeff());
    EXPECT_LE(ratio, 1.0 + 1e-12) << trial;
    EXPECT_GT(ratio, 1.0 - 1e-6) << trial;  // the binding limit is touched
    const double binding = sd.limit == RateLimit::velocity ? v[sd.joint] / vmax[sd.joint]
                                                           : a[sd.joint] / amax[sd.joint];
    EXPECT_GT(binding, 1.0 - 1e-6) << trial << " joint " << sd.joint << " " << to_string(sd.limit);
    // The planner refuses exactly the durations below it (no obstacle: nothing else to do).
    PlannerD planner;
    ASSERT_EQ(planner.configure(robot, PlannerSettings<double>{}), Status::ok);
    EXPECT_EQ(planner.plan(start, goal, sd.duration * 0.999), Status::duration_too_short) << trial;
    EXPECT_EQ(planner.plan(start, goal, sd.duration * (1 + 1e-9)), Status::ok) << trial;
  }
}

TEST(RateLimits, DurationTooShortForTheLimitsIsRefused) {
  const fixture::PaperLike s;
  const ShortestDuration<double> sd = shortest_duration(
      with_rate_limits(melfa_rv1a<double, J>(), Vec::Constant(6, 0.5), Vec::Constant(6, 0.5)),
      s.start, s.goal);
  PlannerD planner;
  ASSERT_EQ(planner.configure(with_rate_limits(melfa_rv1a<double, J>(), Vec::Constant(6, 0.5),
                                               Vec::Constant(6, 0.5)),
                              PlannerSettings<double>{}),
            Status::ok);
  ASSERT_EQ(planner.obstacles().add(s.sphere()), Status::ok);
  EXPECT_EQ(planner.plan(s.start, s.goal, sd.duration * 0.99), Status::duration_too_short);
  EXPECT_NE(planner.plan(s.start, s.goal, sd.duration * 1.01), Status::duration_too_short);
}

// Seeded random plans on every preset, with limits 1.2 to 4 times the pre-designed motion's
// peaks (so the avoidance bumps are what would break them): without the limits the plans break
// them; with them every ok keeps them at every sample and is feasible.
TEST(RateLimits, EveryOkPlanKeepsTheLimitsAtEverySampleOnEveryPreset) {
  Rng rng(73);
  struct Arm {
    const char* name;
    RobotD robot;
  };
  const Arm arms[] = {{"melfa_rv1a", melfa_rv1a<double, J>()},
                      {"ur5e", ur5e<double, J>()},
                      {"panda", panda<double, J>()}};
  int ok = 0, tried = 0, broken_without = 0;
  for (const Arm& arm : arms) {
    const int n = arm.robot.joints();
    for (int trial = 0; trial < 8; ++trial) {
      const int samples = trial % 2 == 0 ? 401 : 1501;
      Vec start(n), goal(n);
      for (int j = 0; j < n; ++j) {
        const double lo = std::max(arm.robot.joint(j).lower + 0.1, -2.5);
        const double hi = std::min(arm.robot.joint(j).upper - 0.1, 2.5);
        start[j] = rng.uniform(lo, hi);
        goal[j] = rng.uniform(lo, hi);
      }
      const double T = 10.0;
      Vec v, a;
      predesigned_peaks(start, goal, T, v, a);
      const double factor = rng.uniform(1.2, 4.0);
      // A joint that hardly moves still gets a usable limit.
      const Vec vmax = (factor * v).cwiseMax(Vec::Constant(n, 0.05));
      const Vec amax = (factor * a).cwiseMax(Vec::Constant(n, 0.05));
      TrajD pre;
      ASSERT_EQ(pre.configure(start, goal, T), Status::ok);
      const Vec3<double> x = tip_position(arm.robot, pre.position(rng.uniform(3.5, 6.5)));
      const double r = rng.uniform(0.02, 0.05);
      const Obstacle<double> sphere = Obstacle<double>::sphere(x + rng.vec3(-1, 1).normalized() * 0.03, r);
      PlannerSettings<double> settings;
      settings.samples = samples;
      PlannerD free, limited;
      ASSERT_EQ(free.configure(arm.robot, settings), Status::ok);
      ASSERT_EQ(limited.configure(with_rate_limits(arm.robot, vmax, amax), settings), Status::ok);
      ASSERT_EQ(free.obstacles().add(sphere), Status::ok);
      ASSERT_EQ(limited.obstacles().add(sphere), Status::ok);
      const Status sf = free.plan(start, goal, T);
      if (sf == Status::start_in_collision || sf == Status::goal_in_collision) continue;
      ++tried;
      if (sf == Status::ok) {
        const Peaks pf = peak_ratios(free.trajectory(), samples, vmax, amax);
        if (pf.velocity > 1 || pf.acceleration > 1) ++broken_without;
      }
      const Status sl = limited.plan(start, goal, T);
      EXPECT_TRUE(sl == Status::ok || sl == Status::no_feasible_solution)
          << arm.name << " " << trial << ": " << to_string(sl);
      if (sl != Status::ok) continue;
      ++ok;
      const Peaks pl = peak_ratios(limited.trajectory(), samples, vmax, amax);
      EXPECT_LE(pl.velocity, 1.0) << arm.name << " " << trial;
      EXPECT_LE(pl.acceleration, 1.0) << arm.name << " " << trial;
      EXPECT_TRUE(limited.feasible()) << arm.name << " " << trial;
    }
  }
  std::printf("rate limits: %d of %d ok with limits; %d plans without them broke the limits\n", ok,
              tried, broken_without);
  EXPECT_GT(tried, 12);
  // Not every case has an answer within its limits: a bump of a 4 s window accelerates a joint
  // far harder than the 10 s motion it rides on, so tight acceleration limits leave a tiny box.
  // Enough of them do for the check above to mean something.
  EXPECT_GE(ok, tried / 4);
  EXPECT_GE(broken_without, tried / 4);  // the limits matter in this set
}

}  // namespace
}  // namespace sidestep::test
