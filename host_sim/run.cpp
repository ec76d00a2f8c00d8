// host_sim run, stage by stage: the scenario's geometry and planners, the timed plan (and in
// replay the control loop), sampling, the figures of the plan, the baseline and the NLopt
// reference, the checks, the output files, the summary.
#include "run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "checks.hpp"
#include "evaluate.hpp"
#include "plots.hpp"
#include "replay.hpp"
#include "scenario.hpp"
#include "sidestep/baseline.hpp"
#include "sidestep/rate_limits.hpp"
#include "summary.hpp"
#ifdef HOST_SIM_WITH_NLOPT
#include "nlopt_reference.hpp"
#endif

namespace host_sim {
namespace {

// A message built with <<, for a stage's error.
struct cat {
  std::ostringstream os;
  template <typename T>
  cat& operator<<(const T& v) {
    os << v;
    return *this;
  }
  operator std::string() const { return os.str(); }
};

// What the library makes of the scenario.
struct Setup {
  TrajectoryD pre;  // the pre-designed trajectory
  ObstacleSetD obstacles;
  sidestep::EllipsoidModel model = sidestep::EllipsoidModel::bounding_sphere;
  // Replay (docs/scenario-format.md section 7) when any obstacle is detected later.
  bool replay = false;
  // The planner (large: on the heap). Without replay every obstacle is known at t = 0; with it,
  // only those with detected_at <= 0.
  std::unique_ptr<PlannerD> planner;
  // A planner with every obstacle, for the figures computed as if all were known at t = 0.
  std::unique_ptr<PlannerD> hindsight;
};

// What was planned and what the robot executes.
struct Execution {
  std::vector<double> times;  // of the timed plans
  sidestep::Status plan_status = sidestep::Status::ok;  // the initial plan
  sidestep::Status run_status = sidestep::Status::ok;
  // The control loop: the robot executes pieces.back() from pieces.back().from on.
  std::vector<TimedTrajectory> pieces;
  std::optional<Replay> replay;
  double slowest_replan_us = 0.0;
};

// The trajectories sampled on the scenario's grid.
struct Samples {
  SampledTrajectory pre;
  LeastClearance least;
  SampledTrajectory executed;
  std::optional<SampledTrajectory> uniform;  // with --plots, when the baseline is feasible
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::vector<double> row(const JointVec& v) {
  std::vector<double> r(static_cast<std::size_t>(v.size()));
  for (int j = 0; j < v.size(); ++j) r[static_cast<std::size_t>(j)] = v[j];
  return r;
}

// The pre-designed trajectory and the obstacle set. Empty on success, else the message.
std::string make_geometry(const Scenario& s, Setup& u) {
  u.model = s.avoidance.ellipsoid_model;
  const sidestep::Status st = make_obstacle_set(s, u.obstacles);
  if (st != sidestep::Status::ok)
    return cat() << s.file << ": obstacles: rejected by the library: " << sidestep::to_string(st);
  return "";
}

// The planner and, in replay, the hindsight planner. Empty on success, else the message.
std::string make_planners(const Scenario& s, Setup& u) {
  u.replay = s.has_detections();
  u.planner = std::make_unique<PlannerD>();
  sidestep::Status st = u.planner->configure(s.robot.robot, planner_settings(s, u.model));
  if (st != sidestep::Status::ok)
    return cat() << s.file << ": avoidance: rejected by the planner: " << sidestep::to_string(st);
  if (u.replay) u.hindsight = std::make_unique<PlannerD>(*u.planner);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    if (u.hindsight) {
      st = u.hindsight->obstacles().add(s.obstacles[i]);
      if (st != sidestep::Status::ok)
        return cat() << s.file << ": obstacles[" << i << "]: rejected by the planner: " << sidestep::to_string(st);
      if (s.obstacles[i].detected_at > 0.0) continue;
    }
    st = u.planner->obstacles().add(s.obstacles[i]);
    if (st != sidestep::Status::ok)
      return cat() << s.file << ": obstacles[" << i << "]: rejected by the planner: " << sidestep::to_string(st);
  }
  return "";
}

// The duration and the pre-designed trajectory. A motion without a given duration gets the
// planner's choice from the rate limits (its search, untimed here: execute() times it). An end
// the inverse kinematics could not reach is planned no further; its pre-designed motion joins
// the nearest postures found, over the given T or, without one, the shortest their limits allow
// (1 s when nothing limits it), so the report still shows where the arm would go.
std::string resolve_motion(Scenario& s, Setup& u, MotionReport& report) {
  Motion& m = s.motion;
  if (!m.duration_given) {
    if (m.resolution == sidestep::Status::ok) {
      const sidestep::Status st = u.planner->plan(m.start, m.goal);
      const sidestep::DurationChoice<double>& c = u.planner->duration_choice();
      if (!(c.duration > 0.0))
        return cat() << s.file << ": motion.duration: the planner could not choose one: "
                     << sidestep::to_string(st);
      m.duration = c.duration;
      report.duration_chosen = true;
      report.duration_plans = c.plans;
      report.duration_without_avoidance = c.unavoided.duration;
    } else {
      const double T0 = sidestep::shortest_duration(s.robot.robot, m.start, m.goal).duration;
      m.duration = T0 > 0.0 ? T0 : 1.0;
    }
  }
  report.duration = m.duration;
  report.start = {row(m.start), m.start_cartesian};
  report.goal = {row(m.goal), m.goal_cartesian};
  const sidestep::Status st = make_trajectory(s, u.pre);
  if (st != sidestep::Status::ok)
    return cat() << s.file << ": motion: rejected by the library: " << sidestep::to_string(st);
  return "";
}

// The timed plans and, in replay, the control loop. Empty on success, else the message.
std::string execute(const Scenario& s, Setup& u, const RunOptions& opt, Execution& x) {
  PlannerD& planner = *u.planner;
  if (s.motion.resolution != sidestep::Status::ok) {  // an unreachable end: nothing to plan
    x.plan_status = x.run_status = s.motion.resolution;
    x.pieces.push_back({0.0, u.pre});
    return "";
  }
  // The call a controller makes: with the given duration, or the search that chooses it.
  const auto plan = [&s, &planner] {
    return s.motion.duration_given ? planner.plan(s.motion.start, s.motion.goal, s.motion.duration)
                                   : planner.plan(s.motion.start, s.motion.goal);
  };
  x.times.reserve(static_cast<std::size_t>(opt.repeat));
  // One untimed plan first: the first touch of the planner's memory (page faults, cold caches)
  // is a cost of the host, not of the plan.
  x.plan_status = plan();
  for (int i = 0; i < opt.repeat; ++i) {
    const std::uint64_t t0 = opt.clock.start();
    x.plan_status = plan();
    x.times.push_back(opt.clock.elapsed_us(t0));
  }
  x.pieces.push_back({0.0, planner.trajectory()});
  x.run_status = x.plan_status;
  if (u.replay) {
    x.replay = replay_loop(s, u.model, planner, x.plan_status, x.pieces, x.run_status,
                           x.slowest_replan_us, opt.clock);
    if (!x.replay) return cat() << s.file << ": obstacles: rejected by the planner";
  }
  return "";
}

Samples sample(const Scenario& s, const Setup& u, Execution& x) {
  Samples m{sample_trajectory(s.robot.robot, u.pre, u.obstacles, s.avoidance.samples), {},
            sample_piecewise(s.robot.robot, x.pieces, u.obstacles, s.avoidance.samples), {}};
  m.least = least_clearance(m.pre);
  if (x.replay) add_missed_clearances(s, u.model, m.executed, *x.replay);
  return m;
}

// The figures of what the robot executes: the plan, or in replay the pieces of the replans.
RunResults executed_results(const Scenario& s, const Setup& u, const Execution& x,
                            const Samples& m) {
  // Of the plan; in replay of the last successful replan (or the initial plan without one).
  const PlannerD::Statistics& stats = u.planner->statistics();
  const PlannerD::TrajectoryType& executed_traj = x.pieces.back().traj;
  RunResults r;
  r.scenario = s.name;
  r.status = sidestep::to_string(x.run_status);
  r.robot_name = s.robot.name;
  r.joints = s.joints();
  r.samples = s.avoidance.samples;
  r.path_length.predesigned = path_length(m.pre.tip);
  if (!s.obstacles.empty()) r.min_clearance.predesigned = m.least.value;
  r.has_reference = s.has_reference();
  for (int w = 0; w < executed_traj.window_count(); ++w) {
    r.windows.push_back({executed_traj.window(w).start, executed_traj.window(w).duration});
    r.rho.push_back(row(executed_traj.window(w).rho));
  }
  if (x.plan_status == sidestep::Status::ok) {
    // Replay: the executed trajectory (whatever the replans did), on the full grid.
    const double length = u.replay ? path_length(m.executed.tip) : stats.optimised_length;
    r.path_length.optimised = length;
    // The planner's figure is over every body with link collisions: the tip's own from the
    // samples then.
    if (!s.obstacles.empty())
      r.min_clearance.optimised = u.replay || s.avoidance.link_collisions
                                      ? least_clearance(m.executed).value
                                      : stats.min_clearance;
    // The certificate is of the planner's last committed trajectory (in replay: the last
    // successful replan's, which is what the robot executes from its switch time on).
    if (!s.obstacles.empty()) r.min_clearance.certified = stats.certified_clearance;
    double ref = 0.0;
    if (reference_number(s, "optimised", ref) && ref > 0.0)
      r.reference_gap = (length - ref) / ref;
  }
  if (!m.pre.link_clearance.empty() && !s.obstacles.empty()) {
    RunResults::LinkFigures l;
    l.checked = s.avoidance.link_collisions;
    l.required = s.avoidance.links_clearance();
    const auto least = [](const SampledTrajectory& t) {
      const LeastClearance c = least_link_clearance(t);
      const std::size_t k = static_cast<std::size_t>(c.index);
      return RunResults::LinkFigures::Least{c.value, t.link_joint[k], t.t[k]};
    };
    l.predesigned = least(m.pre);
    if (x.plan_status == sidestep::Status::ok) l.optimised = least(m.executed);
    r.link_clearance = l;
  }
  r.peaks = peaks(m.executed);
  const sidestep::Robot<double, sidestep::kMaxJoints>& robot = s.robot.robot;
  if (robot.rate_limited()) {
    RunResults::RateLimits l;
    for (int j = 0; j < robot.joints(); ++j) {
      const auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
      l.max_velocity.push_back(finite(robot.joint(j).max_velocity));
      l.max_acceleration.push_back(finite(robot.joint(j).max_acceleration));
    }
    const sidestep::ShortestDuration<double> sd =
        sidestep::shortest_duration(robot, s.motion.start, s.motion.goal);
    l.shortest_duration = sd.duration;
    l.binding_joint = sd.joint;
    l.binding_limit = sidestep::to_string(sd.limit);
    r.rate_limits = l;
  }
  r.replay = x.replay;
  return r;
}

// The uniform baseline, on a copy of the planner, where the windows were placed.
void add_baseline(const Scenario& s, const PlannerD& ref_planner, const ObstacleSetD& obstacles,
                  bool plots, RunResults& r, std::optional<SampledTrajectory>& uniform_sampled) {
  auto baseline = std::make_unique<PlannerD>(ref_planner);
  RhoTable uniform_rho;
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
  if (!feasible || !baseline->feasible_at_samples()) return;  // the baseline is defined on samples
  double length = 0.0, clearance = 0.0;
  baseline->measure(length, clearance);
  r.path_length.uniform = length;
  r.uniform_rho = uniform_rho;
  // With link collisions the planner's least clearance is over every body: the tip's own from
  // the samples.
  if (plots || s.avoidance.link_collisions)
    uniform_sampled =
        sample_trajectory(s.robot.robot, baseline->trajectory(), obstacles, s.avoidance.samples);
  if (s.avoidance.link_collisions && uniform_sampled) clearance = least_clearance(*uniform_sampled).value;
  if (!s.obstacles.empty()) r.min_clearance.uniform = clearance;
}

#ifdef HOST_SIM_WITH_NLOPT
// The NLopt reference on the same windows, each from rho = 0 (the pre-designed point). parity:
// the planner's own plan is comparable with it (planned, and not a replay).
void add_nlopt(const Scenario& s, const PlannerD& ref_planner, bool parity,
               double optimised_length, RunResults& r) {
  const sidestep::reference::NloptPlanResult ref = sidestep::reference::solve_plan_nlopt(ref_planner);
  NloptFigures n;
  n.result = ref.result;
  n.feasible = ref.feasible;
  n.path_length = ref.path_length;
  if (!s.obstacles.empty()) n.min_clearance = ref.min_clearance;
  for (const sidestep::reference::NloptResult& w : ref.windows) n.rho.push_back(row(w.rho));
  n.evaluations = ref.evaluations;
  n.time_us = ref.time_us;
  r.nlopt = n;
  if (parity && ref.feasible && ref.path_length > 0.0)
    r.parity_gap = (optimised_length - ref.path_length) / ref.path_length;
}
#endif

// Baseline and NLopt: on the plan's windows; in replay on a plan with every obstacle known at
// t = 0 (hindsight), since the executed trajectory is no single plan. Returns the status of the
// plan they were computed on.
sidestep::Status add_reference_figures(const Scenario& s, const Setup& u, const Execution& x,
                                       bool plots, RunResults& r,
                                       std::optional<SampledTrajectory>& uniform_sampled) {
  sidestep::Status ref_status = x.plan_status;
  if (u.hindsight) ref_status = u.hindsight->plan(s.motion.start, s.motion.goal, s.motion.duration);
  const PlannerD& ref_planner = u.hindsight ? *u.hindsight : *u.planner;
  if (ref_status != sidestep::Status::ok && ref_status != sidestep::Status::no_feasible_solution)
    return ref_status;
  add_baseline(s, ref_planner, u.obstacles, plots, r, uniform_sampled);
#ifdef HOST_SIM_WITH_NLOPT
  // Replay: no gap - the executed trajectory and the hindsight reference solve different
  // problems.
  const bool parity = !u.replay && x.plan_status == sidestep::Status::ok;
  add_nlopt(s, ref_planner, parity, u.planner->statistics().optimised_length, r);
#endif
  return ref_status;
}

void add_optimiser_and_timing(const Scenario& s, const PlannerD& planner, const Execution& x,
                              const RunOptions& opt, RunResults& r) {
  const PlannerD::Statistics& stats = planner.statistics();
  r.optimiser.status = sidestep::to_string(stats.optimiser);
  r.optimiser.iterations = stats.iterations;
  r.optimiser.evaluations = stats.evaluations;
  r.optimiser.starts = stats.starts;
  r.optimiser.verifications = stats.verifications;
  r.optimiser.worst_case_evaluations = planner.worst_case_evaluations();
  r.timing.plan_us = std::max(median(x.times), x.slowest_replan_us);
  r.timing.repeats = opt.repeat;
  r.timing.budget_us = s.plan_us;
  r.timing.within_budget = r.timing.plan_us <= s.plan_us;
  r.timing.clock = opt.clock.assumed_us ? "assumed" : "measured";
}

// The expect and budget checks; in replay its notes and the C2 check.
void add_notes_and_checks(const Scenario& s, sidestep::Status ref_status, RunResults& r) {
  if (r.replay) {
    r.notes.push_back("replay: optimised figures, windows, rho, peaks and trajectory.csv are of "
                      "the executed trajectory; uniform and nlopt are of a plan with every "
                      "obstacle known at t = 0 (hindsight: status " +
                      std::string(sidestep::to_string(ref_status)) + "); parity is null");
    r.notes.push_back("replay: timing.plan_us is the slower of the initial plan (median) and "
                      "the slowest replan (one call each)");
  }
  add_checks(s, r);
  if (r.replay)
    r.checks.push_back({"replay.c2", false, r.replay->c2_ok, r.replay->c2_max_error,
                        kC2Tolerance, "q, q', q'' of old and new trajectory at each replan"});
}

// trajectory.csv, plot_data.json (--plots) and report.json, atomically. Empty on success, else
// the message.
std::string write_files(const RunOptions& opt, const Scenario& s, const Samples& m,
                        const RunResults& r) {
  AtomicOutput out(opt.out);
  if (!out.prepare()) return out.error();
  std::ofstream* csv = out.open("trajectory.csv");
  if (csv == nullptr) return out.error();
  write_trajectory_csv(*csv, m.executed, m.pre);
  if (opt.plots) {
    std::ofstream* pd = out.open("plot_data.json");
    if (pd == nullptr) return out.error();
    *pd << plot_data_json(s, m.pre, m.uniform, m.executed, r).dump() << '\n';
  }
  std::ofstream* report = out.open("report.json");  // renamed last: marks a complete run
  if (report == nullptr) return out.error();
  *report << report_json(r).dump(2) << '\n';
  if (!out.commit()) return out.error();
  return "";
}

}  // namespace

int run_command(const RunOptions& opt, RunOutcome* outcome) {
  const auto fail = [&](const std::string& m) {
    if (outcome != nullptr) outcome->error = m;
    else std::cerr << m << '\n';
    return kExitBadInput;
  };
  // Before anything is planned or written: --plots without matplotlib is a usage error.
  if (opt.plots) {
    const std::string why = plots_unavailable();
    if (!why.empty()) return fail("host_sim: " + why);
  }
  const LoadResult loaded = load_scenario(opt.scenario);
  if (!loaded) return fail(loaded.error);
  Scenario s = loaded.scenario;  // the motion's duration may still be chosen

  Setup u;
  Execution x;
  MotionReport motion;
  std::string error = make_geometry(s, u);
  if (error.empty()) error = make_planners(s, u);
  if (error.empty()) error = resolve_motion(s, u, motion);
  if (error.empty()) error = execute(s, u, opt, x);
  if (!error.empty()) return fail(error);

  Samples m = sample(s, u, x);
  RunResults r = executed_results(s, u, x, m);
  r.motion = motion;
  if (s.motion.resolution != sidestep::Status::ok)
    r.notes.push_back(std::string("motion: ") + sidestep::to_string(s.motion.resolution) +
                      ": nothing was planned; the pre-designed motion joins the nearest postures "
                      "the inverse kinematics found");
  const sidestep::Status ref_status = add_reference_figures(s, u, x, opt.plots, r, m.uniform);
  add_optimiser_and_timing(s, *u.planner, x, opt, r);
  add_notes_and_checks(s, ref_status, r);

  error = write_files(opt, s, m, r);
  if (error.empty() && opt.plots)
    error = draw_plots(std::filesystem::path(opt.out).string(), opt.quiet);
  if (!error.empty()) return fail(error);
  if (outcome != nullptr) outcome->results = r;
  if (!opt.quiet) {
    print_summary(s, r, m.pre, m.least);
    print_written(opt.out, opt.plots);
  }
  return all_checks_pass(r) ? kExitOk : kExitCheckFailed;
}

}  // namespace host_sim
