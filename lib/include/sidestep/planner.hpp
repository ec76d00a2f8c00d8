// The planner: what a firmware engineer calls. Configure the robot and settings once, add the
// obstacles, then plan() a motion; the result is a Trajectory the servo loop samples.
//
//   sidestep::Planner<float> planner;
//   planner.configure(sidestep::melfa_rv1a<float, sidestep::kMaxJoints>(), settings);
//   planner.obstacles().add(sidestep::Obstacle<float>::sphere(centre, radius));
//   if (planner.plan(start, goal, 15.0f) == sidestep::Status::ok)
//     state = planner.trajectory().sample(t);       // every tick
//
// All working memory is inside the object (sizeof(Planner) is the whole footprint: the window
// problem, the optimiser's and the QP's matrices live here, so plan() needs little stack);
// nothing is allocated. plan() never returns ok for a trajectory that violates a
// constraint: it checks the returned trajectory on every sample of the N-sample grid.
#pragma once

#include <cstdint>
#include <new>
#include <type_traits>

#include "sidestep/optimiser.hpp"
#include "sidestep/rate_limits.hpp"
#include "sidestep/windows.hpp"

namespace sidestep {

template <typename Scalar, int MaxJoints = kMaxJoints, int MaxWindows = kMaxWindows,
          int MaxObstacles = kMaxObstacles>
class Planner {
 public:
  using Vector = JointVector<Scalar, MaxJoints>;
  using RobotType = Robot<Scalar, MaxJoints>;
  using TrajectoryType = Trajectory<Scalar, MaxJoints, MaxWindows>;
  using Obstacles = ObstacleSet<Scalar, MaxObstacles>;
  using Settings = PlannerSettings<Scalar>;
  using Statistics = PlanStatistics<Scalar>;
  using Placement = WindowPlacement<Scalar, MaxWindows>;
  using Problem = WindowProblem<Scalar, MaxJoints, MaxWindows, MaxObstacles>;
  using Optimiser = WindowOptimiser<Scalar, MaxJoints, MaxWindows, MaxObstacles>;

  Status configure(const RobotType& robot, const Settings& settings) {
    planned_ = false;  // a plan for another robot or other settings is no base for replan
    if (robot.joints() < 1) return Status::invalid_joint_count;
    const Settings& s = settings;
    if (!std::isfinite(s.clearance) || s.clearance < Scalar(0) || !std::isfinite(s.window) ||
        !(s.window > Scalar(0)) || !std::isfinite(s.rho_max) || !(s.rho_max > Scalar(0)) ||
        !std::isfinite(s.joint_motion_weight) || s.joint_motion_weight < Scalar(0) ||
        s.samples < 2 || s.coarse_samples < 3 || s.probe_samples < 3 || s.max_starts < 1 ||
        s.max_starts > Optimiser::kMaxStarts || s.max_iterations < 0 ||
        s.probe_iterations < 0 || s.finalists < 0 ||
        s.max_evaluations < 0 || s.max_repairs < 0 || !(s.step_tolerance > Scalar(0)) ||
        s.duration_growth_steps < 0 || s.duration_refine_steps < 0 ||
        !(s.objective_tolerance >= Scalar(0)))
      return Status::invalid_value;
    // link_clearance is the links' clearance: without link collisions it would change nothing,
    // so a value (>= 0) is refused there rather than silently ignored.
    if (!std::isfinite(s.link_clearance) ||
        (!s.link_collisions && !(s.link_clearance < Scalar(0))))
      return Status::invalid_value;
    const Status m = obstacles_.set_model(s.ellipsoid_model);
    if (m != Status::ok) return m;
    const Status b = bodies_.configure(robot, s.link_collisions, s.clearance, s.links_clearance());
    if (b != Status::ok) return b;
    robot_ = robot;
    settings_ = settings;
    return Status::ok;
  }

  Obstacles& obstacles() { return obstacles_; }
  const Obstacles& obstacles() const { return obstacles_; }
  const RobotType& robot() const { return robot_; }
  // What keeps the clearance: the tool point, and with link collisions the link capsules.
  const ArmBodies<Scalar, MaxJoints>& bodies() const { return bodies_; }
  const Settings& settings() const { return settings_; }
  const TrajectoryType& trajectory() const { return trajectory_; }
  const Statistics& statistics() const { return stats_; }
  const Placement& placement() const { return placement_; }
  Status status() const { return status_; }

  // The cap on coarse evaluations a plan can use, known before plan() runs.
  int worst_case_evaluations() const {
    const long long per_plan =
        (Optimiser::worst_case_evaluations(settings_) +
         kCertificateRetries * Optimiser::worst_case_refine_evaluations(settings_)) *
        MaxWindows;
    return per_plan < settings_.max_evaluations ? static_cast<int>(per_plan)
                                                : settings_.max_evaluations;
  }

  Status plan(const Vector& start, const Vector& goal, Scalar duration) {
    duration_choice_ = DurationChoice<Scalar>{};
    duration_choice_.duration = duration;
    duration_choice_.plans = 1;
    return plan_at(start, goal, duration);
  }

  // The duration from the rate limits (docs/algorithm.md section 12): first the shortest T0 the
  // pre-designed motion allows; when no plan keeps the limits there (the bumps add velocity and
  // acceleration of their own), the shortest longer T that plans ok, by a bounded search: T grows
  // by a quarter up to settings().duration_growth_steps times, then the bracket between the last
  // refused and the first ok T is halved duration_refine_steps times, and the plan is made at
  // the ok end. At most worst_case_plans() plans. invalid_duration when no joint that moves has
  // a rate limit (nothing bounds T). duration_choice() says what was chosen.
  Status plan(const Vector& start, const Vector& goal) {
    DurationChoice<Scalar>& c = duration_choice_;
    c = DurationChoice<Scalar>{};
    c.chosen = true;
    const int n = robot_.joints();
    if (n < 1 || start.size() != n || goal.size() != n) return refuse(Status::invalid_joint_count);
    if (!start.allFinite() || !goal.allFinite()) return refuse(Status::invalid_value);
    c.unavoided = shortest_duration(robot_, start, goal);
    if (!(c.unavoided.duration > Scalar(0)) || !std::isfinite(c.unavoided.duration))
      return refuse(Status::invalid_duration);
    Scalar refused = Scalar(0), planned_at = c.unavoided.duration;
    Status st = Status::no_feasible_solution;
    for (int step = 0;; ++step) {
      c.duration = planned_at;
      ++c.plans;
      st = plan_at(start, goal, planned_at);
      // Only a plan the limits may have refused gets a longer T; a collision at an end, a late
      // detection or a full capacity does not depend on it.
      if (st != Status::no_feasible_solution) break;
      if (step >= settings_.duration_growth_steps) return st;
      refused = planned_at;
      planned_at *= kDurationGrowth;
    }
    if (st != Status::ok) return st;
    Scalar ok_at = planned_at;
    bool last_is_ok = true;
    for (int step = 0; refused > Scalar(0) && step < settings_.duration_refine_steps; ++step) {
      const Scalar mid = Scalar(0.5) * (refused + ok_at);
      ++c.plans;
      last_is_ok = plan_at(start, goal, mid) == Status::ok;
      (last_is_ok ? ok_at : refused) = mid;
    }
    c.duration = ok_at;
    if (last_is_ok) return status_;
    ++c.plans;  // plan() is deterministic: the same plan as before at ok_at
    return plan_at(start, goal, ok_at);
  }

  // The most plans plan(start, goal) runs (each bounded by worst_case_evaluations()).
  int worst_case_plans() const {
    return 2 + settings_.duration_growth_steps + settings_.duration_refine_steps;
  }
  const DurationChoice<Scalar>& duration_choice() const { return duration_choice_; }

  // Replanning while the motion runs (e.g. after a sensor reports a new obstacle): the windows
  // that start before `earliest` (the detection time plus the planning budget) are kept as they
  // are, later ones are dropped, and new windows are placed for the hazards of the trajectory as
  // it stands, starting at or after `earliest` and after the kept ones. The motion stays C2: a
  // window added at or after the moment it is added changes nothing before it.
  //
  // Transactional: the work is done on a candidate inside the planner, and trajectory(),
  // placement(), statistics() and status() change only when replan returns ok. A controller that
  // keeps sampling after a refused replan keeps executing the motion it had; what the refused
  // attempt found is in attempt(). The obstacles added for the replan stay added (they are the
  // caller's); ObstacleSet::truncate takes them back.
  Status replan(Scalar earliest) {
    attempt_ = Attempt{};
    if (!std::isfinite(earliest) || earliest < Scalar(0)) return attempt_.status = Status::invalid_value;
    if (!planned_) return attempt_.status = Status::not_planned;
    candidate_ = trajectory_;
    int keep = 0;
    Scalar min_start = earliest;
    while (keep < candidate_.window_count() && candidate_.window(keep).start < earliest) {
      if (candidate_.window(keep).end() > min_start) min_start = candidate_.window(keep).end();
      ++keep;
    }
    candidate_.truncate_windows(keep);
    attempt_.status = place_and_optimise(candidate_, attempt_.placement, attempt_.statistics,
                                         earliest, min_start);
    if (attempt_.status == Status::ok) {
      trajectory_ = candidate_;
      placement_ = attempt_.placement;
      stats_ = attempt_.statistics;
      status_ = Status::ok;
    }
    return attempt_.status;
  }

  // What the last replan found, whether or not it was committed (its status, the placement it
  // tried and its statistics).
  struct Attempt {
    Status status = Status::ok;
    Placement placement;
    Statistics statistics;
  };
  const Attempt& attempt() const { return attempt_; }

  // The problem of window w of the last plan, set up for outside evaluation (the baseline, the
  // NLopt reference and the tests solve exactly this problem). coarse_samples: what evaluate()
  // works on; 0 = the full grid.
  void window_problem(int w, Problem& p, int coarse_samples = 0) const {
    window_problem(trajectory_, w, p, coarse_samples);
  }

  // Installs amplitudes for window w (e.g. the baseline's) and re-checks the whole trajectory.
  void set_window_rho(int w, const Vector& rho) { trajectory_.set_rho(w, rho); }

  // Length, least clearance (at the samples, and certified between them) and joint-limit check
  // of the current trajectory on the full grid.
  struct Measurement {
    Scalar length = Scalar(0);
    Scalar min_clearance = Scalar(0);
    Scalar certified_clearance = Scalar(0);  // <= the clearance at every instant
    // The least clearance at an instant the scan evaluated (the samples, and the certificate's
    // halving points): >= the true least clearance, and close to it where the certificate fails.
    Scalar observed_clearance = Scalar(0);
    bool within_limits = true;
  };
  Measurement measure() const { return measure(trajectory_); }
  // (Its scan's poses, about 1.3 KB for double and 7 joints, are on the caller's stack; plan()
  // keeps its own inside the planner.)
  Measurement measure(const TrajectoryType& traj) const {
    ScanWorkspace<Scalar, MaxJoints> ws;
    const Certifier certifier(robot_, obstacles_, bodies_, traj, settings_.clearance,
                              ws.certificate);
    Measurement m = empty_measurement();
    scan(traj, certifier, 0, settings_.samples, ws, m);
    return m;
  }
  void measure(Scalar& length, Scalar& min_clearance) const {
    const Measurement m = measure();
    length = m.length;
    min_clearance = m.min_clearance;
  }

  // True when every sample keeps the joint limits and the clearance: the discretised problem of
  // docs/algorithm.md section 6, which the NLopt reference and the baseline solve.
  bool feasible_at_samples() const { return at_samples(measure()); }

  // True when every sample keeps the joint limits and every instant the clearance (certified):
  // what an ok plan guarantees.
  bool feasible() const { return certified(measure()); }

  // The internal clearance target sits this far above a, so that rounding cannot fail the final
  // check and the certificate between the samples has room for its bound's slack at the
  // halving's finest pieces; it is far below any length the user can see. 1e-7 m had left no
  // room: the first answer of a plan at N = 401 or 751 often failed its certificate by less than
  // 0.1 um and was re-optimised. Parity survey (seeds 2026 x100, 7 and 11 x300, N = 401 to 3001,
  // with the certificate's exact end motion): plans above x1.005 of NLopt 104 -> 99, above x1.01
  // 66 -> 65, failures where NLopt succeeds 5 -> 3, median time ratio 2-5 % lower; 1e-6 m gave
  // 102 / 68 / 4, 1e-5 m 103 / 68 / 3. Float's 64 epsilons (7.6e-6 m) are above it.
  static Scalar margin() {
    const Scalar m = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
    return m > Scalar(3e-6) ? m : Scalar(3e-6);
  }

 private:
  using Certifier = TrajectoryCertifier<Scalar, MaxJoints, MaxWindows, MaxObstacles>;

  static constexpr Scalar kDurationGrowth = Scalar(1.25);

  Status plan_at(const Vector& start, const Vector& goal, Scalar duration) {
    stats_ = Statistics{};
    status_ = plan_impl(start, goal, duration);
    planned_ = status_ == Status::ok;
    return status_;
  }
  Status refuse(Status st) {
    stats_ = Statistics{};
    status_ = st;
    planned_ = false;
    return st;
  }

  static Measurement empty_measurement() {
    Measurement m;
    m.min_clearance = std::numeric_limits<Scalar>::infinity();
    m.certified_clearance = std::numeric_limits<Scalar>::infinity();
    m.observed_clearance = std::numeric_limits<Scalar>::infinity();
    return m;
  }

  // Samples [k0, k1) of traj folded into m: each sample's limits and clearance, and the segment
  // and certified interval that end at it.
  void scan(const TrajectoryType& traj, const Certifier& certifier, int k0, int k1,
            ScanWorkspace<Scalar, MaxJoints>& ws, Measurement& m) const {
    const SampleGrid<Scalar> grid{settings_.samples, traj.duration()};
    scan_grid(robot_, obstacles_, bodies_, traj, certifier, grid, k0, k1, ws,
              [&m](const GridPoint<Scalar>& p) {
      m.within_limits = m.within_limits && p.within_limits;
      if (p.has_interval) {
        m.length += p.segment;
        if (p.certified < m.certified_clearance) m.certified_clearance = p.certified;
        if (p.observed < m.observed_clearance) m.observed_clearance = p.observed;
      }
      if (p.clearance < m.min_clearance) m.min_clearance = p.clearance;
      if (p.clearance < m.observed_clearance) m.observed_clearance = p.clearance;
    });
  }

  // The measurement of traj, which is placement's scanned trajectory (its figures in blocks_)
  // plus the windows from `kept` on: the blocks those windows change (their samples, and the
  // segments and intervals that meet them) are scanned again, the others are placement's
  // figures. The same figures as measure(traj) (lengths summed in another order), for a
  // fraction of the FK. ws: the scan's poses.
  Measurement measure_changed(const TrajectoryType& traj, int kept,
                              ScanWorkspace<Scalar, MaxJoints>& ws) const {
    const ScanBlocks<Scalar>& blocks = blocks_;
    const SampleGrid<Scalar> grid{settings_.samples, traj.duration()};
    // One bit a block (an array of bools here was 32 bytes of plan()'s deepest frame chain).
    static_assert(kScanBlocks <= 32, "one bit a block");
    std::uint32_t changed = 0;
    for (int w = kept; w < traj.window_count(); ++w) {
      // Samples inside the window move; the segments and intervals ending at first .. last + 1
      // meet it.
      const int first = grid.first_after(traj.window(w).start);
      int last = grid.last_before(traj.window(w).end()) + 1;
      if (last > grid.samples - 1) last = grid.samples - 1;
      for (int b = first / blocks.size; first <= last && b <= last / blocks.size; ++b)
        changed |= std::uint32_t{1} << b;
    }
    const Certifier certifier(robot_, obstacles_, bodies_, traj, settings_.clearance,
                              ws.certificate);
    Measurement m = empty_measurement();
    for (int b = 0; b < blocks.count; ++b) {
      if ((changed >> b) & 1u) {
        const int k1 = (b + 1) * blocks.size;
        scan(traj, certifier, b * blocks.size, k1 < grid.samples ? k1 : grid.samples, ws, m);
        continue;
      }
      m.length += blocks.length[b];
      m.within_limits = m.within_limits && blocks.within_limits[b];
      if (blocks.min_clearance[b] < m.min_clearance) m.min_clearance = blocks.min_clearance[b];
      if (blocks.min_clearance[b] < m.observed_clearance) m.observed_clearance = blocks.min_clearance[b];
      if (blocks.certified_clearance[b] < m.certified_clearance)
        m.certified_clearance = blocks.certified_clearance[b];
    }
    return m;
  }

  Status plan_impl(const Vector& start, const Vector& goal, Scalar duration) {
    const int n = robot_.joints();
    if (n < 1) return Status::invalid_joint_count;
    if (start.size() != n || goal.size() != n) return Status::invalid_joint_count;
    Status st = trajectory_.configure(start, goal, duration, settings_.amplitude);
    if (st != Status::ok) return st;
    if (!robot_.within_limits(start)) return Status::start_outside_limits;
    if (!robot_.within_limits(goal)) return Status::goal_outside_limits;
    if (!keeps_rate_limits(start, goal, duration)) return Status::duration_too_short;
    return place_and_optimise(trajectory_, placement_, stats_, Scalar(0), Scalar(0));
  }

  // Out of line: plan()'s frame is the root of the deepest call chain.
  SIDESTEP_NOINLINE bool keeps_rate_limits(const Vector& start, const Vector& goal,
                                           Scalar duration) const {
    return !(duration < shortest_duration(robot_, start, goal).duration);
  }

  bool at_samples(const Measurement& m) const {
    return m.within_limits && m.min_clearance >= settings_.clearance;
  }
  bool certified(const Measurement& m) const {
    return at_samples(m) && m.certified_clearance >= settings_.clearance;
  }

  // The placed windows, at rho = 0, into traj. Out of line: its zero vector sat in
  // place_and_optimise()'s frame, under every chain of plan() (Cortex-M7).
  SIDESTEP_NOINLINE Status add_windows(TrajectoryType& traj, const Placement& placement) const {
    for (int w = 0; w < placement.count; ++w) {
      const Status st = traj.add_window(placement.window[w].start, placement.window[w].duration,
                                        Vector::Zero(robot_.joints()));
      if (st != Status::ok) return st;
    }
    return Status::ok;
  }

  // raise: how far the optimiser's clearance target sits above a besides margin(), when the
  // certificate between samples asked for more.
  void window_problem(const TrajectoryType& traj, int w, Problem& p, int coarse_samples,
                      Scalar raise = Scalar(0)) const {
    p.setup(robot_, obstacles_, bodies_, traj, w, settings_.samples, coarse_samples, settings_.clearance,
            margin() + raise, settings_.rho_max, settings_.joint_motion_weight);
  }

  // Re-optimisations with a raised target when the samples keep a but the certificate between
  // them does not (each shares the plan's evaluation budget, so the worst case is unchanged).
  static constexpr int kCertificateRetries = 2;
  static constexpr Scalar kMinimumRaise = Scalar(1e-6);  // m

  // What window optimisation may not spend on shortening an answer it already has (see
  // WindowOptimiser::Budget::reserve): with `left` evaluations and `windows` windows still to
  // optimise (this one included), the later windows' even share of `left`, and an eighth of the
  // plan's cap for the certificate's refinements. The parity suite's plans (mostly one window)
  // stay the same at the default cap (600); under a cap of 200 its plans that failed where NLopt
  // found an answer went from 23 to 5 of 300 (N = 401) and from 23 to 6 (N = 1501). Plans with
  // two or three hazards (tests/test_planner.cpp, 900 seeded trials): ok at a cap of 200 in 99 of
  // 250 before, 204 of 257 after; at the default cap 250 -> 257.
  int reserve_after(int left, int windows) const {
    const int later = left - left / (windows > 0 ? windows : 1);
    const int reserve = later + settings_.max_evaluations / 8;
    return reserve < left ? reserve : left;
  }

  // Places windows for the hazards of traj (see place_windows) and optimises the new ones;
  // windows already in traj stay as they are. Writes its three arguments, blocks_ and scratch_.
  Status place_and_optimise(TrajectoryType& traj, Placement& placement, Statistics& stats,
                            Scalar earliest, Scalar min_start) {
    const int kept = traj.window_count();
    stats = Statistics{};
    place_windows(robot_, obstacles_, bodies_, traj, settings_, earliest, min_start,
                  start_scanning(), placement, blocks_);
    stats.predesigned_length = placement.path_length;
    stats.predesigned_min_clearance = placement.min_clearance;
    stats.optimised_length = placement.path_length;
    stats.min_clearance = placement.min_clearance;
    stats.certified_clearance = placement.certified_clearance;
    if (placement.status != Status::ok) return placement.status;
    stats.windows = kept + placement.count;
    if (placement.count == 0) return Status::ok;  // nothing in the way
    if (kept + placement.count > MaxWindows) return Status::capacity_exceeded;

    const Status st = add_windows(traj, placement);
    if (st != Status::ok) return st;
    typename Optimiser::Budget budget;
    budget.evaluations_left = settings_.max_evaluations;
    bool all_feasible = true;
    bool iteration_limit = false, evaluation_limit = false;
    Measurement m;
    Scalar raise = Scalar(0);
    for (int retry = 0;; ++retry) {  // retry 0: the first optimisation
      all_feasible = true;
      Optimising& o = start_optimising();
      for (int i = 0; i < placement.count; ++i) {
        const int w = kept + i;
        Problem& p = o.problem;
        window_problem(traj, w, p, settings_.coarse_samples, raise);
        budget.reserve = retry == 0 ? reserve_after(budget.evaluations_left, placement.count - i)
                                    : 0;
        // A retry starts from the answer it raises: the basin is already chosen.
        const typename Optimiser::Result& r =
            retry == 0 ? Optimiser::run(p, obstacles_, placement.window[i].closest, settings_,
                                        budget, o.workspace)
                       : Optimiser::refine(p, settings_, budget, traj.window(w).rho, o.workspace);
        iteration_limit = iteration_limit || r.hit_iteration_limit;
        evaluation_limit = evaluation_limit || r.hit_evaluation_limit;
        if (r.feasible) {
          traj.set_rho(w, r.rho);
        } else {
          all_feasible = false;
        }
      }
      // The last word: the whole trajectory, every sample and, certified, every instant
      // between them; the user's clearance and the limits (what the new windows changed is
      // scanned again, the rest placement has scanned on the same motion).
      m = measure_changed(traj, kept, start_scanning());
      const Scalar deficit = settings_.clearance - m.certified_clearance;
      if (!all_feasible || !at_samples(m) || !(deficit > Scalar(0)) ||
          retry >= kCertificateRetries || budget.evaluations_left <= 0)
        break;
      // The samples hold but an interval may dip below a. Where the certificate's halving saw
      // the motion dip below a, aim higher by that dip (with room for the curvature the move
      // adds) and a part of the bound's slack, not by the whole certified deficit: at coarse
      // grids the slack is many times the dip (N = 401: 0.17 mm against a dip of 7 um), and a
      // raise that large moves the answer to a longer basin (5 % longer there). Where it saw no
      // dip, the deficit is the bound's slack at its finest halving, small: aim by it.
      // A raise is at least kMinimumRaise: below that the coarse problem cannot resolve it (its
      // dips sit between coarse samples, and a descent stops within a tenth of the raise), and
      // at N = 3001 a plan failed with both retries spent, certified 0.03 um short of a.
      const Scalar dip = settings_.clearance - m.observed_clearance;
      const Scalar step = (dip > Scalar(0) ? Scalar(1.5) * dip + Scalar(0.125) * deficit
                                           : Scalar(1.5) * deficit) +
                          margin();
      raise += step > kMinimumRaise ? step : kMinimumRaise;
      ++stats.certificate_retries;
    }
    stats.iterations = budget.iterations;
    stats.evaluations = budget.evaluations;
    stats.verifications = budget.verifications;
    stats.starts = budget.starts;
    stats.feasible_starts = budget.feasible_starts;
    stats.merged_descents = budget.merged_descents;
    stats.optimiser = evaluation_limit  ? OptimiserStatus::evaluation_limit
                       : iteration_limit ? OptimiserStatus::iteration_limit
                                         : OptimiserStatus::converged;
    stats.optimised_length = m.length;
    stats.min_clearance = m.min_clearance;
    stats.certified_clearance = m.certified_clearance;
    return all_feasible && certified(m) ? Status::ok : Status::no_feasible_solution;
  }

  RobotType robot_;
  Settings settings_;
  Obstacles obstacles_;
  ArmBodies<Scalar, MaxJoints> bodies_;
  TrajectoryType trajectory_;
  Placement placement_;
  Statistics stats_;
  Status status_ = Status::ok;
  DurationChoice<Scalar> duration_choice_;
  bool planned_ = false;      // the last plan() was ok: replan has a motion to change
  TrajectoryType candidate_;  // replan's work; becomes trajectory_ only when it is ok
  Attempt attempt_;
  // Placement's scan block by block, for the last check of the same call (one copy: placement_
  // and attempt_ each held one before, 808 bytes for double).
  ScanBlocks<Scalar> blocks_;

  // Scratch of place_and_optimise, in two phases that are never live at once: the optimiser's
  // (the window problem and the optimiser's arrays, about 10 KB for double and 7 joints) and the
  // scans' (their poses, about 1.3 KB: placement before the optimiser, the last check after
  // it). So they share their memory: the scans' poses cost the object nothing, where on the
  // stack they were 1.6 KB of plan()'s deepest chain (the certificate's halving under the last
  // check). A phase starts its member afresh, and that ends the other's lifetime (the storage is
  // reused; every member is trivially destructible). Nothing in it outlives one call.
  struct Optimising {
    Problem problem;
    typename Optimiser::Workspace workspace;
  };
  using Scan = ScanWorkspace<Scalar, MaxJoints>;
  static_assert(std::is_trivially_destructible<Optimising>::value &&
                    std::is_trivially_destructible<Scan>::value,
                "the phases of Scratch end by reuse of their storage");
  union Scratch {
    Scratch() : scan() {}
    // A copy of the planner starts with scratch of its own: nothing in it is state.
    Scratch(const Scratch&) : scan() {}
    Scratch& operator=(const Scratch&) { return *this; }
    // No destructor declared: the members' are trivial, so the union's is (the C API keeps a
    // planner in plain storage and never destroys it).
    Optimising optimising;
    Scan scan;
  };
  Optimising& start_optimising() {
    return *::new (static_cast<void*>(&scratch_.optimising)) Optimising;
  }
  Scan& start_scanning() { return *::new (static_cast<void*>(&scratch_.scan)) Scan; }
  // Scratch's constructors start its scan member; cppcheck does not follow them into a union.
  // cppcheck-suppress uninitMemberVarPrivate
  Scratch scratch_;
};

}  // namespace sidestep
