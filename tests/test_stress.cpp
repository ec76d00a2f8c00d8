// Random stress (issue #13 item 4): thousands of seeded random scenarios over the whole input
// space the planner accepts, each checked for every invariant a user relies on. Robots of 3 to 7
// joints in both conventions; 1 to 4 obstacles, spheres and ellipsoids (either model); link
// capsules on and off; joint and rate limits on and off; random problem settings and optimiser
// budgets; given and chosen durations. For every outcome:
//   - the status is a named one, and the planner stays usable (a known plan after it is the
//     same bit for bit as a fresh planner's);
//   - evaluations never exceed the cap nor worst_case_evaluations();
// and for every ok plan, re-derived here on the trajectory the planner returns:
//   - clear at every sample, tip and every capsule, and on a grid four times finer;
//   - the certified clearance >= a and below every sampled clearance;
//   - within joint limits, and velocity and acceleration limits, at every sample;
//   - C2 at every window edge; every number finite; sample(t) outside [0, T] holds the ends;
//   - the reported length is the polyline's; the same input plans bit for bit the same;
// and a replan with one more obstacle: refused, the running motion is unchanged bit for bit; ok,
// it keeps the windows before `earliest` and every invariant above; after either, the first
// input plans bit for bit as before.
// SIDESTEP_STRESS_SCENARIOS sets the count (CMake sets it lower under the sanitizers).
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

using PlannerD = Planner<double>;

struct Case {
  RobotD robot;
  PlannerSettings<double> settings;
  Vec start, goal;
  double duration = 0.0;  // <= 0: the planner chooses it
  int obstacles = 0;
  Obstacle<double> obstacle[4];
};

// Everything random but the pieces a planner cannot do anything with (a start or goal inside an
// obstacle is still drawn often: those give the collision statuses).
Case random_case(Rng& rng) {
  Case c;
  const int n = rng.integer(3, 7);
  const DhConvention convention = rng.integer(0, 1) ? DhConvention::standard : DhConvention::modified;
  RobotD base = random_robot(rng, convention, n);
  DhJoint<double> rows[J];
  const bool limits = rng.integer(0, 1) == 1;
  const bool links = rng.integer(0, 2) == 0;
  for (int j = 0; j < n; ++j) {
    rows[j] = base.joint(j);
    if (limits) {
      rows[j].lower = -rng.uniform(1.0, 3.2);
      rows[j].upper = rng.uniform(1.0, 3.2);
    }
    if (links && rng.integer(0, 2) > 0) rows[j].link_radius = rng.uniform(0.0, 0.05);
  }
  const double tool_z = rng.uniform(0.0, 0.15);
  EXPECT_EQ(c.robot.configure(convention, rows, n, Vec3<double>(0, 0, tool_z)), Status::ok);
  random_ends(rng, c.robot, 0.05, 3.0, c.start, c.goal);
  c.duration = rng.integer(0, 9) == 0 ? 0.0 : rng.uniform(4.0, 20.0);
  // Rate limits: a multiple of the pre-designed motion's peaks (below 1 the given duration is
  // too short, which must say so).
  const bool rates = rng.integer(0, 3) == 0;
  if (rates) {
    const double T = c.duration > 0.0 ? c.duration : 10.0;
    Trajectory<double, J, W> pre;
    EXPECT_EQ(pre.configure(c.start, c.goal, T), Status::ok);
    const double factor = rng.uniform(0.8, 4.0);
    for (int j = 0; j < n; ++j) {
      const double d = std::abs(c.goal[j] - c.start[j]);
      rows[j].max_velocity = std::max(0.05, factor * 1.875 * d / T);
      rows[j].max_acceleration = std::max(0.05, factor * 5.7735 * d / (T * T));
    }
    EXPECT_EQ(c.robot.configure(convention, rows, n, Vec3<double>(0, 0, tool_z)), Status::ok);
  }
  PlannerSettings<double>& s = c.settings;
  s.clearance = rng.uniform(0.01, 0.15);
  s.window = rng.uniform(1.0, 6.0);
  s.samples = rng.integer(101, 1201);
  s.rho_max = rng.uniform(0.3, 3.0);
  s.amplitude = rng.integer(0, 3) == 0 ? Amplitude::absolute : Amplitude::relative;
  s.window_policy = rng.integer(0, 1) ? WindowPolicy::centred : WindowPolicy::on_entry;
  s.ellipsoid_model = rng.integer(0, 1) ? EllipsoidModel::exact : EllipsoidModel::bounding_sphere;
  s.joint_motion_weight = rng.integer(0, 1) ? 0.0 : rng.uniform(0.0, 0.01);
  s.link_collisions = links && rng.integer(0, 3) > 0;
  if (s.link_collisions && rng.integer(0, 2) == 0) s.link_clearance = rng.uniform(0.0, 0.1);
  s.coarse_samples = rng.integer(3, 60);
  s.max_starts = rng.integer(1, 16);
  s.probe_iterations = rng.integer(0, 6);
  s.probe_samples = rng.integer(3, 40);
  s.finalists = rng.integer(0, 3);
  s.max_iterations = rng.integer(0, 60);
  s.max_evaluations = rng.integer(0, 700);
  s.max_repairs = rng.integer(0, 3);
  s.duration_growth_steps = rng.integer(0, 4);
  s.duration_refine_steps = rng.integer(0, 3);
  // Obstacles where they matter: beside the pre-designed tip path (or a link) mid-motion.
  Trajectory<double, J, W> pre;
  EXPECT_EQ(pre.configure(c.start, c.goal, 10.0), Status::ok);
  c.obstacles = rng.integer(1, 4);
  for (int i = 0; i < c.obstacles; ++i) {
    ArmPose<double, J> pose;
    arm_pose(c.robot, pre.position(rng.uniform(2.0, 8.0)), pose);
    const int point = rng.integer(0, 2) == 0 ? rng.integer(1, n) : n + 1;
    const double size = rng.uniform(0.01, 0.08);
    // One draw a statement (Rng::offset says why): the sanitizer run (Clang) plans the Release
    // run's (GCC) first scenarios, not others.
    const Vec3<double> centre = pose.point[point] + rng.offset(0.0, size + 2 * s.clearance);
    if (rng.integer(0, 1)) {
      c.obstacle[i] = Obstacle<double>::sphere(centre, size);
    } else {
      const double second = rng.uniform(0.2, 1.0) * size;
      const double third = rng.uniform(0.05, 1.0) * size;
      const Vec3<double> semi(size, second, third);
      c.obstacle[i] = Obstacle<double>::ellipsoid(centre, semi, rng.vec3(-3.2, 3.2));
    }
  }
  return c;
}

bool named(Status s) { return std::string(to_string(s)) != "unknown"; }

struct Tally {
  std::map<std::string, int> statuses, replans;
  int ok = 0, windows = 0, most_evaluations = -1, slowest = -1;
};

// The invariants of one ok plan, re-derived from the returned trajectory.
void check_ok_plan(const PlannerD& planner, int index) {
  const auto& traj = planner.trajectory();
  const auto& s = planner.settings();
  const auto& stats = planner.statistics();
  const RobotD& robot = planner.robot();
  const double a = s.clearance;
  const double T = traj.duration();
  ASSERT_TRUE(std::isfinite(T) && T > 0.0) << index;
  const ArmBodies<double, J>& bodies = planner.bodies();
  const int N = s.samples;
  double length = 0.0, least = std::numeric_limits<double>::infinity();
  Vec3<double> previous = Vec3<double>::Zero();
  for (int k = 0; k < N; ++k) {
    const double t = T * k / (N - 1);
    const JointState<double, J> st = traj.sample(t);
    ASSERT_TRUE(st.q.allFinite() && st.qd.allFinite() && st.qdd.allFinite()) << index << " t " << t;
    for (int j = 0; j < robot.joints(); ++j) {
      const DhJoint<double>& jt = robot.joint(j);
      EXPECT_TRUE(st.q[j] >= jt.lower - 1e-12 && st.q[j] <= jt.upper + 1e-12) << index << " joint " << j;
      EXPECT_LE(std::abs(st.qd[j]), jt.max_velocity * (1 + 1e-9)) << index << " joint " << j;
      EXPECT_LE(std::abs(st.qdd[j]), jt.max_acceleration * (1 + 1e-9)) << index << " joint " << j;
    }
    ArmPose<double, J> pose;
    arm_pose(robot, st.q, pose);
    const double clearance = arm_clearance(planner.obstacles(), bodies, pose).distance;
    least = std::min(least, clearance);
    if (k > 0) length += (pose.tip() - previous).norm();
    previous = pose.tip();
  }
  EXPECT_GE(least, a) << index;
  EXPECT_NEAR(length, stats.optimised_length, 1e-9 * (1 + length)) << index;
  EXPECT_GE(stats.certified_clearance, a) << index;
  EXPECT_LE(stats.certified_clearance, least + 1e-12) << index;
  // Four times finer than the plan's grid: the certificate promises every instant.
  for (int k = 0; k <= 4 * (N - 1); ++k) {
    ArmPose<double, J> pose;
    arm_pose(robot, traj.position(T * k / (4.0 * (N - 1))), pose);
    const double clearance = arm_clearance(planner.obstacles(), bodies, pose).distance;
    EXPECT_GE(clearance, a - 1e-12) << index << " fine sample " << k;
    if (!(clearance >= a - 1e-12)) break;
  }
  // C2 at every window edge.
  for (int w = 0; w < traj.window_count(); ++w) {
    const auto& win = traj.window(w);
    ASSERT_TRUE(win.amplitude.allFinite()) << index;
    for (const double t : {win.start, win.end()}) {
      const auto lo = traj.sample(t - 1e-9), hi = traj.sample(t + 1e-9);
      EXPECT_LT((lo.q - hi.q).norm(), 1e-6) << index;
      EXPECT_LT((lo.qd - hi.qd).norm(), 1e-5) << index;
      EXPECT_LT((lo.qdd - hi.qdd).norm(), 1e-3) << index;
    }
  }
  // Outside [0, T] the motion holds its ends.
  EXPECT_EQ(traj.sample(-1.0).q, traj.sample(0.0).q) << index;
  EXPECT_EQ(traj.sample(T + 1.0).q, traj.sample(T).q) << index;
  EXPECT_TRUE(traj.sample(-1.0).qd.isZero()) << index;
}

// A known plan after any outcome: the planner is as good as new.
void check_reusable(PlannerD& planner, const PlannerD& fresh_result, int index) {
  ASSERT_EQ(plan_paper_like(planner), Status::ok) << index;
  expect_same_windows(planner.trajectory(), fresh_result.trajectory(), index);
}

// planned: configure and the obstacles were accepted, so plan() ran (a refused configure leaves
// the planner, its statistics too, as it was).
Status run_case(PlannerD& planner, const Case& c, bool* planned = nullptr) {
  if (planned) *planned = false;
  Status st = planner.configure(c.robot, c.settings);
  if (st != Status::ok) return st;
  planner.obstacles().clear();
  for (int i = 0; i < c.obstacles; ++i) {
    st = planner.obstacles().add(c.obstacle[i]);
    if (st != Status::ok) return st;
  }
  if (planned) *planned = true;
  return c.duration > 0.0 ? planner.plan(c.start, c.goal, c.duration) : planner.plan(c.start, c.goal);
}

TEST(Stress, RandomScenariosKeepEveryInvariant) {
  int scenarios = 10000;
  if (const char* v = std::getenv("SIDESTEP_STRESS_SCENARIOS")) scenarios = std::atoi(v);
  // Another seed explores other scenarios (the suite's own is fixed, so CI repeats exactly).
  std::uint32_t seed = 13013;
  if (const char* v = std::getenv("SIDESTEP_STRESS_SEED")) seed = static_cast<std::uint32_t>(std::strtoul(v, nullptr, 10));
  Rng rng(seed);
  auto planner = std::make_unique<PlannerD>();
  auto twin = std::make_unique<PlannerD>();
  // The known plan, from a planner that has done nothing else.
  auto reference = std::make_unique<PlannerD>();
  ASSERT_EQ(plan_paper_like(*reference), Status::ok);
  Tally tally;
  for (int i = 0; i < scenarios; ++i) {
    const Case c = random_case(rng);
    bool planned = false;
    const Status st = run_case(*planner, c, &planned);
    ASSERT_TRUE(named(st)) << i;
    ++tally.statuses[to_string(st)];
    const PlanStatistics<double>& stats = planner->statistics();
    // The cap holds for the plan (the last of a chosen duration's plans: each has its own).
    if (planned) {
      EXPECT_LE(stats.evaluations, c.settings.max_evaluations) << i;
      EXPECT_LE(stats.evaluations, planner->worst_case_evaluations()) << i;
    }
    if (planned && stats.evaluations > tally.most_evaluations) {
      tally.most_evaluations = stats.evaluations;
      tally.slowest = i;
    }
    if (st == Status::ok) {
      ++tally.ok;
      tally.windows += planner->trajectory().window_count();
      check_ok_plan(*planner, i);
      // The same input plans bit for bit the same, in another planner object.
      if (i % 10 == 0) {
        ASSERT_EQ(run_case(*twin, c), Status::ok) << i;
        expect_same_windows(twin->trajectory(), planner->trajectory(), i);
        EXPECT_EQ(twin->trajectory().duration(), planner->trajectory().duration()) << i;
      }
      // A replan with one more obstacle: refused, it leaves the running motion bit for bit;
      // ok, the new motion keeps every invariant and the windows before `earliest`. After
      // either, the same input plans as before (a failed replan leaves no trace).
      if (i % 5 == 0 && c.obstacles < 4) {
        const Trajectory<double, J, W> before = planner->trajectory();
        const double T = before.duration();
        const double earliest = rng.uniform(0.0, T);
        ArmPose<double, J> pose;
        arm_pose(planner->robot(), before.position(rng.uniform(earliest, T)), pose);
        const Vec3<double> centre = pose.tip() + rng.offset(0.0, 0.3);
        ASSERT_EQ(planner->obstacles().add(Obstacle<double>::sphere(centre, rng.uniform(0.01, 0.06))),
                  Status::ok);
        const Status rs = planner->replan(earliest);
        ASSERT_TRUE(named(rs)) << i;
        ++tally.replans[to_string(rs)];
        const auto& after = planner->trajectory();
        if (rs != Status::ok) {
          expect_same_windows(after, before, i);
        } else {
          for (int w = 0; w < before.window_count() && before.window(w).start < earliest; ++w)
            EXPECT_EQ(after.window(w).rho, before.window(w).rho) << i;
          check_ok_plan(*planner, i);
        }
        EXPECT_LE(planner->attempt().statistics.evaluations, c.settings.max_evaluations) << i;
        // The first plan's input again (run_case replaces the replan's obstacle).
        ASSERT_EQ(run_case(*planner, c), Status::ok) << i;
        expect_same_windows(planner->trajectory(), before, i);
      }
    } else if (i % 25 == 0) {
      check_reusable(*planner, *reference, i);
    }
    if (::testing::Test::HasFatalFailure()) return;
    if ((i + 1) % 2000 == 0) std::printf("stress: %d of %d scenarios\n", i + 1, scenarios);
  }
  std::printf("stress: %d scenarios, %d ok (%d windows); most evaluations %d (scenario %d)\n",
              scenarios, tally.ok, tally.windows, tally.most_evaluations, tally.slowest);
  for (const auto& [name, count] : tally.statuses) std::printf("  %-22s %d\n", name.c_str(), count);
  std::printf("replans:\n");
  for (const auto& [name, count] : tally.replans) std::printf("  %-22s %d\n", name.c_str(), count);
  // The space is exercised: plans succeed and the failure statuses appear.
  EXPECT_GT(tally.ok, scenarios / 10);
  EXPECT_GT(tally.windows, tally.ok / 4);
}

}  // namespace
}  // namespace sidestep::test
