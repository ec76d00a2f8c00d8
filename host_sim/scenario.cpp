// Strict scenario loader. Every problem is reported as one line, "<file>: <key path>: <problem>",
// and the first problem found ends the load.
#include "scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace host_sim {

using nlohmann::json;

const std::vector<std::string>& robot_preset_names() {
  static const std::vector<std::string> names = {"melfa_rv1a", "melfa_rv1a_as_printed", "ur5e",
                                                 "panda"};
  return names;
}

const std::vector<std::string>& expect_status_names() {
  static const std::vector<std::string> names = {
      "ok", "late_detection", "start_in_collision", "goal_in_collision", "no_feasible_solution",
      "duration_too_short", "unreachable"};
  return names;
}


namespace {

// Thrown inside the loader only; turned into LoadResult::error at the boundary.
class LoadError : public std::runtime_error {
 public:
  LoadError(std::string path, const std::string& problem)
      : std::runtime_error(problem), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw LoadError(path, problem);
}

std::string member(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

std::string element(const std::string& base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

// Shortest text that reads back as the same double.
std::string num(double v) { return json(v).dump(); }

std::string json_quoted(const std::string& s) { return json(s).dump(); }

std::string kind(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    case json::value_t::binary: return "binary data";
    case json::value_t::discarded: return "nothing";
  }
  return "something else";
}

[[noreturn]] void wrong_type(const std::string& path, const char* expected, const json& got) {
  fail(path, std::string("expected ") + expected + ", got " + kind(got));
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

using Keys = std::initializer_list<const char*>;

// Rejects every key of obj not in allowed, suggesting the nearest allowed one.
void check_keys(const json& obj, const std::string& path, Keys allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& key = it.key();
    bool known = false;
    std::string best;
    std::size_t best_distance = 3;  // suggest only close matches
    for (const char* a : allowed) {
      if (key == a) {
        known = true;
        break;
      }
      const std::size_t d = edit_distance(key, a);
      if (d < best_distance) {
        best_distance = d;
        best = a;
      }
    }
    if (known) continue;
    std::string problem = "unknown key";
    if (!best.empty()) problem += " (did you mean " + json_quoted(best) + "?)";
    fail(member(path, key), problem);
  }
}

const json& object_at(const json& j, const std::string& path) {
  if (!j.is_object()) wrong_type(path, "an object", j);
  return j;
}

const json* optional_member(const json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& required_member(const json& obj, const std::string& path, const char* key) {
  const json* j = optional_member(obj, key);
  if (j == nullptr) fail(member(path, key), "missing required key");
  return *j;
}

double number(const json& j, const std::string& path) {
  if (!j.is_number()) wrong_type(path, "a number", j);
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "not a finite number");
  return v;
}

enum class Bound { any, non_negative, positive };

double bounded(const json& j, const std::string& path, Bound bound) {
  const double v = number(j, path);
  if (bound == Bound::non_negative && v < 0.0) fail(path, "must be >= 0, got " + num(v));
  if (bound == Bound::positive && !(v > 0.0)) fail(path, "must be > 0, got " + num(v));
  return v;
}

// Integer-valued numbers only (1501 or 1501.0), within [lo, hi].
long long integer(const json& j, const std::string& path, long long lo, long long hi) {
  if (!j.is_number()) wrong_type(path, "an integer", j);
  if (j.is_number_unsigned()) {
    const auto u = j.get<unsigned long long>();
    if (u > static_cast<unsigned long long>(hi))
      fail(path, "must be <= " + std::to_string(hi) + ", got " + std::to_string(u));
    const auto v = static_cast<long long>(u);
    if (v < lo) fail(path, "must be >= " + std::to_string(lo) + ", got " + std::to_string(v));
    return v;
  }
  long long v = 0;
  if (j.is_number_integer()) {
    v = j.get<long long>();
  } else {
    const double d = j.get<double>();
    if (!std::isfinite(d)) fail(path, "not a finite number");
    if (d != std::floor(d)) fail(path, "expected an integer, got " + num(d));
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     num(d));
    v = static_cast<long long>(d);
  }
  if (v < lo) fail(path, "must be >= " + std::to_string(lo) + ", got " + std::to_string(v));
  if (v > hi) fail(path, "must be <= " + std::to_string(hi) + ", got " + std::to_string(v));
  return v;
}

std::string string_at(const json& j, const std::string& path) {
  if (!j.is_string()) wrong_type(path, "a string", j);
  return j.get<std::string>();
}

bool boolean(const json& j, const std::string& path) {
  if (!j.is_boolean()) wrong_type(path, "true or false", j);
  return j.get<bool>();
}

// One of the listed strings; returns its index.
std::size_t choice(const json& j, const std::string& path, const std::vector<std::string>& names) {
  const std::string s = string_at(j, path);
  const auto it = std::find(names.begin(), names.end(), s);
  if (it == names.end())
    fail(path, "unknown value " + json_quoted(s) + " (expected one of: " + join(names) + ")");
  return static_cast<std::size_t>(it - names.begin());
}

// An array of exactly `count` finite numbers (count < 0: any length), each checked by bound.
std::vector<double> numbers(const json& j, const std::string& path, long long count,
                            Bound bound = Bound::any) {
  if (!j.is_array()) wrong_type(path, "an array of numbers", j);
  if (count >= 0 && j.size() != static_cast<std::size_t>(count))
    fail(path, "expected " + std::to_string(count) + " numbers, got " + std::to_string(j.size()));
  std::vector<double> out;
  out.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(bounded(j[i], element(path, i), bound));
  return out;
}

Vec3d vec3(const json& j, const std::string& path, Bound bound = Bound::any) {
  const std::vector<double> v = numbers(j, path, 3, bound);
  return Vec3d(v[0], v[1], v[2]);
}

// --- robot ---------------------------------------------------------------------------------

RobotD preset_robot(std::size_t index) {
  switch (index) {
    case 0: return sidestep::melfa_rv1a<double, kMaxJoints>();
    case 1: return sidestep::melfa_rv1a_as_printed<double, kMaxJoints>();
    case 2: return sidestep::ur5e<double, kMaxJoints>();
    default: return sidestep::panda<double, kMaxJoints>();
  }
}

RobotSpec parse_robot(const json& j) {
  const std::string path = "robot";
  RobotSpec spec;
  if (j.is_string()) {
    const std::vector<std::string>& presets = robot_preset_names();
    const std::string name = j.get<std::string>();
    const auto it = std::find(presets.begin(), presets.end(), name);
    if (it == presets.end())
      fail(path, "unknown robot preset " + json_quoted(name) + " (known: " + join(presets) + ")");
    const auto index = static_cast<std::size_t>(it - presets.begin());
    spec.preset = presets[index];
    spec.name = spec.preset;
    spec.robot = preset_robot(index);
    return spec;
  }
  if (!j.is_object()) wrong_type(path, "a preset name or an object", j);
  check_keys(j, path, {"name", "convention", "tool", "joints"});
  spec.name = string_at(required_member(j, path, "name"), member(path, "name"));
  if (spec.name.empty()) fail(member(path, "name"), "must not be empty");
  const std::vector<std::string> conventions = {"modified", "standard"};
  const sidestep::DhConvention convention =
      choice(required_member(j, path, "convention"), member(path, "convention"), conventions) == 0
          ? sidestep::DhConvention::modified
          : sidestep::DhConvention::standard;
  Vec3d tool = Vec3d::Zero();
  if (const json* t = optional_member(j, "tool")) tool = vec3(*t, member(path, "tool"));

  const std::string jpath = member(path, "joints");
  const json& joints = required_member(j, path, "joints");
  if (!joints.is_array()) wrong_type(jpath, "an array of joints", joints);
  if (joints.empty()) fail(jpath, "needs at least one joint");
  if (joints.size() > static_cast<std::size_t>(kMaxJoints))
    fail(jpath, "has " + std::to_string(joints.size()) + " joints; this build holds at most " +
                    std::to_string(kMaxJoints));

  std::vector<sidestep::DhJoint<double>> table(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string p = element(jpath, i);
    const json& jt = object_at(joints[i], p);
    check_keys(jt, p,
               {"alpha", "a", "d", "offset", "lower", "upper", "max_velocity",
                "max_acceleration", "radius"});
    sidestep::DhJoint<double>& dh = table[i];
    dh.alpha = number(required_member(jt, p, "alpha"), member(p, "alpha"));
    dh.a = number(required_member(jt, p, "a"), member(p, "a"));
    dh.d = number(required_member(jt, p, "d"), member(p, "d"));
    if (const json* v = optional_member(jt, "offset")) dh.offset = number(*v, member(p, "offset"));
    if (const json* v = optional_member(jt, "lower")) dh.lower = number(*v, member(p, "lower"));
    if (const json* v = optional_member(jt, "upper")) dh.upper = number(*v, member(p, "upper"));
    if (dh.lower > dh.upper)
      fail(member(p, "lower"),
           "lower limit " + num(dh.lower) + " is above upper limit " + num(dh.upper));
    // The link capsule's radius: planned for with avoidance.link_collisions, and reported
    // (the links' least clearance) either way.
    if (const json* v = optional_member(jt, "radius"))
      dh.link_radius = bounded(*v, member(p, "radius"), Bound::non_negative);
    if (const json* v = optional_member(jt, "max_velocity"))
      dh.max_velocity = bounded(*v, member(p, "max_velocity"), Bound::positive);
    if (const json* v = optional_member(jt, "max_acceleration"))
      dh.max_acceleration = bounded(*v, member(p, "max_acceleration"), Bound::positive);
  }
  const sidestep::Status st =
      spec.robot.configure(convention, table.data(), static_cast<int>(table.size()), tool);
  if (st != sidestep::Status::ok) fail(path, std::string("rejected: ") + sidestep::to_string(st));
  return spec;
}

// --- motion --------------------------------------------------------------------------------

JointVec joint_vector(const json& j, const std::string& path, const RobotSpec& robot) {
  const int n = robot.robot.joints();
  if (!j.is_array()) wrong_type(path, "an array of numbers", j);
  if (j.size() != static_cast<std::size_t>(n))
    fail(path, "has " + std::to_string(j.size()) + " entries but the robot has " +
                   std::to_string(n) + " joints");
  JointVec q(n);
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    q[i] = number(j[k], element(path, k));
  }
  for (int i = 0; i < n; ++i) {
    const sidestep::DhJoint<double>& jt = robot.robot.joint(i);
    if (!(q[i] >= jt.lower && q[i] <= jt.upper))
      fail(element(path, static_cast<std::size_t>(i)),
           num(q[i]) + " is outside joint " + std::to_string(i + 1) + "'s limits [" +
               num(jt.lower) + ", " + num(jt.upper) + "]");
  }
  return q;
}

// One end of the motion: joint angles (`which`), or a Cartesian target (`which`_position, with
// an optional _orientation and _seed) solved by the library's inverse kinematics. `fallback`
// seeds it when no _seed is given (the start: zero clamped into the limits; the goal: the
// start's posture).
JointVec motion_end(const json& j, const std::string& path, const std::string& which,
                    const RobotSpec& robot, const JointVec& fallback,
                    std::optional<CartesianEnd>& cartesian, sidestep::Status& resolution) {
  const std::string position_key = which + "_position", orientation_key = which + "_orientation",
                    seed_key = which + "_seed";
  const json* joints = optional_member(j, which.c_str());
  const json* position = optional_member(j, position_key.c_str());
  if (joints != nullptr && position != nullptr)
    fail(member(path, position_key), "give either " + which + " or " + position_key + ", not both");
  if (position == nullptr) {
    for (const std::string& k : {orientation_key, seed_key})
      if (optional_member(j, k.c_str()) != nullptr)
        fail(member(path, k), "needs " + position_key + " (the inverse kinematics' target)");
    return joint_vector(required_member(j, path, which.c_str()), member(path, which), robot);
  }
  CartesianEnd end;
  end.position = vec3(*position, member(path, position_key));
  sidestep::IkTarget<double> target;
  target.position = end.position;
  if (const json* o = optional_member(j, orientation_key.c_str())) {
    if (robot.robot.joints() < 6)
      fail(member(path, orientation_key),
           "needs an arm of six or more joints; this one has " + std::to_string(robot.robot.joints()));
    end.rpy = vec3(*o, member(path, orientation_key));
    target.has_orientation = true;
    target.orientation = sidestep::rotation_from_rpy(*end.rpy);
  }
  const json* seed = optional_member(j, seed_key.c_str());
  end.seed = seed != nullptr ? joint_vector(*seed, member(path, seed_key), robot) : fallback;
  JointVec q;
  end.ik = sidestep::inverse_kinematics(robot.robot, target, end.seed, sidestep::IkSettings<double>{}, q);
  if (end.ik.status != sidestep::Status::ok && resolution == sidestep::Status::ok)
    resolution = end.ik.status;
  cartesian = end;
  return q;
}

Motion parse_motion(const json& j, const RobotSpec& robot) {
  const std::string path = "motion";
  object_at(j, path);
  check_keys(j, path, {"start", "goal", "duration", "start_position", "goal_position",
                       "start_orientation", "goal_orientation", "start_seed", "goal_seed"});
  Motion m;
  const int n = robot.robot.joints();
  JointVec zero = JointVec::Zero(n);
  for (int i = 0; i < n; ++i)
    zero[i] = std::min(std::max(zero[i], robot.robot.joint(i).lower), robot.robot.joint(i).upper);
  m.start = motion_end(j, path, "start", robot, zero, m.start_cartesian, m.resolution);
  m.goal = motion_end(j, path, "goal", robot, m.start, m.goal_cartesian, m.resolution);
  if (const json* d = optional_member(j, "duration")) {
    m.duration = bounded(*d, member(path, "duration"), Bound::positive);
    return m;
  }
  // Left out: the planner chooses T from the limits of the joints that move, each of which
  // must have both (docs/scenario-format.md).
  m.duration_given = false;
  if (m.resolution != sidestep::Status::ok) return m;  // no motion to time: the run says why
  bool moves = false;
  for (int i = 0; i < n; ++i) {
    if (m.goal[i] == m.start[i]) continue;
    moves = true;
    const sidestep::DhJoint<double>& jt = robot.robot.joint(i);
    const char* missing = !std::isfinite(jt.max_velocity)       ? "max_velocity"
                          : !std::isfinite(jt.max_acceleration) ? "max_acceleration"
                                                                : nullptr;
    if (missing != nullptr)
      fail(member(path, "duration"), "required: joint " + std::to_string(i + 1) +
                                         " moves and has no " + missing +
                                         " to choose the duration from");
  }
  if (!moves) fail(member(path, "duration"), "required: no joint moves, so no limit sets it");
  return m;
}

// --- obstacles -----------------------------------------------------------------------------

void parse_obstacles(const json& j, Scenario& s) {
  const std::string path = "obstacles";
  if (!j.is_array()) wrong_type(path, "an array of obstacles", j);
  if (j.size() > static_cast<std::size_t>(kMaxObstacles))
    fail(path, "has " + std::to_string(j.size()) + " obstacles; this build holds at most " +
                   std::to_string(kMaxObstacles));
  const std::vector<std::string> types = {"sphere", "ellipsoid"};
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = element(path, i);
    const json& o = object_at(j[i], p);
    const bool sphere = choice(required_member(o, p, "type"), member(p, "type"), types) == 0;
    if (sphere) {
      check_keys(o, p, {"type", "center", "radius", "detected_at"});
    } else {
      check_keys(o, p, {"type", "center", "semi_axes", "rpy", "detected_at"});
    }
    const Vec3d center = vec3(required_member(o, p, "center"), member(p, "center"));
    ScenarioObstacle obstacle;
    Vec3d rpy = Vec3d::Zero();
    if (sphere) {
      const double r =
          bounded(required_member(o, p, "radius"), member(p, "radius"), Bound::non_negative);
      static_cast<ObstacleD&>(obstacle) = ObstacleD::sphere(center, r);
    } else {
      const Vec3d semi = vec3(required_member(o, p, "semi_axes"), member(p, "semi_axes"),
                              Bound::non_negative);
      if (const json* v = optional_member(o, "rpy")) rpy = vec3(*v, member(p, "rpy"));
      static_cast<ObstacleD&>(obstacle) = ObstacleD::ellipsoid(center, semi, rpy);
    }
    if (const json* v = optional_member(o, "detected_at"))
      obstacle.detected_at = bounded(*v, member(p, "detected_at"), Bound::non_negative);
    s.obstacles.push_back(obstacle);
    s.obstacle_rpy.push_back(rpy);
  }
}

// --- settings ------------------------------------------------------------------------------

Avoidance parse_avoidance(const json& j) {
  const std::string path = "avoidance";
  object_at(j, path);
  check_keys(j, path,
             {"clearance", "window", "samples", "rho_max", "amplitude", "window_policy",
              "ellipsoid_model", "joint_motion_weight", "link_collisions", "link_clearance"});
  Avoidance a;
  auto at = [&](const char* key) { return member(path, key); };
  if (const json* v = optional_member(j, "clearance"))
    a.clearance = bounded(*v, at("clearance"), Bound::non_negative);
  if (const json* v = optional_member(j, "window"))
    a.window = bounded(*v, at("window"), Bound::positive);
  if (const json* v = optional_member(j, "samples"))
    a.samples = static_cast<int>(integer(*v, at("samples"), 2, kMaxSamples));
  if (const json* v = optional_member(j, "rho_max"))
    a.rho_max = bounded(*v, at("rho_max"), Bound::positive);
  if (const json* v = optional_member(j, "amplitude"))
    a.amplitude = choice(*v, at("amplitude"), {"relative", "absolute"}) == 0
                      ? sidestep::Amplitude::relative
                      : sidestep::Amplitude::absolute;
  if (const json* v = optional_member(j, "window_policy"))
    a.window_policy = choice(*v, at("window_policy"), {"centred", "on_entry"}) == 0
                          ? sidestep::WindowPolicy::centred
                          : sidestep::WindowPolicy::on_entry;
  if (const json* v = optional_member(j, "ellipsoid_model"))
    a.ellipsoid_model = choice(*v, at("ellipsoid_model"), {"bounding_sphere", "exact"}) == 0
                            ? sidestep::EllipsoidModel::bounding_sphere
                            : sidestep::EllipsoidModel::exact;
  if (const json* v = optional_member(j, "joint_motion_weight"))
    a.joint_motion_weight = bounded(*v, at("joint_motion_weight"), Bound::non_negative);
  if (const json* v = optional_member(j, "link_collisions"))
    a.link_collisions = boolean(*v, at("link_collisions"));
  if (const json* v = optional_member(j, "link_clearance")) {
    a.link_clearance = bounded(*v, at("link_clearance"), Bound::non_negative);
    // A key that would change nothing is refused, not ignored.
    if (!a.link_collisions)
      fail(at("link_clearance"), "has no effect without avoidance.link_collisions: true");
  }
  return a;
}

Expect parse_expect(const json& j) {
  const std::string path = "expect";
  object_at(j, path);
  check_keys(j, path,
             {"status", "max_path_length", "min_clearance", "windows", "max_reference_gap",
              "max_parity_gap"});
  Expect e;
  auto at = [&](const char* key) { return member(path, key); };
  if (const json* v = optional_member(j, "status"))
    e.status = expect_status_names()[choice(*v, at("status"), expect_status_names())];
  if (const json* v = optional_member(j, "max_path_length"))
    e.max_path_length = bounded(*v, at("max_path_length"), Bound::positive);
  if (const json* v = optional_member(j, "min_clearance"))
    e.min_clearance = number(*v, at("min_clearance"));
  if (const json* v = optional_member(j, "windows"))
    e.windows = static_cast<int>(integer(*v, at("windows"), 0, kMaxWindows));
  if (const json* v = optional_member(j, "max_reference_gap"))
    e.max_reference_gap = number(*v, at("max_reference_gap"));
  if (const json* v = optional_member(j, "max_parity_gap"))
    e.max_parity_gap = number(*v, at("max_parity_gap"));
  return e;
}

// An expectation the run can never meet is refused at load, naming its key, rather than
// failing every run with a reason that points elsewhere.
void check_expect_can_be_checked(const Scenario& s) {
  const Expect& e = s.expect;
  const std::string status = e.status ? *e.status : "ok";
  // Without replay the status is the plan's, and a plan that is not ok leaves no path to
  // measure. A replay's status is the run's (a refused replan makes it late_detection) while
  // its figures are of the executed motion, which an ok first plan gives.
  if (!s.has_detections())
    for (const auto& [key, given] :
         {std::pair<const char*, bool>{"max_path_length", e.max_path_length.has_value()},
          {"min_clearance", e.min_clearance.has_value()},
          {"max_reference_gap", e.max_reference_gap.has_value()},
          {"max_parity_gap", e.max_parity_gap.has_value()}})
      if (given && status != "ok")
        fail(member("expect", key), "expect.status \"" + status +
                                        "\" leaves no optimised path to check it against");
  if (e.min_clearance && s.obstacles.empty())
    fail("expect.min_clearance", "the scenario has no obstacles: there is no clearance to check");
  if (e.max_reference_gap) {
    const json* ref = s.has_reference() ? optional_member(s.reference, "optimised") : nullptr;
    if (ref == nullptr || !ref->is_number() || !(ref->get<double>() > 0.0))
      fail("expect.max_reference_gap",
           "needs reference.optimised, the reference's optimised path length (a number > 0)");
  }
  if (e.max_parity_gap && s.has_detections())
    fail("expect.max_parity_gap",
         "a replay (an obstacle's detected_at > 0) runs no NLopt parity: its executed motion and "
         "the hindsight reference solve different problems");
}

double single_setting(const json& j, const std::string& path, const char* key) {
  object_at(j, path);
  check_keys(j, path, {key});
  const json* v = optional_member(j, key);
  return v == nullptr ? -1.0 : bounded(*v, member(path, key), Bound::positive);
}

Scenario parse_root(const json& root, const std::string& file) {
  if (!root.is_object()) wrong_type("", "an object at the top level", root);
  check_keys(root, "",
             {"name", "description", "robot", "motion", "obstacles", "avoidance", "control",
              "budget", "expect", "reference"});
  Scenario s;
  s.file = file;
  if (const json* v = optional_member(root, "name")) {
    s.name = string_at(*v, "name");
    if (s.name.empty()) fail("name", "must not be empty");
  } else {
    s.name = std::filesystem::path(file).stem().string();
  }
  if (const json* v = optional_member(root, "description")) s.description = string_at(*v, "description");
  s.robot = parse_robot(required_member(root, "", "robot"));
  s.motion = parse_motion(required_member(root, "", "motion"), s.robot);
  if (const json* v = optional_member(root, "obstacles")) parse_obstacles(*v, s);
  if (const json* v = optional_member(root, "avoidance")) s.avoidance = parse_avoidance(*v);
  if (s.avoidance.link_collisions) {
    bool any = false;
    for (int i = 0; i < s.robot.robot.joints(); ++i) any = any || s.robot.robot.has_capsule(i);
    if (!any)
      fail("avoidance.link_collisions",
           "true, but no joint of the robot has a \"radius\" (robot.joints[i].radius: the link "
           "capsules to keep clear; a preset name carries none)");
  }
  // The exact model signs the distance by the ellipsoid's inside: a flat one has none.
  if (s.avoidance.ellipsoid_model == sidestep::EllipsoidModel::exact)
    for (std::size_t i = 0; i < s.obstacles.size(); ++i)
      if (s.obstacles[i].shape == sidestep::ObstacleShape::ellipsoid &&
          !(s.obstacles[i].semi_axes.minCoeff() > 0.0))
        fail(member(element("obstacles", i), "semi_axes"),
             "every semi-axis must be > 0 with avoidance.ellipsoid_model \"exact\"");
  if (const json* v = optional_member(root, "control")) {
    const double r = single_setting(*v, "control", "rate_hz");
    if (r > 0.0) s.rate_hz = r;
  }
  if (const json* v = optional_member(root, "budget")) {
    const double b = single_setting(*v, "budget", "plan_us");
    if (b > 0.0) s.plan_us = b;
  }
  if (const json* v = optional_member(root, "expect")) s.expect = parse_expect(*v);
  if (const json* v = optional_member(root, "reference")) {
    if (!v->is_object()) wrong_type("reference", "an object", *v);
    s.reference = *v;
  }
  check_expect_can_be_checked(s);
  return s;
}

// Follows the parser through the document so that errors the JSON parser raises itself (syntax,
// number overflow such as 1e999) and duplicate keys can be given a key path too.
class PathTracker {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: frames_.push_back(Frame{false, {}, 0, {}}); break;
      case json::parse_event_t::array_start: frames_.push_back(Frame{true, {}, 0, {}}); break;
      case json::parse_event_t::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        // Keys inside "reference" are free-form: no duplicate check there.
        const bool in_reference = frames_.size() >= 2 && frames_.front().key == "reference";
        if (!in_reference && !top.keys.insert(top.key).second) fail(path(), "duplicate key");
        break;
      }
      case json::parse_event_t::value: element_done(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        element_done();
        break;
    }
    return true;
  }

  // Where the parser is: the key or array element being read.
  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.array) {
        out = element(out, f.count);
      } else if (!f.key.empty()) {
        out = member(out, f.key);
      }
    }
    return out;
  }

 private:
  struct Frame {
    bool array;
    std::string key;
    std::size_t count;  // array elements completed
    std::set<std::string> keys;
  };
  void element_done() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
  }
  std::vector<Frame> frames_;
};

// A message is one line: a control character in a key (JSON allows "\n" in one), a file name or
// the parser's text is written as an escape (found by fuzzing the loader).
std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 0xf];
    } else {
      out += ch;
    }
  }
  return out;
}

std::string format_error(const std::string& file, const std::string& path,
                         const std::string& problem) {
  return one_line(path.empty() ? file + ": " + problem : file + ": " + path + ": " + problem);
}

// "[json.exception.parse_error.101] parse error at line 2, column 7: ..." -> "at line 2, ...".
std::string json_problem(const json::exception& e) {
  std::string what = e.what();
  const std::size_t close = what.find("] ");
  if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos)
    what = what.substr(close + 2);
  if (what.rfind("parse error ", 0) == 0) return "invalid JSON " + what.substr(12);
  if (what.rfind("number overflow", 0) == 0) return what + ": not a finite number";
  return what;
}

}  // namespace

LoadResult parse_scenario(const std::string& text, const std::string& file) {
  LoadResult result;
  PathTracker tracker;
  try {
    json root;
    try {
      root = json::parse(text, [&tracker](int depth, json::parse_event_t event, json& parsed) {
        return tracker(depth, event, parsed);
      });
    } catch (const json::exception& e) {
      result.error = format_error(file, tracker.path(), json_problem(e));
      return result;
    }
    result.scenario = parse_root(root, file);
    result.ok = true;
  } catch (const LoadError& e) {
    result.error = format_error(file, e.path(), e.what());
  } catch (const json::exception& e) {  // not expected: every access is checked first
    result.error = format_error(file, "", json_problem(e));
  }
  return result;
}

LoadResult load_scenario(const std::string& path) {
  LoadResult result;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    result.error = path + ": is a directory, not a scenario file";
    return result;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    result.error = path + ": cannot open: " + std::strerror(errno);
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    result.error = path + ": cannot read: " + std::strerror(errno);
    return result;
  }
  return parse_scenario(text.str(), path);
}

sidestep::Status make_obstacle_set(const Scenario& s, ObstacleSetD& out) {
  out.clear();
  sidestep::Status st = out.set_model(s.avoidance.ellipsoid_model);
  if (st != sidestep::Status::ok) return st;
  for (const ObstacleD& o : s.obstacles) {
    st = out.add(o);
    if (st != sidestep::Status::ok) return st;
  }
  return sidestep::Status::ok;
}

sidestep::Status make_trajectory(const Scenario& s, TrajectoryD& out) {
  return out.configure(s.motion.start, s.motion.goal, s.motion.duration, s.avoidance.amplitude);
}

sidestep::PlannerSettings<double> planner_settings(const Scenario& s,
                                                   sidestep::EllipsoidModel model) {
  sidestep::PlannerSettings<double> p(s.avoidance);  // the budget: the library's defaults
  p.ellipsoid_model = model;
  return p;
}

}  // namespace host_sim
