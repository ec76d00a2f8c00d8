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
struct Arm {
  const char* name;
  RobotD robot;
};

TEST(RateLimits, EveryOkPlanKeepsTheLimitsAtEverySampleOnEveryPreset) {
  Rng rng(73);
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

// Limits that bind near T_target: each joint's own limits put its shortest duration at
// T_target / f_j for a random f_j in [1, 1.6], so one joint binds and the others have room.
RobotD limited_for(const RobotD& robot, const Vec& start, const Vec& goal, double T_target, Rng& rng) {
  const int n = robot.joints();
  Vec v(n), a(n);
  for (int j = 0; j < n; ++j) {
    const double d = std::max(std::abs(goal[j] - start[j]), 0.05);
    const double Tj = T_target / rng.uniform(1.0, 1.6);
    v[j] = kPeakVelocityFactor * d / Tj;
    a[j] = kPeakAccelerationFactor * d / (Tj * Tj);
  }
  return with_rate_limits(robot, v, a);
}

// With nothing in the way the motion without avoidance is the answer: T0 itself, one plan.
TEST(DurationFromLimits, NothingInTheWayPlansTheShortest) {
  Rng rng(3);
  const RobotD arm = melfa_rv1a<double, J>();
  const fixture::PaperLike f;
  const Vec start = f.start, goal = f.goal;
  PlannerD planner;
  ASSERT_EQ(planner.configure(limited_for(arm, start, goal, 6.0, rng), PlannerSettings<double>{}), Status::ok);
  ASSERT_EQ(planner.plan(start, goal), Status::ok);
  const DurationChoice<double> c = planner.duration_choice();
  EXPECT_TRUE(c.chosen);
  EXPECT_EQ(c.plans, 1);
  EXPECT_EQ(c.duration, c.unavoided.duration);
  EXPECT_EQ(planner.trajectory().duration(), c.duration);
  EXPECT_EQ(c.unavoided.duration, shortest_duration(planner.robot(), start, goal).duration);
  EXPECT_GE(c.unavoided.joint, 0);
  // A plan given its duration says so.
  ASSERT_EQ(planner.plan(start, goal, 2 * c.unavoided.duration), Status::ok);
  EXPECT_FALSE(planner.duration_choice().chosen);
  EXPECT_EQ(planner.duration_choice().duration, 2 * c.unavoided.duration);
}

TEST(DurationFromLimits, NoRateLimitNoDuration) {
  PlannerD planner;
  ASSERT_EQ(planner.configure(melfa_rv1a<double, J>(), PlannerSettings<double>{}), Status::ok);
  const fixture::PaperLike f;
  EXPECT_EQ(planner.plan(f.start, f.goal), Status::invalid_duration);
  EXPECT_EQ(planner.status(), Status::invalid_duration);
  EXPECT_EQ(planner.plan(f.start, Vec(f.goal.head(5))), Status::invalid_joint_count);
}

// The chosen T against a brute-force scan: T0 (1 + 0.5 % k), k = 0, 1, ..., planned one by one
// until the first ok (the slow independent answer). The search's T must plan ok, lie no more
// than its resolution (and the scan's step) above the scan's, and no lower than one step below
// it. Cases where the bumps need a longer T than T0 are what the search is for: the test
// asserts there are some.
TEST(DurationFromLimits, ChosenDurationAgainstABruteForceScan) {
  // The scan's step, a fraction of T0: each refused T spends a plan's whole budget, so a finer
  // step costs minutes under the sanitizers.
  constexpr double kScanStep = 0.01;
  Rng rng(2027);
  const Arm arms[] = {{"melfa_rv1a", melfa_rv1a<double, J>()}, {"ur5e", ur5e<double, J>()},
                      {"panda", panda<double, J>()}};
  int cases = 0, longer = 0, matched = 0;
  for (int trial = 0; trial < 24 && cases < 9; ++trial) {
    const Arm& arm = arms[trial % 3];
    const int n = arm.robot.joints();
    Vec start(n), goal(n);
    for (int j = 0; j < n; ++j) {
      const double lo = std::max(arm.robot.joint(j).lower + 0.1, -2.5);
      const double hi = std::min(arm.robot.joint(j).upper - 0.1, 2.5);
      start[j] = rng.uniform(lo, hi);
      goal[j] = rng.uniform(lo, hi);
    }
    const RobotD robot = limited_for(arm.robot, start, goal, rng.uniform(4.0, 7.0), rng);
    const double T0 = shortest_duration(robot, start, goal).duration;
    TrajD pre;
    ASSERT_EQ(pre.configure(start, goal, T0), Status::ok);
    const Vec3<double> x = tip_position(robot, pre.position(T0 * rng.uniform(0.4, 0.6)));
    PlannerSettings<double> settings;
    settings.samples = 401;
    PlannerD planner;
    ASSERT_EQ(planner.configure(robot, settings), Status::ok);
    ASSERT_EQ(planner.obstacles().add(Obstacle<double>::sphere(
                  x + rng.vec3(-1, 1).normalized() * 0.02, rng.uniform(0.02, 0.04))),
              Status::ok);
    const Status st = planner.plan(start, goal);
    if (st == Status::start_in_collision || st == Status::goal_in_collision) continue;
    ++cases;
    const DurationChoice<double> c = planner.duration_choice();
    EXPECT_LE(c.plans, planner.worst_case_plans());
    const double growth_limit = T0 * std::pow(1.25, settings.duration_growth_steps);
    if (st != Status::ok) {
      // Nothing found up to where the search stops growing: nor at 12 durations in between.
      int found = 0;
      for (int k = 0; k < 12; ++k)
        found += planner.plan(start, goal, rng.uniform(T0, growth_limit)) == Status::ok;
      std::printf("duration %s %d: T0 %.4f s, %s after %d plans; 0 of 12 random T ok: %s\n",
                  arm.name, trial, T0, to_string(st), c.plans, found == 0 ? "yes" : "no");
      EXPECT_EQ(found, 0) << arm.name << " " << trial;
      continue;
    }
    double scanned = 0;
    for (int k = 0; T0 * (1 + kScanStep * k) <= growth_limit; ++k) {
      const double T = T0 * (1 + kScanStep * k);
      if (planner.plan(start, goal, T) == Status::ok) {
        scanned = T;
        break;
      }
    }
    std::printf("duration %s %d: T0 %.4f s, chosen %.4f s (%d plans), brute force %.4f s\n",
                arm.name, trial, T0, c.duration, c.plans, scanned);
    EXPECT_GE(c.duration, T0);
    if (c.duration > T0) ++longer;
    EXPECT_EQ(planner.plan(start, goal, c.duration), Status::ok);  // the chosen T plans ok
    // Within the search's resolution (a quarter / 2^refine of the bracket) and the scan's step.
    const double resolution = 0.25 / (1 << settings.duration_refine_steps) + kScanStep;
    EXPECT_LE(c.duration, scanned * (1 + resolution)) << arm.name << " " << trial;
    // An ok T below the scan's first ok can only lie within one step of it.
    EXPECT_GE(c.duration, scanned - kScanStep * T0) << arm.name << " " << trial;
    if (c.duration <= scanned * (1 + resolution) && c.duration >= scanned - kScanStep * T0) ++matched;
  }
  std::printf("duration search: %d cases, %d needed more than T0, %d matched the scan\n", cases,
              longer, matched);
  EXPECT_GE(cases, 6);
  EXPECT_GE(longer, 2);
}

// The search is bounded: a plan that can never be feasible (no evaluations allowed) runs
// 1 + duration_growth_steps plans and stops, within worst_case_plans().
TEST(DurationFromLimits, TheSearchIsBounded) {
  const fixture::PaperLike f;
  Rng rng(9);
  PlannerSettings<double> settings;
  settings.max_evaluations = 0;
  PlannerD planner;
  ASSERT_EQ(planner.configure(limited_for(melfa_rv1a<double, J>(), f.start, f.goal, 15.0, rng), settings),
            Status::ok);
  ASSERT_EQ(planner.obstacles().add(f.sphere()), Status::ok);
  EXPECT_EQ(planner.plan(f.start, f.goal), Status::no_feasible_solution);
  EXPECT_EQ(planner.duration_choice().plans, 1 + settings.duration_growth_steps);
  EXPECT_LE(planner.duration_choice().plans, planner.worst_case_plans());
  EXPECT_NEAR(planner.duration_choice().duration,
              planner.duration_choice().unavoided.duration * std::pow(1.25, settings.duration_growth_steps),
              1e-9);
}

}  // namespace
}  // namespace sidestep::test
