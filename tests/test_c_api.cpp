// The C API (sidestep.h) against the C++ planner it wraps: the same plan, replan and samples,
// bit for bit, in double and float; the status names and values one to one; and the C test's
// copy of paper_like (tests/c_api/paper_like_fixture.h) against the C++ one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "c_api/paper_like_fixture.h"
#include "link_only_fixture.hpp"
#include "paper_like_fixture.hpp"
#include "sidestep.h"
#include "sidestep/sidestep.hpp"

namespace sidestep {
namespace {

using fixture::PaperLike;

TEST(CApi, StatusesMirrorTheLibraryOneToOne) {
  for (int v = 0; v < SIDESTEP_STATUS_COUNT; ++v)
    EXPECT_STREQ(sidestep_status_string(static_cast<sidestep_status>(v)),
                 to_string(static_cast<Status>(v)));
  // The next value past the C enum is past the C++ one too.
  EXPECT_STREQ(to_string(static_cast<Status>(SIDESTEP_STATUS_COUNT)), "unknown");
  EXPECT_STREQ(sidestep_version(), SIDESTEP_VERSION_STRING);
}

TEST(CApi, CFixtureHoldsTheCppFixturesNumbers) {
  const PaperLike s;
  for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) {
    EXPECT_EQ(paper_like_start[j], s.start[j]);
    EXPECT_EQ(paper_like_goal[j], s.goal[j]);
  }
  EXPECT_EQ(PAPER_LIKE_JOINTS, s.start.size());
  EXPECT_EQ(paper_like_duration, s.duration);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(paper_like_centre[k], s.centre[k]);
  EXPECT_EQ(paper_like_radius, s.radius);
}

TEST(CApi, SettingsDefaultsAreTheLibrarys) {
  sidestep_settings c;
  ASSERT_EQ(sidestep_settings_default(&c), SIDESTEP_OK);
  const PlannerSettings<double> s;
  EXPECT_EQ(c.clearance, s.clearance);
  EXPECT_EQ(c.window, s.window);
  EXPECT_EQ(c.samples, s.samples);
  EXPECT_EQ(c.rho_max, s.rho_max);
  EXPECT_EQ(c.joint_motion_weight, s.joint_motion_weight);
  EXPECT_EQ(c.max_starts, s.max_starts);
  EXPECT_EQ(c.max_evaluations, s.max_evaluations);
  EXPECT_EQ(c.step_tolerance, s.step_tolerance);
  EXPECT_EQ(c.objective_tolerance, s.objective_tolerance);
  EXPECT_EQ(c.duration_growth_steps, s.duration_growth_steps);
  EXPECT_EQ(c.duration_refine_steps, s.duration_refine_steps);
}

// The duration search's two settings reach the planner through the C API: with rate limits on
// every joint, sidestep_plan_within_limits chooses the C++ planner's T under the same settings,
// and without refinement a T at least as long (the first T of the growth that plans ok).
TEST(CApi, DurationSearchSettingsReachThePlanner) {
  const PaperLike s;
  sidestep_dh_convention convention;
  sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS];
  int count = 0;
  double tool[3];
  ASSERT_EQ(sidestep_preset_table(SIDESTEP_ROBOT_MELFA_RV1A, &convention, rows, &count, tool),
            SIDESTEP_OK);
  using RobotD = Robot<double, kMaxJoints>;
  const RobotD preset = melfa_rv1a<double, kMaxJoints>();
  DhJoint<double> cpp_rows[kMaxJoints];
  for (int j = 0; j < count; ++j) {
    rows[j].max_velocity = 0.4;
    rows[j].max_acceleration = 0.3;
    cpp_rows[j] = preset.joint(j);
    cpp_rows[j].max_velocity = rows[j].max_velocity;
    cpp_rows[j].max_acceleration = rows[j].max_acceleration;
  }
  RobotD limited;
  ASSERT_EQ(limited.configure(preset.convention(), cpp_rows, count, preset.tool()), Status::ok);
  double chosen[2] = {0, 0};
  for (int refine : {6, 0}) {
    sidestep_settings settings;
    ASSERT_EQ(sidestep_settings_default(&settings), SIDESTEP_OK);
    settings.duration_refine_steps = refine;
    static sidestep_planner c;
    ASSERT_EQ(sidestep_planner_init(&c), SIDESTEP_OK);
    ASSERT_EQ(sidestep_configure(&c, convention, rows, count, tool, &settings), SIDESTEP_OK);
    ASSERT_EQ(sidestep_add_sphere(&c, paper_like_centre, paper_like_radius), SIDESTEP_OK);
    ASSERT_EQ(sidestep_plan_within_limits(&c, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS),
              SIDESTEP_OK);
    double duration = 0;
    ASSERT_EQ(sidestep_duration(&c, &duration), SIDESTEP_OK);
    static Planner<double> cpp;
    PlannerSettings<double> cpp_settings;
    cpp_settings.duration_refine_steps = refine;
    ASSERT_EQ(cpp.configure(limited, cpp_settings), Status::ok);
    cpp.obstacles().clear();  // configure keeps them, and the planner is static
    ASSERT_EQ(cpp.obstacles().add(s.sphere()), Status::ok);
    ASSERT_EQ(cpp.plan(s.start, s.goal), Status::ok);
    EXPECT_EQ(duration, cpp.duration_choice().duration) << "refine " << refine;
    // Without refinement T is the shortest T without avoidance grown by whole quarters.
    const double growths =
        std::log(duration / cpp.duration_choice().unavoided.duration) / std::log(1.25);
    if (refine == 0) {
      EXPECT_NEAR(growths, std::round(growths), 1e-9) << duration;
    }
    EXPECT_GT(growths, 0.0);  // the bumps needed a longer T than the motion alone
    chosen[refine == 0 ? 1 : 0] = duration;
  }
  EXPECT_GT(chosen[1], chosen[0]);
  // No growth allowed: the shortest T fails (the bumps need more), and so does the search, in
  // the C API as in C++.
  sidestep_settings settings;
  ASSERT_EQ(sidestep_settings_default(&settings), SIDESTEP_OK);
  settings.duration_growth_steps = 0;
  static sidestep_planner c;
  ASSERT_EQ(sidestep_planner_init(&c), SIDESTEP_OK);
  ASSERT_EQ(sidestep_configure(&c, convention, rows, count, tool, &settings), SIDESTEP_OK);
  ASSERT_EQ(sidestep_add_sphere(&c, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  static Planner<double> cpp;
  PlannerSettings<double> cpp_settings;
  cpp_settings.duration_growth_steps = 0;
  ASSERT_EQ(cpp.configure(limited, cpp_settings), Status::ok);
  cpp.obstacles().clear();
  ASSERT_EQ(cpp.obstacles().add(s.sphere()), Status::ok);
  EXPECT_EQ(cpp.plan(s.start, s.goal), Status::no_feasible_solution);
  EXPECT_EQ(sidestep_plan_within_limits(&c, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS),
            SIDESTEP_NO_FEASIBLE_SOLUTION);
}

void expect_same_statistics(const sidestep_statistics& c, const PlanStatistics<double>& s) {
  EXPECT_EQ(static_cast<int>(c.optimiser), static_cast<int>(s.optimiser));
  EXPECT_EQ(c.windows, s.windows);
  EXPECT_EQ(c.iterations, s.iterations);
  EXPECT_EQ(c.evaluations, s.evaluations);
  EXPECT_EQ(c.verifications, s.verifications);
  EXPECT_EQ(c.starts, s.starts);
  EXPECT_EQ(c.feasible_starts, s.feasible_starts);
  EXPECT_EQ(c.predesigned_length, s.predesigned_length);
  EXPECT_EQ(c.optimised_length, s.optimised_length);
  EXPECT_EQ(c.predesigned_min_clearance, s.predesigned_min_clearance);
  EXPECT_EQ(c.min_clearance, s.min_clearance);
  EXPECT_EQ(c.certified_clearance, s.certified_clearance);
  EXPECT_EQ(c.certificate_retries, s.certificate_retries);
  EXPECT_EQ(c.merged_descents, s.merged_descents);
}

template <typename Planner, typename CPlanner, typename SampleFn>
void expect_same_samples(const Planner& cpp, const CPlanner* c, SampleFn sample) {
  const int n = cpp.trajectory().joints();
  for (double t = -0.5; t <= 15.5; t += 0.0625) {
    double q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS], qdd[SIDESTEP_C_MAX_JOINTS];
    ASSERT_EQ(sample(c, t, q, qd, qdd), SIDESTEP_OK);
    using Scalar = typename Planner::Vector::Scalar;
    const auto s = cpp.trajectory().sample(static_cast<Scalar>(t));
    for (int j = 0; j < n; ++j) {
      EXPECT_EQ(q[j], static_cast<double>(s.q[j])) << "t = " << t << ", joint " << j;
      EXPECT_EQ(qd[j], static_cast<double>(s.qd[j]));
      EXPECT_EQ(qdd[j], static_cast<double>(s.qdd[j]));
    }
  }
}

TEST(CApi, PaperLikePlanAndReplanAreTheCppPlannersBitForBit) {
  const PaperLike s;
  static sidestep_planner c;
  static Planner<double> cpp;
  ASSERT_EQ(sidestep_planner_init(&c), SIDESTEP_OK);
  ASSERT_EQ(sidestep_configure_preset(&c, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  ASSERT_EQ(sidestep_add_sphere(&c, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  ASSERT_EQ(sidestep_plan(&c, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS,
                          paper_like_duration),
            SIDESTEP_OK);
  ASSERT_EQ(cpp.configure(melfa_rv1a<double, kMaxJoints>(), {}), Status::ok);
  cpp.obstacles().clear();  // configure keeps them, and the planner is static
  ASSERT_EQ(cpp.obstacles().add(s.sphere()), Status::ok);
  ASSERT_EQ(cpp.plan(s.start, s.goal, s.duration), Status::ok);

  sidestep_statistics stats;
  ASSERT_EQ(sidestep_statistics_get(&c, &stats), SIDESTEP_OK);
  expect_same_statistics(stats, cpp.statistics());
  EXPECT_NEAR(stats.optimised_length, paper_like_optimised_length, paper_like_length_tolerance);
  int windows = 0;
  ASSERT_EQ(sidestep_window_count(&c, &windows), SIDESTEP_OK);
  ASSERT_EQ(windows, cpp.trajectory().window_count());
  for (int w = 0; w < windows; ++w) {
    double start = 0, duration = 0, rho[SIDESTEP_C_MAX_JOINTS];
    ASSERT_EQ(sidestep_window(&c, w, &start, &duration, rho), SIDESTEP_OK);
    EXPECT_EQ(start, cpp.trajectory().window(w).start);
    EXPECT_EQ(duration, cpp.trajectory().window(w).duration);
    for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) EXPECT_EQ(rho[j], cpp.trajectory().window(w).rho[j]);
  }
  expect_same_samples(cpp, &c, sidestep_sample);

  // A second sphere beside the first, reported before the window starts: both replan the same.
  const double centre2[3] = {paper_like_centre[0], paper_like_centre[1], paper_like_centre[2] + 0.05};
  ASSERT_EQ(sidestep_add_sphere(&c, centre2, 0.03), SIDESTEP_OK);
  ASSERT_EQ(cpp.obstacles().add(Obstacle<double>::sphere({centre2[0], centre2[1], centre2[2]}, 0.03)),
            Status::ok);
  const Status cpp_replan = cpp.replan(3.0);
  EXPECT_EQ(static_cast<int>(sidestep_replan(&c, 3.0)), static_cast<int>(cpp_replan));
  ASSERT_EQ(sidestep_statistics_get(&c, &stats), SIDESTEP_OK);
  expect_same_statistics(stats, cpp.statistics());
  expect_same_samples(cpp, &c, sidestep_sample);
  int count = 0;
  ASSERT_EQ(sidestep_obstacle_count(&c, &count), SIDESTEP_OK);
  EXPECT_EQ(count, 2);
}

// Whole arm through the C API: link_radius per row and link_collisions in the settings give the
// C++ planner's plan of link_only bit for bit; link collisions without any radius are named.
TEST(CApi, WholeArmPlanIsTheCppPlannersBitForBit) {
  const sidestep::fixture::LinkOnly s;
  sidestep_dh_convention convention;
  sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS];
  int count = 0;
  double tool[3];
  ASSERT_EQ(sidestep_preset_table(SIDESTEP_ROBOT_UR5E, &convention, rows, &count, tool), SIDESTEP_OK);
  EXPECT_LT(rows[0].link_radius, 0.0);  // a preset has no capsules
  sidestep_settings settings;
  ASSERT_EQ(sidestep_settings_default(&settings), SIDESTEP_OK);
  EXPECT_EQ(settings.link_collisions, 0);
  settings.link_collisions = 1;
  static sidestep_planner c;
  ASSERT_EQ(sidestep_planner_init(&c), SIDESTEP_OK);
  EXPECT_EQ(sidestep_configure(&c, convention, rows, count, tool, &settings), SIDESTEP_NO_LINK_CAPSULES);
  for (int j = 0; j < count; ++j) rows[j].link_radius = sidestep::fixture::LinkOnly::kRadius[j];
  ASSERT_EQ(sidestep_configure(&c, convention, rows, count, tool, &settings), SIDESTEP_OK);
  const double centre[3] = {s.centre.x(), s.centre.y(), s.centre.z()};
  ASSERT_EQ(sidestep_add_sphere(&c, centre, s.radius), SIDESTEP_OK);
  ASSERT_EQ(sidestep_plan(&c, s.start.data(), s.goal.data(), 6, s.duration), SIDESTEP_OK);
  static Planner<double> cpp;
  ASSERT_EQ(cpp.configure(sidestep::fixture::LinkOnly::robot(), sidestep::fixture::LinkOnly::settings()),
            Status::ok);
  cpp.obstacles().clear();  // configure keeps them, and the planner is static
  ASSERT_EQ(cpp.obstacles().add(s.sphere()), Status::ok);
  ASSERT_EQ(cpp.plan(s.start, s.goal, s.duration), Status::ok);
  sidestep_statistics stats;
  ASSERT_EQ(sidestep_statistics_get(&c, &stats), SIDESTEP_OK);
  expect_same_statistics(stats, cpp.statistics());
  EXPECT_GE(stats.windows, 1);  // the link was avoided
}

// The handoff gives the servo side the last published ok plan, sample for sample what
// sidestep_sample gave for it, and keeps it through a replan until the next publish.
template <typename Planner, typename Handoff, typename Init, typename PlannerInit,
          typename Configure, typename AddSphere, typename Plan, typename Replan,
          typename Publish, typename HandoffSample, typename Sample>
void expect_handoff_follows_publish(Planner* p, Handoff* h, Init init, PlannerInit planner_init,
                                    Configure configure_preset, AddSphere add_sphere, Plan plan,
                                    Replan replan, Publish publish, HandoffSample handoff_sample,
                                    Sample sample) {
  double q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS], qdd[SIDESTEP_C_MAX_JOINTS];
  double duration = 0;
  EXPECT_EQ(init(nullptr), SIDESTEP_INVALID_VALUE);
  std::memset(static_cast<void*>(h), 0, sizeof *h);
  EXPECT_EQ(handoff_sample(h, 1.0, q, qd, qdd, &duration), SIDESTEP_INVALID_VALUE);  // not init
  ASSERT_EQ(init(h), SIDESTEP_OK);
  EXPECT_EQ(handoff_sample(h, 1.0, q, qd, qdd, &duration), SIDESTEP_NOT_PLANNED);
  EXPECT_EQ(handoff_sample(nullptr, 1.0, q, qd, qdd, &duration), SIDESTEP_INVALID_VALUE);
  std::memset(static_cast<void*>(p), 0, sizeof *p);
  EXPECT_EQ(publish(h, p), SIDESTEP_INVALID_VALUE);  // a planner never initialised
  EXPECT_EQ(publish(h, nullptr), SIDESTEP_INVALID_VALUE);
  ASSERT_EQ(planner_init(p), SIDESTEP_OK);
  EXPECT_EQ(publish(nullptr, p), SIDESTEP_INVALID_VALUE);  // a planner that is fine, no handoff
  ASSERT_EQ(configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  ASSERT_EQ(add_sphere(p, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  // A refused plan is not published.
  EXPECT_EQ(plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, -1.0),
            SIDESTEP_INVALID_DURATION);
  EXPECT_EQ(publish(h, p), SIDESTEP_NOT_PLANNED);
  EXPECT_EQ(handoff_sample(h, 1.0, q, qd, qdd, &duration), SIDESTEP_NOT_PLANNED);

  ASSERT_EQ(plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, paper_like_duration),
            SIDESTEP_OK);
  ASSERT_EQ(publish(h, p), SIDESTEP_OK);
  const auto same_as_planner = [&](const char* when) {
    for (double t = 0.0; t <= 15.0; t += 0.25) {
      double pq[SIDESTEP_C_MAX_JOINTS], pqd[SIDESTEP_C_MAX_JOINTS], pqdd[SIDESTEP_C_MAX_JOINTS];
      ASSERT_EQ(sample(p, t, pq, pqd, pqdd), SIDESTEP_OK);
      ASSERT_EQ(handoff_sample(h, t, q, qd, nullptr, &duration), SIDESTEP_OK);
      EXPECT_EQ(duration, paper_like_duration);
      for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) {
        EXPECT_EQ(q[j], pq[j]) << when << ", t = " << t << ", joint " << j;
        EXPECT_EQ(qd[j], pqd[j]) << when;
      }
    }
  };
  same_as_planner("after the first publish");
  EXPECT_EQ(handoff_sample(h, std::nan(""), q, qd, qdd, nullptr), SIDESTEP_INVALID_VALUE);

  // A replan for a sphere on the tip's later path changes the planner's trajectory; the servo
  // side keeps the published one until the next publish.
  constexpr int kTimes = 61;  // every 0.25 s over [0, 15]
  double before[kTimes][PAPER_LIKE_JOINTS];
  for (int k = 0; k < kTimes; ++k)
    ASSERT_EQ(handoff_sample(h, 0.25 * k, before[k], nullptr, nullptr, nullptr), SIDESTEP_OK);
  // 9 cm above where the tip is at 9 s (the C++ planner's paper_like plan: the same motion).
  static sidestep::Planner<double> cpp;
  ASSERT_EQ(cpp.configure(melfa_rv1a<double, kMaxJoints>(), {}), Status::ok);
  cpp.obstacles().clear();  // configure keeps them, and the planner is static
  ASSERT_EQ(cpp.obstacles().add(PaperLike().sphere()), Status::ok);
  ASSERT_EQ(cpp.plan(PaperLike().start, PaperLike().goal, PaperLike().duration), Status::ok);
  const Vec3<double> x = tip_position(cpp.robot(), cpp.trajectory().position(9.0));
  const double centre2[3] = {x.x(), x.y(), x.z() + 0.09};
  ASSERT_EQ(add_sphere(p, centre2, 0.03), SIDESTEP_OK);
  ASSERT_EQ(replan(p, 3.0), SIDESTEP_OK);
  int differs = 0;
  for (int k = 0; k < kTimes; ++k) {
    double replanned[PAPER_LIKE_JOINTS];
    ASSERT_EQ(sample(p, 0.25 * k, replanned, nullptr, nullptr), SIDESTEP_OK);
    ASSERT_EQ(handoff_sample(h, 0.25 * k, q, nullptr, nullptr, nullptr), SIDESTEP_OK);
    for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) {
      EXPECT_EQ(q[j], before[k][j]) << "t = " << 0.25 * k << ", joint " << j;
      if (replanned[j] != before[k][j]) ++differs;
    }
  }
  ASSERT_GT(differs, 0) << "the replan should change the motion";
  ASSERT_EQ(publish(h, p), SIDESTEP_OK);
  same_as_planner("after the replan's publish");
}

TEST(CApi, HandoffGivesTheLastPublishedOkPlan) {
  static sidestep_planner p;
  static sidestep_handoff h;
  expect_handoff_follows_publish(&p, &h, sidestep_handoff_init, sidestep_planner_init,
                                 sidestep_configure_preset, sidestep_add_sphere, sidestep_plan,
                                 sidestep_replan, sidestep_handoff_publish,
                                 sidestep_handoff_sample, sidestep_sample);
  static sidestep_plannerf pf;
  static sidestep_f_handoff hf;
  expect_handoff_follows_publish(&pf, &hf, sidestep_f_handoff_init, sidestep_plannerf_init,
                                 sidestep_f_configure_preset, sidestep_f_add_sphere, sidestep_f_plan,
                                 sidestep_f_replan, sidestep_f_handoff_publish,
                                 sidestep_f_handoff_sample, sidestep_f_sample);
}

TEST(CApi, FloatPlanIsPlannerFloatsBitForBit) {
  const PaperLike s;
  static sidestep_plannerf c;
  static Planner<float> cpp;
  ASSERT_EQ(sidestep_plannerf_init(&c), SIDESTEP_OK);
  ASSERT_EQ(sidestep_f_configure_preset(&c, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  ASSERT_EQ(sidestep_f_add_sphere(&c, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  const sidestep_status cs = sidestep_f_plan(&c, paper_like_start, paper_like_goal,
                                             PAPER_LIKE_JOINTS, paper_like_duration);
  Robot<float, kMaxJoints> robot;
  const Robot<double, kMaxJoints> table = melfa_rv1a<double, kMaxJoints>();
  ASSERT_EQ(table.cast_into(robot), Status::ok);
  const PlannerSettings<float> settings = PlannerSettings<double>{}.cast<float>();
  ASSERT_EQ(cpp.configure(robot, settings), Status::ok);
  cpp.obstacles().clear();  // configure keeps them, and the planner is static
  ASSERT_EQ(cpp.obstacles().add(s.sphere().cast<float>()), Status::ok);
  const Status st = cpp.plan(s.start.cast<float>(), s.goal.cast<float>(), 15.0f);
  ASSERT_EQ(static_cast<int>(cs), static_cast<int>(st));
  ASSERT_EQ(st, Status::ok);
  sidestep_statistics stats;
  ASSERT_EQ(sidestep_f_statistics_get(&c, &stats), SIDESTEP_OK);
  EXPECT_EQ(stats.optimised_length, static_cast<double>(cpp.statistics().optimised_length));
  EXPECT_EQ(stats.min_clearance, static_cast<double>(cpp.statistics().min_clearance));
  EXPECT_EQ(stats.evaluations, cpp.statistics().evaluations);
  expect_same_samples(cpp, &c, sidestep_f_sample);
}

TEST(CApi, DhTableRoundTripsThroughThePresetTable) {
  sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS];
  sidestep_dh_convention convention;
  int count = 0;
  double tool[3];
  ASSERT_EQ(sidestep_preset_table(SIDESTEP_ROBOT_PANDA, &convention, rows, &count, tool), SIDESTEP_OK);
  const Robot<double, kMaxJoints> panda_robot = panda<double, kMaxJoints>();
  ASSERT_EQ(count, panda_robot.joints());
  EXPECT_EQ(convention, SIDESTEP_DH_MODIFIED);
  for (int i = 0; i < count; ++i) {
    EXPECT_EQ(rows[i].alpha, panda_robot.joint(i).alpha);
    EXPECT_EQ(rows[i].lower, panda_robot.joint(i).lower);
    EXPECT_EQ(rows[i].upper, panda_robot.joint(i).upper);
    EXPECT_TRUE(std::isinf(rows[i].max_velocity));
  }
  EXPECT_EQ(tool[2], 0.107);
  sidestep_dh_joint d;
  ASSERT_EQ(sidestep_dh_joint_default(&d), SIDESTEP_OK);
  EXPECT_TRUE(std::isinf(d.lower) && d.lower < 0 && std::isinf(d.upper) && d.alpha == 0.0);
  EXPECT_EQ(sidestep_dh_joint_default(nullptr), SIDESTEP_INVALID_VALUE);
}

}  // namespace
}  // namespace sidestep
