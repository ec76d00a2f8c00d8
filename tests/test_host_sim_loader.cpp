// host_sim: the strict scenario loader and the `run` command line.
//
// Suite names start with host_sim so that `ctest -R host_sim` selects them.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenario.hpp"

#include "host_sim_test_support.hpp"
#include "link_only_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using host_sim_test::TempDir;

using host_sim_test::write_file;

using host_sim_test::read_file;

std::vector<fs::path> recorded_scenarios() {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(HOST_SIM_SCENARIO_DIR))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// --- every recorded scenario loads ---------------------------------------------------------

TEST(host_sim_loader, every_recorded_scenario_loads) {
  const std::vector<fs::path> files = recorded_scenarios();
  ASSERT_GE(files.size(), 5u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const host_sim::LoadResult r = host_sim::load_scenario(f.string());
    ASSERT_TRUE(r.ok) << r.error;
    const host_sim::Scenario& s = r.scenario;
    EXPECT_EQ(s.name, f.stem().string());
    EXPECT_GE(s.joints(), 6);
    EXPECT_EQ(s.motion.start.size(), s.joints());
    EXPECT_EQ(s.motion.goal.size(), s.joints());
    // Only a scenario that expects no window may have no obstacle (no_obstacle).
    if (s.expect.windows.value_or(1) != 0) {
      EXPECT_FALSE(s.obstacles.empty());
    }
    EXPECT_EQ(s.obstacles.size(), s.obstacle_rpy.size());
    // Every solvable copy of the shared scenarios (paper_like, sample_*) carries an independent
    // reference; an infeasible one (expect.status other than "ok") has nothing to refer to. The
    // project's own recorded scenarios have no independent solver figures: their expect blocks
    // hold the limits instead.
    const bool shared = s.name == "paper_like" || s.name.rfind("sample_", 0) == 0;
    if (shared && s.expect.status.value_or("ok") == "ok") {
      EXPECT_TRUE(s.has_reference());
      EXPECT_TRUE(s.reference.contains("predesigned"));
    }
  }
}

// link_only.json holds the numbers of tests/link_only_fixture.hpp, and its robot is the UR5e
// preset with those link radii, frame for frame.
TEST(host_sim_loader, link_only_matches_its_fixture) {
  const host_sim::LoadResult r =
      host_sim::load_scenario(std::string(HOST_SIM_SCENARIO_DIR) + "/link_only.json");
  ASSERT_TRUE(r.ok) << r.error;
  const host_sim::Scenario& s = r.scenario;
  const sidestep::fixture::LinkOnly f;
  const auto robot = sidestep::fixture::LinkOnly::robot();
  ASSERT_EQ(s.joints(), 6);
  EXPECT_TRUE(s.avoidance.link_collisions);
  for (int j = 0; j < 6; ++j) {
    EXPECT_DOUBLE_EQ(s.motion.start[j], f.start[j]);
    EXPECT_DOUBLE_EQ(s.motion.goal[j], f.goal[j]);
    EXPECT_DOUBLE_EQ(s.robot.robot.joint(j).link_radius, robot.joint(j).link_radius);
  }
  EXPECT_DOUBLE_EQ(s.motion.duration, f.duration);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].center, f.centre);
  EXPECT_DOUBLE_EQ(s.obstacles[0].bounding_radius(), f.radius);
  sidestep::ArmPose<double, sidestep::kMaxJoints> a, b;
  sidestep::arm_pose(s.robot.robot, f.start, a);
  sidestep::arm_pose(robot, f.start, b);
  for (int i = 0; i <= 7; ++i) EXPECT_LT((a.point[i] - b.point[i]).norm(), 1e-15);
}

TEST(host_sim_loader, paper_like_fields_and_defaults) {
  const host_sim::LoadResult r =
      host_sim::load_scenario(std::string(HOST_SIM_SCENARIO_DIR) + "/paper_like.json");
  ASSERT_TRUE(r.ok) << r.error;
  const host_sim::Scenario& s = r.scenario;
  EXPECT_EQ(s.robot.name, "melfa_rv1a");
  EXPECT_EQ(s.robot.preset, "melfa_rv1a");
  EXPECT_EQ(s.joints(), 6);
  EXPECT_DOUBLE_EQ(s.motion.start[0], 1.521);
  EXPECT_DOUBLE_EQ(s.motion.goal[5], 1.3599);
  EXPECT_DOUBLE_EQ(s.motion.duration, 15.0);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].shape, sidestep::ObstacleShape::sphere);
  EXPECT_DOUBLE_EQ(s.obstacles[0].bounding_radius(), 0.0561);
  EXPECT_DOUBLE_EQ(s.obstacles[0].center[2], 0.5738);
  EXPECT_DOUBLE_EQ(s.obstacles[0].detected_at, 0.0);
  // Given in the file.
  EXPECT_DOUBLE_EQ(s.avoidance.clearance, 0.1);
  EXPECT_DOUBLE_EQ(s.avoidance.window, 4.0);
  EXPECT_EQ(s.avoidance.samples, 1501);
  // Defaults of docs/scenario-format.md.
  EXPECT_DOUBLE_EQ(s.avoidance.rho_max, 2.0);
  EXPECT_EQ(s.avoidance.amplitude, sidestep::Amplitude::relative);
  EXPECT_EQ(s.avoidance.window_policy, sidestep::WindowPolicy::centred);
  EXPECT_EQ(s.avoidance.ellipsoid_model, sidestep::EllipsoidModel::bounding_sphere);
  EXPECT_DOUBLE_EQ(s.avoidance.joint_motion_weight, 0.001);
  EXPECT_DOUBLE_EQ(s.rate_hz, 1000.0);
  EXPECT_DOUBLE_EQ(s.plan_us, 2000.0);
  EXPECT_FALSE(s.expect.status.has_value());
  EXPECT_DOUBLE_EQ(s.reference.at("predesigned").get<double>(), 0.532605);
}

TEST(host_sim_loader, ellipsoid_and_object_robot) {
  const host_sim::LoadResult r = host_sim::load_scenario(std::string(HOST_SIM_SCENARIO_DIR) +
                                                         "/sample_ellipsoid_9004_0.json");
  ASSERT_TRUE(r.ok) << r.error;
  const host_sim::Scenario& s = r.scenario;
  EXPECT_TRUE(s.robot.preset.empty());
  EXPECT_EQ(s.robot.name, "melfa_rv1a");
  EXPECT_EQ(s.robot.robot.convention(), sidestep::DhConvention::modified);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].shape, sidestep::ObstacleShape::ellipsoid);
  EXPECT_DOUBLE_EQ(s.obstacles[0].bounding_radius(), 0.0598);
  EXPECT_DOUBLE_EQ(s.obstacle_rpy[0][2], 0.8);
  // The same arm as the preset: same tip for the same q.
  const host_sim::RobotD preset = sidestep::melfa_rv1a<double, host_sim::kMaxJoints>();
  const host_sim::Vec3d a = sidestep::tip_position(s.robot.robot, s.motion.start);
  const host_sim::Vec3d b = sidestep::tip_position(preset, s.motion.start);
  EXPECT_LT((a - b).norm(), 1e-12);
}

// --- a valid scenario exercising every key, and its broken variants ------------------------

json full_scenario() {
  return json::parse(R"({
    "name": "full",
    "description": "every key",
    "robot": "melfa_rv1a",
    "motion": { "start": [1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823],
                "goal": [-0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599],
                "duration": 15.0 },
    "obstacles": [
      { "type": "sphere", "center": [0.1957, 0.1401, 0.5738], "radius": 0.0561 },
      { "type": "ellipsoid", "center": [0.1, 0.2, 0.3], "semi_axes": [0.05, 0.03, 0.02],
        "rpy": [0.0, 0.0, 0.5], "detected_at": 3.0 }
    ],
    "avoidance": { "clearance": 0.1, "window": 4.0, "samples": 1501, "rho_max": 2.0,
                   "amplitude": "absolute", "window_policy": "on_entry",
                   "ellipsoid_model": "bounding_sphere", "joint_motion_weight": 0.002,
                   "link_collisions": false },
    "control": { "rate_hz": 500 },
    "budget": { "plan_us": 3000 },
    "expect": { "status": "ok", "max_path_length": 0.80, "min_clearance": 0.1, "windows": 1,
                "max_reference_gap": 0.01 },
    "reference": { "optimised": 0.58, "anything": [1, "two"],
                   "nested": { "free": "form", "free ": 1 } }
  })");
}

// A custom 6-joint arm (the RV-1A table as an object) with every joint key this build plans
// for but the rate limits (radius is refused: see below).
json custom_robot(int joints) {
  json j = json::array();
  for (int i = 0; i < joints; ++i)
    j.push_back({{"alpha", 0.0}, {"a", 0.1}, {"d", 0.0}, {"offset", 0.0}, {"lower", -3.0},
                 {"upper", 3.0}});
  return {{"name", "custom"}, {"convention", "standard"}, {"tool", {0.0, 0.0, 0.05}},
          {"joints", j}};
}

TEST(host_sim_loader, full_scenario_loads_every_key) {
  TempDir dir;
  const std::string file = write_file(dir.path() / "full.json", full_scenario().dump(1));
  const host_sim::LoadResult r = host_sim::load_scenario(file);
  ASSERT_TRUE(r.ok) << r.error;
  const host_sim::Scenario& s = r.scenario;
  EXPECT_EQ(s.description, "every key");
  EXPECT_EQ(s.avoidance.amplitude, sidestep::Amplitude::absolute);
  EXPECT_EQ(s.avoidance.window_policy, sidestep::WindowPolicy::on_entry);
  EXPECT_DOUBLE_EQ(s.avoidance.joint_motion_weight, 0.002);
  EXPECT_DOUBLE_EQ(s.rate_hz, 500.0);
  EXPECT_DOUBLE_EQ(s.plan_us, 3000.0);
  EXPECT_EQ(s.expect.status.value_or(""), "ok");
  EXPECT_DOUBLE_EQ(s.expect.max_path_length.value_or(0.0), 0.80);
  EXPECT_DOUBLE_EQ(s.expect.min_clearance.value_or(0.0), 0.1);
  EXPECT_EQ(s.expect.windows.value_or(-1), 1);
  EXPECT_DOUBLE_EQ(s.expect.max_reference_gap.value_or(0.0), 0.01);
  EXPECT_FALSE(s.expect.max_parity_gap.has_value());
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(s.obstacles[1].detected_at, 3.0);
  // max_parity_gap: in a scenario without replay (a replay runs no parity: see the bad cases).
  json plain = full_scenario();
  plain["obstacles"][1].erase("detected_at");
  plain["expect"]["max_parity_gap"] = 0.02;
  const host_sim::LoadResult p =
      host_sim::load_scenario(write_file(dir.path() / "plain.json", plain.dump(1)));
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_DOUBLE_EQ(p.scenario.expect.max_parity_gap.value_or(0.0), 0.02);
  // A replay's status is the run's: a refused replan's late_detection still leaves the executed
  // motion to measure, so its path and clearance expectations load.
  json replay = full_scenario();
  replay["expect"]["status"] = "late_detection";
  const host_sim::LoadResult q =
      host_sim::load_scenario(write_file(dir.path() / "replay.json", replay.dump(1)));
  ASSERT_TRUE(q.ok) << q.error;
  EXPECT_DOUBLE_EQ(q.scenario.expect.max_path_length.value_or(0.0), 0.80);
  EXPECT_TRUE(s.reference.contains("nested"));

  json custom = full_scenario();
  custom["robot"] = custom_robot(6);
  custom["motion"]["start"] = {0, 0, 0, 0, 0, 0};
  custom["motion"]["goal"] = {1, 1, 1, 1, 1, 1};
  const host_sim::LoadResult c =
      host_sim::load_scenario(write_file(dir.path() / "custom.json", custom.dump()));
  ASSERT_TRUE(c.ok) << c.error;
  EXPECT_EQ(c.scenario.robot.name, "custom");
  EXPECT_EQ(c.scenario.robot.robot.convention(), sidestep::DhConvention::standard);
  EXPECT_DOUBLE_EQ(c.scenario.robot.robot.tool()[2], 0.05);
  EXPECT_EQ(c.scenario.robot.robot.joints(), 6);
}

// Link capsules: a joint's radius reaches the robot, link_collisions and link_clearance the
// settings; asking for link collisions without any radius, a negative radius, or a
// link_clearance that would do nothing (link_collisions off) is refused with the key's path.
TEST(host_sim_loader, link_capsule_keys_are_loaded_and_bad_ones_named) {
  TempDir dir;
  const auto load = [&](const json& j) {
    return host_sim::load_scenario(write_file(dir.path() / "s.json", j.dump()));
  };
  const auto error_of = [&](const json& j) {
    const host_sim::LoadResult r = load(j);
    EXPECT_FALSE(r.ok);
    return r.error;
  };
  json j = full_scenario();
  j["robot"] = custom_robot(6);
  j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
  j["motion"]["goal"] = {1, 1, 1, 1, 1, 1};
  j["robot"]["joints"][3]["radius"] = 0.05;
  j["avoidance"]["link_collisions"] = true;
  j["avoidance"]["link_clearance"] = 0.08;
  {
    const host_sim::LoadResult r = load(j);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_DOUBLE_EQ(r.scenario.robot.robot.joint(3).link_radius, 0.05);
    EXPECT_FALSE(r.scenario.robot.robot.has_capsule(2));
    EXPECT_TRUE(r.scenario.avoidance.link_collisions);
    EXPECT_DOUBLE_EQ(r.scenario.avoidance.links_clearance(), 0.08);
  }
  {
    json k = j;
    k["robot"]["joints"][3]["radius"] = -0.1;
    const std::string e = error_of(k);
    EXPECT_NE(e.find("robot.joints[3].radius: must be >= 0"), std::string::npos) << e;
  }
  {
    json k = j;
    k["robot"]["joints"][3].erase("radius");
    const std::string e = error_of(k);
    EXPECT_NE(e.find("avoidance.link_collisions: true, but no joint of the robot has a \"radius\""),
              std::string::npos)
        << e;
  }
  {
    json k = j;
    k["avoidance"]["link_collisions"] = false;
    const std::string e = error_of(k);
    EXPECT_NE(e.find("avoidance.link_clearance: has no effect without avoidance.link_collisions: true"),
              std::string::npos)
        << e;
    k["avoidance"].erase("link_clearance");  // a radius without link collisions: reported only
    EXPECT_TRUE(load(k).ok);
  }
  {
    json k = full_scenario();  // a preset carries no radius
    k["avoidance"]["link_collisions"] = true;
    EXPECT_NE(error_of(k).find("avoidance.link_collisions"), std::string::npos);
  }
}

// Rate limits reach the library's robot; a bad one is named.
TEST(host_sim_loader, rate_limits_are_loaded_and_bad_ones_named) {
  TempDir dir;
  json j = full_scenario();
  j["robot"] = custom_robot(6);
  j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
  j["motion"]["goal"] = {1, 1, 1, 1, 1, 1};
  j["robot"]["joints"][2]["max_velocity"] = 0.75;
  j["robot"]["joints"][4]["max_acceleration"] = 1.25;
  const host_sim::LoadResult r = host_sim::load_scenario(write_file(dir.path() / "s.json", j.dump()));
  ASSERT_TRUE(r.ok) << r.error;
  const auto& robot = r.scenario.robot.robot;
  EXPECT_TRUE(robot.rate_limited());
  EXPECT_EQ(robot.joint(2).max_velocity, 0.75);
  EXPECT_EQ(robot.joint(4).max_acceleration, 1.25);
  EXPECT_FALSE(std::isfinite(robot.joint(0).max_velocity));
  for (const char* key : {"max_velocity", "max_acceleration"}) {
    for (double bad : {0.0, -2.0}) {
      json b = j;
      b["robot"]["joints"][1][key] = bad;
      const host_sim::LoadResult e = host_sim::load_scenario(write_file(dir.path() / "b.json", b.dump()));
      EXPECT_FALSE(e.ok);
      EXPECT_NE(e.error.find(std::string("robot.joints[1].") + key), std::string::npos) << e.error;
    }
  }
}

// Cartesian ends: the library's inverse kinematics solves them at load time (checked by FK
// here); an unreachable one loads, and the run reports it.
TEST(host_sim_loader, cartesian_ends_are_solved_and_unreachable_ones_kept) {
  TempDir dir;
  json j = full_scenario();
  const sidestep::Robot<double, sidestep::kMaxJoints> robot = sidestep::melfa_rv1a<double, sidestep::kMaxJoints>();
  host_sim::JointVec goal(6);
  goal << -0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599;
  sidestep::Frames<double, sidestep::kMaxJoints> f;
  sidestep::forward_kinematics(robot, goal, f);
  j["motion"].erase("goal");
  j["motion"]["goal_position"] = {f.tip.x(), f.tip.y(), f.tip.z()};
  j["motion"]["goal_seed"] = {-0.4, -0.2, 1.9, -1.6, 0.3, 1.3};
  host_sim::LoadResult r = host_sim::load_scenario(write_file(dir.path() / "c.json", j.dump()));
  ASSERT_TRUE(r.ok) << r.error;
  const host_sim::Motion& m = r.scenario.motion;
  ASSERT_TRUE(m.goal_cartesian.has_value());
  EXPECT_FALSE(m.start_cartesian.has_value());
  EXPECT_EQ(m.resolution, sidestep::Status::ok);
  EXPECT_EQ(m.goal_cartesian->ik.status, sidestep::Status::ok);
  EXPECT_LE((sidestep::tip_position(robot, m.goal) - f.tip).norm(), 1e-6);
  EXPECT_TRUE(robot.within_limits(m.goal));
  EXPECT_DOUBLE_EQ(m.goal_cartesian->seed[0], -0.4);
  // With the orientation too: the frame is the goal posture's.
  j["motion"]["goal_orientation"] = {std::atan2(f.tip_rotation(2, 1), f.tip_rotation(2, 2)),
                                     -std::asin(f.tip_rotation(2, 0)),
                                     std::atan2(f.tip_rotation(1, 0), f.tip_rotation(0, 0))};
  r = host_sim::load_scenario(write_file(dir.path() / "c.json", j.dump()));
  ASSERT_TRUE(r.ok) << r.error;
  sidestep::Frames<double, sidestep::kMaxJoints> g;
  sidestep::forward_kinematics(robot, r.scenario.motion.goal, g);
  EXPECT_LE((g.tip - f.tip).norm(), 1e-6);
  EXPECT_LE((g.tip_rotation - f.tip_rotation).norm(), 1e-5);
  // Out of reach: loads, with the status for the run.
  j["motion"]["goal_position"] = {1.2, 0.6, 0.7};
  j["motion"].erase("goal_orientation");
  r = host_sim::load_scenario(write_file(dir.path() / "c.json", j.dump()));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.scenario.motion.resolution, sidestep::Status::unreachable);
  EXPECT_EQ(r.scenario.motion.goal_cartesian->ik.status, sidestep::Status::unreachable);
  // An orientation needs six joints.
  json small = full_scenario();
  small["robot"] = custom_robot(3);
  small["motion"]["start"] = {0, 0, 0};
  small["motion"].erase("goal");
  small["motion"]["goal_position"] = {0.2, 0.1, 0.3};
  small["motion"]["goal_orientation"] = {0, 0, 0};
  r = host_sim::load_scenario(write_file(dir.path() / "s.json", small.dump()));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("motion.goal_orientation: needs an arm of six or more joints"), std::string::npos)
      << r.error;
}

// A duration left out is chosen at run time when every joint that moves has both rate limits.
TEST(host_sim_loader, duration_may_be_left_out_with_rate_limits) {
  TempDir dir;
  json j = full_scenario();
  j["robot"] = custom_robot(6);
  j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
  j["motion"]["goal"] = {1, 1, 1, 0, 0, 0};
  j["motion"].erase("duration");
  for (std::size_t i = 0; i < 3; ++i) {
    j["robot"]["joints"][i]["max_velocity"] = 0.5;
    j["robot"]["joints"][i]["max_acceleration"] = 0.5;
  }
  host_sim::LoadResult r = host_sim::load_scenario(write_file(dir.path() / "d.json", j.dump()));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.scenario.motion.duration_given);
  EXPECT_EQ(r.scenario.motion.duration, 0.0);
  j["robot"]["joints"][2].erase("max_acceleration");
  r = host_sim::load_scenario(write_file(dir.path() / "d.json", j.dump()));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("motion.duration: required: joint 3 moves and has no max_acceleration"),
            std::string::npos)
      << r.error;
  j["motion"]["goal"] = {0, 0, 0, 0, 0, 0};
  r = host_sim::load_scenario(write_file(dir.path() / "d.json", j.dump()));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("motion.duration: required: no joint moves"), std::string::npos) << r.error;
}

TEST(host_sim_loader, minimal_scenario_takes_name_from_file) {
  TempDir dir;
  json j = full_scenario();
  for (const char* k : {"name", "description", "obstacles", "avoidance", "control", "budget",
                        "expect", "reference"})
    j.erase(k);
  const host_sim::LoadResult r =
      host_sim::load_scenario(write_file(dir.path() / "bare_minimum.json", j.dump()));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.scenario.name, "bare_minimum");
  EXPECT_TRUE(r.scenario.obstacles.empty());
  EXPECT_FALSE(r.scenario.has_reference());
  EXPECT_EQ(r.scenario.avoidance.samples, 1501);
}

struct BadCase {
  const char* name;
  std::function<void(json&)> edit;  // applied to full_scenario()
  const char* path;                 // expected key path
  const char* problem;              // expected part of the problem text
  // Text replacements applied after dumping (JSON cannot hold 1e999 as a value).
  std::vector<std::pair<std::string, std::string>> replace = {};
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.name; }

class host_sim_bad_scenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(host_sim_bad_scenario, fails_with_key_path) {
  const BadCase& c = GetParam();
  TempDir dir;
  json j = full_scenario();
  c.edit(j);
  std::string text = j.dump(1);
  for (const auto& [from, to] : c.replace) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  const std::string file = write_file(dir.path() / "bad.json", text);
  const host_sim::LoadResult r = host_sim::load_scenario(file);
  ASSERT_FALSE(r.ok) << text;
  const std::string prefix = file + ": " + c.path + ": ";
  EXPECT_EQ(r.error.rfind(prefix, 0), 0u) << r.error;
  EXPECT_NE(r.error.find(c.problem), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
}

const BadCase kBadCases[] = {
    {"flat_ellipsoid_under_the_exact_model",
     [](json& j) {
       j["avoidance"]["ellipsoid_model"] = "exact";
       j["obstacles"][1]["semi_axes"] = {0.05, 0.03, 0.0};
     },
     "obstacles[1].semi_axes", "every semi-axis must be > 0 with avoidance.ellipsoid_model"},
    {"start_and_start_position",
     [](json& j) { j["motion"]["start_position"] = {0.2, 0.1, 0.5}; }, "motion.start_position",
     "give either start or start_position, not both"},
    {"goal_orientation_without_position",
     [](json& j) { j["motion"]["goal_orientation"] = {0, 0, 0}; }, "motion.goal_orientation",
     "needs goal_position"},
    {"goal_seed_without_position",
     [](json& j) { j["motion"]["goal_seed"] = {0, 0, 2, 0, 0, 0}; }, "motion.goal_seed",
     "needs goal_position"},
    {"goal_position_is_not_a_point",
     [](json& j) {
       j["motion"].erase("goal");
       j["motion"]["goal_position"] = {0.2, 0.1};
     },
     "motion.goal_position", "3"},
    {"goal_seed_outside_the_limits",
     [](json& j) {
       j["motion"].erase("goal");
       j["motion"]["goal_position"] = {0.2, 0.1, 0.5};
       j["motion"]["goal_seed"] = {0, 0, 0.5, 0, 0, 0};
     },
     "motion.goal_seed[2]", "outside joint 3's limits"},
    {"duration_left_out_without_limits", [](json& j) { j["motion"].erase("duration"); },
     "motion.duration", "required: joint 1 moves and has no max_velocity"},
    {"unknown_top_level_key", [](json& j) { j["obstacle"] = json::array(); }, "obstacle",
     "unknown key"},
    {"misspelt_obstacle_key",
     [](json& j) {
       j["obstacles"][0].erase("radius");
       j["obstacles"][0]["radus"] = 0.05;
     },
     "obstacles[0].radus", "did you mean \"radius\"?"},
    {"unknown_avoidance_key", [](json& j) { j["avoidance"]["sample"] = 100; },
     "avoidance.sample", "unknown key"},
    {"sphere_with_semi_axes", [](json& j) { j["obstacles"][0]["semi_axes"] = {1, 1, 1}; },
     "obstacles[0].semi_axes", "unknown key"},
    {"unknown_joint_key",
     [](json& j) {
       j["robot"] = custom_robot(6);
       j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
       j["robot"]["joints"][2]["theta"] = 0.0;
     },
     "robot.joints[2].theta", "unknown key"},
    {"duration_is_a_string", [](json& j) { j["motion"]["duration"] = "15"; }, "motion.duration",
     "expected a number, got a string"},
    {"link_collisions_is_a_number", [](json& j) { j["avoidance"]["link_collisions"] = 1; },
     "avoidance.link_collisions", "expected true or false"},
    {"center_is_an_object", [](json& j) { j["obstacles"][1]["center"] = json::object(); },
     "obstacles[1].center", "expected an array"},
    {"center_has_two_numbers", [](json& j) { j["obstacles"][1]["center"] = {1, 2}; },
     "obstacles[1].center", "expected 3 numbers"},
    {"alpha_is_null",
     [](json& j) {
       j["robot"] = custom_robot(6);
       j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
       j["robot"]["joints"][1]["alpha"] = nullptr;
     },
     "robot.joints[1].alpha", "expected a number, got null"},
    {"robot_is_a_number", [](json& j) { j["robot"] = 6; }, "robot",
     "expected a preset name or an object"},
    {"samples_not_integer", [](json& j) { j["avoidance"]["samples"] = 1500.5; },
     "avoidance.samples", "expected an integer"},
    {"radius_overflows_to_inf", [](json& j) { j["obstacles"][0]["radius"] = 12345.678; },
     "obstacles[0].radius", "not a finite number", {{"12345.678", "1e999"}}},
    {"start_overflows_to_minus_inf", [](json& j) { j["motion"]["start"][2] = 12345.678; },
     "motion.start[2]", "not a finite number", {{"12345.678", "-1e999"}}},
    {"clearance_overflows", [](json& j) { j["avoidance"]["clearance"] = 12345.678; },
     "avoidance.clearance", "not a finite number", {{"12345.678", "1e999"}}},
    {"goal_has_five_joints", [](json& j) { j["motion"]["goal"].erase(5); }, "motion.goal",
     "has 5 entries but the robot has 6 joints"},
    {"start_has_seven_joints", [](json& j) { j["motion"]["start"].push_back(0.0); },
     "motion.start", "has 7 entries but the robot has 6 joints"},
    {"start_below_lower_limit", [](json& j) { j["motion"]["start"][2] = 0.5; },
     "motion.start[2]", "outside joint 3's limits"},
    {"goal_above_upper_limit", [](json& j) { j["motion"]["goal"][0] = 2.7; }, "motion.goal[0]",
     "outside joint 1's limits"},
    {"negative_radius", [](json& j) { j["obstacles"][0]["radius"] = -0.01; },
     "obstacles[0].radius", "must be >= 0"},
    {"negative_semi_axis", [](json& j) { j["obstacles"][1]["semi_axes"][2] = -0.02; },
     "obstacles[1].semi_axes[2]", "must be >= 0"},
    {"negative_link_radius",
     [](json& j) {
       j["robot"] = custom_robot(6);
       j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
       j["robot"]["joints"][4]["radius"] = -0.1;
     },
     "robot.joints[4].radius", "must be >= 0"},
    {"negative_duration", [](json& j) { j["motion"]["duration"] = -15.0; }, "motion.duration",
     "must be > 0"},
    {"zero_duration", [](json& j) { j["motion"]["duration"] = 0; }, "motion.duration",
     "must be > 0"},
    {"negative_detected_at", [](json& j) { j["obstacles"][1]["detected_at"] = -1.0; },
     "obstacles[1].detected_at", "must be >= 0"},
    {"one_sample", [](json& j) { j["avoidance"]["samples"] = 1; }, "avoidance.samples",
     "must be >= 2"},
    {"zero_rate", [](json& j) { j["control"]["rate_hz"] = 0; }, "control.rate_hz",
     "must be > 0"},
    {"unknown_robot_preset", [](json& j) { j["robot"] = "melfa_rv2a"; }, "robot",
     "unknown robot preset \"melfa_rv2a\""},
    {"unknown_amplitude", [](json& j) { j["avoidance"]["amplitude"] = "relativ"; },
     "avoidance.amplitude", "unknown value \"relativ\""},
    {"unknown_window_policy", [](json& j) { j["avoidance"]["window_policy"] = "centered"; },
     "avoidance.window_policy", "unknown value"},
    {"unknown_ellipsoid_model", [](json& j) { j["avoidance"]["ellipsoid_model"] = "sphere"; },
     "avoidance.ellipsoid_model", "unknown value"},
    {"unknown_obstacle_type", [](json& j) { j["obstacles"][1]["type"] = "box"; },
     "obstacles[1].type", "unknown value"},
    {"unknown_expect_status", [](json& j) { j["expect"]["status"] = "fine"; }, "expect.status",
     "unknown value"},
    {"unknown_convention",
     [](json& j) {
       j["robot"] = custom_robot(6);
       j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
       j["robot"]["convention"] = "craig";
     },
     "robot.convention", "unknown value"},
    {"too_many_joints",
     [](json& j) {
       j["robot"] = custom_robot(host_sim::kMaxJoints + 1);
     },
     "robot.joints", "this build holds at most"},
    {"no_joints", [](json& j) { j["robot"] = custom_robot(0); }, "robot.joints",
     "at least one joint"},
    {"too_many_obstacles",
     [](json& j) {
       for (int i = 0; i < host_sim::kMaxObstacles; ++i)
         j["obstacles"].push_back(j["obstacles"][0]);
     },
     "obstacles", "this build holds at most"},
    {"lower_above_upper",
     [](json& j) {
       j["robot"] = custom_robot(6);
       j["motion"]["start"] = {0, 0, 0, 0, 0, 0};
       j["robot"]["joints"][0]["lower"] = 3.5;
     },
     "robot.joints[0].lower", "above upper limit"},
    {"missing_motion", [](json& j) { j.erase("motion"); }, "motion", "missing required key"},
    {"missing_radius", [](json& j) { j["obstacles"][0].erase("radius"); },
     "obstacles[0].radius", "missing required key"},
    {"reference_not_an_object", [](json& j) { j["reference"] = 0.5; }, "reference",
     "expected an object"},
    // Expectations no run can meet: refused at load, not failed at every run.
    {"parity_gap_in_a_replay", [](json& j) { j["expect"]["max_parity_gap"] = 0.02; },
     "expect.max_parity_gap", "a replay (an obstacle's detected_at > 0) runs no NLopt parity"},
    {"reference_gap_without_the_reference_length",
     [](json& j) { j["reference"].erase("optimised"); }, "expect.max_reference_gap",
     "needs reference.optimised"},
    {"reference_gap_without_a_reference", [](json& j) { j.erase("reference"); },
     "expect.max_reference_gap", "needs reference.optimised"},
    {"min_clearance_without_obstacles", [](json& j) { j.erase("obstacles"); },
     "expect.min_clearance", "no obstacles"},
    {"path_length_with_a_failure_expected",
     [](json& j) {
       j["obstacles"][1].erase("detected_at");  // no replay: the status is the plan's
       j["expect"]["status"] = "no_feasible_solution";
     },
     "expect.max_path_length", "expect.status \"no_feasible_solution\" leaves no optimised path"},
    {"duplicate_key", [](json& j) { j["budget"]["plan_us"] = 12345.678; }, "budget.plan_us",
     "duplicate key", {{"12345.678", "1000, \"plan_us\": 2000"}}},
    {"syntax_error", [](json& j) { j["control"]["rate_hz"] = 12345.678; }, "control.rate_hz",
     "invalid JSON at line", {{"12345.678", "]"}}},
};

std::string bad_case_name(const ::testing::TestParamInfo<BadCase>& param) {
  return param.param.name;
}

INSTANTIATE_TEST_SUITE_P(cases, host_sim_bad_scenario, ::testing::ValuesIn(kBadCases),
                         bad_case_name);

TEST(host_sim_loader, missing_file_and_directory_name_the_file) {
  TempDir dir;
  const std::string missing = (dir.path() / "nope.json").string();
  const host_sim::LoadResult r = host_sim::load_scenario(missing);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.rfind(missing + ": ", 0), 0u) << r.error;
  const host_sim::LoadResult d = host_sim::load_scenario(dir.path().string());
  ASSERT_FALSE(d.ok);
  EXPECT_EQ(d.error.rfind(dir.path().string() + ": ", 0), 0u) << d.error;
  const host_sim::LoadResult e = host_sim::load_scenario(write_file(dir.path() / "e.json", ""));
  ASSERT_FALSE(e.ok);
  EXPECT_NE(e.error.find("invalid JSON"), std::string::npos) << e.error;
}

// --- the command line ----------------------------------------------------------------------

// Runs host_sim with args; returns its exit status, stderr in *err.
int host_sim_cli(const std::string& args, const fs::path& err_file, std::string* err = nullptr) {
  const std::string cmd = std::string("'") + HOST_SIM_EXE + "' " + args + " >'" +
                          (err_file.string() + ".out") + "' 2>'" + err_file.string() + "'";
  const int status = std::system(cmd.c_str());
  if (err != nullptr) *err = read_file(err_file) + read_file(err_file.string() + ".out");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(host_sim_cli, run_paper_like_writes_report_and_trajectory) {
  TempDir dir;
  const std::string scenario = std::string(HOST_SIM_SCENARIO_DIR) + "/paper_like.json";
  const fs::path out = dir.path() / "out";
  std::string err;
  // The plan time is assumed (within the budget), not measured: exit 0 needs every check, and a
  // measured time would make that depend on the machine's load.
  const int code = host_sim_cli("run '" + scenario + "' --out '" + out.string() +
                                    "' --assume-plan-us 500",
                                dir.path() / "err", &err);
  ASSERT_EQ(code, 0) << err;
  const json reference = json::parse(read_file(scenario)).at("reference");
  const json report = json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report.at("scenario"), "paper_like");
  EXPECT_EQ(report.at("status"), "ok");
  EXPECT_EQ(report.at("robot").at("name"), "melfa_rv1a");
  EXPECT_EQ(report.at("robot").at("joints"), 6);
  EXPECT_EQ(report.at("samples"), 1501);
  EXPECT_NEAR(report.at("path_length").at("predesigned").get<double>(),
              reference.at("predesigned").get<double>(), 1e-4);
  EXPECT_NEAR(report.at("min_clearance").at("predesigned").get<double>(),
              reference.at("predesigned_min_clearance").get<double>(), 1e-4);
  const double optimised = report.at("path_length").at("optimised").get<double>();
  EXPECT_LE(optimised, reference.at("optimised").get<double>() * 1.01);
  EXPECT_GE(report.at("min_clearance").at("optimised").get<double>(), 0.1);
  // The certified bound between samples: at least a, and never above the sampled least.
  EXPECT_GE(report.at("min_clearance").at("certified").get<double>(), 0.1);
  EXPECT_LE(report.at("min_clearance").at("certified").get<double>(),
            report.at("min_clearance").at("optimised").get<double>());
  ASSERT_TRUE(report.at("path_length").at("uniform").is_number());
  EXPECT_GE(report.at("path_length").at("uniform").get<double>(), optimised);
  EXPECT_GE(report.at("min_clearance").at("uniform").get<double>(), 0.1);
  // nlopt and parity are null in builds without the NLopt reference.
  if (report.at("nlopt").is_null()) {
    EXPECT_TRUE(report.at("parity").is_null());
  } else {
    const json& n = report.at("nlopt");
    EXPECT_EQ(n.at("algorithm"), "LD_SLSQP");
    EXPECT_TRUE(n.at("feasible").get<bool>()) << n.dump();
    EXPECT_GE(n.at("path_length").get<double>(), reference.at("optimised").get<double>() - 1e-5);
    EXPECT_GE(n.at("min_clearance").get<double>(), 0.1);
    EXPECT_EQ(n.at("rho").size(), report.at("windows").size());
    EXPECT_GT(n.at("evaluations").get<int>(), 0);
    const double gap = report.at("parity").at("relative_gap").get<double>();
    EXPECT_NEAR(gap, (optimised - n.at("path_length").get<double>()) / n.at("path_length").get<double>(),
                1e-12);
  }
  EXPECT_TRUE(report.at("reference_gap").is_number());
  EXPECT_GE(report.at("windows").size(), 1u);
  EXPECT_EQ(report.at("rho").size(), report.at("windows").size());
  EXPECT_EQ(report.at("uniform_rho").size(), report.at("windows").size());
  EXPECT_EQ(report.at("peaks").at("jerk").size(), 6u);
  EXPECT_EQ(report.at("timing").at("repeats"), 1);
  bool others_pass = true;
  bool budget_seen = false;
  for (const json& c : report.at("checks")) {
    if (c.at("name") == "budget.plan_us") {
      budget_seen = true;
      EXPECT_EQ(c.at("ok"), report.at("timing").at("within_budget"));
    } else if (!c.at("ok").is_null()) {
      others_pass = others_pass && c.at("ok").get<bool>();
      EXPECT_TRUE(c.at("ok").get<bool>()) << c.dump();
    }
  }
  EXPECT_TRUE(budget_seen);
  EXPECT_TRUE(others_pass);
  EXPECT_TRUE(report.at("timing").at("within_budget").get<bool>());
  EXPECT_EQ(report.at("timing").at("clock"), "assumed");
  EXPECT_DOUBLE_EQ(report.at("timing").at("plan_us").get<double>(), 500.0);

  // trajectory.csv: the header of docs/scenario-format.md and one row per sample.
  std::istringstream csv(read_file(out / "trajectory.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line,
            "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,"
            "x,y,z,x0,y0,z0,clearance");
  int rows = 0;
  std::string last;
  while (std::getline(csv, line)) {
    ++rows;
    last = line;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 25) << line;
  }
  EXPECT_EQ(rows, 1501);
  EXPECT_EQ(last.rfind("15,", 0), 0u) << last;  // the last sample is t = T exactly

  // Nothing but the two files: no temporary left behind.
  int entries = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 2);
}

// A sphere on the start tip: the planner reports start_in_collision; expect.status decides the
// exit status.
json start_in_collision_scenario() {
  json j = json::parse(read_file(std::string(HOST_SIM_SCENARIO_DIR) + "/paper_like.json"));
  j.erase("reference");
  j["name"] = "start_tip_sphere";
  j["obstacles"] = json::array(
      {{{"type", "sphere"}, {"center", {0.0274, 0.2568, 0.4010}}, {"radius", 0.03}}});
  j["budget"] = {{"plan_us", 1e9}};  // not what this test is about
  return j;
}

TEST(host_sim_cli, start_in_collision_follows_expect_status) {
  TempDir dir;
  json j = start_in_collision_scenario();
  j["expect"] = {{"status", "start_in_collision"}};
  const std::string file = write_file(dir.path() / "s.json", j.dump());
  std::string err;
  EXPECT_EQ(host_sim_cli("run '" + file + "' --out '" + (dir.path() / "a").string() + "'",
                         dir.path() / "err", &err),
            0)
      << err;
  const json report = json::parse(read_file(dir.path() / "a" / "report.json"));
  EXPECT_EQ(report.at("status"), "start_in_collision");
  EXPECT_TRUE(report.at("path_length").at("optimised").is_null());
  EXPECT_TRUE(report.at("path_length").at("uniform").is_null());
  EXPECT_EQ(report.at("windows").size(), 0u);

  // The same plan without the expect block: status must be "ok", so a check fails: exit 1.
  j.erase("expect");
  write_file(dir.path() / "s.json", j.dump());
  EXPECT_EQ(host_sim_cli("run '" + file + "' --out '" + (dir.path() / "b").string() + "'",
                         dir.path() / "err", &err),
            1)
      << err;
  const json failed = json::parse(read_file(dir.path() / "b" / "report.json"));
  ASSERT_FALSE(failed.at("checks").empty());
  EXPECT_EQ(failed.at("checks")[0].at("name"), "expect.status");
  EXPECT_EQ(failed.at("checks")[0].at("ok"), false);

  // The recorded scenario says the same (plan time assumed within its budget).
  const int code = host_sim_cli("run '" + std::string(HOST_SIM_SCENARIO_DIR) +
                                    "/infeasible_start.json' --out '" +
                                    (dir.path() / "c").string() + "' --assume-plan-us 1",
                                dir.path() / "err", &err);
  const json recorded = json::parse(read_file(dir.path() / "c" / "report.json"));
  EXPECT_EQ(recorded.at("status"), "start_in_collision");
  EXPECT_EQ(recorded.at("checks")[0].at("ok"), true);
  EXPECT_EQ(code, 0) << err;
}

// The recorded scenarios of issue #11: a duration chosen from the limits (longer than the motion
// without avoidance needs, and within its limits at every sample), Cartesian goals (reached by
// the planned motion's last sample), an unreachable goal (its status, nothing planned).
TEST(host_sim_cli, chosen_duration_and_cartesian_ends_are_reported) {
  TempDir dir;
  std::string err;
  const auto run = [&](const char* name) {
    const std::string out = (dir.path() / name).string();
    EXPECT_EQ(host_sim_cli("run '" + std::string(HOST_SIM_SCENARIO_DIR) + "/" + name +
                               ".json' --out '" + out + "' --assume-plan-us 1",
                           dir.path() / "err", &err),
              0)
        << name << ": " << err;
    return json::parse(read_file(dir.path() / name / "report.json"));
  };
  const json chosen = run("duration_chosen");
  EXPECT_EQ(chosen.at("status"), "ok");
  const json& m = chosen.at("motion");
  EXPECT_TRUE(m.at("duration_chosen").get<bool>());
  EXPECT_GT(m.at("duration").get<double>(), 1.05 * m.at("duration_without_avoidance").get<double>());
  EXPECT_DOUBLE_EQ(m.at("duration_without_avoidance").get<double>(),
                   chosen.at("rate_limits").at("shortest_duration").get<double>());
  EXPECT_GT(m.at("duration_plans").get<int>(), 1);
  for (std::size_t i = 0; i < chosen.at("peaks").at("velocity").size(); ++i) {
    EXPECT_LE(chosen.at("peaks").at("velocity")[i].get<double>(),
              chosen.at("rate_limits").at("max_velocity")[i].get<double>() * (1 + 1e-12));
    EXPECT_LE(chosen.at("peaks").at("acceleration")[i].get<double>(),
              chosen.at("rate_limits").at("max_acceleration")[i].get<double>() * (1 + 1e-12));
  }
  const json cartesian = run("cartesian_goal");
  EXPECT_EQ(cartesian.at("status"), "ok");
  const json& goal = cartesian.at("motion").at("goal");
  EXPECT_EQ(goal.at("ik").at("status"), "ok");
  EXPECT_LE(goal.at("ik").at("position_error").get<double>(), 1e-6);
  EXPECT_LE(goal.at("ik").at("orientation_error").get<double>(), 1e-6);
  EXPECT_TRUE(cartesian.at("motion").at("start").at("position").is_null());
  // The trajectory's last sample is at the target point.
  const std::string csv = read_file(dir.path() / "cartesian_goal" / "trajectory.csv");
  std::istringstream rows(csv);
  std::string header, line, last;
  std::getline(rows, header);
  while (std::getline(rows, line))
    if (!line.empty()) last = line;
  std::vector<double> cells;
  std::istringstream cell(last);
  for (std::string c; std::getline(cell, c, ',');) cells.push_back(std::stod(c));
  const std::size_t x = 1 + 3 * 6;  // t, q, q', q'', then x y z
  ASSERT_GT(cells.size(), x + 2);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(cells[x + i], goal.at("position")[i].get<double>(), 1e-6);
  const json unreachable = run("unreachable_goal");
  EXPECT_EQ(unreachable.at("status"), "unreachable");
  EXPECT_EQ(unreachable.at("motion").at("goal").at("ik").at("status"), "unreachable");
  EXPECT_EQ(unreachable.at("optimiser").at("evaluations"), 0);
  EXPECT_TRUE(unreachable.at("path_length").at("optimised").is_null());
}

// --plots writes every figure, the rate plot among them (a PNG each, by its signature).
TEST(host_sim_cli, plots_are_written) {
  TempDir dir;
  std::string err;
  const fs::path out = dir.path() / "p";
  ASSERT_EQ(host_sim_cli("run '" + std::string(HOST_SIM_SCENARIO_DIR) +
                             "/duration_chosen.json' --plots --out '" + out.string() +
                             "' --assume-plan-us 1",
                         dir.path() / "err", &err),
            0)
      << err;
  for (const char* png : {"path.png", "joints.png", "accelerations.png", "rates.png", "deviation.png", "clearance.png"}) {
    const std::string bytes = read_file(out / png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

TEST(host_sim_cli, bad_scenario_exits_2_and_writes_nothing) {
  TempDir dir;
  json j = full_scenario();
  j["obstacles"][0]["radius"] = -1.0;
  const std::string file = write_file(dir.path() / "bad.json", j.dump());
  const fs::path out = dir.path() / "out";
  std::string err;
  EXPECT_EQ(host_sim_cli("run '" + file + "' --out '" + out.string() + "'", dir.path() / "err",
                         &err),
            2);
  EXPECT_EQ(err.rfind(file + ": obstacles[0].radius: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(out / "report.json"));
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
}

// The firmware image has no replay: a header of a scenario with a detection time is refused,
// naming the obstacle, instead of writing a time the image would ignore.
TEST(host_sim_cli, header_refuses_a_detection_time) {
  TempDir dir;
  const std::string scenario =
      read_file(std::string(HOST_SIM_SCENARIO_DIR) + "/late_detection_recorded.json");
  const std::string file = write_file(dir.path() / "replay.json", scenario);
  std::string err;
  EXPECT_EQ(host_sim_cli("header '" + file + "'", dir.path() / "err", &err), 2) << err;
  EXPECT_NE(err.find("obstacles: a detected_at > 0: the firmware image plans with every obstacle"),
            std::string::npos)
      << err;
}

TEST(host_sim_cli, usage_errors_exit_2_and_help_exits_0) {
  TempDir dir;
  const fs::path err = dir.path() / "err";
  EXPECT_EQ(host_sim_cli("", err), 2);
  EXPECT_EQ(host_sim_cli("run", err), 2);
  EXPECT_EQ(host_sim_cli("run x.json", err), 2);  // --out missing
  EXPECT_EQ(host_sim_cli("run x.json --out d --repeat 0", err), 2);
  EXPECT_EQ(host_sim_cli("run '" + (dir.path() / "missing.json").string() + "' --out '" +
                             (dir.path() / "out").string() + "'",
                         err),
            2);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
  for (const char* help : {"--help", "run --help", "batch --help", "header --help"})
    EXPECT_EQ(host_sim_cli(help, err), 0) << help;
}

}  // namespace

// A refusal is one line whatever the input holds: a key with a newline or a control character
// in it (JSON allows both, escaped) is named with escapes, not broken across lines (the loader
// fuzzer found the newline).
TEST(host_sim_loader, refusal_is_one_line_for_keys_with_control_characters) {
  json j = full_scenario();
  j["avoidance"]["bad\nkey\x01"] = 1;
  const host_sim::LoadResult r = host_sim::parse_scenario(j.dump(), "s.json");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.error.find('\n'), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("bad\\nkey\\x01"), std::string::npos) << r.error;
  // Broken JSON after such a key: the same.
  const host_sim::LoadResult broken = host_sim::parse_scenario("{\"a\\nb\": [1,", "s.json");
  ASSERT_FALSE(broken.ok);
  EXPECT_EQ(broken.error.find('\n'), std::string::npos) << broken.error;
}
