// The C API (include/sidestep.h) over sidestep::Planner<double> and Planner<float> at the
// default capacities. No heap: each planner is constructed with placement new in the caller's
// sidestep_planner / sidestep_plannerf. Compiled like the library: no exceptions, no RTTI.
#include "sidestep.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <type_traits>

#include "sidestep/sidestep.hpp"
#include "sidestep/version.hpp"

namespace {

using sidestep::Status;

// ---- the enums mirror the library's, value for value ------------------------------------
#define SIDESTEP_C_SAME(c, cpp) \
  static_assert(static_cast<int>(c) == static_cast<int>(cpp), #c " differs from " #cpp)
SIDESTEP_C_SAME(SIDESTEP_OK, Status::ok);
SIDESTEP_C_SAME(SIDESTEP_INVALID_JOINT_COUNT, Status::invalid_joint_count);
SIDESTEP_C_SAME(SIDESTEP_INVALID_DURATION, Status::invalid_duration);
SIDESTEP_C_SAME(SIDESTEP_INVALID_WINDOW, Status::invalid_window);
SIDESTEP_C_SAME(SIDESTEP_INVALID_VALUE, Status::invalid_value);
SIDESTEP_C_SAME(SIDESTEP_INVALID_OBSTACLE, Status::invalid_obstacle);
SIDESTEP_C_SAME(SIDESTEP_INVALID_LIMITS, Status::invalid_limits);
SIDESTEP_C_SAME(SIDESTEP_START_OUTSIDE_LIMITS, Status::start_outside_limits);
SIDESTEP_C_SAME(SIDESTEP_GOAL_OUTSIDE_LIMITS, Status::goal_outside_limits);
SIDESTEP_C_SAME(SIDESTEP_DURATION_TOO_SHORT, Status::duration_too_short);
SIDESTEP_C_SAME(SIDESTEP_UNREACHABLE, Status::unreachable);
SIDESTEP_C_SAME(SIDESTEP_CAPACITY_EXCEEDED, Status::capacity_exceeded);
SIDESTEP_C_SAME(SIDESTEP_UNSUPPORTED, Status::unsupported);
SIDESTEP_C_SAME(SIDESTEP_START_IN_COLLISION, Status::start_in_collision);
SIDESTEP_C_SAME(SIDESTEP_GOAL_IN_COLLISION, Status::goal_in_collision);
SIDESTEP_C_SAME(SIDESTEP_NO_FEASIBLE_SOLUTION, Status::no_feasible_solution);
SIDESTEP_C_SAME(SIDESTEP_LATE_DETECTION, Status::late_detection);
SIDESTEP_C_SAME(SIDESTEP_NOT_PLANNED, Status::not_planned);
SIDESTEP_C_SAME(SIDESTEP_NO_LINK_CAPSULES, Status::no_link_capsules);
// A Status added after the last one has a name: the C enum must get it too.
constexpr bool is_unknown(const char* s) {
  const char* u = "unknown";
  for (; *s != '\0' && *s == *u; ++s, ++u) {
  }
  return *s == '\0' && *u == '\0';
}
static_assert(is_unknown(sidestep::to_string(static_cast<Status>(SIDESTEP_STATUS_COUNT))),
              "a sidestep::Status the C API lacks: add it to sidestep_status in sidestep.h");
static_assert(!is_unknown(sidestep::to_string(static_cast<Status>(SIDESTEP_STATUS_COUNT - 1))),
              "SIDESTEP_STATUS_COUNT");
SIDESTEP_C_SAME(SIDESTEP_DH_MODIFIED, sidestep::DhConvention::modified);
SIDESTEP_C_SAME(SIDESTEP_DH_STANDARD, sidestep::DhConvention::standard);
SIDESTEP_C_SAME(SIDESTEP_AMPLITUDE_RELATIVE, sidestep::Amplitude::relative);
SIDESTEP_C_SAME(SIDESTEP_AMPLITUDE_ABSOLUTE, sidestep::Amplitude::absolute);
SIDESTEP_C_SAME(SIDESTEP_WINDOW_CENTRED, sidestep::WindowPolicy::centred);
SIDESTEP_C_SAME(SIDESTEP_WINDOW_ON_ENTRY, sidestep::WindowPolicy::on_entry);
SIDESTEP_C_SAME(SIDESTEP_ELLIPSOID_BOUNDING_SPHERE, sidestep::EllipsoidModel::bounding_sphere);
SIDESTEP_C_SAME(SIDESTEP_ELLIPSOID_EXACT, sidestep::EllipsoidModel::exact);
SIDESTEP_C_SAME(SIDESTEP_OPTIMISER_NOT_RUN, sidestep::OptimiserStatus::not_run);
SIDESTEP_C_SAME(SIDESTEP_OPTIMISER_CONVERGED, sidestep::OptimiserStatus::converged);
SIDESTEP_C_SAME(SIDESTEP_OPTIMISER_ITERATION_LIMIT, sidestep::OptimiserStatus::iteration_limit);
SIDESTEP_C_SAME(SIDESTEP_OPTIMISER_EVALUATION_LIMIT, sidestep::OptimiserStatus::evaluation_limit);
static_assert(SIDESTEP_C_MAX_JOINTS == sidestep::kMaxJoints, "sidestep.h capacity");
static_assert(SIDESTEP_C_MAX_WINDOWS == sidestep::kMaxWindows, "sidestep.h capacity");
static_assert(SIDESTEP_C_MAX_OBSTACLES == sidestep::kMaxObstacles, "sidestep.h capacity");
#undef SIDESTEP_C_SAME

// What a sidestep_planner holds: the planner and the API's own state.
template <typename Scalar>
struct Impl {
  static constexpr std::uint32_t kMagic = std::is_same_v<Scalar, double> ? 0x5D5E0D0Bu : 0x5D5E0F10u;
  std::uint32_t magic = kMagic;
  bool planned = false;  // the trajectory is a successful plan's: sample/window may read it
  sidestep::Planner<Scalar> planner;
};

// What the caller's storage holds: an object of T with a magic number first, constructed in
// place by the init call (the magic tells an initialised storage from garbage). It must fit the
// storage and need no destructor (C never destroys it).
template <typename T, typename S>
constexpr bool fits_in() {
  constexpr bool small_enough = sizeof(T) <= sizeof(S);
  constexpr bool aligned_enough = alignof(T) <= alignof(S);
  return small_enough && aligned_enough && std::is_trivially_destructible_v<T>;
}
static_assert(fits_in<Impl<double>, sidestep_planner>(),
              "sidestep_planner is too small or too weakly aligned for Planner<double>: raise "
              "SIDESTEP_PLANNER_SIZE / SIDESTEP_PLANNER_ALIGN in sidestep.h");
static_assert(fits_in<Impl<float>, sidestep_plannerf>(),
              "sidestep_plannerf is too small or too weakly aligned for Planner<float>: raise "
              "SIDESTEP_PLANNERF_SIZE / SIDESTEP_PLANNER_ALIGN in sidestep.h");
static_assert(alignof(sidestep_planner) == SIDESTEP_PLANNER_ALIGN, "sidestep_planner alignment");

// What a sidestep_handoff holds: the triple buffer of the planner's trajectory type.
template <typename Scalar>
struct HandoffImpl {
  static constexpr std::uint32_t kMagic = std::is_same_v<Scalar, double> ? 0x5D5E4A0Du : 0x5D5E4A0Fu;
  using Traj = typename sidestep::Planner<Scalar>::TrajectoryType;
  std::uint32_t magic = kMagic;
  sidestep::TrajectoryHandoff<Traj> handoff;
};
static_assert(fits_in<HandoffImpl<double>, sidestep_handoff>(),
              "sidestep_handoff is too small or too weakly aligned: raise SIDESTEP_HANDOFF_SIZE");
static_assert(fits_in<HandoffImpl<float>, sidestep_f_handoff>(),
              "sidestep_f_handoff is too small or too weakly aligned: raise "
              "SIDESTEP_F_HANDOFF_SIZE");

template <typename T, typename S>
sidestep_status construct_in(S* storage) {
  if (storage == nullptr) return SIDESTEP_INVALID_VALUE;
  ::new (static_cast<void*>(storage)) T();
  return SIDESTEP_OK;
}
// The object in storage, or nullptr for null or uninitialised storage.
template <typename T, typename S>
T* object_in(S* storage) {
  if (storage == nullptr) return nullptr;
  T* p = std::launder(reinterpret_cast<T*>(storage));
  return p->magic == T::kMagic ? p : nullptr;
}

sidestep_status to_c(Status s) { return static_cast<sidestep_status>(s); }

// The value of a C enum the caller passed, read as its bytes: a C caller may pass any int, and
// in C++ loading an enum object whose value is outside the enum's range is undefined (UBSan's
// -fsanitize=enum reports it), so every enum argument is checked as an int first.
// (The size of a C enum is the ABI's: int on x86-64, one byte under arm-none-eabi's short enums.)
template <typename E>
int raw(const E& e) {
  using U = std::underlying_type_t<E>;
  U v{};
  static_assert(sizeof v == sizeof e, "an enum and its underlying type");
  std::memcpy(&v, &e, sizeof v);
  return sidestep::convert<int>(v);
}

template <typename Scalar, typename S>
Impl<Scalar>* impl(S* storage) {
  return object_in<Impl<Scalar>>(storage);
}
template <typename Scalar, typename S>
const Impl<Scalar>* impl(const S* storage) {
  return object_in<const Impl<Scalar>>(storage);
}

using Settings = sidestep::PlannerSettings<double>;
using RobotD = sidestep::Robot<double, sidestep::kMaxJoints>;

Settings from_c(const sidestep_settings& c) {
  Settings s;
  s.clearance = c.clearance;
  s.window = c.window;
  s.samples = c.samples;
  s.rho_max = c.rho_max;
  s.amplitude = static_cast<sidestep::Amplitude>(c.amplitude);
  s.window_policy = static_cast<sidestep::WindowPolicy>(c.window_policy);
  s.ellipsoid_model = static_cast<sidestep::EllipsoidModel>(c.ellipsoid_model);
  s.joint_motion_weight = c.joint_motion_weight;
  s.link_collisions = c.link_collisions != 0;
  s.link_clearance = c.link_clearance;
  s.coarse_samples = c.coarse_samples;
  s.max_starts = c.max_starts;
  s.probe_iterations = c.probe_iterations;
  s.probe_samples = c.probe_samples;
  s.finalists = c.finalists;
  s.max_iterations = c.max_iterations;
  s.max_evaluations = c.max_evaluations;
  s.max_repairs = c.max_repairs;
  s.step_tolerance = c.step_tolerance;
  s.objective_tolerance = c.objective_tolerance;
  s.duration_growth_steps = c.duration_growth_steps;
  s.duration_refine_steps = c.duration_refine_steps;
  return s;
}

bool valid_enums(const sidestep_settings& c) {
  const int amplitude = raw(c.amplitude), policy = raw(c.window_policy), model = raw(c.ellipsoid_model);
  return (amplitude == SIDESTEP_AMPLITUDE_RELATIVE || amplitude == SIDESTEP_AMPLITUDE_ABSOLUTE) &&
         (policy == SIDESTEP_WINDOW_CENTRED || policy == SIDESTEP_WINDOW_ON_ENTRY) &&
         (model == SIDESTEP_ELLIPSOID_BOUNDING_SPHERE || model == SIDESTEP_ELLIPSOID_EXACT);
}

Status preset_robot(const sidestep_robot_preset& preset, RobotD& out) {
  switch (raw(preset)) {
    case SIDESTEP_ROBOT_MELFA_RV1A: out = sidestep::melfa_rv1a<double, sidestep::kMaxJoints>(); return Status::ok;
    case SIDESTEP_ROBOT_UR5E: out = sidestep::ur5e<double, sidestep::kMaxJoints>(); return Status::ok;
    case SIDESTEP_ROBOT_PANDA: out = sidestep::panda<double, sidestep::kMaxJoints>(); return Status::ok;
    default: return Status::invalid_value;
  }
}

// The robot is built in double and cast to Scalar, the settings likewise: the float planner
// starts from the numbers host_sim and the firmware give Planner<float>.
template <typename Scalar>
Status configure_with(Impl<Scalar>& p, const RobotD& robot, const sidestep_settings* settings) {
  p.planned = false;
  Settings s;
  if (settings != nullptr) {
    if (!valid_enums(*settings)) return Status::invalid_value;
    s = from_c(*settings);
  }
  sidestep::Robot<Scalar, sidestep::kMaxJoints> r;
  const Status cast = robot.cast_into(r);
  if (cast != Status::ok) return cast;
  return p.planner.configure(r, s.cast<Scalar>());
}

template <typename Scalar, typename S>
sidestep_status init(S* storage) {
  return construct_in<Impl<Scalar>>(storage);
}

template <typename Scalar, typename S>
sidestep_status configure(S* storage, const sidestep_dh_convention& convention,
                          const sidestep_dh_joint* joints, int count, const double* tool,
                          const sidestep_settings* settings) {
  Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr) return SIDESTEP_INVALID_VALUE;
  p->planned = false;
  const int conv = raw(convention);
  if (conv != SIDESTEP_DH_MODIFIED && conv != SIDESTEP_DH_STANDARD) return SIDESTEP_INVALID_VALUE;
  if (count < 1 || count > sidestep::kMaxJoints) return SIDESTEP_INVALID_JOINT_COUNT;
  if (joints == nullptr) return SIDESTEP_INVALID_VALUE;
  sidestep::DhJoint<double> rows[sidestep::kMaxJoints];
  for (int i = 0; i < count; ++i) {
    const sidestep_dh_joint& j = joints[i];
    rows[i] = {j.alpha, j.a, j.d, j.offset, j.lower, j.upper, j.max_velocity, j.max_acceleration,
               j.link_radius};
  }
  const sidestep::Vec3<double> t =
      tool != nullptr ? sidestep::Vec3<double>(tool[0], tool[1], tool[2]) : sidestep::Vec3<double>::Zero();
  RobotD robot;
  const Status st = robot.configure(static_cast<sidestep::DhConvention>(conv), rows, count, t);
  if (st != Status::ok) return to_c(st);
  return to_c(configure_with(*p, robot, settings));
}

template <typename Scalar, typename S>
sidestep_status configure_preset(S* storage, const sidestep_robot_preset& preset,
                                 const sidestep_settings* settings) {
  Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr) return SIDESTEP_INVALID_VALUE;
  p->planned = false;
  RobotD robot;
  const Status st = preset_robot(preset, robot);
  if (st != Status::ok) return to_c(st);
  return to_c(configure_with(*p, robot, settings));
}

sidestep::Vec3<double> vec3(const double* v) { return {v[0], v[1], v[2]}; }

template <typename Scalar, typename S>
sidestep_status add_sphere(S* storage, const double* centre, double radius) {
  Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr || centre == nullptr) return SIDESTEP_INVALID_VALUE;
  return to_c(p->planner.obstacles().add(
      sidestep::Obstacle<double>::sphere(vec3(centre), radius).template cast<Scalar>()));
}

template <typename Scalar, typename S>
sidestep_status add_ellipsoid(S* storage, const double* centre, const double* semi,
                              const double* rpy) {
  Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr || centre == nullptr || semi == nullptr || rpy == nullptr)
    return SIDESTEP_INVALID_VALUE;
  return to_c(p->planner.obstacles().add(
      sidestep::Obstacle<double>::ellipsoid(vec3(centre), vec3(semi), vec3(rpy))
          .template cast<Scalar>()));
}

template <typename Scalar, typename S>
sidestep_status truncate_obstacles(S* storage, int count) {
  Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr) return SIDESTEP_INVALID_VALUE;
  return to_c(p->planner.obstacles().truncate(count));
}

template <typename Scalar, typename S>
sidestep_status obstacle_count(const S* storage, int* count) {
  const Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr || count == nullptr) return SIDESTEP_INVALID_VALUE;
  *count = p->planner.obstacles().size();
  return SIDESTEP_OK;
}

template <typename Scalar, typename S>
sidestep_status plan(S* storage, const double* start, const double* goal, int joints,
                     double duration, bool choose_duration = false) {
  Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr) return SIDESTEP_INVALID_VALUE;
  p->planned = false;
  if (joints < 1 || joints > sidestep::kMaxJoints || joints != p->planner.robot().joints())
    return SIDESTEP_INVALID_JOINT_COUNT;
  if (start == nullptr || goal == nullptr) return SIDESTEP_INVALID_VALUE;
  using Vector = typename sidestep::Planner<Scalar>::Vector;
  Vector q0(joints), q1(joints);
  for (int i = 0; i < joints; ++i) {
    q0[i] = sidestep::convert<Scalar>(start[i]);
    q1[i] = sidestep::convert<Scalar>(goal[i]);
  }
  const Status st = choose_duration ? p->planner.plan(q0, q1)
                                    : p->planner.plan(q0, q1, sidestep::convert<Scalar>(duration));
  p->planned = st == Status::ok;
  return to_c(st);
}

template <typename Scalar, typename S>
sidestep_status replan(S* storage, double earliest) {
  Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr) return SIDESTEP_INVALID_VALUE;
  return to_c(p->planner.replan(sidestep::convert<Scalar>(earliest)));  // keeps planned as is
}

// q, q', q'' of every joint of traj at t, widened to double, into the arrays not null.
template <typename Traj>
void sample_into(const Traj& traj, double t, double* q, double* qd, double* qdd) {
  using Scalar = std::decay_t<decltype(traj.duration())>;
  typename Traj::State s;
  traj.sample(sidestep::convert<Scalar>(t), s);
  for (int i = 0; i < traj.joints(); ++i) {
    if (q != nullptr) q[i] = sidestep::convert<double>(s.q[i]);
    if (qd != nullptr) qd[i] = sidestep::convert<double>(s.qd[i]);
    if (qdd != nullptr) qdd[i] = sidestep::convert<double>(s.qdd[i]);
  }
}

template <typename Scalar, typename S>
sidestep_status sample(const S* storage, double t, double* q, double* qd, double* qdd) {
  const Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr) return SIDESTEP_INVALID_VALUE;
  if (!p->planned) return SIDESTEP_NOT_PLANNED;
  if (!std::isfinite(t)) return SIDESTEP_INVALID_VALUE;
  sample_into(p->planner.trajectory(), t, q, qd, qdd);
  return SIDESTEP_OK;
}

template <typename Scalar, typename H, typename S>
sidestep_status handoff_publish(H* storage, const S* planner) {
  HandoffImpl<Scalar>* h = object_in<HandoffImpl<Scalar>>(storage);
  const Impl<Scalar>* p = impl<Scalar>(planner);
  if (h == nullptr || p == nullptr) return SIDESTEP_INVALID_VALUE;
  if (!p->planned) return SIDESTEP_NOT_PLANNED;  // a refused plan is not a motion
  h->handoff.publish(p->planner.trajectory());
  return SIDESTEP_OK;
}

template <typename Scalar, typename H>
sidestep_status handoff_sample(H* storage, double t, double* q, double* qd, double* qdd,
                               double* duration) {
  HandoffImpl<Scalar>* h = object_in<HandoffImpl<Scalar>>(storage);
  if (h == nullptr) return SIDESTEP_INVALID_VALUE;
  // In sidestep_sample's order: nothing to sample first, then a bad time.
  const typename HandoffImpl<Scalar>::Traj* traj = h->handoff.latest();
  if (traj == nullptr) return SIDESTEP_NOT_PLANNED;
  if (!std::isfinite(t)) return SIDESTEP_INVALID_VALUE;
  sample_into(*traj, t, q, qd, qdd);
  if (duration != nullptr) *duration = sidestep::convert<double>(traj->duration());
  return SIDESTEP_OK;
}

template <typename Scalar, typename S>
sidestep_status statistics(const S* storage, sidestep_statistics* out) {
  const Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr || out == nullptr) return SIDESTEP_INVALID_VALUE;
  const sidestep::PlanStatistics<Scalar>& s = p->planner.statistics();
  out->optimiser = static_cast<sidestep_optimiser_status>(s.optimiser);
  out->windows = s.windows;
  out->iterations = s.iterations;
  out->evaluations = s.evaluations;
  out->verifications = s.verifications;
  out->starts = s.starts;
  out->feasible_starts = s.feasible_starts;
  out->merged_descents = s.merged_descents;
  out->predesigned_length = sidestep::convert<double>(s.predesigned_length);
  out->optimised_length = sidestep::convert<double>(s.optimised_length);
  out->predesigned_min_clearance = sidestep::convert<double>(s.predesigned_min_clearance);
  out->min_clearance = sidestep::convert<double>(s.min_clearance);
  out->certified_clearance = sidestep::convert<double>(s.certified_clearance);
  out->certificate_retries = s.certificate_retries;
  return SIDESTEP_OK;
}

template <typename Scalar, typename S>
sidestep_status joint_count(const S* storage, int* joints) {
  const Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr || joints == nullptr) return SIDESTEP_INVALID_VALUE;
  *joints = p->planner.robot().joints();
  return SIDESTEP_OK;
}

template <typename Scalar, typename S>
sidestep_status duration(const S* storage, double* d) {
  const Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr || d == nullptr) return SIDESTEP_INVALID_VALUE;
  if (!p->planned) return SIDESTEP_NOT_PLANNED;
  *d = sidestep::convert<double>(p->planner.trajectory().duration());
  return SIDESTEP_OK;
}

template <typename Scalar, typename S>
sidestep_status window_count(const S* storage, int* windows) {
  const Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr || windows == nullptr) return SIDESTEP_INVALID_VALUE;
  if (!p->planned) return SIDESTEP_NOT_PLANNED;
  *windows = p->planner.trajectory().window_count();
  return SIDESTEP_OK;
}

template <typename Scalar, typename S>
sidestep_status window(const S* storage, int w, double* start, double* dur, double* rho) {
  const Impl<Scalar>* p = impl<Scalar>(storage);
  if (p == nullptr) return SIDESTEP_INVALID_VALUE;
  if (!p->planned) return SIDESTEP_NOT_PLANNED;
  const auto& traj = p->planner.trajectory();
  if (w < 0 || w >= traj.window_count()) return SIDESTEP_INVALID_WINDOW;
  const auto& win = traj.window(w);
  if (start != nullptr) *start = sidestep::convert<double>(win.start);
  if (dur != nullptr) *dur = sidestep::convert<double>(win.duration);
  if (rho != nullptr)
    for (int j = 0; j < traj.joints(); ++j) rho[j] = sidestep::convert<double>(win.rho[j]);
  return SIDESTEP_OK;
}

}  // namespace

extern "C" {

const char* sidestep_status_string(sidestep_status status) {
  const int v = raw(status);
  if (v < 0 || v >= SIDESTEP_STATUS_COUNT) return "unknown";
  return sidestep::to_string(static_cast<Status>(v));
}

const char* sidestep_version(void) { return SIDESTEP_VERSION_STRING; }
size_t sidestep_planner_size(void) { return sizeof(Impl<double>); }
size_t sidestep_plannerf_size(void) { return sizeof(Impl<float>); }
size_t sidestep_planner_align(void) { return alignof(Impl<double>); }

sidestep_status sidestep_dh_joint_default(sidestep_dh_joint* joint) {
  if (joint == nullptr) return SIDESTEP_INVALID_VALUE;
  const sidestep::DhJoint<double> d;
  *joint = {d.alpha, d.a, d.d, d.offset, d.lower, d.upper, d.max_velocity, d.max_acceleration,
            d.link_radius};
  return SIDESTEP_OK;
}

sidestep_status sidestep_preset_table(sidestep_robot_preset preset,
                                      sidestep_dh_convention* convention,
                                      sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS], int* count,
                                      double tool[3]) {
  if (convention == nullptr || rows == nullptr || count == nullptr || tool == nullptr)
    return SIDESTEP_INVALID_VALUE;
  RobotD robot;
  const Status st = preset_robot(preset, robot);
  if (st != Status::ok) return to_c(st);
  *convention = static_cast<sidestep_dh_convention>(robot.convention());
  *count = robot.joints();
  for (int i = 0; i < robot.joints(); ++i) {
    const sidestep::DhJoint<double>& j = robot.joint(i);
    rows[i] = {j.alpha, j.a, j.d, j.offset, j.lower, j.upper, j.max_velocity, j.max_acceleration,
               j.link_radius};
  }
  for (int k = 0; k < 3; ++k) tool[k] = robot.tool()[k];
  return SIDESTEP_OK;
}

sidestep_status sidestep_settings_default(sidestep_settings* c) {
  if (c == nullptr) return SIDESTEP_INVALID_VALUE;
  const Settings s;
  c->clearance = s.clearance;
  c->window = s.window;
  c->samples = s.samples;
  c->rho_max = s.rho_max;
  c->amplitude = static_cast<sidestep_amplitude>(s.amplitude);
  c->window_policy = static_cast<sidestep_window_policy>(s.window_policy);
  c->ellipsoid_model = static_cast<sidestep_ellipsoid_model>(s.ellipsoid_model);
  c->joint_motion_weight = s.joint_motion_weight;
  c->link_collisions = s.link_collisions ? 1 : 0;
  c->link_clearance = s.link_clearance;
  c->coarse_samples = s.coarse_samples;
  c->max_starts = s.max_starts;
  c->probe_iterations = s.probe_iterations;
  c->probe_samples = s.probe_samples;
  c->finalists = s.finalists;
  c->max_iterations = s.max_iterations;
  c->max_evaluations = s.max_evaluations;
  c->max_repairs = s.max_repairs;
  c->step_tolerance = s.step_tolerance;
  c->objective_tolerance = s.objective_tolerance;
  c->duration_growth_steps = s.duration_growth_steps;
  c->duration_refine_steps = s.duration_refine_steps;
  return SIDESTEP_OK;
}

// One entry point per call and scalar: the C names over the templates above. (P is pasted into
// names; S, H and T are types, the planner's storage, its handoff's and the scalar: none can be
// parenthesised, hence the NOLINT.)
// NOLINTBEGIN(bugprone-macro-parentheses)
#define SIDESTEP_C_API(P, S, H, T)                                                               \
  sidestep_status P##configure(S* p, sidestep_dh_convention c, const sidestep_dh_joint* j,      \
                               int n, const double* tool, const sidestep_settings* s) {         \
    return configure<T>(p, c, j, n, tool, s);                                                    \
  }                                                                                              \
  sidestep_status P##configure_preset(S* p, sidestep_robot_preset r,                             \
                                      const sidestep_settings* s) {                              \
    return configure_preset<T>(p, r, s);                                                         \
  }                                                                                              \
  sidestep_status P##add_sphere(S* p, const double centre[3], double radius) {                   \
    return add_sphere<T>(p, centre, radius);                                                     \
  }                                                                                              \
  sidestep_status P##add_ellipsoid(S* p, const double centre[3], const double semi[3],           \
                                   const double rpy[3]) {                                        \
    return add_ellipsoid<T>(p, centre, semi, rpy);                                               \
  }                                                                                              \
  sidestep_status P##clear_obstacles(S* p) { return truncate_obstacles<T>(p, 0); }               \
  sidestep_status P##truncate_obstacles(S* p, int n) { return truncate_obstacles<T>(p, n); }     \
  sidestep_status P##obstacle_count(const S* p, int* n) { return obstacle_count<T>(p, n); }      \
  sidestep_status P##plan(S* p, const double* q0, const double* q1, int n, double d) {           \
    return plan<T>(p, q0, q1, n, d);                                                             \
  }                                                                                              \
  sidestep_status P##plan_within_limits(S* p, const double* q0, const double* q1, int n) {       \
    return plan<T>(p, q0, q1, n, 0.0, true);                                                     \
  }                                                                                              \
  sidestep_status P##replan(S* p, double earliest) { return replan<T>(p, earliest); }            \
  sidestep_status P##sample(const S* p, double t, double* q, double* qd, double* qdd) {          \
    return sample<T>(p, t, q, qd, qdd);                                                          \
  }                                                                                              \
  sidestep_status P##statistics_get(const S* p, sidestep_statistics* s) {                        \
    return statistics<T>(p, s);                                                                  \
  }                                                                                              \
  sidestep_status P##joint_count(const S* p, int* n) { return joint_count<T>(p, n); }            \
  sidestep_status P##duration(const S* p, double* d) { return duration<T>(p, d); }               \
  sidestep_status P##window_count(const S* p, int* n) { return window_count<T>(p, n); }          \
  sidestep_status P##window(const S* p, int w, double* start, double* d, double* rho) {          \
    return window<T>(p, w, start, d, rho);                                                       \
  }                                                                                              \
  sidestep_status P##handoff_init(H* h) { return construct_in<HandoffImpl<T>>(h); }              \
  sidestep_status P##handoff_publish(H* h, const S* p) { return handoff_publish<T>(h, p); }      \
  sidestep_status P##handoff_sample(H* h, double t, double* q, double* qd, double* qdd,          \
                                    double* duration) {                                          \
    return handoff_sample<T>(h, t, q, qd, qdd, duration);                                        \
  }

sidestep_status sidestep_planner_init(sidestep_planner* p) { return init<double>(p); }
sidestep_status sidestep_plannerf_init(sidestep_plannerf* p) { return init<float>(p); }
SIDESTEP_C_API(sidestep_, sidestep_planner, sidestep_handoff, double)
SIDESTEP_C_API(sidestep_f_, sidestep_plannerf, sidestep_f_handoff, float)
#undef SIDESTEP_C_API
// NOLINTEND(bugprone-macro-parentheses)

}  // extern "C"
