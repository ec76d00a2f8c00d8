/* sidestep.h: the C API of sidestep (C99; usable from C++ too). docs/c-api.md describes it.
 *
 *   static sidestep_planner planner;          (the whole planner: no heap, caller's storage)
 *   static sidestep_handoff handoff;          (what the servo interrupt samples)
 *   sidestep_settings settings;
 *   sidestep_settings_default(&settings);
 *   sidestep_planner_init(&planner);
 *   sidestep_handoff_init(&handoff);
 *   sidestep_configure_preset(&planner, SIDESTEP_ROBOT_MELFA_RV1A, &settings);
 *   sidestep_add_sphere(&planner, centre, radius);
 *   if (sidestep_plan(&planner, start, goal, 6, 15.0) == SIDESTEP_OK)
 *     sidestep_handoff_publish(&handoff, &planner);
 *   sidestep_handoff_sample(&handoff, t, q, qd, qdd, NULL);   (every servo tick)
 *
 * The planner is sidestep::Planner<double> at the library's default capacities
 * (SIDESTEP_C_MAX_JOINTS joints, SIDESTEP_C_MAX_WINDOWS windows, SIDESTEP_C_MAX_OBSTACLES
 * obstacles) living in a sidestep_planner, a statically sized opaque struct: declare one where
 * you want it (static storage, a member, the stack of a thread that has room), call
 * sidestep_planner_init() on it once, and nothing else is ever allocated. It needs no clean-up.
 * The float variant is the same API with the prefix sidestep_plannerf / sidestep_f_ (below).
 *
 * Every call that can fail returns a sidestep_status, the enum of sidestep::Status one to one
 * (same names, same values). A null pointer where an object is required, or a planner that was
 * not initialised by sidestep_planner_init(), gives SIDESTEP_INVALID_VALUE. The queries that
 * cannot fail (sizes, version, status names) return their value.
 */
#ifndef SIDESTEP_H
#define SIDESTEP_H

#include <stddef.h>

#include "sidestep/version.hpp" /* SIDESTEP_VERSION_MAJOR ...: macros only, C-compatible */

#ifdef __cplusplus
extern "C" {
#endif

/* Capacities of the planner behind this API (the library's defaults, sidestep/platform.hpp). */
#define SIDESTEP_C_MAX_JOINTS 7
#define SIDESTEP_C_MAX_WINDOWS 4
#define SIDESTEP_C_MAX_OBSTACLES 8

/* Storage of one planner: at least sizeof(sidestep::Planner<double>) plus the API's own state,
 * aligned for it (the implementation static_asserts both on every target it is compiled for).
 * The float planner is smaller and fits in SIDESTEP_PLANNERF_SIZE. */
#define SIDESTEP_PLANNER_SIZE 16384
#define SIDESTEP_PLANNERF_SIZE 10240
#define SIDESTEP_PLANNER_ALIGN 16

#if defined(__GNUC__) || defined(__clang__)
#  define SIDESTEP_C_ALIGNED __attribute__((aligned(SIDESTEP_PLANNER_ALIGN)))
#else
#  define SIDESTEP_C_ALIGNED
#endif

/* Opaque: only the library reads or writes the bytes. */
typedef struct sidestep_planner {
  union {
    unsigned char bytes[SIDESTEP_PLANNER_SIZE];
    long double align_ld;
    double align_d;
    void* align_p;
  } opaque;
} SIDESTEP_C_ALIGNED sidestep_planner;

typedef struct sidestep_plannerf {
  union {
    unsigned char bytes[SIDESTEP_PLANNERF_SIZE];
    long double align_ld;
    double align_d;
    void* align_p;
  } opaque;
} SIDESTEP_C_ALIGNED sidestep_plannerf;

/* A plan handed to the servo loop (sidestep::TrajectoryHandoff, a lock-free triple buffer): the
 * planning side publishes each ok plan, the servo tick samples the latest published one, and
 * never a trajectory the planner is rewriting. One publisher and one sampler. Caller's storage,
 * like the planner's; sidestep_handoff for sidestep_planner, sidestep_f_handoff for
 * sidestep_plannerf. */
#define SIDESTEP_HANDOFF_SIZE 2560
#define SIDESTEP_F_HANDOFF_SIZE 1536

typedef struct sidestep_handoff {
  union {
    unsigned char bytes[SIDESTEP_HANDOFF_SIZE];
    long double align_ld;
    double align_d;
    void* align_p;
  } opaque;
} SIDESTEP_C_ALIGNED sidestep_handoff;

typedef struct sidestep_f_handoff {
  union {
    unsigned char bytes[SIDESTEP_F_HANDOFF_SIZE];
    long double align_ld;
    double align_d;
    void* align_p;
  } opaque;
} SIDESTEP_C_ALIGNED sidestep_f_handoff;

/* sidestep::Status, one to one (a static_assert in the implementation checks every value). */
typedef enum sidestep_status {
  SIDESTEP_OK = 0,
  /* Bad input, detected before any work is done. */
  SIDESTEP_INVALID_JOINT_COUNT = 1, /* zero joints, more than the capacity, arrays disagree */
  SIDESTEP_INVALID_DURATION = 2,    /* duration not finite or not > 0 */
  SIDESTEP_INVALID_WINDOW = 3,      /* window duration <= 0, or window not inside [0, T] */
  SIDESTEP_INVALID_VALUE = 4,       /* non-finite number, null pointer, uninitialised planner */
  SIDESTEP_INVALID_OBSTACLE = 5,    /* negative radius / semi-axis, non-finite geometry */
  SIDESTEP_INVALID_LIMITS = 6,      /* lower > upper, or a rate limit NaN or <= 0 */
  SIDESTEP_START_OUTSIDE_LIMITS = 7,
  SIDESTEP_GOAL_OUTSIDE_LIMITS = 8,
  SIDESTEP_DURATION_TOO_SHORT = 9,  /* the pre-designed motion breaks a rate limit */
  SIDESTEP_UNREACHABLE = 10,        /* inverse kinematics: no posture within the limits reaches it */
  SIDESTEP_CAPACITY_EXCEEDED = 11,  /* more windows / obstacles than the capacity */
  SIDESTEP_UNSUPPORTED = 12,        /* reserved: no option returns it today */
  /* Planning outcomes. */
  SIDESTEP_START_IN_COLLISION = 13,
  SIDESTEP_GOAL_IN_COLLISION = 14,
  SIDESTEP_NO_FEASIBLE_SOLUTION = 15,
  SIDESTEP_LATE_DETECTION = 16,     /* replanning: a hazard starts before a window may start */
  SIDESTEP_NOT_PLANNED = 17,        /* replan/sample/window without a successful plan */
  SIDESTEP_NO_LINK_CAPSULES = 18    /* link collisions on, but no joint has a link radius */
} sidestep_status;

#define SIDESTEP_STATUS_COUNT 19

/* The status's name as sidestep::to_string spells it ("ok", "invalid_limits", ...); "unknown"
 * for a value outside the enum. Never null. */
const char* sidestep_status_string(sidestep_status status);

/* The library's version, "MAJOR.MINOR.PATCH" (the same as SIDESTEP_VERSION_STRING). */
const char* sidestep_version(void);

/* sizeof and alignment of the C++ planner the storage holds (for a run-time check of the
 * macros above, or for allocating storage some other way). */
size_t sidestep_planner_size(void);
size_t sidestep_plannerf_size(void);
size_t sidestep_planner_align(void);

typedef enum sidestep_dh_convention {
  SIDESTEP_DH_MODIFIED = 0, /* Craig: row i holds alpha_{i-1}, a_{i-1} */
  SIDESTEP_DH_STANDARD = 1  /* classic: row i holds alpha_i, a_i */
} sidestep_dh_convention;

/* One row of a DH table (metres, radians). No limit: lower = -HUGE_VAL, upper = HUGE_VAL,
 * max_velocity = max_acceleration = HUGE_VAL, no capsule: link_radius = -1 (what
 * sidestep_dh_joint_default writes). */
typedef struct sidestep_dh_joint {
  double alpha;
  double a;
  double d;
  double offset;
  double lower;
  double upper;
  double max_velocity;     /* |q'| rad/s */
  double max_acceleration; /* |q''| rad/s^2 */
  double link_radius;      /* m: the capsule of the link after this joint; < 0: none (default) */
} sidestep_dh_joint;

sidestep_status sidestep_dh_joint_default(sidestep_dh_joint* joint);

typedef enum sidestep_robot_preset {
  SIDESTEP_ROBOT_MELFA_RV1A = 0, /* 6 joints, modified DH */
  SIDESTEP_ROBOT_UR5E = 1,       /* 6 joints, standard DH */
  SIDESTEP_ROBOT_PANDA = 2       /* 7 joints, modified DH, tool = flange */
} sidestep_robot_preset;

/* A preset's DH table: rows[0 .. *count) (rows has room for SIDESTEP_C_MAX_JOINTS), its
 * convention and tool point. */
sidestep_status sidestep_preset_table(sidestep_robot_preset preset,
                                      sidestep_dh_convention* convention,
                                      sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS], int* count,
                                      double tool[3]);

typedef enum sidestep_amplitude {
  SIDESTEP_AMPLITUDE_RELATIVE = 0, /* A = D rho (the paper's eq. 10) */
  SIDESTEP_AMPLITUDE_ABSOLUTE = 1  /* A = rho */
} sidestep_amplitude;

typedef enum sidestep_window_policy {
  SIDESTEP_WINDOW_CENTRED = 0,
  SIDESTEP_WINDOW_ON_ENTRY = 1
} sidestep_window_policy;

typedef enum sidestep_ellipsoid_model {
  SIDESTEP_ELLIPSOID_BOUNDING_SPHERE = 0,
  SIDESTEP_ELLIPSOID_EXACT = 1 /* the exact distance to the ellipsoid's surface */
} sidestep_ellipsoid_model;

typedef enum sidestep_optimiser_status {
  SIDESTEP_OPTIMISER_NOT_RUN = 0,
  SIDESTEP_OPTIMISER_CONVERGED = 1,
  SIDESTEP_OPTIMISER_ITERATION_LIMIT = 2,
  SIDESTEP_OPTIMISER_EVALUATION_LIMIT = 3
} sidestep_optimiser_status;

/* sidestep::PlannerSettings: the problem, then the optimiser's budget (docs/algorithm.md). */
typedef struct sidestep_settings {
  double clearance; /* a (m) */
  double window;    /* T_w (s) */
  int samples;      /* N */
  double rho_max;
  sidestep_amplitude amplitude;
  sidestep_window_policy window_policy;
  sidestep_ellipsoid_model ellipsoid_model;
  double joint_motion_weight; /* lambda (m/rad^2) */
  int link_collisions;        /* nonzero: every link capsule keeps link_clearance too */
  double link_clearance;      /* m; < 0: the same as clearance */
  int coarse_samples;
  int max_starts;
  int probe_iterations;
  int probe_samples;
  int finalists;
  int max_iterations;
  int max_evaluations;
  int max_repairs;
  double step_tolerance;
  double objective_tolerance;
  /* sidestep_plan_within_limits's search for a duration: growth steps of a quarter, then
   * halvings of the bracket (PlannerSettings::duration_growth_steps / _refine_steps). */
  int duration_growth_steps;
  int duration_refine_steps;
} sidestep_settings;

/* The library's defaults (a = 0.1 m, T_w = 4 s, N = 1501, ...). */
sidestep_status sidestep_settings_default(sidestep_settings* settings);

/* sidestep::PlanStatistics of the last successful plan or replan (of the last plan() whatever
 * its status). */
typedef struct sidestep_statistics {
  sidestep_optimiser_status optimiser;
  int windows;
  int iterations;
  int evaluations;
  int verifications;
  int starts;
  int feasible_starts;
  double predesigned_length;
  double optimised_length;
  double predesigned_min_clearance;
  double min_clearance;
  double certified_clearance;
  int certificate_retries;
  int merged_descents;
} sidestep_statistics;

/* ---- double planner ---------------------------------------------------------------------- */

/* Constructs the planner in planner's storage (again: a fresh planner). */
sidestep_status sidestep_planner_init(sidestep_planner* planner);

/* The robot from a DH table (tool: the tip in the last frame, null = origin) and the settings
 * (null = the defaults). Keeps the obstacles; forgets the last plan. */
sidestep_status sidestep_configure(sidestep_planner* planner, sidestep_dh_convention convention,
                                   const sidestep_dh_joint* joints, int count, const double* tool,
                                   const sidestep_settings* settings);
sidestep_status sidestep_configure_preset(sidestep_planner* planner, sidestep_robot_preset preset,
                                          const sidestep_settings* settings);

sidestep_status sidestep_add_sphere(sidestep_planner* planner, const double centre[3],
                                    double radius);
/* rpy = (roll, pitch, yaw) in radians: axes rotated by Rz(yaw) Ry(pitch) Rx(roll). */
sidestep_status sidestep_add_ellipsoid(sidestep_planner* planner, const double centre[3],
                                       const double semi_axes[3], const double rpy[3]);
sidestep_status sidestep_clear_obstacles(sidestep_planner* planner);
/* Keeps obstacles [0, count) (e.g. drops those added for a refused replan). */
sidestep_status sidestep_truncate_obstacles(sidestep_planner* planner, int count);
sidestep_status sidestep_obstacle_count(const sidestep_planner* planner, int* count);

/* start and goal hold `joints` values each (the robot's joint count). */
sidestep_status sidestep_plan(sidestep_planner* planner, const double* start, const double* goal,
                              int joints, double duration);
/* No duration: the shortest T whose plan keeps every joint's rate limits (a bounded search from
 * the shortest T of the motion without avoidance; sidestep_duration() reads the T chosen).
 * SIDESTEP_INVALID_DURATION when no joint that moves has a rate limit. */
sidestep_status sidestep_plan_within_limits(sidestep_planner* planner, const double* start,
                                            const double* goal, int joints);
/* Keeps the windows that start before `earliest` and plans new ones for the obstacles as they
 * are now; transactional: a refused replan leaves the running trajectory as it was. */
sidestep_status sidestep_replan(sidestep_planner* planner, double earliest);

/* q, q', q'' of every joint at time t into the caller's arrays (room for the robot's joint
 * count; any of the three may be null). Before 0 the start is held, after T the goal. */
sidestep_status sidestep_sample(const sidestep_planner* planner, double t, double* q, double* qd,
                                double* qdd);

sidestep_status sidestep_statistics_get(const sidestep_planner* planner,
                                        sidestep_statistics* statistics);
sidestep_status sidestep_joint_count(const sidestep_planner* planner, int* joints);
sidestep_status sidestep_duration(const sidestep_planner* planner, double* duration);
sidestep_status sidestep_window_count(const sidestep_planner* planner, int* windows);
/* Window w of the planned trajectory: start (s), duration (s), rho (joint count values; may be
 * null). */
sidestep_status sidestep_window(const sidestep_planner* planner, int w, double* start,
                                double* duration, double* rho);

/* The handoff (see sidestep_handoff above). init: empty (sample returns SIDESTEP_NOT_PLANNED
 * until the first publish). publish (planning side): copies the planner's trajectory, which must
 * be an ok plan's (SIDESTEP_NOT_PLANNED otherwise, and the handoff keeps what it had). sample
 * (servo side): takes the latest published trajectory and writes q, q', q'' at t as
 * sidestep_sample does; *duration (may be null) receives that trajectory's T. */
sidestep_status sidestep_handoff_init(sidestep_handoff* handoff);
sidestep_status sidestep_handoff_publish(sidestep_handoff* handoff,
                                         const sidestep_planner* planner);
sidestep_status sidestep_handoff_sample(sidestep_handoff* handoff, double t, double* q,
                                        double* qd, double* qdd, double* duration);

/* ---- float planner: the same calls on sidestep::Planner<float> (arguments stay double and
 * are converted with a cast, results are widened) ------------------------------------------ */

sidestep_status sidestep_plannerf_init(sidestep_plannerf* planner);
sidestep_status sidestep_f_configure(sidestep_plannerf* planner, sidestep_dh_convention convention,
                                     const sidestep_dh_joint* joints, int count,
                                     const double* tool, const sidestep_settings* settings);
sidestep_status sidestep_f_configure_preset(sidestep_plannerf* planner,
                                            sidestep_robot_preset preset,
                                            const sidestep_settings* settings);
sidestep_status sidestep_f_add_sphere(sidestep_plannerf* planner, const double centre[3],
                                      double radius);
sidestep_status sidestep_f_add_ellipsoid(sidestep_plannerf* planner, const double centre[3],
                                         const double semi_axes[3], const double rpy[3]);
sidestep_status sidestep_f_clear_obstacles(sidestep_plannerf* planner);
sidestep_status sidestep_f_truncate_obstacles(sidestep_plannerf* planner, int count);
sidestep_status sidestep_f_obstacle_count(const sidestep_plannerf* planner, int* count);
sidestep_status sidestep_f_plan(sidestep_plannerf* planner, const double* start,
                                const double* goal, int joints, double duration);
sidestep_status sidestep_f_plan_within_limits(sidestep_plannerf* planner, const double* start,
                                              const double* goal, int joints);
sidestep_status sidestep_f_replan(sidestep_plannerf* planner, double earliest);
sidestep_status sidestep_f_sample(const sidestep_plannerf* planner, double t, double* q,
                                  double* qd, double* qdd);
sidestep_status sidestep_f_statistics_get(const sidestep_plannerf* planner,
                                          sidestep_statistics* statistics);
sidestep_status sidestep_f_joint_count(const sidestep_plannerf* planner, int* joints);
sidestep_status sidestep_f_duration(const sidestep_plannerf* planner, double* duration);
sidestep_status sidestep_f_window_count(const sidestep_plannerf* planner, int* windows);
sidestep_status sidestep_f_window(const sidestep_plannerf* planner, int w, double* start,
                                  double* duration, double* rho);
sidestep_status sidestep_f_handoff_init(sidestep_f_handoff* handoff);
sidestep_status sidestep_f_handoff_publish(sidestep_f_handoff* handoff,
                                           const sidestep_plannerf* planner);
sidestep_status sidestep_f_handoff_sample(sidestep_f_handoff* handoff, double t, double* q,
                                          double* qd, double* qdd, double* duration);

#ifdef __cplusplus
}
#endif

#endif /* SIDESTEP_H */
