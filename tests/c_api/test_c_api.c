/* The C API from C (C99, -pedantic): plans paper_like through a DH table, samples it, checks
 * the figures and that bad input gets its named status. Exit 0 when every check holds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "paper_like_fixture.h"
#include "sidestep.h"

static int failures = 0;

#define CHECK(cond)                                                 \
  do {                                                              \
    if (!(cond)) {                                                  \
      printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);        \
      ++failures;                                                   \
    }                                                               \
  } while (0)

#define CHECK_STATUS(call, expected)                                                    \
  do {                                                                                  \
    sidestep_status got_ = (call);                                                      \
    if (got_ != (expected)) {                                                           \
      printf("FAIL %s:%d: %s returned %s, expected %s\n", __FILE__, __LINE__, #call,     \
             sidestep_status_string(got_), sidestep_status_string(expected));           \
      ++failures;                                                                       \
    }                                                                                   \
  } while (0)

static sidestep_planner planner; /* static storage, as firmware would have it */
static sidestep_plannerf plannerf;
static sidestep_handoff handoff; /* what a servo interrupt would sample */

static void check_names(void) {
  CHECK(strcmp(sidestep_status_string(SIDESTEP_OK), "ok") == 0);
  CHECK(strcmp(sidestep_status_string(SIDESTEP_INVALID_LIMITS), "invalid_limits") == 0);
  CHECK(strcmp(sidestep_status_string(SIDESTEP_NOT_PLANNED), "not_planned") == 0);
  CHECK(strcmp(sidestep_status_string((sidestep_status)SIDESTEP_STATUS_COUNT), "unknown") == 0);
  {
    char expected[32];
    sprintf(expected, "%d.%d.%d", SIDESTEP_VERSION_MAJOR, SIDESTEP_VERSION_MINOR,
            SIDESTEP_VERSION_PATCH);
    CHECK(strcmp(sidestep_version(), expected) == 0);
    CHECK(strcmp(sidestep_version(), SIDESTEP_VERSION_STRING) == 0);
  }
  CHECK(sidestep_planner_size() <= sizeof(sidestep_planner));
  CHECK(sidestep_plannerf_size() <= sizeof(sidestep_plannerf));
  CHECK(sidestep_planner_align() <= SIDESTEP_PLANNER_ALIGN);
}

/* paper_like through the DH table of the melfa_rv1a preset. */
static void check_paper_like(void) {
  sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS];
  sidestep_dh_convention convention;
  sidestep_settings settings;
  sidestep_statistics stats;
  double tool[3], q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS], qdd[SIDESTEP_C_MAX_JOINTS];
  double start = 0, length = 0, duration = 0;
  int count = 0, windows = 0, j;

  CHECK_STATUS(sidestep_preset_table(SIDESTEP_ROBOT_MELFA_RV1A, &convention, rows, &count, tool),
               SIDESTEP_OK);
  CHECK(count == PAPER_LIKE_JOINTS && convention == SIDESTEP_DH_MODIFIED);
  CHECK_STATUS(sidestep_settings_default(&settings), SIDESTEP_OK);
  CHECK(settings.clearance == 0.1 && settings.window == 4.0 && settings.samples == 1501);
  CHECK_STATUS(sidestep_planner_init(&planner), SIDESTEP_OK);
  CHECK_STATUS(sidestep_sample(&planner, 1.0, q, qd, qdd), SIDESTEP_NOT_PLANNED);
  CHECK_STATUS(sidestep_replan(&planner, 1.0), SIDESTEP_NOT_PLANNED);
  CHECK_STATUS(sidestep_configure(&planner, convention, rows, count, tool, &settings), SIDESTEP_OK);
  CHECK_STATUS(sidestep_add_sphere(&planner, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  CHECK_STATUS(sidestep_plan(&planner, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS,
                             paper_like_duration),
               SIDESTEP_OK);
  CHECK_STATUS(sidestep_statistics_get(&planner, &stats), SIDESTEP_OK);
  printf("paper_like through the C API: %d window(s), optimised %.9f m (pre-designed %.9f m), "
         "least clearance %.9f m, certified %.9f m\n",
         stats.windows, stats.optimised_length, stats.predesigned_length, stats.min_clearance,
         stats.certified_clearance);
  CHECK(fabs(stats.optimised_length - paper_like_optimised_length) <= paper_like_length_tolerance);
  CHECK(stats.windows == 1 && stats.min_clearance >= settings.clearance &&
        stats.certified_clearance >= settings.clearance);
  CHECK(stats.predesigned_length < stats.optimised_length);
  CHECK_STATUS(sidestep_window_count(&planner, &windows), SIDESTEP_OK);
  CHECK(windows == 1);
  CHECK_STATUS(sidestep_window(&planner, 0, &start, &length, q), SIDESTEP_OK);
  CHECK(start > 0.0 && start + length < paper_like_duration);
  CHECK_STATUS(sidestep_window(&planner, 1, &start, &length, q), SIDESTEP_INVALID_WINDOW);
  CHECK_STATUS(sidestep_duration(&planner, &duration), SIDESTEP_OK);
  CHECK(duration == paper_like_duration);
  /* The ends are held exactly; in the middle the motion is under way. */
  CHECK_STATUS(sidestep_sample(&planner, 0.0, q, qd, qdd), SIDESTEP_OK);
  for (j = 0; j < PAPER_LIKE_JOINTS; ++j) CHECK(q[j] == paper_like_start[j] && qd[j] == 0.0);
  CHECK_STATUS(sidestep_sample(&planner, paper_like_duration, q, NULL, NULL), SIDESTEP_OK);
  for (j = 0; j < PAPER_LIKE_JOINTS; ++j) CHECK(q[j] == paper_like_goal[j]);
  CHECK_STATUS(sidestep_sample(&planner, 7.5, q, qd, qdd), SIDESTEP_OK);
  for (j = 0; j < PAPER_LIKE_JOINTS; ++j) CHECK(isfinite(q[j]) && isfinite(qd[j]) && isfinite(qdd[j]));
  CHECK(qd[0] != 0.0);

  /* The servo side through the handoff: the published plan, the same samples. */
  {
    double hq[SIDESTEP_C_MAX_JOINTS], t_end = 0;
    CHECK_STATUS(sidestep_handoff_init(&handoff), SIDESTEP_OK);
    CHECK_STATUS(sidestep_handoff_sample(&handoff, 7.5, hq, NULL, NULL, &t_end),
                 SIDESTEP_NOT_PLANNED);
    CHECK_STATUS(sidestep_handoff_publish(&handoff, &planner), SIDESTEP_OK);
    CHECK_STATUS(sidestep_handoff_sample(&handoff, 7.5, hq, NULL, NULL, &t_end), SIDESTEP_OK);
    CHECK(t_end == paper_like_duration);
    for (j = 0; j < PAPER_LIKE_JOINTS; ++j) CHECK(hq[j] == q[j]);
  }

  /* The preset directly gives the same plan, bit for bit. */
  {
    sidestep_statistics again;
    CHECK_STATUS(sidestep_configure_preset(&planner, SIDESTEP_ROBOT_MELFA_RV1A, NULL), SIDESTEP_OK);
    CHECK_STATUS(sidestep_plan(&planner, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS,
                               paper_like_duration),
                 SIDESTEP_OK);
    CHECK_STATUS(sidestep_statistics_get(&planner, &again), SIDESTEP_OK);
    CHECK(again.optimised_length == stats.optimised_length);
  }

  /* Float: the same problem in Planner<float>, within float's reach of the double figure. */
  CHECK_STATUS(sidestep_plannerf_init(&plannerf), SIDESTEP_OK);
  CHECK_STATUS(sidestep_f_configure(&plannerf, convention, rows, count, tool, &settings),
               SIDESTEP_OK);
  CHECK_STATUS(sidestep_f_add_sphere(&plannerf, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  CHECK_STATUS(sidestep_f_plan(&plannerf, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS,
                               paper_like_duration),
               SIDESTEP_OK);
  CHECK_STATUS(sidestep_f_statistics_get(&plannerf, &stats), SIDESTEP_OK);
  printf("paper_like through the C API in float: optimised %.6f m\n", stats.optimised_length);
  CHECK(fabs(stats.optimised_length - paper_like_optimised_length) <= 1e-3);
}

/* Bad input: each gets its named status, nothing is planned. */
static void check_bad_input(void) {
  static sidestep_planner never_initialised; /* zeroed storage, no sidestep_planner_init */
  sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS];
  sidestep_dh_convention convention;
  sidestep_settings settings;
  double tool[3], q[SIDESTEP_C_MAX_JOINTS];
  const double centre[3] = {0.5, 0.0, 0.5};
  int count = 0;

  CHECK_STATUS(sidestep_preset_table(SIDESTEP_ROBOT_MELFA_RV1A, &convention, rows, &count, tool),
               SIDESTEP_OK);
  CHECK_STATUS(sidestep_settings_default(&settings), SIDESTEP_OK);
  CHECK_STATUS(sidestep_planner_init(&planner), SIDESTEP_OK);

  rows[2].lower = 1.0; /* lower > upper */
  rows[2].upper = -1.0;
  CHECK_STATUS(sidestep_configure(&planner, convention, rows, count, tool, &settings),
               SIDESTEP_INVALID_LIMITS);
  CHECK(strcmp(sidestep_status_string(sidestep_configure(&planner, convention, rows, count, tool,
                                                         &settings)),
               "invalid_limits") == 0);
  CHECK_STATUS(sidestep_preset_table(SIDESTEP_ROBOT_MELFA_RV1A, &convention, rows, &count, tool),
               SIDESTEP_OK);
  rows[0].max_velocity = 0.0; /* a rate limit must be > 0 */
  CHECK_STATUS(sidestep_configure(&planner, convention, rows, count, tool, &settings),
               SIDESTEP_INVALID_LIMITS);
  CHECK_STATUS(sidestep_configure(&planner, convention, rows, 0, tool, &settings),
               SIDESTEP_INVALID_JOINT_COUNT);
  CHECK_STATUS(sidestep_configure(&planner, convention, rows, SIDESTEP_C_MAX_JOINTS + 1, tool,
                                  &settings),
               SIDESTEP_INVALID_JOINT_COUNT);
  CHECK_STATUS(sidestep_configure(&planner, convention, NULL, count, tool, &settings),
               SIDESTEP_INVALID_VALUE);
  settings.ellipsoid_model = SIDESTEP_ELLIPSOID_EXACT;
  CHECK_STATUS(sidestep_configure_preset(&planner, SIDESTEP_ROBOT_MELFA_RV1A, &settings),
               SIDESTEP_OK);
  {
    /* The exact model signs the distance by the inside: a flat ellipsoid has none. */
    const double flat[3] = {0.1, 0.05, 0.0}, rpy[3] = {0.0, 0.0, 0.0};
    CHECK_STATUS(sidestep_add_ellipsoid(&planner, centre, flat, rpy), SIDESTEP_INVALID_OBSTACLE);
  }
  CHECK_STATUS(sidestep_settings_default(&settings), SIDESTEP_OK);
  settings.clearance = -0.1;
  CHECK_STATUS(sidestep_configure_preset(&planner, SIDESTEP_ROBOT_MELFA_RV1A, &settings),
               SIDESTEP_INVALID_VALUE);
  CHECK_STATUS(sidestep_configure_preset(&planner, SIDESTEP_ROBOT_MELFA_RV1A, NULL), SIDESTEP_OK);
  CHECK_STATUS(sidestep_add_sphere(&planner, centre, -0.1), SIDESTEP_INVALID_OBSTACLE);
  CHECK_STATUS(sidestep_plan(&planner, paper_like_start, paper_like_goal, 5, 15.0),
               SIDESTEP_INVALID_JOINT_COUNT);
  CHECK_STATUS(sidestep_plan(&planner, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 0.0),
               SIDESTEP_INVALID_DURATION);
  CHECK_STATUS(sidestep_sample(&planner, 1.0, q, NULL, NULL), SIDESTEP_NOT_PLANNED);
  {
    double outside[PAPER_LIKE_JOINTS];
    memcpy(outside, paper_like_start, sizeof outside);
    outside[0] = 3.0; /* beyond 150 degrees */
    CHECK_STATUS(sidestep_plan(&planner, outside, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
                 SIDESTEP_START_OUTSIDE_LIMITS);
  }
  CHECK_STATUS(sidestep_configure_preset(&never_initialised, SIDESTEP_ROBOT_MELFA_RV1A, NULL),
               SIDESTEP_INVALID_VALUE);
  CHECK_STATUS(sidestep_planner_init(NULL), SIDESTEP_INVALID_VALUE);
  CHECK_STATUS(sidestep_configure_preset(&planner, (sidestep_robot_preset)99, NULL),
               SIDESTEP_INVALID_VALUE);
}

/* paper_like with drive limits of 0.5 rad/s and 0.2 rad/s^2 on every joint and no duration
 * (host_sim/scenarios/duration_chosen.json): the planner chooses T = 18.158 s. */
static void check_duration_from_limits(void) {
  sidestep_dh_convention convention;
  sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS];
  int count = 0, j;
  double tool[3], duration = 0.0;
  sidestep_settings settings;
  CHECK_STATUS(sidestep_settings_default(&settings), SIDESTEP_OK);
  CHECK_STATUS(sidestep_preset_table(SIDESTEP_ROBOT_MELFA_RV1A, &convention, rows, &count, tool),
               SIDESTEP_OK);
  CHECK_STATUS(sidestep_configure(&planner, convention, rows, count, tool, &settings), SIDESTEP_OK);
  CHECK_STATUS(sidestep_plan_within_limits(&planner, paper_like_start, paper_like_goal, count),
               SIDESTEP_INVALID_DURATION); /* no rate limit: nothing bounds T */
  for (j = 0; j < count; ++j) {
    rows[j].max_velocity = 0.5;
    rows[j].max_acceleration = 0.2;
  }
  CHECK_STATUS(sidestep_configure(&planner, convention, rows, count, tool, &settings), SIDESTEP_OK);
  CHECK_STATUS(sidestep_clear_obstacles(&planner), SIDESTEP_OK); /* configure keeps them */
  CHECK_STATUS(sidestep_add_sphere(&planner, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  CHECK_STATUS(sidestep_plan_within_limits(&planner, paper_like_start, paper_like_goal, count),
               SIDESTEP_OK);
  CHECK_STATUS(sidestep_duration(&planner, &duration), SIDESTEP_OK);
  CHECK(fabs(duration - 18.158) < 1e-3);
  printf("duration from the limits through the C API: T = %.4f s\n", duration);
}

int main(void) {
  check_names();
  check_paper_like();
  check_bad_input();
  check_duration_from_limits();
  if (failures != 0) {
    printf("test_c_api: %d check(s) failed\n", failures);
    return 1;
  }
  printf("test_c_api: every check passed\n");
  return 0;
}
