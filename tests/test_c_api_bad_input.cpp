// Every category of bad input at the C API (issue #13 item 1), one test each, for the double and
// the float planner: a named status (a value of sidestep_status, never undefined behaviour: the
// sanitizer run covers that), never an ok plan that breaks a constraint, and the planner as good as
// new afterwards (paper_like planned after the refusal is bit for bit a fresh planner's). The C++
// API's side is test_bad_input.cpp, the loader's test_host_sim_loader.cpp.
//
// The float planner takes the same doubles and converts them, so a finite double beyond float's
// range (1e300) arrives as infinity: where that changes the status, the test says so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "c_api/enum_calls.h"
#include "c_api/paper_like_fixture.h"
#include "sidestep.h"
#include "test_support.hpp"

namespace sidestep::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The two planners behind one set of names.
struct DoubleApi {
  using Storage = sidestep_planner;
  static constexpr bool is_float = false;
  static constexpr auto init = &sidestep_planner_init;
  static constexpr auto configure = &sidestep_configure;
  static constexpr auto configure_preset = &sidestep_configure_preset;
  static constexpr auto add_sphere = &sidestep_add_sphere;
  static constexpr auto add_ellipsoid = &sidestep_add_ellipsoid;
  static constexpr auto clear_obstacles = &sidestep_clear_obstacles;
  static constexpr auto truncate_obstacles = &sidestep_truncate_obstacles;
  static constexpr auto obstacle_count = &sidestep_obstacle_count;
  static constexpr auto plan = &sidestep_plan;
  static constexpr auto plan_within_limits = &sidestep_plan_within_limits;
  static constexpr auto replan = &sidestep_replan;
  static constexpr auto sample = &sidestep_sample;
  static constexpr auto statistics = &sidestep_statistics_get;
  static constexpr auto duration = &sidestep_duration;
  static constexpr auto window_count = &sidestep_window_count;
  static constexpr auto window = &sidestep_window;
  static constexpr auto configure_convention = &test_configure_convention;  // from C: any int
  static constexpr auto configure_preset_raw = &test_configure_preset;
};
struct FloatApi {
  using Storage = sidestep_plannerf;
  static constexpr bool is_float = true;
  static constexpr auto init = &sidestep_plannerf_init;
  static constexpr auto configure = &sidestep_f_configure;
  static constexpr auto configure_preset = &sidestep_f_configure_preset;
  static constexpr auto add_sphere = &sidestep_f_add_sphere;
  static constexpr auto add_ellipsoid = &sidestep_f_add_ellipsoid;
  static constexpr auto clear_obstacles = &sidestep_f_clear_obstacles;
  static constexpr auto truncate_obstacles = &sidestep_f_truncate_obstacles;
  static constexpr auto obstacle_count = &sidestep_f_obstacle_count;
  static constexpr auto plan = &sidestep_f_plan;
  static constexpr auto plan_within_limits = &sidestep_f_plan_within_limits;
  static constexpr auto replan = &sidestep_f_replan;
  static constexpr auto sample = &sidestep_f_sample;
  static constexpr auto statistics = &sidestep_f_statistics_get;
  static constexpr auto duration = &sidestep_f_duration;
  static constexpr auto window_count = &sidestep_f_window_count;
  static constexpr auto window = &sidestep_f_window;
  static constexpr auto configure_convention = &test_f_configure_convention;
  static constexpr auto configure_preset_raw = &test_f_configure_preset;
};

// A status is named when it is one of the enum's values (the C API's one-to-one mirror of
// sidestep::Status is checked in test_c_api.cpp).
bool named(sidestep_status s) {
  const int v = static_cast<int>(s);
  return v >= 0 && v < SIDESTEP_STATUS_COUNT;
}

// Puts the int v into a C enum field the way a C caller can: as its bytes (loading an enum
// value outside its range is undefined in C++, so the test never makes one as an enum).
template <typename E>
void poke_enum(E& field, int v) {
  static_assert(sizeof(E) == sizeof(int), "C enums are ints on the host");
  std::memcpy(&field, &v, sizeof v);
}

struct Rows {
  sidestep_dh_convention convention = SIDESTEP_DH_MODIFIED;
  sidestep_dh_joint row[SIDESTEP_C_MAX_JOINTS] = {};
  int count = 0;
  double tool[3] = {};
};
Rows rv1a_rows() {
  Rows r;
  EXPECT_EQ(sidestep_preset_table(SIDESTEP_ROBOT_MELFA_RV1A, &r.convention, r.row, &r.count, r.tool),
            SIDESTEP_OK);
  return r;
}

template <typename Api>
class CApiBadInput : public ::testing::Test {
 protected:
  using Storage = typename Api::Storage;
  void SetUp() override {
    ASSERT_EQ(Api::init(fresh_.get()), SIDESTEP_OK);
    ASSERT_EQ(Api::init(planner_.get()), SIDESTEP_OK);
    ASSERT_EQ(plan_paper_like(fresh_.get()), SIDESTEP_OK);
    ASSERT_EQ(plan_paper_like(planner_.get()), SIDESTEP_OK);
    ASSERT_EQ(sidestep_settings_default(&settings_), SIDESTEP_OK);
  }
  static sidestep_status plan_paper_like(Storage* p) {
    const sidestep_status c = Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr);
    if (c != SIDESTEP_OK) return c;
    if (Api::clear_obstacles(p) != SIDESTEP_OK) return SIDESTEP_INVALID_VALUE;
    if (Api::add_sphere(p, paper_like_centre, paper_like_radius) != SIDESTEP_OK)
      return SIDESTEP_INVALID_VALUE;
    return Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, paper_like_duration);
  }
  // The planner after a refusal: configured again, it plans paper_like bit for bit as a fresh one.
  void expect_reusable() {
    ASSERT_EQ(plan_paper_like(planner_.get()), SIDESTEP_OK);
    sidestep_statistics a{}, b{};
    ASSERT_EQ(Api::statistics(planner_.get(), &a), SIDESTEP_OK);
    ASSERT_EQ(Api::statistics(fresh_.get(), &b), SIDESTEP_OK);
    EXPECT_EQ(a.optimised_length, b.optimised_length);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.certified_clearance, b.certified_clearance);
    int wa = 0, wb = 0;
    ASSERT_EQ(Api::window_count(planner_.get(), &wa), SIDESTEP_OK);
    ASSERT_EQ(Api::window_count(fresh_.get(), &wb), SIDESTEP_OK);
    ASSERT_EQ(wa, wb);
    for (int w = 0; w < wa; ++w) {
      double sa = 0, da = 0, sb = 0, db = 0, ra[SIDESTEP_C_MAX_JOINTS], rb[SIDESTEP_C_MAX_JOINTS];
      ASSERT_EQ(Api::window(planner_.get(), w, &sa, &da, ra), SIDESTEP_OK);
      ASSERT_EQ(Api::window(fresh_.get(), w, &sb, &db, rb), SIDESTEP_OK);
      EXPECT_EQ(sa, sb);
      EXPECT_EQ(da, db);
      for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) EXPECT_EQ(ra[j], rb[j]) << "window " << w;
    }
  }
  // An ok plan keeps a at every sample (tip; links when configured) and every rate is finite:
  // checked with the C++ library's own kinematics on the C API's samples.
  void expect_ok_plan_is_safe(const RobotD& robot, const ArmBodies<double, J>& bodies,
                              const ObstacleSet<double, O>& obstacles, int samples) {
    double T = 0;
    ASSERT_EQ(Api::duration(planner_.get(), &T), SIDESTEP_OK);
    double q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS], qdd[SIDESTEP_C_MAX_JOINTS];
    const double a = settings_.clearance - (Api::is_float ? 1e-5 : 0.0);
    for (int k = 0; k < samples; ++k) {
      ASSERT_EQ(Api::sample(planner_.get(), T * k / (samples - 1), q, qd, qdd), SIDESTEP_OK);
      Vec qv(robot.joints());
      for (int j = 0; j < robot.joints(); ++j) {
        ASSERT_TRUE(std::isfinite(q[j]) && std::isfinite(qd[j]) && std::isfinite(qdd[j]));
        qv[j] = q[j];
      }
      ArmPose<double, J> pose;
      arm_pose(robot, qv, pose);
      EXPECT_GE(arm_clearance(obstacles, bodies, pose).distance, a) << "sample " << k;
    }
  }
  std::unique_ptr<Storage> fresh_ = std::make_unique<Storage>();
  std::unique_ptr<Storage> planner_ = std::make_unique<Storage>();
  sidestep_settings settings_{};
};

using Apis = ::testing::Types<DoubleApi, FloatApi>;
class ApiNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    return T::is_float ? "float" : "double";
  }
};
TYPED_TEST_SUITE(CApiBadInput, Apis, ApiNames);

TYPED_TEST(CApiBadInput, NotFiniteNumbersInTheRobot) {
  using Api = TypeParam;
  for (int field = 0; field < 9; ++field) {
    for (const double bad : {kNaN, kInf, -kInf}) {
      Rows r = rv1a_rows();
      double* f[9] = {&r.row[2].alpha, &r.row[2].a, &r.row[2].d, &r.row[2].offset,
                      &r.row[2].lower, &r.row[2].upper, &r.row[2].max_velocity,
                      &r.row[2].max_acceleration, &r.row[2].link_radius};
      *f[field] = bad;
      const sidestep_status st =
          Api::configure(this->planner_.get(), r.convention, r.row, r.count, r.tool, nullptr);
      // Infinite limits are "no limit" (sidestep_dh_joint_default's); a radius must be finite.
      const bool no_limit = (field == 4 && bad == -kInf) || (field == 5 && bad == kInf) ||
                            ((field == 6 || field == 7) && bad == kInf);
      if (no_limit) {
        EXPECT_EQ(st, SIDESTEP_OK) << field;
      } else {
        EXPECT_TRUE(st == SIDESTEP_INVALID_VALUE || st == SIDESTEP_INVALID_LIMITS)
            << "field " << field << " value " << bad << ": " << sidestep_status_string(st);
      }
    }
  }
  Rows r = rv1a_rows();
  r.tool[1] = kNaN;
  EXPECT_EQ(Api::configure(this->planner_.get(), r.convention, r.row, r.count, r.tool, nullptr),
            SIDESTEP_INVALID_VALUE);
  EXPECT_EQ(Api::configure(this->planner_.get(), r.convention, nullptr, r.count, r.tool, nullptr),
            SIDESTEP_INVALID_VALUE);
  // Enum arguments past their enums, passed from C (c_api/enum_calls.c).
  EXPECT_EQ(Api::configure_convention(this->planner_.get(), 2, r.row, 6), SIDESTEP_INVALID_VALUE);
  EXPECT_EQ(Api::configure_preset_raw(this->planner_.get(), -1), SIDESTEP_INVALID_VALUE);
  EXPECT_EQ(Api::configure_preset_raw(this->planner_.get(), 3), SIDESTEP_INVALID_VALUE);
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, NotFiniteNumbersInTheMotion) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  for (const double bad : {kNaN, kInf, -kInf}) {
    double s[PAPER_LIKE_JOINTS], g[PAPER_LIKE_JOINTS];
    std::memcpy(s, paper_like_start, sizeof s);
    std::memcpy(g, paper_like_goal, sizeof g);
    s[3] = bad;
    EXPECT_EQ(Api::plan(p, s, paper_like_goal, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_INVALID_VALUE);
    g[0] = bad;
    EXPECT_EQ(Api::plan(p, paper_like_start, g, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_INVALID_VALUE);
    EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, bad),
              SIDESTEP_INVALID_DURATION);
  }
  // Beyond float's range: a limit for the double planner, infinity (not finite) for the float one.
  double far[PAPER_LIKE_JOINTS];
  std::memcpy(far, paper_like_start, sizeof far);
  far[1] = 1e300;
  EXPECT_EQ(Api::plan(p, far, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
            Api::is_float ? SIDESTEP_INVALID_VALUE : SIDESTEP_START_OUTSIDE_LIMITS);
  EXPECT_EQ(Api::plan(p, nullptr, paper_like_goal, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_INVALID_VALUE);
  EXPECT_EQ(Api::plan(p, paper_like_start, nullptr, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_INVALID_VALUE);
  // replan: its time must be finite; a refused replan keeps the running trajectory.
  ASSERT_EQ(this->plan_paper_like(p), SIDESTEP_OK);
  for (const double bad : {kNaN, kInf, -kInf}) EXPECT_EQ(Api::replan(p, bad), SIDESTEP_INVALID_VALUE);
  double q[SIDESTEP_C_MAX_JOINTS], q_fresh[SIDESTEP_C_MAX_JOINTS];
  ASSERT_EQ(Api::sample(p, 7.5, q, nullptr, nullptr), SIDESTEP_OK);
  ASSERT_EQ(Api::sample(this->fresh_.get(), 7.5, q_fresh, nullptr, nullptr), SIDESTEP_OK);
  for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) EXPECT_EQ(q[j], q_fresh[j]);
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, NotFiniteNumbersInTheObstacles) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  const double zero[3] = {0, 0, 0}, axes[3] = {0.1, 0.1, 0.1};
  for (const double bad : {kNaN, kInf, -kInf}) {
    const double c[3] = {bad, 0, 0}, ax[3] = {0.1, bad, 0.1}, rpy[3] = {0, 0, bad};
    EXPECT_EQ(Api::add_sphere(p, c, 0.1), SIDESTEP_INVALID_OBSTACLE);
    EXPECT_EQ(Api::add_sphere(p, zero, bad), SIDESTEP_INVALID_OBSTACLE);
    EXPECT_EQ(Api::add_ellipsoid(p, zero, ax, zero), SIDESTEP_INVALID_OBSTACLE);
    EXPECT_EQ(Api::add_ellipsoid(p, zero, axes, rpy), SIDESTEP_INVALID_OBSTACLE);
    EXPECT_EQ(Api::add_ellipsoid(p, c, axes, zero), SIDESTEP_INVALID_OBSTACLE);
  }
  EXPECT_EQ(Api::add_sphere(p, zero, -0.1), SIDESTEP_INVALID_OBSTACLE);
  EXPECT_EQ(Api::add_sphere(p, nullptr, 0.1), SIDESTEP_INVALID_VALUE);
  EXPECT_EQ(Api::add_ellipsoid(p, zero, nullptr, zero), SIDESTEP_INVALID_VALUE);
  EXPECT_EQ(Api::truncate_obstacles(p, -1), SIDESTEP_INVALID_VALUE);
  int count = -1;
  ASSERT_EQ(Api::obstacle_count(p, &count), SIDESTEP_OK);
  EXPECT_EQ(count, 0);  // nothing refused was kept
  EXPECT_EQ(Api::obstacle_count(p, nullptr), SIDESTEP_INVALID_VALUE);
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, SettingsAtAndPastEveryBound) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  const auto configure = [&](const sidestep_settings& s) {
    return Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, &s);
  };
  // The real-valued settings: NaN and negative refused; infinity too where it is a length.
  for (int field = 0; field < 6; ++field) {
    for (const double bad : {kNaN, kInf, -1.0}) {
      sidestep_settings s = this->settings_;
      double* f[6] = {&s.clearance, &s.window, &s.rho_max, &s.joint_motion_weight,
                      &s.step_tolerance, &s.objective_tolerance};
      *f[field] = bad;
      if (bad == kInf && field >= 3) continue;  // an infinite weight or tolerance still runs
      EXPECT_EQ(configure(s), SIDESTEP_INVALID_VALUE) << "field " << field << " value " << bad;
    }
  }
  {
    sidestep_settings s = this->settings_;
    s.link_clearance = kNaN;
    EXPECT_EQ(configure(s), SIDESTEP_INVALID_VALUE);
    s.link_clearance = 0.05;  // without link_collisions it would do nothing
    EXPECT_EQ(configure(s), SIDESTEP_INVALID_VALUE);
  }
  // The integer settings: at their bound accepted, one past it refused.
  struct Bound {
    int sidestep_settings::*field;
    int at, past;
  };
  const Bound bounds[] = {
      {&sidestep_settings::samples, 2, 1},
      {&sidestep_settings::coarse_samples, 3, 2},
      {&sidestep_settings::probe_samples, 3, 2},
      {&sidestep_settings::max_starts, 1, 0},
      {&sidestep_settings::max_starts, 16, 17},
      {&sidestep_settings::probe_iterations, 0, -1},
      {&sidestep_settings::finalists, 0, -1},
      {&sidestep_settings::max_iterations, 0, -1},
      {&sidestep_settings::max_evaluations, 0, -1},
      {&sidestep_settings::max_repairs, 0, -1},
      {&sidestep_settings::duration_growth_steps, 0, -1},
      {&sidestep_settings::duration_refine_steps, 0, -1},
  };
  for (const Bound& b : bounds) {
    sidestep_settings s = this->settings_;
    s.*b.field = b.at;
    EXPECT_EQ(configure(s), SIDESTEP_OK) << "at " << b.at;
    s.*b.field = b.past;
    EXPECT_EQ(configure(s), SIDESTEP_INVALID_VALUE) << "past " << b.past;
  }
  // Zero budgets plan to a named status, never an ok plan that was not checked.
  {
    sidestep_settings s = this->settings_;
    s.max_evaluations = 0;
    ASSERT_EQ(configure(s), SIDESTEP_OK);
    ASSERT_EQ(Api::add_sphere(p, paper_like_centre, paper_like_radius), SIDESTEP_OK);
    EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
              SIDESTEP_NO_FEASIBLE_SOLUTION);
  }
  // The enum settings, one past their last value.
  for (int field = 0; field < 3; ++field) {
    sidestep_settings s = this->settings_;
    if (field == 0) poke_enum(s.amplitude, 2);
    if (field == 1) poke_enum(s.window_policy, 2);
    if (field == 2) poke_enum(s.ellipsoid_model, -1);
    EXPECT_EQ(configure(s), SIDESTEP_INVALID_VALUE) << "enum " << field;
  }
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, DurationAtOrBelowZero) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  for (const double T : {0.0, -1.0, -1e-300, std::numeric_limits<double>::denorm_min()}) {
    const sidestep_status st = Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, T);
    EXPECT_NE(st, SIDESTEP_OK) << T;
    EXPECT_TRUE(named(st)) << T;
  }
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 0.0),
            SIDESTEP_INVALID_DURATION);
  double T = 0;
  EXPECT_EQ(Api::duration(p, &T), SIDESTEP_NOT_PLANNED);  // nothing refused became a plan
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, StartOrGoalOutsideTheJointLimits) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  const Rows r = rv1a_rows();
  ASSERT_EQ(Api::configure(p, r.convention, r.row, r.count, r.tool, nullptr), SIDESTEP_OK);
  double s[PAPER_LIKE_JOINTS], g[PAPER_LIKE_JOINTS];
  std::memcpy(s, paper_like_start, sizeof s);
  std::memcpy(g, paper_like_goal, sizeof g);
  s[1] = r.row[1].upper + 0.01;
  EXPECT_EQ(Api::plan(p, s, paper_like_goal, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_START_OUTSIDE_LIMITS);
  g[4] = r.row[4].lower - 0.01;
  EXPECT_EQ(Api::plan(p, paper_like_start, g, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_GOAL_OUTSIDE_LIMITS);
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, StartOrGoalInsideTheClearanceShellOfTipOrLink) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  const RobotD rv1a = melfa_rv1a<double, J>();
  const fixture::PaperLike pl;  // the same numbers as the C fixture (CApi.CFixtureHolds...)
  const Vec& qs = pl.start;
  const Vec& qg = pl.goal;
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  const Vec3<double> start_tip = tip_position(rv1a, qs), goal_tip = tip_position(rv1a, qg);
  const double near_start[3] = {start_tip.x(), start_tip.y(), start_tip.z() + 0.05};
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, near_start, 0.02), SIDESTEP_OK);
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
            SIDESTEP_START_IN_COLLISION);
  const double at_goal[3] = {goal_tip.x(), goal_tip.y(), goal_tip.z()};
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, at_goal, 0.01), SIDESTEP_OK);
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
            SIDESTEP_GOAL_IN_COLLISION);
  // A link: capsules on every link, a sphere on the forearm's axis at the start only.
  Rows r = rv1a_rows();
  for (int j = 0; j < r.count; ++j) r.row[j].link_radius = 0.03;
  sidestep_settings s = this->settings_;
  s.link_collisions = 1;
  ASSERT_EQ(Api::configure(p, r.convention, r.row, r.count, r.tool, &s), SIDESTEP_OK);
  ArmPose<double, J> pose;
  arm_pose(rv1a, qs, pose);
  const Vec3<double> mid = 0.5 * (pose.point[2] + pose.point[3]);
  const double on_link[3] = {mid.x(), mid.y(), mid.z()};
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, on_link, 0.01), SIDESTEP_OK);
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
            SIDESTEP_START_IN_COLLISION);
  // Link collisions with no capsule at all: named, not ignored.
  r = rv1a_rows();
  EXPECT_EQ(Api::configure(p, r.convention, r.row, r.count, r.tool, &s), SIDESTEP_NO_LINK_CAPSULES);
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, ZeroLengthMotion) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  // Standing still far from the sphere: ok, nothing to avoid, and it stands still.
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_start, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_OK);
  int windows = -1;
  ASSERT_EQ(Api::window_count(p, &windows), SIDESTEP_OK);
  EXPECT_EQ(windows, 0);
  double q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS];
  ASSERT_EQ(Api::sample(p, 7.5, q, qd, nullptr), SIDESTEP_OK);
  for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) {
    EXPECT_EQ(q[j], Api::is_float ? double(float(paper_like_start[j])) : paper_like_start[j]);
    EXPECT_EQ(qd[j], 0.0);
  }
  // A chosen duration for a motion that does not move: nothing bounds T.
  EXPECT_EQ(Api::plan_within_limits(p, paper_like_start, paper_like_start, PAPER_LIKE_JOINTS),
            SIDESTEP_INVALID_DURATION);
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, MoreJointsObstaclesOrWindowsThanTheCapacity) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  Rows r = rv1a_rows();
  sidestep_dh_joint eight[SIDESTEP_C_MAX_JOINTS + 1];
  for (auto& row : eight) ASSERT_EQ(sidestep_dh_joint_default(&row), SIDESTEP_OK);
  EXPECT_EQ(Api::configure(p, r.convention, eight, SIDESTEP_C_MAX_JOINTS + 1, nullptr, nullptr),
            SIDESTEP_INVALID_JOINT_COUNT);
  EXPECT_EQ(Api::configure(p, r.convention, r.row, 0, nullptr, nullptr), SIDESTEP_INVALID_JOINT_COUNT);
  EXPECT_EQ(Api::configure(p, r.convention, r.row, -5, nullptr, nullptr), SIDESTEP_INVALID_JOINT_COUNT);
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  const double seven[SIDESTEP_C_MAX_JOINTS] = {};
  EXPECT_EQ(Api::plan(p, seven, seven, 7, 15.0), SIDESTEP_INVALID_JOINT_COUNT);
  EXPECT_EQ(Api::plan(p, seven, seven, 5, 15.0), SIDESTEP_INVALID_JOINT_COUNT);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  for (int i = 0; i < SIDESTEP_C_MAX_OBSTACLES; ++i) {
    const double c[3] = {5.0 + i, 0, 0};
    ASSERT_EQ(Api::add_sphere(p, c, 0.01), SIDESTEP_OK);
  }
  const double c9[3] = {9, 9, 9};
  EXPECT_EQ(Api::add_sphere(p, c9, 0.01), SIDESTEP_CAPACITY_EXCEEDED);
  int count = 0;
  ASSERT_EQ(Api::obstacle_count(p, &count), SIDESTEP_OK);
  EXPECT_EQ(count, SIDESTEP_C_MAX_OBSTACLES);
  // More hazards than windows: five small spheres along the path, far enough apart not to merge.
  sidestep_settings s = this->settings_;
  s.window = 1.0;
  s.clearance = 0.02;
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, &s), SIDESTEP_OK);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  TrajD pre;
  const fixture::PaperLike pl;  // the same numbers as the C fixture (CApi.CFixtureHolds...)
  const Vec& qs = pl.start;
  const Vec& qg = pl.goal;
  ASSERT_EQ(pre.configure(qs, qg, 15.0), Status::ok);
  const RobotD rv1a = melfa_rv1a<double, J>();
  for (const double t : {4.0, 5.6, 7.2, 8.8, 10.4}) {
    const Vec3<double> x = tip_position(rv1a, pre.position(t)) + Vec3<double>(0, 0, 0.01);
    const double c[3] = {x.x(), x.y(), x.z()};
    ASSERT_EQ(Api::add_sphere(p, c, 0.005), SIDESTEP_OK);
  }
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
            SIDESTEP_CAPACITY_EXCEEDED);
  this->expect_reusable();
  // A window index past the plan's.
  int windows = 0;
  ASSERT_EQ(Api::window_count(p, &windows), SIDESTEP_OK);
  double start = 0, length = 0;
  EXPECT_EQ(Api::window(p, windows, &start, &length, nullptr), SIDESTEP_INVALID_WINDOW);
  EXPECT_EQ(Api::window(p, -1, &start, &length, nullptr), SIDESTEP_INVALID_WINDOW);
}

TYPED_TEST(CApiBadInput, DegenerateRobots) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  // Every length zero: the tool point sits at the base whatever the joints do.
  sidestep_dh_joint flat[6];
  for (auto& row : flat) ASSERT_EQ(sidestep_dh_joint_default(&row), SIDESTEP_OK);
  ASSERT_EQ(Api::configure(p, SIDESTEP_DH_MODIFIED, flat, 6, nullptr, nullptr), SIDESTEP_OK);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  const double away[3] = {0.5, 0, 0}, near[3] = {0.05, 0, 0};
  ASSERT_EQ(Api::add_sphere(p, away, 0.05), SIDESTEP_OK);
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_OK);
  sidestep_statistics st{};
  ASSERT_EQ(Api::statistics(p, &st), SIDESTEP_OK);
  EXPECT_EQ(st.optimised_length, 0.0);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, near, 0.01), SIDESTEP_OK);
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
            SIDESTEP_START_IN_COLLISION);
  // Coincident frames with link capsules: zero-length capsules are points, still checked.
  for (auto& row : flat) row.link_radius = 0.02;
  sidestep_settings s = this->settings_;
  s.link_collisions = 1;
  ASSERT_EQ(Api::configure(p, SIDESTEP_DH_MODIFIED, flat, 6, nullptr, &s), SIDESTEP_OK);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, away, 0.05), SIDESTEP_OK);
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0), SIDESTEP_OK);
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, AnObstacleThatSwallowsTheWorkspace) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, nullptr), SIDESTEP_OK);
  const double origin[3] = {0, 0, 0};
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, origin, 100.0), SIDESTEP_OK);
  EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
            SIDESTEP_START_IN_COLLISION);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  // 1e300 m is a radius for the double planner; for the float one it is infinity, refused.
  const sidestep_status added = Api::add_sphere(p, origin, 1e300);
  if (Api::is_float) {
    EXPECT_EQ(added, SIDESTEP_INVALID_OBSTACLE);
  } else {
    ASSERT_EQ(added, SIDESTEP_OK);
    EXPECT_EQ(Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0),
              SIDESTEP_START_IN_COLLISION);
  }
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, AWindowLongerThanTheMotion) {
  using Api = TypeParam;
  auto* p = this->planner_.get();
  this->settings_.window = 100.0;  // T = 15 s
  ASSERT_EQ(Api::configure_preset(p, SIDESTEP_ROBOT_MELFA_RV1A, &this->settings_), SIDESTEP_OK);
  ASSERT_EQ(Api::clear_obstacles(p), SIDESTEP_OK);
  ASSERT_EQ(Api::add_sphere(p, paper_like_centre, paper_like_radius), SIDESTEP_OK);
  const sidestep_status st =
      Api::plan(p, paper_like_start, paper_like_goal, PAPER_LIKE_JOINTS, 15.0);
  EXPECT_TRUE(st == SIDESTEP_OK || st == SIDESTEP_NO_FEASIBLE_SOLUTION) << sidestep_status_string(st);
  if (st == SIDESTEP_OK) {
    ObstacleSet<double, O> obstacles;
    ASSERT_EQ(obstacles.add(Obstacle<double>::sphere(
                  Vec3<double>(paper_like_centre[0], paper_like_centre[1], paper_like_centre[2]),
                  paper_like_radius)),
              Status::ok);
    ArmBodies<double, J> bodies;
    const RobotD rv1a = melfa_rv1a<double, J>();
    ASSERT_EQ(bodies.configure(rv1a, false, this->settings_.clearance, this->settings_.clearance),
              Status::ok);
    this->expect_ok_plan_is_safe(rv1a, bodies, obstacles, this->settings_.samples);
    int windows = 0;
    ASSERT_EQ(Api::window_count(p, &windows), SIDESTEP_OK);
    for (int w = 0; w < windows; ++w) {
      double start = -1, length = -1;
      ASSERT_EQ(Api::window(p, w, &start, &length, nullptr), SIDESTEP_OK);
      EXPECT_GE(start, 0.0);
      EXPECT_LE(start + length, 15.0 + 1e-5);
    }
  }
  this->expect_reusable();
}

TYPED_TEST(CApiBadInput, SampleTimesOutsideTheMotion) {
  using Api = TypeParam;
  const auto* p = this->fresh_.get();
  double T = 0;
  ASSERT_EQ(Api::duration(p, &T), SIDESTEP_OK);
  double q0[SIDESTEP_C_MAX_JOINTS], q1[SIDESTEP_C_MAX_JOINTS];
  ASSERT_EQ(Api::sample(p, 0.0, q0, nullptr, nullptr), SIDESTEP_OK);
  ASSERT_EQ(Api::sample(p, T, q1, nullptr, nullptr), SIDESTEP_OK);
  for (const double t : {-1e300, -1.0, T + 1e-6, T + 1.0, 1e300}) {
    double q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS], qdd[SIDESTEP_C_MAX_JOINTS];
    ASSERT_EQ(Api::sample(p, t, q, qd, qdd), SIDESTEP_OK) << t;
    for (int j = 0; j < PAPER_LIKE_JOINTS; ++j) {
      EXPECT_EQ(q[j], t < 0 ? q0[j] : q1[j]) << t;
      EXPECT_EQ(qd[j], 0.0) << t;
      EXPECT_EQ(qdd[j], 0.0) << t;
    }
  }
  // A time that is not a number is refused by name; the arrays are left alone.
  for (const double t : {kNaN, kInf, -kInf}) {
    double q[SIDESTEP_C_MAX_JOINTS] = {42, 42, 42, 42, 42, 42, 42};
    EXPECT_EQ(Api::sample(p, t, q, nullptr, nullptr), SIDESTEP_INVALID_VALUE) << t;
    EXPECT_EQ(q[0], 42.0);
  }
  // Before any plan: not planned; a null planner: invalid.
  const auto unplanned = std::make_unique<typename Api::Storage>();
  ASSERT_EQ(Api::init(unplanned.get()), SIDESTEP_OK);
  double q[SIDESTEP_C_MAX_JOINTS];
  EXPECT_EQ(Api::sample(unplanned.get(), 1.0, q, nullptr, nullptr), SIDESTEP_NOT_PLANNED);
  EXPECT_EQ(Api::sample(nullptr, 1.0, q, nullptr, nullptr), SIDESTEP_INVALID_VALUE);
  EXPECT_EQ(Api::replan(unplanned.get(), 1.0), SIDESTEP_NOT_PLANNED);
}

}  // namespace
}  // namespace sidestep::test
