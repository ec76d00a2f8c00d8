// host_sim: runs scenario files on the host (docs/scenario-format.md section 3).
//
//   host_sim run SCENARIO.json --out DIR [--plots] [--repeat N]
//   host_sim batch SCENARIO_DIR --out DIR
//   host_sim header SCENARIO.json > scenario.hpp
//
// Exit status: 0 success (every expect and budget held), 1 a check failed, 2 bad input or usage
// (one line on stderr naming the file, the key path and the problem).
#include <algorithm>
#include <cassert>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sidestep_port/port.hpp"
#include "evaluate.hpp"
#include "report.hpp"
#include "scenario.hpp"
#include "sidestep/baseline.hpp"
#include "sidestep/planner.hpp"
#ifdef HOST_SIM_WITH_NLOPT
#include "nlopt_reference.hpp"
#endif

namespace host_sim {
int header_command(const std::string& path, const std::string& ns);  // header.cpp
}  // namespace host_sim

namespace {

constexpr int kExitOk = 0;
constexpr int kExitCheckFailed = 1;
constexpr int kExitBadInput = 2;

// How plan times are taken: through the port layer's clock, as on a target (host:
// steady_clock, in ns), or, with --assume-plan-us, as the given figure for every plan and
// replan. The budget logic then sees a reproducible time: tests check it that way, because a
// test must not depend on how loaded the machine is.
struct PlanClock {
  std::optional<double> assumed_us;
  std::uint64_t start() const { return sidestep::port::now(); }
  double elapsed_us(std::uint64_t t0) const {
    if (assumed_us) return *assumed_us;
    return static_cast<double>(sidestep::port::to_units(sidestep::port::now() - t0)) / 1000.0;
  }
};

struct RunOptions {
  std::string scenario;
  std::string out;
  bool plots = false;
  int repeat = 1;
  bool quiet = false;  // batch: no per-run summary on stdout
  PlanClock clock;
};

// What one run leaves for batch: the results (when it got that far) or the bad-input message.
struct RunOutcome {
  std::string error;  // set when the run exited 2
  std::optional<host_sim::RunResults> results;
};

// A message built with <<, for fail().
struct cat {
  std::ostringstream os;
  template <typename T>
  cat& operator<<(const T& v) {
    os << v;
    return *this;
  }
};

// --- plots (host_sim/plots.py, run by python3 with matplotlib) ---

#ifndef HOST_SIM_PLOTS_PY
#define HOST_SIM_PLOTS_PY "plots.py"
#endif

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : std::string(fallback);
}

// The interpreter: $HOST_SIM_PYTHON, else /usr/bin/python3 (Debian's python3-matplotlib).
std::string plots_python() { return env_or("HOST_SIM_PYTHON", "/usr/bin/python3"); }
// The script: $HOST_SIM_PLOTS_SCRIPT, else the source tree's host_sim/plots.py.
std::string plots_script() { return env_or("HOST_SIM_PLOTS_SCRIPT", HOST_SIM_PLOTS_PY); }

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

// Empty when python3 and matplotlib are usable, else the reason.
std::string plots_unavailable() {
  const std::string py = plots_python();
  const std::string script = plots_script();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec))
    return "--plots: the plotting script " + script + " is missing";
  const std::string cmd =
      shell_quote(py) + " -c 'import matplotlib' >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0)
    return "--plots: needs " + py + " with matplotlib (Debian: apt-get install python3-matplotlib); '" +
           py + " -c \"import matplotlib\"' failed";
  return "";
}

nlohmann::ordered_json vec3_json(const host_sim::Vec3d& v) {
  return nlohmann::ordered_json::array({v[0], v[1], v[2]});
}

nlohmann::ordered_json joint_rows(const std::vector<host_sim::JointVec>& rows) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const host_sim::JointVec& v : rows) {
    nlohmann::ordered_json r = nlohmann::ordered_json::array();
    for (int j = 0; j < v.size(); ++j) r.push_back(v[j]);
    a.push_back(std::move(r));
  }
  return a;
}

nlohmann::ordered_json sampled_json(const host_sim::SampledTrajectory& t) {
  nlohmann::ordered_json o;
  o["q"] = joint_rows(t.q);
  o["qdd"] = joint_rows(t.qdd);
  nlohmann::ordered_json tip = nlohmann::ordered_json::array();
  for (const host_sim::Vec3d& x : t.tip) tip.push_back(vec3_json(x));
  o["tip"] = std::move(tip);
  nlohmann::ordered_json c = nlohmann::ordered_json::array();
  for (const double v : t.clearance) c.push_back(std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr);
  o["clearance"] = std::move(c);
  return o;
}

// DIR/plot_data.json: what the plots need beyond trajectory.csv and report.json.
nlohmann::ordered_json plot_data_json(const host_sim::Scenario& s,
                                      const host_sim::SampledTrajectory& pre,
                                      const std::optional<host_sim::SampledTrajectory>& uniform,
                                      const host_sim::RunResults& r) {
  nlohmann::ordered_json d;
  d["scenario"] = s.name;
  d["robot"] = s.robot.name;
  d["joints"] = s.joints();
  d["clearance"] = s.avoidance.clearance;
  d["ellipsoid_model"] = sidestep::to_string(s.avoidance.ellipsoid_model);
  nlohmann::ordered_json windows = nlohmann::ordered_json::array();
  for (const host_sim::WindowSpan& w : r.windows)
    windows.push_back({{"start", w.start}, {"duration", w.duration}});
  d["windows"] = std::move(windows);
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const host_sim::ScenarioObstacle& o = s.obstacles[i];
    nlohmann::ordered_json j;
    const bool sphere = o.shape == sidestep::ObstacleShape::sphere;
    j["type"] = sphere ? "sphere" : "ellipsoid";
    j["center"] = vec3_json(o.center);
    if (sphere) j["radius"] = o.semi_axes[0];
    j["semi_axes"] = vec3_json(o.semi_axes);
    j["rpy"] = vec3_json(s.obstacle_rpy[i]);
    nlohmann::ordered_json rot = nlohmann::ordered_json::array();
    for (int row = 0; row < 3; ++row)
      rot.push_back({o.rotation(row, 0), o.rotation(row, 1), o.rotation(row, 2)});
    j["rotation"] = std::move(rot);
    j["detected_at"] = o.detected_at;
    obstacles.push_back(std::move(j));
  }
  d["obstacles"] = std::move(obstacles);
  d["predesigned"] = sampled_json(pre);
  d["uniform"] = uniform ? sampled_json(*uniform) : nlohmann::ordered_json(nullptr);
  return d;
}

bool has_ellipsoid(const host_sim::Scenario& s) {
  for (const host_sim::ObstacleD& o : s.obstacles)
    if (o.shape == sidestep::ObstacleShape::ellipsoid) return true;
  return false;
}

// reference.<key> when it is a finite number.
bool reference_number(const host_sim::Scenario& s, const char* key, double& out) {
  if (!s.has_reference()) return false;
  if (!s.reference.contains(key)) return false;
  const nlohmann::json& v = s.reference.at(key);
  if (!v.is_number()) return false;
  out = v.get<double>();
  return std::isfinite(out);
}

using PlannerD = sidestep::Planner<double>;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::vector<double> row(const host_sim::JointVec& v) {
  std::vector<double> r(static_cast<std::size_t>(v.size()));
  for (int j = 0; j < v.size(); ++j) r[static_cast<std::size_t>(j)] = v[j];
  return r;
}

nlohmann::ordered_json optional_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

// The checks of docs/scenario-format.md: every expect key, plus the plan-time budget.
void add_checks(const host_sim::Scenario& s, host_sim::RunResults& r) {
  const host_sim::Expect& e = s.expect;
  const std::string want = e.status ? *e.status : "ok";
  r.checks.push_back({"expect.status", false, r.status == want, r.status, want, ""});
  if (e.max_path_length) {
    const std::optional<double>& v = r.path_length.optimised;
    r.checks.push_back({"expect.max_path_length", false, v && *v <= *e.max_path_length,
                        optional_number(v), *e.max_path_length, ""});
  }
  if (e.min_clearance) {
    const std::optional<double>& v = r.min_clearance.optimised;
    r.checks.push_back({"expect.min_clearance", false, v && *v >= *e.min_clearance,
                        optional_number(v), *e.min_clearance, ""});
  }
  if (e.windows) {
    const int n = static_cast<int>(r.windows.size());
    r.checks.push_back({"expect.windows", false, n == *e.windows, n, *e.windows, ""});
  }
  if (e.max_reference_gap) {
    const std::optional<double>& v = r.reference_gap;
    r.checks.push_back({"expect.max_reference_gap", false, v && *v <= *e.max_reference_gap,
                        optional_number(v), *e.max_reference_gap,
                        r.has_reference ? "" : "the scenario has no reference"});
  }
  if (e.max_parity_gap) {
#ifdef HOST_SIM_WITH_NLOPT
    const std::optional<double>& v = r.parity_gap;
    r.checks.push_back({"expect.max_parity_gap", false, v && *v <= *e.max_parity_gap,
                        optional_number(v), *e.max_parity_gap,
                        v ? "" : "no gap: the plan or NLopt found no feasible path"});
#else
    r.checks.push_back({"expect.max_parity_gap", true, false, nullptr, *e.max_parity_gap,
                        "not checked: no NLopt reference in this build"});
#endif
  }
  r.checks.push_back({"budget.plan_us", false, r.timing.within_budget, r.timing.plan_us,
                      r.timing.budget_us, ""});
}

bool all_checks_pass(const host_sim::RunResults& r) {
  for (const host_sim::Check& c : r.checks)
    if (!c.skipped && !c.ok) return false;
  return true;
}

std::string json_text(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "null";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  return v.dump();
}

void print_length(const char* label, const std::optional<double>& length,
                  const std::optional<double>& clearance) {
  std::printf("  %-13s", label);
  if (length && std::isfinite(*length)) {
    std::printf("path length %.6f m", *length);
    if (clearance && std::isfinite(*clearance))
      std::printf(", least tip clearance %.6f m", *clearance);
    std::printf("\n");
  } else {
    std::printf("none\n");
  }
}

void print_summary(const host_sim::Scenario& s, const host_sim::RunResults& r,
                   const host_sim::SampledTrajectory& pre, const host_sim::LeastClearance& least,
                   const RunOptions& /*opt*/) {
  std::printf("scenario %s (%s)\n", s.name.c_str(), s.file.c_str());
  std::printf("  robot %s, %d joints; T = %g s; %zu obstacle%s; %d samples\n",
              s.robot.name.c_str(), s.joints(), s.motion.duration, s.obstacles.size(),
              s.obstacles.size() == 1 ? "" : "s", s.avoidance.samples);
  std::printf("  pre-designed: path length %.6f m", *r.path_length.predesigned);
  if (least.index >= 0 && std::isfinite(least.value)) {
    std::printf(", least tip clearance %.6f m at t = %.3f s (required %g m)\n", least.value,
                pre.t[static_cast<std::size_t>(least.index)], s.avoidance.clearance);
  } else {
    std::printf(", no obstacles\n");
  }
  std::printf("  status: %s; %zu window%s", r.status.c_str(), r.windows.size(),
              r.windows.size() == 1 ? "" : "s");
  for (const host_sim::WindowSpan& w : r.windows)
    std::printf(" [%.3f s, +%.3f s]", w.start, w.duration);
  std::printf("\n");
  if (r.replay) {
    const host_sim::Replay& p = *r.replay;
    std::printf("  replay at %g Hz, %ld ticks: initial plan (%d obstacle%s known at t = 0) %s; "
                "C2 across replans %s (max error %.3g)\n",
                p.rate_hz, p.ticks, p.initial_obstacles, p.initial_obstacles == 1 ? "" : "s",
                p.initial_status.c_str(), p.c2_ok ? "ok" : "BROKEN", p.c2_max_error);
    for (const host_sim::ReplayDetection& d : p.detections) {
      std::string ids;
      for (const int i : d.obstacles) ids += (ids.empty() ? "" : ",") + std::to_string(i);
      std::printf("    detection at %.3f s (obstacle %s): replan from %.3f s %s, %d window%s, "
                  "%.0f us",
                  d.time, ids.c_str(), d.earliest, d.status.c_str(), d.windows_after,
                  d.windows_after == 1 ? "" : "s", d.plan_us);
      if (d.least_clearance)
        std::printf("; not avoided: least clearance to it %.6f m at t = %.3f s",
                    *d.least_clearance, d.least_clearance_t ? *d.least_clearance_t : 0.0);
      std::printf("\n");
    }
  }
  print_length(r.replay ? "baseline (hindsight):" : "baseline:", r.path_length.uniform, r.min_clearance.uniform);
  print_length(r.replay ? "executed:" : "optimised:", r.path_length.optimised, r.min_clearance.optimised);
  if (r.min_clearance.certified && std::isfinite(*r.min_clearance.certified))
    std::printf("  %-13sleast tip clearance %.6f m at every instant, not only the samples\n",
                "certified:", *r.min_clearance.certified);
  if (r.path_length.uniform && r.path_length.optimised && *r.path_length.uniform > 0.0)
    std::printf("  optimised / baseline = %.4f\n",
                *r.path_length.optimised / *r.path_length.uniform);
  if (r.nlopt) {
    const host_sim::NloptFigures& n = *r.nlopt;
    print_length("NLopt:", n.path_length, n.min_clearance);
    std::printf("  NLopt %s from rho = 0: %s%s, %d evaluations, %.0f us; parity gap ",
                n.algorithm.c_str(), n.result.c_str(), n.feasible ? "" : " (INFEASIBLE)",
                n.evaluations, n.time_us);
    if (r.parity_gap)
      std::printf("%+.4f%%\n", 100.0 * *r.parity_gap);
    else
      std::printf("n/a\n");
  }
  double ref = 0.0;
  if (reference_number(s, "optimised", ref)) {
    std::printf("  reference optimised %.6f m; gap ", ref);
    if (r.reference_gap)
      std::printf("%+.4f%%\n", 100.0 * *r.reference_gap);
    else
      std::printf("n/a\n");
  }
  if (r.timing.clock == "assumed")
    std::printf("  plan time %.1f us (assumed with --assume-plan-us, not measured) vs budget %.0f us: %s\n",
                r.timing.plan_us, r.timing.budget_us, r.timing.within_budget ? "within" : "OVER");
  else
    std::printf("  plan time %.1f us (median of %d, after one untimed plan) vs budget %.0f us: %s\n",
                r.timing.plan_us, r.timing.repeats, r.timing.budget_us,
                r.timing.within_budget ? "within" : "OVER");
  std::printf("  optimiser %s: %d iterations, %d evaluations (worst case %d), %d starts, "
              "%d verifications\n",
              r.optimiser.status.c_str(), r.optimiser.iterations, r.optimiser.evaluations,
              r.optimiser.worst_case_evaluations, r.optimiser.starts, r.optimiser.verifications);
  for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  checks:\n");
  for (const host_sim::Check& c : r.checks) {
    std::printf("    %-4s %s: %s (limit %s)%s%s\n", c.skipped ? "SKIP" : c.ok ? "PASS" : "FAIL",
                c.name.c_str(), json_text(c.value).c_str(), json_text(c.limit).c_str(),
                c.note.empty() ? "" : "; ", c.note.c_str());
  }
}

constexpr double kC2Tolerance = 1e-9;

// max over joints of |a - b| for q, q', q''.
double c2_difference(const PlannerD::TrajectoryType& a, const PlannerD::TrajectoryType& b,
                     double t) {
  const auto x = a.sample(t);
  const auto y = b.sample(t);
  double e = 0.0;
  for (int j = 0; j < x.q.size(); ++j) {
    e = std::max(e, std::abs(x.q[j] - y.q[j]));
    e = std::max(e, std::abs(x.qd[j] - y.qd[j]));
    e = std::max(e, std::abs(x.qdd[j] - y.qdd[j]));
  }
  return e;
}

// The simulated control loop of a replay: ticks t = i / rate_hz over [0, T]; each tick samples
// the trajectory being executed, then hands the obstacles detected by t to the planner and
// replans with new windows at or after t + budget.plan_us. A replan that does not succeed leaves
// the robot on the old trajectory (and the planner without the obstacles of that detection). pieces gets one
// entry per successful replan; run_status the first status that is not ok. Empty when the
// planner rejects an obstacle.
std::optional<host_sim::Replay> replay_loop(const host_sim::Scenario& s,
                                            sidestep::EllipsoidModel model, PlannerD& planner,
                                            sidestep::Status plan_status,
                                            std::vector<host_sim::TimedTrajectory>& pieces,
                                            sidestep::Status& run_status,
                                            double& slowest_replan_us, const PlanClock& clock) {
  host_sim::Replay rp;
  rp.rate_hz = s.rate_hz;
  rp.initial_status = sidestep::to_string(plan_status);
  std::vector<std::size_t> pending;  // detected later, by detected_at
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    if (s.obstacles[i].detected_at > 0.0) pending.push_back(i);
    else ++rp.initial_obstacles;
  }
  std::stable_sort(pending.begin(), pending.end(), [&](std::size_t a, std::size_t b) {
    return s.obstacles[a].detected_at < s.obstacles[b].detected_at;
  });
  host_sim::ObstacleSetD all;
  if (all.set_model(model) != sidestep::Status::ok) return std::nullopt;
  for (const host_sim::ObstacleD& o : s.obstacles)
    if (all.add(o) != sidestep::Status::ok) return std::nullopt;
  const double T = s.motion.duration;
  const double dt = 1.0 / s.rate_hz;
  const double budget = s.plan_us * 1e-6;
  std::size_t next = 0;
  if (plan_status == sidestep::Status::ok) {
    const long ticks = static_cast<long>(std::floor(T * s.rate_hz + 1e-9)) + 1;
    rp.ticks = ticks;
    bool have_prev = false;
    PlannerD::TrajectoryType::State prev, now;
    double max_qd = 0.0, min_clearance = std::numeric_limits<double>::infinity();
    for (long i = 0; i < ticks; ++i) {
      const double t = std::min(static_cast<double>(i) * dt, T);
      pieces.back().traj.sample(t, now);  // what the robot executes at t
      for (int j = 0; j < now.q.size(); ++j) {
        max_qd = std::max(max_qd, std::abs(now.qd[j]));
        if (have_prev) rp.max_tick_step = std::max(rp.max_tick_step, std::abs(now.q[j] - prev.q[j]));
      }
      min_clearance = std::min(min_clearance, all.clearance(sidestep::tip_position(s.robot.robot, now.q)));
      prev = now;
      have_prev = true;
      if (next >= pending.size() || s.obstacles[pending[next]].detected_at > t + 1e-12) continue;
      // Every obstacle detected by this tick, in one replan.
      host_sim::ReplayDetection d;
      d.detected_at = s.obstacles[pending[next]].detected_at;
      d.time = t;
      d.earliest = t + budget;
      const int known = planner.obstacles().size();
      while (next < pending.size() && s.obstacles[pending[next]].detected_at <= t + 1e-12) {
        d.obstacles.push_back(static_cast<int>(pending[next]));
        if (planner.obstacles().add(s.obstacles[pending[next]]) != sidestep::Status::ok)
          return std::nullopt;
        ++next;
      }
      const std::uint64_t t0 = clock.start();
      const sidestep::Status st = planner.replan(d.earliest);
      d.plan_us = clock.elapsed_us(t0);
      slowest_replan_us = std::max(slowest_replan_us, d.plan_us);
      d.status = sidestep::to_string(st);
      if (st == sidestep::Status::ok) {
        // C2 across the switch: the new trajectory must agree with the old one where the robot
        // switches (t) and up to where new windows may start (earliest).
        const PlannerD::TrajectoryType& old = pieces.back().traj;
        d.c2_error = std::max(c2_difference(old, planner.trajectory(), t),
                              c2_difference(old, planner.trajectory(), std::min(d.earliest, T)));
        assert(d.c2_error <= kC2Tolerance);
        pieces.push_back({t, planner.trajectory()});
      } else {
        // Keep executing the old trajectory: a refused replan leaves the planner's trajectory
        // as it was (replan is transactional). The obstacles it could not avoid are taken back,
        // so that later detections are still planned for.
        planner.obstacles().truncate(known);
        if (run_status == sidestep::Status::ok) run_status = st;
      }
      rp.c2_max_error = std::max(rp.c2_max_error, d.c2_error);
      d.windows_after = pieces.back().traj.window_count();
      rp.detections.push_back(std::move(d));
    }
    rp.max_tick_step_bound = max_qd * dt;
    rp.tick_min_clearance = min_clearance;
  }
  // Detections the motion never reached (after T, or no initial plan to execute).
  for (; next < pending.size(); ++next) {
    host_sim::ReplayDetection d;
    d.detected_at = d.time = s.obstacles[pending[next]].detected_at;
    d.earliest = d.time + budget;
    d.obstacles.push_back(static_cast<int>(pending[next]));
    d.status = "not_reached";
    d.windows_after = pieces.back().traj.window_count();
    rp.detections.push_back(std::move(d));
  }
  rp.c2_ok = rp.c2_max_error <= kC2Tolerance;
  return rp;
}

int run_command(const RunOptions& opt, RunOutcome* outcome = nullptr) {
  const auto fail = [&](const cat& m) {
    if (outcome != nullptr) outcome->error = m.os.str();
    else std::cerr << m.os.str() << '\n';
    return kExitBadInput;
  };
  // Before anything is planned or written: --plots without matplotlib is a usage error.
  if (opt.plots) {
    const std::string why = plots_unavailable();
    if (!why.empty()) return fail(cat() << "host_sim: " << why);
  }
  const host_sim::LoadResult loaded = host_sim::load_scenario(opt.scenario);
  if (!loaded) {
    return fail(cat() << loaded.error);
  }
  const host_sim::Scenario& s = loaded.scenario;

  host_sim::TrajectoryD traj;
  sidestep::Status st = host_sim::make_trajectory(s, traj);
  if (st != sidestep::Status::ok) {
    return fail(cat() << s.file << ": motion: rejected by the library: " << sidestep::to_string(st));
  }
  host_sim::ObstacleSetD obstacles;
  sidestep::EllipsoidModel model = s.avoidance.ellipsoid_model;
  st = host_sim::make_obstacle_set(s, obstacles);
  if (st == sidestep::Status::unsupported && !has_ellipsoid(s)) {
    // Spheres are modelled exactly either way: the bounding-sphere set gives the same distances.
    host_sim::Scenario spheres = s;
    model = spheres.avoidance.ellipsoid_model = sidestep::EllipsoidModel::bounding_sphere;
    st = host_sim::make_obstacle_set(spheres, obstacles);
  }
  if (st == sidestep::Status::unsupported) {
    return fail(cat() << s.file << ": avoidance.ellipsoid_model: \""
                      << sidestep::to_string(s.avoidance.ellipsoid_model)
                      << "\" is not supported by this build of the library");
  }
  if (st != sidestep::Status::ok) {
    return fail(cat() << s.file << ": obstacles: rejected by the library: " << sidestep::to_string(st));
  }

  // Replay (docs/scenario-format.md section 7) when any obstacle is detected later.
  bool replay = false;
  for (const host_sim::ScenarioObstacle& o : s.obstacles)
    if (o.detected_at > 0.0) replay = true;

  // The planner (large: on the heap). Without replay every obstacle is known at t = 0; with it,
  // only those with detected_at <= 0.
  auto planner = std::make_unique<PlannerD>();
  st = planner->configure(s.robot.robot, planner_settings(s, model));
  if (st != sidestep::Status::ok) {
    return fail(cat() << s.file << ": avoidance: rejected by the planner: " << sidestep::to_string(st));
  }
  // A planner with every obstacle, for the figures computed as if all were known at t = 0.
  std::unique_ptr<PlannerD> hindsight;
  if (replay) hindsight = std::make_unique<PlannerD>(*planner);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    if (hindsight) {
      st = hindsight->obstacles().add(s.obstacles[i]);
      if (st != sidestep::Status::ok)
        return fail(cat() << s.file << ": obstacles[" << i << "]: rejected by the planner: " << sidestep::to_string(st));
      if (s.obstacles[i].detected_at > 0.0) continue;
    }
    st = planner->obstacles().add(s.obstacles[i]);
    if (st != sidestep::Status::ok) {
      return fail(cat() << s.file << ": obstacles[" << i << "]: rejected by the planner: " << sidestep::to_string(st));
    }
  }
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(opt.repeat));
  // One untimed plan first: the first touch of the planner's memory (page faults, cold caches)
  // is a cost of the host, not of the plan.
  sidestep::Status plan_status = planner->plan(s.motion.start, s.motion.goal, s.motion.duration);
  for (int i = 0; i < opt.repeat; ++i) {
    const std::uint64_t t0 = opt.clock.start();
    plan_status = planner->plan(s.motion.start, s.motion.goal, s.motion.duration);
    times.push_back(opt.clock.elapsed_us(t0));
  }
  // Of the plan; in replay of the last successful replan (or the initial plan without one).
  const PlannerD::Statistics& stats = planner->statistics();

  // The control loop: the robot executes pieces.back() from pieces.back().from on.
  std::vector<host_sim::TimedTrajectory> pieces;
  pieces.push_back({0.0, planner->trajectory()});
  std::optional<host_sim::Replay> replay_info;
  sidestep::Status run_status = plan_status;
  double slowest_replan_us = 0.0;
  if (replay) {
    replay_info = replay_loop(s, model, *planner, plan_status, pieces, run_status, slowest_replan_us,
                              opt.clock);
    if (!replay_info) return fail(cat() << s.file << ": obstacles: rejected by the planner");
  }
  const bool planned = plan_status == sidestep::Status::ok;  // the initial plan
  const PlannerD::TrajectoryType& executed_traj = pieces.back().traj;

  const host_sim::SampledTrajectory pre =
      host_sim::sample_trajectory(s.robot.robot, traj, obstacles, s.avoidance.samples);
  const host_sim::LeastClearance least = host_sim::least_clearance(pre);
  const host_sim::SampledTrajectory executed =
      host_sim::sample_piecewise(s.robot.robot, pieces, obstacles, s.avoidance.samples);
  if (replay_info) {
    // What the robot did about each detection that was not avoided.
    for (host_sim::ReplayDetection& d : replay_info->detections) {
      if (d.status == "ok") continue;
      host_sim::ObstacleSetD these;
      if (these.set_model(model) != sidestep::Status::ok) continue;
      for (const int i : d.obstacles) (void)these.add(s.obstacles[static_cast<std::size_t>(i)]);
      double best = std::numeric_limits<double>::infinity();
      double when = 0.0;
      for (std::size_t k = 0; k < executed.size(); ++k) {
        const double c = these.clearance(executed.tip[k]);
        if (c < best) {
          best = c;
          when = executed.t[k];
        }
      }
      d.least_clearance = best;
      d.least_clearance_t = when;
    }
  }

  host_sim::RunResults r;
  r.scenario = s.name;
  r.status = sidestep::to_string(run_status);
  r.robot_name = s.robot.name;
  r.joints = s.joints();
  r.samples = s.avoidance.samples;
  r.path_length.predesigned = host_sim::path_length(pre.tip);
  if (!s.obstacles.empty()) r.min_clearance.predesigned = least.value;
  r.has_reference = s.has_reference();
  for (int w = 0; w < executed_traj.window_count(); ++w) {
    r.windows.push_back({executed_traj.window(w).start, executed_traj.window(w).duration});
    r.rho.push_back(row(executed_traj.window(w).rho));
  }
  if (planned) {
    // Replay: the executed trajectory (whatever the replans did), on the full grid.
    const double length = replay ? host_sim::path_length(executed.tip) : stats.optimised_length;
    r.path_length.optimised = length;
    if (!s.obstacles.empty())
      r.min_clearance.optimised =
          replay ? host_sim::least_clearance(executed).value : stats.min_clearance;
    // The certificate is of the planner's last committed trajectory (in replay: the last
    // successful replan's, which is what the robot executes from its switch time on).
    if (!s.obstacles.empty()) r.min_clearance.certified = stats.certified_clearance;
    double ref = 0.0;
    if (reference_number(s, "optimised", ref) && ref > 0.0)
      r.reference_gap = (length - ref) / ref;
  }

  // Baseline and NLopt: on the plan's windows; in replay on a plan with every obstacle known at
  // t = 0 (hindsight), since the executed trajectory is no single plan.
  sidestep::Status ref_status = plan_status;
  if (hindsight) ref_status = hindsight->plan(s.motion.start, s.motion.goal, s.motion.duration);
  const PlannerD& ref_planner = hindsight ? *hindsight : *planner;
  const bool ref_planned = ref_status == sidestep::Status::ok;

  // The uniform baseline, on a copy of the planner, where the windows were placed.
  std::optional<host_sim::SampledTrajectory> uniform_sampled;
  if (ref_planned || ref_status == sidestep::Status::no_feasible_solution) {
    auto baseline = std::make_unique<PlannerD>(ref_planner);
    host_sim::RhoTable uniform_rho;
    bool feasible = true;
    for (int w = 0; w < baseline->trajectory().window_count() && feasible; ++w) {
      auto problem = std::make_unique<PlannerD::Problem>();
      baseline->window_problem(w, *problem);
      const auto b = sidestep::uniform_baseline(*problem, s.avoidance.rho_max);
      feasible = b.feasible;
      if (feasible) {
        baseline->set_window_rho(w, b.rho);
        uniform_rho.push_back(row(b.rho));
      }
    }
    if (feasible && baseline->feasible_at_samples()) {  // the baseline is defined on samples
      double length = 0.0, clearance = 0.0;
      baseline->measure(length, clearance);
      r.path_length.uniform = length;
      if (!s.obstacles.empty()) r.min_clearance.uniform = clearance;
      r.uniform_rho = uniform_rho;
      if (opt.plots)
        uniform_sampled = host_sim::sample_trajectory(s.robot.robot, baseline->trajectory(),
                                                      obstacles, s.avoidance.samples);
    }
  }

#ifdef HOST_SIM_WITH_NLOPT
  // The NLopt reference on the same windows, each from rho = 0 (the pre-designed point).
  if (ref_planned || ref_status == sidestep::Status::no_feasible_solution) {
    const sidestep::reference::NloptPlanResult ref = sidestep::reference::solve_plan_nlopt(ref_planner);
    host_sim::NloptFigures n;
    n.result = ref.result;
    n.feasible = ref.feasible;
    n.path_length = ref.path_length;
    if (!s.obstacles.empty()) n.min_clearance = ref.min_clearance;
    for (const sidestep::reference::NloptResult& w : ref.windows) n.rho.push_back(row(w.rho));
    n.evaluations = ref.evaluations;
    n.time_us = ref.time_us;
    r.nlopt = n;
    // Replay: no gap - the executed trajectory and the hindsight reference solve different
    // problems.
    if (!replay && planned && ref.feasible && ref.path_length > 0.0)
      r.parity_gap = (stats.optimised_length - ref.path_length) / ref.path_length;
  }
#endif

  r.optimiser.status = sidestep::to_string(stats.optimiser);
  r.optimiser.iterations = stats.iterations;
  r.optimiser.evaluations = stats.evaluations;
  r.optimiser.starts = stats.starts;
  r.optimiser.verifications = stats.verifications;
  r.optimiser.worst_case_evaluations = planner->worst_case_evaluations();
  r.timing.plan_us = std::max(median(times), slowest_replan_us);
  r.timing.repeats = opt.repeat;
  r.timing.budget_us = s.plan_us;
  r.timing.within_budget = r.timing.plan_us <= s.plan_us;
  r.timing.clock = opt.clock.assumed_us ? "assumed" : "measured";
  r.peaks = host_sim::peaks(executed);
  if (replay_info) {
    r.replay = replay_info;
    r.notes.push_back("replay: optimised figures, windows, rho, peaks and trajectory.csv are of "
                      "the executed trajectory; uniform and nlopt are of a plan with every "
                      "obstacle known at t = 0 (hindsight: status " +
                      std::string(sidestep::to_string(ref_status)) + "); parity is null");
    r.notes.push_back("replay: timing.plan_us is the slower of the initial plan (median) and "
                      "the slowest replan (one call each)");
  }
  add_checks(s, r);
  if (replay_info)
    r.checks.push_back({"replay.c2", false, replay_info->c2_ok, replay_info->c2_max_error,
                        kC2Tolerance, "q, q', q'' of old and new trajectory at each replan"});

  host_sim::AtomicOutput out(opt.out);
  if (!out.prepare()) {
    return fail(cat() << out.error());
  }
  std::ofstream* csv = out.open("trajectory.csv");
  if (csv == nullptr) {
    return fail(cat() << out.error());
  }
  host_sim::write_trajectory_csv(*csv, executed, pre);
  if (opt.plots) {
    std::ofstream* pd = out.open("plot_data.json");
    if (pd == nullptr) return fail(cat() << out.error());
    *pd << plot_data_json(s, pre, uniform_sampled, r).dump() << '\n';
  }
  std::ofstream* report = out.open("report.json");  // renamed last: marks a complete run
  if (report == nullptr) {
    return fail(cat() << out.error());
  }
  *report << host_sim::report_json(r).dump(2) << '\n';
  if (!out.commit()) {
    return fail(cat() << out.error());
  }

  const std::filesystem::path dir(opt.out);
  if (opt.plots) {
    // plots.py writes each PNG to a temporary file and renames it into place.
    const std::string cmd = shell_quote(plots_python()) + " " + shell_quote(plots_script()) +
                            " " + shell_quote(dir.string()) + (opt.quiet ? " >/dev/null" : "");
    if (std::system(cmd.c_str()) != 0)
      return fail(cat() << "host_sim: --plots: " << plots_script() << " failed on "
                        << dir.string() << " (report.json and trajectory.csv were written)");
  }
  if (outcome != nullptr) outcome->results = r;
  if (!opt.quiet) {
    print_summary(s, r, pre, least, opt);
    std::printf("  wrote %s, %s%s\n", (dir / "report.json").string().c_str(),
                (dir / "trajectory.csv").string().c_str(),
                opt.plots ? ", plot_data.json, path.png, joints.png, accelerations.png, deviation.png"
                          : "");
  }
  return all_checks_pass(r) ? kExitOk : kExitCheckFailed;
}

// --- batch ---

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (const char c : v) {
    if (c == '"') q += '"';
    q += c == '\n' ? ' ' : c;
  }
  return q + "\"";
}

std::string csv_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", *v);
  return buf;
}

// "%.4f", or with percent: "%+.3f%%" of 100 v; "n/a" when empty.
std::string short_number(const std::optional<double>& v, bool percent = false) {
  if (!v || !std::isfinite(*v)) return "n/a";
  char buf[40];
  if (percent)
    std::snprintf(buf, sizeof buf, "%+.3f%%", 100.0 * *v);
  else
    std::snprintf(buf, sizeof buf, "%.4f", *v);
  return buf;
}

// host_sim batch SCENARIO_DIR --out DIR: every *.json of the directory (sorted by file name),
// each run as `run` would into DIR/<file stem>/, then DIR/summary.csv and DIR/summary.json.
// Exit: 2 when the directory is unusable (nothing run) or when any scenario was bad input (it is
// reported in its summary row and the batch goes on), else 1 when any scenario's checks failed,
// else 0.
int batch_command(const std::string& scenario_dir, const std::string& out_dir,
                  const PlanClock& clock) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(scenario_dir, ec)) {
    std::cerr << scenario_dir << ": not a directory\n";
    return kExitBadInput;
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(scenario_dir, ec))
    if (e.path().extension() == ".json" && e.is_regular_file()) files.push_back(e.path());
  if (ec) {
    std::cerr << scenario_dir << ": cannot list: " << ec.message() << '\n';
    return kExitBadInput;
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::cerr << scenario_dir << ": no *.json scenario files\n";
    return kExitBadInput;
  }

  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::ostringstream csv;
  csv << "name,file,status,exit,windows,predesigned_length,uniform_length,optimised_length,"
         "min_clearance,parity_gap,plan_us,budget_us,checks_ok,failed_checks,error\n";
  int bad = 0, failed = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string stem = files[i].stem().string();
    RunOptions opt;
    opt.scenario = files[i].string();
    opt.out = (fs::path(out_dir) / stem).string();
    opt.quiet = true;
    opt.clock = clock;
    RunOutcome o;
    int code = kExitBadInput;
    try {
      code = run_command(opt, &o);
    } catch (const std::exception& e) {
      o.error = std::string("host_sim: ") + e.what();
    }
    nlohmann::ordered_json row;
    std::string failed_checks;
    std::printf("[%zu/%zu] ", i + 1, files.size());
    if (code == kExitBadInput || !o.results) {
      ++bad;
      code = kExitBadInput;
      row["name"] = stem;
      row["file"] = files[i].filename().string();
      row["status"] = "error";
      row["exit"] = code;
      row["windows"] = nullptr;
      row["predesigned_length"] = nullptr;
      row["uniform_length"] = nullptr;
      row["optimised_length"] = nullptr;
      row["min_clearance"] = nullptr;
      row["parity_gap"] = nullptr;
      row["plan_us"] = nullptr;
      row["budget_us"] = nullptr;
      row["checks_ok"] = false;
      row["failed_checks"] = nlohmann::ordered_json::array();
      row["error"] = o.error;
      std::printf("%s: ERROR: %s\n", stem.c_str(), o.error.c_str());
      csv << csv_field(stem) << ',' << csv_field(files[i].filename().string()) << ",error,"
          << code << ",,,,,,,,,false,," << csv_field(o.error) << '\n';
    } else {
      const host_sim::RunResults& r = *o.results;
      const bool ok = code == kExitOk;
      if (!ok) ++failed;
      nlohmann::ordered_json fc = nlohmann::ordered_json::array();
      for (const host_sim::Check& c : r.checks)
        if (!c.skipped && !c.ok) {
          fc.push_back(c.name);
          failed_checks += (failed_checks.empty() ? "" : " ") + c.name;
        }
      row["name"] = r.scenario;
      row["file"] = files[i].filename().string();
      row["status"] = r.status;
      row["exit"] = code;
      row["windows"] = r.windows.size();
      row["predesigned_length"] = optional_number(r.path_length.predesigned);
      row["uniform_length"] = optional_number(r.path_length.uniform);
      row["optimised_length"] = optional_number(r.path_length.optimised);
      row["min_clearance"] = optional_number(r.min_clearance.optimised);
      row["parity_gap"] = optional_number(r.parity_gap);
      row["plan_us"] = r.timing.plan_us;
      row["budget_us"] = r.timing.budget_us;
      row["checks_ok"] = ok;
      row["failed_checks"] = std::move(fc);
      row["error"] = nullptr;
      std::printf("%s: %s, optimised %s m (baseline %s m), gap vs NLopt %s, plan %.0f us, "
                  "checks %s%s%s\n",
                  r.scenario.c_str(), r.status.c_str(),
                  short_number(r.path_length.optimised).c_str(),
                  short_number(r.path_length.uniform).c_str(),
                  short_number(r.parity_gap, true).c_str(),
                  r.timing.plan_us, ok ? "PASS" : "FAIL", ok ? "" : ": ", failed_checks.c_str());
      csv << csv_field(r.scenario) << ',' << csv_field(files[i].filename().string()) << ','
          << r.status << ',' << code << ',' << r.windows.size() << ','
          << csv_number(r.path_length.predesigned) << ',' << csv_number(r.path_length.uniform)
          << ',' << csv_number(r.path_length.optimised) << ','
          << csv_number(r.min_clearance.optimised) << ',' << csv_number(r.parity_gap) << ','
          << csv_number(r.timing.plan_us) << ',' << csv_number(r.timing.budget_us) << ','
          << (ok ? "true" : "false") << ',' << csv_field(failed_checks) << ",\n";
    }
    std::fflush(stdout);
    rows.push_back(std::move(row));
  }

  const int code = bad > 0 ? kExitBadInput : failed > 0 ? kExitCheckFailed : kExitOk;
  nlohmann::ordered_json summary;
  summary["scenario_dir"] = scenario_dir;
  summary["scenarios"] = files.size();
  summary["passed"] = files.size() - static_cast<std::size_t>(bad + failed);
  summary["failed"] = failed;
  summary["errors"] = bad;
  summary["exit"] = code;
  summary["rows"] = std::move(rows);
  host_sim::AtomicOutput out(out_dir);
  if (!out.prepare()) {
    std::cerr << out.error() << '\n';
    return kExitBadInput;
  }
  std::ofstream* c = out.open("summary.csv");
  std::ofstream* j = c != nullptr ? out.open("summary.json") : nullptr;
  if (j == nullptr) {
    std::cerr << out.error() << '\n';
    return kExitBadInput;
  }
  *c << csv.str();
  *j << summary.dump(2) << '\n';
  if (!out.commit()) {
    std::cerr << out.error() << '\n';
    return kExitBadInput;
  }
  std::printf("%zu scenarios: %zu passed, %d failed checks, %d bad input; wrote %s, %s\n",
              files.size(), files.size() - static_cast<std::size_t>(bad + failed), failed, bad,
              (fs::path(out_dir) / "summary.csv").string().c_str(),
              (fs::path(out_dir) / "summary.json").string().c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  sidestep::port::init();
  CLI::App app{"host_sim: plans sidestep scenarios on the host and reports the results.\n"
               "Exit status: 0 success, 1 a check failed, 2 bad input or usage."};
  app.require_subcommand(1);

  RunOptions run_opt;
  CLI::App* run = app.add_subcommand(
      "run", "Plan one scenario; write DIR/report.json and DIR/trajectory.csv");
  run->add_option("scenario", run_opt.scenario, "Scenario file (JSON, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO.json");
  run->add_option("--out", run_opt.out, "Output directory (created when missing)")
      ->required()
      ->type_name("DIR");
  run->add_flag("--plots", run_opt.plots,
                "Also write path.png, joints.png, accelerations.png, deviation.png");
  run->add_option("--repeat", run_opt.repeat, "Time the plan N times and report the median")
      ->check(CLI::Range(1, 1000000))
      ->type_name("N");
  const char* assume_help =
      "Do not measure plan times: take every plan and replan to have lasted US microseconds "
      "(reproducible budget checks, for tests)";
  double run_assume = 0.0;
  CLI::Option* run_assume_opt = run->add_option("--assume-plan-us", run_assume, assume_help)
                                    ->check(CLI::NonNegativeNumber)
                                    ->type_name("US");

  std::string batch_dir;
  std::string batch_out;
  CLI::App* batch =
      app.add_subcommand("batch", "Run every *.json scenario in a directory; one report each");
  batch->add_option("scenario_dir", batch_dir, "Directory of scenario files")
      ->required()
      ->type_name("SCENARIO_DIR");
  batch->add_option("--out", batch_out, "Output directory (one subdirectory per scenario)")
      ->required()
      ->type_name("DIR");
  double batch_assume = 0.0;
  CLI::Option* batch_assume_opt = batch->add_option("--assume-plan-us", batch_assume, assume_help)
                                      ->check(CLI::NonNegativeNumber)
                                      ->type_name("US");

  std::string header_scenario;
  CLI::App* header = app.add_subcommand(
      "header", "Print the scenario as a C++ header for the firmware image (to stdout)");
  header->add_option("scenario", header_scenario, "Scenario file (JSON)")
      ->required()
      ->type_name("SCENARIO.json");
  std::string header_namespace = "sidestep_scenario";
  header->add_option("--namespace", header_namespace, "C++ namespace of the header's data")
      ->capture_default_str()
      ->type_name("NAME");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "host_sim: " << e.what() << " (see host_sim --help)\n";
    return kExitBadInput;
  }

  try {
    if (run->parsed()) {
      if (run_assume_opt->count() > 0) run_opt.clock.assumed_us = run_assume;
      return run_command(run_opt);
    }
    if (batch->parsed()) {
      PlanClock clock;
      if (batch_assume_opt->count() > 0) clock.assumed_us = batch_assume;
      return batch_command(batch_dir, batch_out, clock);
    }
    if (header->parsed()) return host_sim::header_command(header_scenario, header_namespace);
  } catch (const std::exception& e) {
    std::cerr << "host_sim: " << e.what() << '\n';
    return kExitBadInput;
  }
  return kExitBadInput;
}
