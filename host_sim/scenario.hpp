// Scenario files (docs/scenario-format.md): a strict loader producing a host-side,
// double-precision description of one planning problem.
//
// Host code only: it allocates, throws internally and uses nlohmann::json. The library never
// includes anything from host_sim.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sidestep/sidestep.hpp"

namespace host_sim {

using sidestep::kMaxJoints;
using sidestep::kMaxObstacles;
using sidestep::kMaxWindows;
using RobotD = sidestep::Robot<double, kMaxJoints>;
using JointVec = sidestep::JointVector<double, kMaxJoints>;
using Vec3d = sidestep::Vec3<double>;
using ObstacleD = sidestep::Obstacle<double>;
// An obstacle of a scenario file: the library's geometry plus when a recorded sensor first
// reports it (replay; 0 = known from the start). It converts to the library's type by slicing.
struct ScenarioObstacle : ObstacleD {
  double detected_at = 0.0;  // s
};
using ObstacleSetD = sidestep::ObstacleSet<double, kMaxObstacles>;
using TrajectoryD = sidestep::Trajectory<double, kMaxJoints, kMaxWindows>;

// Upper bound on avoidance.samples accepted by the loader (host memory, not a library limit).
inline constexpr long long kMaxSamples = 1000000;

// Robot preset names accepted for "robot": "...". The spec's two plus the library's published
// UR5e and Panda tables.
const std::vector<std::string>& robot_preset_names();

// Values accepted for expect.status.
const std::vector<std::string>& expect_status_names();

struct RobotSpec {
  std::string name;    // the preset name, or robot.name
  std::string preset;  // empty when the robot was given as an object
  RobotD robot;        // configured: robot.joints() joints
};

// A Cartesian end of the motion (motion.start_position / goal_position): the target the inverse
// kinematics solved, and how it went.
struct CartesianEnd {
  Vec3d position = Vec3d::Zero();  // the tool point in the base frame (m)
  std::optional<Vec3d> rpy;        // the last frame's orientation, when given
  JointVec seed;                   // where the inverse kinematics started
  sidestep::IkResult<double> ik;
};

struct Motion {
  // Joint angles; for a Cartesian end the inverse kinematics' solution (when it is unreachable,
  // the nearest posture it found, and resolution says so).
  JointVec start;
  JointVec goal;
  double duration = 0.0;        // T (s): given, or 0 until the planner chooses it
  bool duration_given = true;   // false: motion.duration was left out
  std::optional<CartesianEnd> start_cartesian, goal_cartesian;
  sidestep::Status resolution = sidestep::Status::ok;  // unreachable: an end has no posture
};


// The avoidance block is the library's problem settings (every key optional; the defaults of
// docs/scenario-format.md are the library's): one home for the fields and their defaults.
using Avoidance = sidestep::ProblemSettings<double>;

// What the run must show (each key optional; absent means "not checked"). See README.md.
struct Expect {
  std::optional<std::string> status;          // the run's status, e.g. "ok"
  std::optional<double> max_path_length;      // m: optimised path length <= this
  std::optional<double> min_clearance;        // m: least clearance of the result >= this
  std::optional<int> windows;                 // exact number of avoidance windows
  std::optional<double> max_reference_gap;    // (optimised - reference.optimised) / ref <= this
  std::optional<double> max_parity_gap;       // (optimised - nlopt) / nlopt <= this
};

struct Scenario {
  std::string file;  // the path it was loaded from
  std::string name;  // "name", or the file's stem when absent
  std::string description;
  RobotSpec robot;
  Motion motion;
  // Obstacles in file order; obstacle_rpy[i] is obstacle i's "rpy" (zero for spheres).
  std::vector<ScenarioObstacle> obstacles;
  std::vector<Vec3d> obstacle_rpy;
  Avoidance avoidance;
  double rate_hz = 1000.0;   // control.rate_hz
  double plan_us = 2000.0;   // budget.plan_us
  Expect expect;
  nlohmann::json reference;  // the free-form "reference" object; null when absent

  int joints() const { return robot.robot.joints(); }
  bool has_reference() const { return reference.is_object(); }
  // True when some obstacle is detected after t = 0: the run is a replay.
  bool has_detections() const {
    for (const ScenarioObstacle& o : obstacles)
      if (o.detected_at > 0.0) return true;
    return false;
  }
};

struct LoadResult {
  bool ok = false;
  Scenario scenario;  // valid only when ok
  std::string error;  // when !ok: one line, "<file>: <key path>: <problem>"

  explicit operator bool() const { return ok; }
};

// Reads and validates the scenario file at path.
LoadResult load_scenario(const std::string& path);

// Same, from text already in memory; `file` names it in messages.
LoadResult parse_scenario(const std::string& text, const std::string& file);

// The scenario's obstacles in a library ObstacleSet with the scenario's ellipsoid model.
// Returns the library's status (unsupported when the model is not implemented in this build).
sidestep::Status make_obstacle_set(const Scenario& s, ObstacleSetD& out);

// The pre-designed trajectory (no windows) with the scenario's amplitude mode.
sidestep::Status make_trajectory(const Scenario& s, TrajectoryD& out);

// The library's planner settings for the scenario's avoidance block (model: the ellipsoid model
// to plan with; the scenario's own unless the caller overrides it).
sidestep::PlannerSettings<double> planner_settings(const Scenario& s,
                                                   sidestep::EllipsoidModel model);
inline sidestep::PlannerSettings<double> planner_settings(const Scenario& s) {
  return planner_settings(s, s.avoidance.ellipsoid_model);
}

}  // namespace host_sim
