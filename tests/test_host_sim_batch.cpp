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

// NLopt's time_us is measured whatever the plan clock: the one wall-clock field of report.json.
json without_wall_clock(json j) {
  if (j.is_object()) {
    j.erase("time_us");
    for (auto& [key, value] : j.items()) value = without_wall_clock(value);
  } else if (j.is_array()) {
    for (json& value : j) value = without_wall_clock(value);
  }
  return j;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// --jobs 1, 2 and 5 (more threads than some scenarios need) give the same progress lines, the
// same summaries and the same files, in the same order; a failing check and a bad file are
// reported once each, in their place.
TEST(host_sim_batch, job_count_changes_nothing_but_the_time_taken) {
  TempDir dir;
  const fs::path in = dir.path() / "in";
  fs::create_directories(in);
  write_file(in / "a_sphere.json", small_scenario("a_sphere", true, 10.0));
  write_file(in / "b_tight.json", small_scenario("b_tight", true, 0.01));  // check fails
  write_file(in / "c_bad.json", R"({"robot": "melfa_rv1a", "motoin": {}})");
  write_file(in / "d_free.json", small_scenario("d_free", false, 10.0));
  write_file(in / "e_sphere.json", small_scenario("e_sphere", true, 10.0));
  const char* stems[] = {"a_sphere", "b_tight", "c_bad", "d_free", "e_sphere"};
  const int jobs[] = {1, 2, 5};
  std::string first_log, first_csv;
  json first_summary;
  std::vector<json> first_reports;
  std::vector<std::string> first_trajectories;
  for (const int j : jobs) {
    const fs::path out = dir.path() / ("out_" + std::to_string(j));
    const fs::path log = dir.path() / ("log_" + std::to_string(j));
    EXPECT_EQ(host_sim_cli("batch '" + in.string() + "' --out '" + out.string() +
                               "' --assume-plan-us 100 --jobs " + std::to_string(j),
                           log),
              2)
        << read_file(log);
    const std::string text = replaced(read_file(log), out.string(), "OUT");
    const std::string csv = read_file(out / "summary.csv");
    const json summary = json::parse(read_file(out / "summary.json"));
    std::vector<json> reports;
    std::vector<std::string> trajectories;
    for (const char* stem : stems) {
      if (std::string(stem) == "c_bad") {
        EXPECT_FALSE(fs::exists(out / stem / "report.json"));
        continue;
      }
      reports.push_back(without_wall_clock(json::parse(read_file(out / stem / "report.json"))));
      trajectories.push_back(read_file(out / stem / "trajectory.csv"));
    }
    // Each scenario once, in file order, with its outcome.
    ASSERT_EQ(summary["rows"].size(), 5u) << text;
    for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(summary["rows"][i]["name"], stems[i]);
    EXPECT_EQ(summary["rows"][1]["checks_ok"], false);
    EXPECT_EQ(summary["rows"][2]["status"], "error");
    EXPECT_EQ(summary["passed"], 3);
    EXPECT_EQ(summary["failed"], 1);
    EXPECT_EQ(summary["errors"], 1);
    EXPECT_EQ(lines(text).size(), 6u) << text;  // five progress lines and the summary line
    for (std::size_t i = 0; i < 5; ++i)
      EXPECT_EQ(lines(text)[i].rfind("[" + std::to_string(i + 1) + "/5] " + stems[i] + ":", 0), 0u)
          << text;
    if (j == jobs[0]) {
      first_log = text;
      first_csv = csv;
      first_summary = summary;
      first_reports = reports;
      first_trajectories = trajectories;
      continue;
    }
    EXPECT_EQ(text, first_log) << "--jobs " << j;
    EXPECT_EQ(csv, first_csv) << "--jobs " << j;
    EXPECT_EQ(summary, first_summary) << "--jobs " << j;
    ASSERT_EQ(reports.size(), first_reports.size());
    for (std::size_t i = 0; i < reports.size(); ++i) {
      EXPECT_EQ(reports[i], first_reports[i]) << "--jobs " << j << ", report " << i;
      EXPECT_EQ(trajectories[i], first_trajectories[i]) << "--jobs " << j << ", trajectory " << i;
    }
  }
}

// A sweep in shards (--shard K/N, as a Slurm array or GNU parallel would run it) merged with
// host_sim merge: the same summaries as one batch over everything; a shard missing or given
// twice is refused.
TEST(host_sim_batch, shards_merge_into_the_whole_batch) {
  TempDir dir;
  const fs::path in = dir.path() / "in";
  fs::create_directories(in);
  write_file(in / "a_sphere.json", small_scenario("a_sphere", true, 10.0));
  write_file(in / "b_tight.json", small_scenario("b_tight", true, 0.01));  // check fails
  write_file(in / "c_bad.json", R"({"robot": "melfa_rv1a", "motoin": {}})");
  write_file(in / "d_free.json", small_scenario("d_free", false, 10.0));
  const std::string common = " --assume-plan-us 100 --jobs 2";
  const fs::path whole = dir.path() / "whole";
  EXPECT_EQ(host_sim_cli("batch '" + in.string() + "' --out '" + whole.string() + "'" + common,
                         dir.path() / "log"),
            2);
  std::string shards;
  for (int k = 0; k < 3; ++k) {
    const fs::path out = dir.path() / ("shard_" + std::to_string(k));
    const int code = host_sim_cli("batch '" + in.string() + "' --out '" + out.string() +
                                      "' --shard " + std::to_string(k) + "/3" + common,
                                  dir.path() / "log");
    // Round robin over the sorted files: a_sphere and d_free, b_tight (fails), c_bad (bad).
    EXPECT_EQ(code, k) << read_file(dir.path() / "log");
    const json s = json::parse(read_file(out / "summary.json"));
    EXPECT_EQ(s["shard"]["index"], k);
    EXPECT_EQ(s["shard"]["count"], 3);
    shards += " '" + out.string() + "'";
  }
  const fs::path merged = dir.path() / "merged";
  EXPECT_EQ(host_sim_cli("merge" + shards + " --out '" + merged.string() + "'", dir.path() / "log"), 2)
      << read_file(dir.path() / "log");
  EXPECT_EQ(read_file(merged / "summary.csv"), read_file(whole / "summary.csv"));
  EXPECT_EQ(json::parse(read_file(merged / "summary.json")),
            json::parse(read_file(whole / "summary.json")));
  EXPECT_EQ(lines(read_file(merged / "summary.csv")).size(), 5u);

  const std::string shard0 = " '" + (dir.path() / "shard_0").string() + "'";
  const std::string shard1 = " '" + (dir.path() / "shard_1").string() + "'";
  const fs::path refused = dir.path() / "refused";
  EXPECT_EQ(host_sim_cli("merge" + shard0 + shard1 + " --out '" + refused.string() + "'",
                         dir.path() / "log"),
            2);  // shard 2 missing
  EXPECT_NE(read_file(dir.path() / "log").find("not 0..2 once each"), std::string::npos);
  EXPECT_EQ(host_sim_cli("merge" + shard0 + shard0 + shard1 + " --out '" + refused.string() + "'",
                         dir.path() / "log"),
            2);  // shard 0 twice
  EXPECT_FALSE(fs::exists(refused / "summary.json"));
  EXPECT_EQ(host_sim_cli("batch '" + in.string() + "' --out '" + refused.string() + "' --shard 3/3",
                         dir.path() / "log"),
            2);

  // A file of the same name in another directory is another scenario: merged beside the first.
  // The same directory's summary given twice is refused, a second directory given or not.
  const fs::path in2 = dir.path() / "in2";
  fs::create_directories(in2);
  write_file(in2 / "a_sphere.json", small_scenario("a_sphere", true, 10.0));
  const fs::path other = dir.path() / "other";
  EXPECT_EQ(host_sim_cli("batch '" + in2.string() + "' --out '" + other.string() + "'" + common,
                         dir.path() / "log"),
            0);
  const std::string whole_arg = " '" + whole.string() + "'", other_arg = " '" + other.string() + "'";
  const fs::path both = dir.path() / "both";
  EXPECT_EQ(host_sim_cli("merge" + whole_arg + other_arg + " --out '" + both.string() + "'",
                         dir.path() / "log"),
            2)  // c_bad's exit
      << read_file(dir.path() / "log");
  EXPECT_EQ(lines(read_file(both / "summary.csv")).size(), 6u);  // header + 4 + 1
  EXPECT_EQ(host_sim_cli("merge" + whole_arg + other_arg + whole_arg + " --out '" +
                             refused.string() + "'",
                         dir.path() / "log"),
            2);
  EXPECT_NE(read_file(dir.path() / "log").find("a_sphere.json is in two summaries of"),
            std::string::npos)
      << read_file(dir.path() / "log");
  EXPECT_FALSE(fs::exists(refused / "summary.json"));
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

// Determinism across processes (issue #13 item 5): host_sim run in two separate processes on
// scenarios of every kind writes the same trajectory, byte for byte, and the same amplitudes.
// (Within one process, and after a refused replan, test_stress checks it on thousands.)
TEST(HostSimDeterminism, TwoProcessesWriteTheSameTrajectoryByteForByte) {
  TempDir dir;
  int compared = 0;
  for (const char* name : {"paper_like", "three_spheres", "ellipsoid_exact", "panda_sphere",
                           "link_and_tip", "rate_limits_active", "duration_chosen"}) {
    const std::string file = std::string(HOST_SIM_SCENARIO_DIR) + "/" + name + ".json";
    std::string csv[2];
    json rho[2];
    for (int run = 0; run < 2; ++run) {
      const fs::path out = dir.path() / (std::string(name) + "_" + std::to_string(run));
      const int code = host_sim_cli("run '" + file + "' --out '" + out.string() +
                                        "' --assume-plan-us 1",
                                    dir.path() / "log");
      ASSERT_EQ(code, 0) << name << ": " << read_file(dir.path() / "log");
      csv[run] = read_file(out / "trajectory.csv");
      rho[run] = json::parse(read_file(out / "report.json"))["rho"];
    }
    ASSERT_FALSE(csv[0].empty()) << name;
    EXPECT_EQ(csv[0], csv[1]) << name;
    EXPECT_EQ(rho[0], rho[1]) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 7);
}
