// host_sim run with recorded detections (docs/scenario-format.md section 7): the
// executed trajectory in trajectory.csv has no jump anywhere and q, q' are continuous at the
// replan times; the report's replay block and the exit codes follow the expect blocks.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host_sim_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using host_sim_test::TempDir;

std::string scenario(const std::string& name) {
  return std::string(HOST_SIM_SCENARIO_DIR) + "/" + name + ".json";
}

// Plan times are assumed, not measured (--assume-plan-us): what these tests check must not
// depend on how loaded the machine is. 100 us is well inside every recorded budget.
int run(const std::string& file, const fs::path& out, double assume_plan_us = 100.0) {
  const std::string cmd = std::string("'") + HOST_SIM_EXE + "' run '" + file + "' --out '" +
                          out.string() + "' --assume-plan-us " + std::to_string(assume_plan_us) +
                          " >'" + (out.string() + ".log") + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

// trajectory.csv as rows of numbers (header checked for the column count).
struct Csv {
  int joints = 0;
  std::vector<std::vector<double>> rows;
  double t(std::size_t k) const { return rows[k][0]; }
  double q(std::size_t k, int j) const { return rows[k][static_cast<std::size_t>(1 + j)]; }
  double qd(std::size_t k, int j) const { return rows[k][static_cast<std::size_t>(1 + joints + j)]; }
  double qdd(std::size_t k, int j) const {
    return rows[k][static_cast<std::size_t>(1 + 2 * joints + j)];
  }
};

Csv read_csv(const fs::path& p, int joints) {
  Csv c;
  c.joints = joints;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(std::count(line.begin(), line.end(), ','), 3 * joints + 7) << line;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) r.push_back(std::stod(cell));
    c.rows.push_back(std::move(r));
  }
  return c;
}

// No jump anywhere: |x_{k+1} - x_k| <= max|x'| dt * 1.01 + eps for q (x' = q') and q' (q'').
void expect_no_jumps(const Csv& c) {
  ASSERT_GT(c.rows.size(), 2u);
  for (int j = 0; j < c.joints; ++j) {
    double max_qd = 0.0, max_qdd = 0.0, step_q = 0.0, step_qd = 0.0;
    for (std::size_t k = 0; k < c.rows.size(); ++k) {
      max_qd = std::max(max_qd, std::abs(c.qd(k, j)));
      max_qdd = std::max(max_qdd, std::abs(c.qdd(k, j)));
    }
    for (std::size_t k = 0; k + 1 < c.rows.size(); ++k) {
      const double dt = c.t(k + 1) - c.t(k);
      step_q = std::max(step_q, std::abs(c.q(k + 1, j) - c.q(k, j)) - max_qd * dt * 1.01);
      step_qd = std::max(step_qd, std::abs(c.qd(k + 1, j) - c.qd(k, j)) - max_qdd * dt * 1.01);
    }
    EXPECT_LE(step_q, 1e-12) << "joint " << j;
    EXPECT_LE(step_qd, 1e-12) << "joint " << j;
  }
}

// At time t: q and q' continuous (C2 motion): their second differences across the replan are
// bounded by max|q''| dt^2 and max|q'''| dt^2 (q''' estimated from the q'' column), far below
// what a jump would give.
void expect_continuous_at(const Csv& c, double t) {
  std::size_t k = 1;
  while (k + 2 < c.rows.size() && c.t(k) < t) ++k;
  ASSERT_GE(k, 2u);
  for (int j = 0; j < c.joints; ++j) {
    double max_qdd = 0.0, max_qddd = 0.0;
    for (std::size_t i = 0; i + 1 < c.rows.size(); ++i) {
      max_qdd = std::max(max_qdd, std::abs(c.qdd(i, j)));
      max_qddd =
          std::max(max_qddd, std::abs(c.qdd(i + 1, j) - c.qdd(i, j)) / (c.t(i + 1) - c.t(i)));
    }
    const double dt = c.t(k) - c.t(k - 1);
    const double d2q = c.q(k + 1, j) - 2.0 * c.q(k, j) + c.q(k - 1, j);
    const double d2qd = c.qd(k + 1, j) - 2.0 * c.qd(k, j) + c.qd(k - 1, j);
    EXPECT_LE(std::abs(d2q), max_qdd * dt * dt * 1.01 + 1e-12) << "joint " << j << " at t = " << t;
    EXPECT_LE(std::abs(d2qd), max_qddd * dt * dt * 1.5 + 1e-12) << "joint " << j << " at t = " << t;
  }
}

TEST(HostSimReplay, TwoDetectionsBothReplanOkAndTheMotionStaysContinuous) {
  TempDir dir;
  const fs::path out = dir.path() / "two";
  ASSERT_EQ(run(scenario("two_detections"), out), 0);
  const json r = read_json(out / "report.json");
  EXPECT_EQ(r["status"], "ok");
  ASSERT_TRUE(r.contains("replay"));
  const json& p = r["replay"];
  EXPECT_TRUE(p["c2_ok"].get<bool>());
  EXPECT_LE(p["max_tick_step"].get<double>(), p["max_tick_step_bound"].get<double>() * 1.01 + 1e-12);
  ASSERT_EQ(p["detections"].size(), 2u);
  int previous_windows = 0;
  for (const json& d : p["detections"]) {
    EXPECT_EQ(d["status"], "ok");
    EXPECT_GE(d["windows_after"].get<int>(), previous_windows);
    previous_windows = d["windows_after"].get<int>();
    EXPECT_GE(d["earliest"].get<double>(), d["time"].get<double>());
  }
  EXPECT_EQ(r["windows"].size(), static_cast<std::size_t>(previous_windows));
  EXPECT_GE(r["min_clearance"]["optimised"].get<double>(), 0.08 - 1e-9);
  const Csv c = read_csv(out / "trajectory.csv", r["robot"]["joints"].get<int>());
  EXPECT_EQ(c.rows.size(), r["samples"].get<std::size_t>());
  expect_no_jumps(c);
  for (const json& d : p["detections"]) {
    expect_continuous_at(c, d["time"].get<double>());
    expect_continuous_at(c, d["earliest"].get<double>());
  }
  // New windows start at or after their replan's earliest time.
  const json& w = r["windows"];
  EXPECT_GE(w.back()["start"].get<double>(), p["detections"][1]["earliest"].get<double>() - 1e-12);
}

TEST(HostSimReplay, EarlyEnoughDetectionIsAvoided) {
  TempDir dir;
  const fs::path out = dir.path() / "rec";
  ASSERT_EQ(run(scenario("late_detection_recorded"), out), 0);
  const json r = read_json(out / "report.json");
  EXPECT_EQ(r["status"], "ok");
  ASSERT_EQ(r["replay"]["detections"].size(), 1u);
  EXPECT_EQ(r["replay"]["detections"][0]["status"], "ok");
  EXPECT_GE(r["min_clearance"]["optimised"].get<double>(), 0.1 - 1e-9);
  const Csv c = read_csv(out / "trajectory.csv", 6);
  expect_no_jumps(c);
  expect_continuous_at(c, r["replay"]["detections"][0]["time"].get<double>());
}

TEST(HostSimReplay, LateDetectionIsReportedAndTheOldMotionKept) {
  TempDir dir;
  const fs::path out = dir.path() / "late";
  ASSERT_EQ(run(scenario("late_detection_unavoidable"), out), 0);  // expect.status late_detection
  const json r = read_json(out / "report.json");
  EXPECT_EQ(r["status"], "late_detection");
  ASSERT_EQ(r["replay"]["detections"].size(), 1u);
  const json& d = r["replay"]["detections"][0];
  EXPECT_EQ(d["status"], "late_detection");
  EXPECT_EQ(d["windows_after"], 0);
  ASSERT_TRUE(d["least_clearance"].is_number());
  EXPECT_LT(d["least_clearance"].get<double>(), 0.1);
  EXPECT_GT(d["least_clearance_t"].get<double>(), d["time"].get<double>());
  // What the robot did: the pre-designed motion, so x = x0 on every row.
  const Csv c = read_csv(out / "trajectory.csv", 6);
  for (std::size_t k = 0; k < c.rows.size(); ++k)
    for (int i = 0; i < 3; ++i)
      ASSERT_NEAR(c.rows[k][19 + static_cast<std::size_t>(i)], c.rows[k][22 + static_cast<std::size_t>(i)], 1e-12);
  expect_no_jumps(c);
}

TEST(HostSimReplay, SharedDetectionTimeAndFailedExpectExitOne) {
  TempDir dir;
  std::ifstream in(scenario("two_detections"));
  json s = json::parse(in);
  s["obstacles"][1]["detected_at"] = 1.0;  // both at one tick: one replan
  s["expect"] = {{"status", "ok"}, {"windows", 3}};
  const fs::path file = dir.path() / "shared.json";
  std::ofstream(file) << s.dump(1);
  const fs::path out = dir.path() / "shared";
  EXPECT_EQ(run(file.string(), out), 1);  // expect.windows fails
  const json r = read_json(out / "report.json");
  EXPECT_EQ(r["status"], "ok");
  ASSERT_EQ(r["replay"]["detections"].size(), 1u);
  EXPECT_EQ(r["replay"]["detections"][0]["obstacles"].size(), 2u);
  EXPECT_EQ(r["replay"]["detections"][0]["status"], "ok");
  expect_no_jumps(read_csv(out / "trajectory.csv", 6));
}

// The budget logic with an injected time: a replan taken to last longer than the budget fails
// budget.plan_us (exit 1) and nothing else; the same run taken to be fast passes. The replans
// themselves do not depend on the clock (new windows start at detection + budget either way).
TEST(HostSimReplay, ReplanOverItsBudgetFailsTheBudgetCheckOnly) {
  TempDir dir;
  const std::string file = scenario("two_detections");
  std::ifstream in(file);
  const double budget = json::parse(in)["budget"]["plan_us"].get<double>();
  const fs::path slow = dir.path() / "slow", fast = dir.path() / "fast";
  EXPECT_EQ(run(file, slow, budget * 1.5), 1);
  EXPECT_EQ(run(file, fast, budget * 0.5), 0);
  const json rs = read_json(slow / "report.json"), rf = read_json(fast / "report.json");
  EXPECT_EQ(rs["timing"]["clock"], "assumed");
  EXPECT_FALSE(rs["timing"]["within_budget"].get<bool>());
  EXPECT_TRUE(rf["timing"]["within_budget"].get<bool>());
  for (const json& d : rs["replay"]["detections"]) EXPECT_DOUBLE_EQ(d["plan_us"].get<double>(), budget * 1.5);
  for (const json& c : rs["checks"]) {
    if (c["name"] == "budget.plan_us")
      EXPECT_FALSE(c["ok"].get<bool>());
    else
      EXPECT_TRUE(c["ok"].get<bool>()) << c.dump();
  }
  EXPECT_EQ(rs["windows"], rf["windows"]);
  EXPECT_EQ(rs["rho"], rf["rho"]);
}

}  // namespace
