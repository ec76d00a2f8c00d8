// host_sim batch (summary.csv / summary.json, exit codes) and an independent re-derivation of
// trajectory.csv: the tip from q with sidestep::tip_position, the path length from the tips.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host_sim_test_support.hpp"
#include "scenario.hpp"
#include "sidestep/kinematics.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using host_sim_test::TempDir;

using host_sim_test::read_file;

void write_file(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

int host_sim_cli(const std::string& args, const fs::path& log) {
  const std::string cmd =
      std::string("'") + HOST_SIM_EXE + "' " + args + " >'" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Two small scenarios: one sphere beside the paper_like sweep (a window), and no obstacle.
std::string small_scenario(const std::string& name, bool obstacle, double max_length) {
  json s = {{"name", name},
            {"robot", "melfa_rv1a"},
            {"motion",
             {{"start", {1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823}},
              {"goal", {-0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599}},
              {"duration", 15.0}}},
            {"avoidance", {{"clearance", 0.1}, {"window", 4.0}, {"samples", 301}}},
            {"budget", {{"plan_us", 1e7}}},
            {"expect", {{"status", "ok"}, {"max_path_length", max_length}}}};
  s["obstacles"] = json::array();
  if (obstacle)
    s["obstacles"].push_back(
        {{"type", "sphere"}, {"center", {0.1957, 0.1401, 0.5738}}, {"radius", 0.0561}});
  return s.dump(1);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

TEST(host_sim_batch, two_scenarios_pass) {
  TempDir dir;
  fs::create_directories(dir.path() / "in");
  write_file(dir.path() / "in" / "a_sphere.json", small_scenario("a_sphere", true, 10.0));
  write_file(dir.path() / "in" / "b_free.json", small_scenario("b_free", false, 10.0));
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(host_sim_cli("batch '" + (dir.path() / "in").string() + "' --out '" + out.string() + "'",
                         dir.path() / "log"),
            0)
      << read_file(dir.path() / "log");
  const std::vector<std::string> csv = lines(read_file(out / "summary.csv"));
  ASSERT_EQ(csv.size(), 3u);  // header + 2 rows
  EXPECT_EQ(split(csv[0])[0], "name");
  EXPECT_EQ(split(csv[1])[0], "a_sphere");
  EXPECT_EQ(split(csv[2])[0], "b_free");
  const json summary = json::parse(read_file(out / "summary.json"));
  ASSERT_EQ(summary["rows"].size(), 2u);
  EXPECT_EQ(summary["exit"], 0);
  for (const json& r : summary["rows"]) {
    EXPECT_EQ(r["status"], "ok");
    EXPECT_EQ(r["checks_ok"], true);
  }
  EXPECT_EQ(summary["rows"][0]["windows"], 1);
  EXPECT_EQ(summary["rows"][1]["windows"], 0);
  EXPECT_TRUE(fs::exists(out / "a_sphere" / "report.json"));
  EXPECT_TRUE(fs::exists(out / "b_free" / "trajectory.csv"));
  const std::string log = read_file(dir.path() / "log");
  EXPECT_NE(log.find("[1/2] a_sphere: ok"), std::string::npos) << log;
  EXPECT_NE(log.find("[2/2] b_free: ok"), std::string::npos) << log;
}

TEST(host_sim_batch, failed_check_exits_1_and_bad_file_exits_2) {
  TempDir dir;
  fs::create_directories(dir.path() / "in");
  write_file(dir.path() / "in" / "a.json", small_scenario("a", true, 0.01));  // limit too tight
  write_file(dir.path() / "in" / "b.json", small_scenario("b", false, 10.0));
  const std::string args =
      "batch '" + (dir.path() / "in").string() + "' --out '" + (dir.path() / "out").string() + "'";
  EXPECT_EQ(host_sim_cli(args, dir.path() / "log"), 1) << read_file(dir.path() / "log");
  json summary = json::parse(read_file(dir.path() / "out" / "summary.json"));
  EXPECT_EQ(summary["rows"][0]["checks_ok"], false);
  EXPECT_EQ(summary["rows"][0]["failed_checks"][0], "expect.max_path_length");
  EXPECT_EQ(summary["rows"][1]["checks_ok"], true);

  // A bad file is reported in its row, the batch goes on, and the exit is 2.
  write_file(dir.path() / "in" / "c.json", R"({"robot": "melfa_rv1a", "motoin": {}})");
  EXPECT_EQ(host_sim_cli(args, dir.path() / "log"), 2) << read_file(dir.path() / "log");
  summary = json::parse(read_file(dir.path() / "out" / "summary.json"));
  ASSERT_EQ(summary["rows"].size(), 3u);
  EXPECT_EQ(summary["rows"][2]["status"], "error");
  EXPECT_NE(summary["rows"][2]["error"].get<std::string>().find("motoin"), std::string::npos);
  EXPECT_EQ(lines(read_file(dir.path() / "out" / "summary.csv")).size(), 4u);

  EXPECT_EQ(host_sim_cli("batch '" + (dir.path() / "nowhere").string() + "' --out '" +
                             (dir.path() / "o2").string() + "'",
                         dir.path() / "log"),
            2);
}

// trajectory.csv re-derived: x,y,z = tip_position(robot, q); x0,y0,z0 = the tip of the
// pre-designed trajectory at t; sum |x_k - x_{k-1}| = report.json path_length.optimised.
TEST(host_sim_batch, trajectory_csv_rederived) {
  TempDir dir;
  const fs::path file = dir.path() / "s.json";
  write_file(file, small_scenario("s", true, 10.0));
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(host_sim_cli("run '" + file.string() + "' --out '" + out.string() + "'",
                         dir.path() / "log"),
            0)
      << read_file(dir.path() / "log");
  const host_sim::LoadResult loaded = host_sim::load_scenario(file.string());
  ASSERT_TRUE(loaded) << loaded.error;
  const host_sim::Scenario& s = loaded.scenario;
  host_sim::TrajectoryD pre;
  ASSERT_EQ(host_sim::make_trajectory(s, pre), sidestep::Status::ok);
  const int n = s.joints();

  const std::vector<std::string> csv = lines(read_file(out / "trajectory.csv"));
  ASSERT_EQ(csv.size(), 302u);
  const std::vector<std::string> header = split(csv[0]);
  ASSERT_EQ(header.size(), static_cast<std::size_t>(1 + 3 * n + 7));
  EXPECT_EQ(header[1], "q1");
  EXPECT_EQ(header[static_cast<std::size_t>(1 + 3 * n)], "x");
  double length = 0.0;
  host_sim::Vec3d previous = host_sim::Vec3d::Zero();
  for (std::size_t k = 1; k < csv.size(); ++k) {
    const std::vector<std::string> cells = split(csv[k]);
    ASSERT_EQ(cells.size(), header.size());
    std::vector<double> v;
    for (const std::string& c : cells) v.push_back(std::strtod(c.c_str(), nullptr));
    const double t = v[0];
    EXPECT_NEAR(t, 15.0 * static_cast<double>(k - 1) / 300.0, 1e-12);
    host_sim::JointVec q(n);
    for (int j = 0; j < n; ++j) q[j] = v[static_cast<std::size_t>(1 + j)];
    const host_sim::Vec3d x = sidestep::tip_position(s.robot.robot, q);
    const std::size_t c = static_cast<std::size_t>(1 + 3 * n);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(v[c + static_cast<std::size_t>(i)], x[i], 1e-12);
    const host_sim::Vec3d x0 = sidestep::tip_position(s.robot.robot, pre.position(t));
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(v[c + 3 + static_cast<std::size_t>(i)], x0[i], 1e-12);
    // The tip clearance of the one sphere.
    const double clearance = (x - host_sim::Vec3d(0.1957, 0.1401, 0.5738)).norm() - 0.0561;
    EXPECT_NEAR(v[c + 6], clearance, 1e-12);
    if (k > 1) length += (x - previous).norm();
    previous = x;
  }
  const json report = json::parse(read_file(out / "report.json"));
  EXPECT_NEAR(length, report["path_length"]["optimised"].get<double>(), 1e-9);
}

}  // namespace
