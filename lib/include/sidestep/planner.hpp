// The planner: what a firmware engineer calls. Configure the robot and settings once, add the
// obstacles, then plan() a motion; the result is a Trajectory the servo loop samples.
//
//   sidestep::Planner<float> planner;
//   planner.configure(sidestep::melfa_rv1a<float, sidestep::kMaxJoints>(), settings);
//   planner.obstacles().add(sidestep::Obstacle<float>::sphere(centre, radius));
//   if (planner.plan(start, goal, 15.0f) == sidestep::Status::ok)
//     state = planner.trajectory().sample(t);       // every tick
//
// All working memory is inside the object (sizeof(Planner) is the whole footprint) or on the
// stack of plan(); nothing is allocated. plan() never returns ok for a trajectory that violates a
// constraint: it checks the returned trajectory on every sample of the N-sample grid.
#pragma once

#include "sidestep/optimiser.hpp"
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
    if (robot.joints() < 1) return Status::invalid_joint_count;
    const Settings& s = settings;
    if (!std::isfinite(s.clearance) || s.clearance < Scalar(0) || !std::isfinite(s.window) ||
        !(s.window > Scalar(0)) || !std::isfinite(s.rho_max) || !(s.rho_max > Scalar(0)) ||
        !std::isfinite(s.joint_motion_weight) || s.joint_motion_weight < Scalar(0) ||
        s.samples < 2 || s.coarse_stride < 1 || s.max_starts < 1 || s.max_iterations < 0 ||
        s.probe_iterations < 0 || s.finalists < 0 ||
        s.max_evaluations < 0 || s.max_repairs < 0 || !(s.step_tolerance > Scalar(0)) ||
        !(s.objective_tolerance >= Scalar(0)))
      return Status::invalid_value;
    const Status m = obstacles_.set_model(s.ellipsoid_model);
    if (m != Status::ok) return m;
    robot_ = robot;
    settings_ = settings;
    return Status::ok;
  }

  Obstacles& obstacles() { return obstacles_; }
  const Obstacles& obstacles() const { return obstacles_; }
  const RobotType& robot() const { return robot_; }
  const Settings& settings() const { return settings_; }
  const TrajectoryType& trajectory() const { return trajectory_; }
  const Statistics& statistics() const { return stats_; }
  const Placement& placement() const { return placement_; }
  Status status() const { return status_; }

  // The cap on coarse evaluations a plan can use, known before plan() runs.
  int worst_case_evaluations() const {
    const int per_window = Optimiser::worst_case_evaluations(settings_) * MaxWindows;
    return per_window < settings_.max_evaluations ? per_window : settings_.max_evaluations;
  }

  Status plan(const Vector& start, const Vector& goal, Scalar duration) {
    stats_ = Statistics{};
    status_ = plan_impl(start, goal, duration);
    return status_;
  }

  // Replanning while the motion runs (e.g. after a sensor reports a new obstacle): the windows
  // that start before `earliest` (the detection time plus the planning budget) are kept as they
  // are, later ones are dropped, and new windows are placed for the hazards of the trajectory as
  // it stands, starting at or after `earliest` and after the kept ones. The motion stays C2: a
  // window added at or after the moment it is added changes nothing before it.
  // late_detection: a hazard begins before a new window could; the trajectory is left as it was.
  Status replan(Scalar earliest) {
    if (!std::isfinite(earliest) || earliest < Scalar(0)) return Status::invalid_value;
    const TrajectoryType previous = trajectory_;
    int keep = 0;
    Scalar min_start = earliest;
    while (keep < trajectory_.window_count() && trajectory_.window(keep).start < earliest) {
      if (trajectory_.window(keep).end() > min_start) min_start = trajectory_.window(keep).end();
      ++keep;
    }
    trajectory_.truncate_windows(keep);
    stats_ = Statistics{};
    status_ = place_and_optimise(earliest, min_start);
    if (status_ == Status::late_detection) trajectory_ = previous;
    return status_;
  }

  // The problem of window w of the last plan, set up for outside evaluation (the baseline, the
  // NLopt reference and the tests solve exactly this problem).
  void window_problem(int w, Problem& p, int stride = 1) const {
    p.setup(robot_, obstacles_, trajectory_, w, settings_.samples, stride, settings_.clearance,
            margin(), settings_.rho_max, settings_.joint_motion_weight);
  }

  // Installs amplitudes for window w (e.g. the baseline's) and re-checks the whole trajectory.
  void set_window_rho(int w, const Vector& rho) { trajectory_.set_rho(w, rho); }

  // Length, least clearance and joint-limit check of the current trajectory on the full grid.
  struct Measurement {
    Scalar length = Scalar(0);
    Scalar min_clearance = Scalar(0);
    bool within_limits = true;
  };
  Measurement measure() const {
    const SampleGrid<Scalar> grid{settings_.samples, trajectory_.duration()};
    Measurement m;
    m.min_clearance = std::numeric_limits<Scalar>::infinity();
    Vec3<Scalar> prev = Vec3<Scalar>::Zero();
    for (int k = 0; k < grid.samples; ++k) {
      const Vector q = trajectory_.position(grid.time(k));
      m.within_limits = m.within_limits && robot_.within_limits(q);
      const Vec3<Scalar> x = tip_position(robot_, q);
      if (k > 0) m.length += (x - prev).norm();
      prev = x;
      const Scalar c = obstacles_.clearance(x);
      if (c < m.min_clearance) m.min_clearance = c;
    }
    return m;
  }
  void measure(Scalar& length, Scalar& min_clearance) const {
    const Measurement m = measure();
    length = m.length;
    min_clearance = m.min_clearance;
  }

  // True when every sample keeps the clearance and the joint limits.
  bool feasible() const {
    const Measurement m = measure();
    return m.within_limits && m.min_clearance >= settings_.clearance;
  }

  // The internal clearance target sits this far above a, so rounding cannot fail the final
  // check; it is far below any length the user can see.
  static Scalar margin() {
    const Scalar m = Scalar(64) * std::numeric_limits<Scalar>::epsilon();
    return m > Scalar(1e-7) ? m : Scalar(1e-7);
  }

 private:
  Status plan_impl(const Vector& start, const Vector& goal, Scalar duration) {
    const int n = robot_.joints();
    if (n < 1) return Status::invalid_joint_count;
    if (start.size() != n || goal.size() != n) return Status::invalid_joint_count;
    Status st = trajectory_.configure(start, goal, duration, settings_.amplitude);
    if (st != Status::ok) return st;
    if (!robot_.within_limits(start)) return Status::start_outside_limits;
    if (!robot_.within_limits(goal)) return Status::goal_outside_limits;
    return place_and_optimise(Scalar(0), Scalar(0));
  }

  // Places windows for the hazards of the current trajectory (see place_windows) and optimises
  // the new ones; windows already in the trajectory stay as they are.
  Status place_and_optimise(Scalar earliest, Scalar min_start) {
    const int n = robot_.joints();
    const int kept = trajectory_.window_count();
    Status st = Status::ok;
    placement_ = place_windows(robot_, obstacles_, trajectory_, settings_, earliest, min_start);
    stats_.predesigned_length = placement_.path_length;
    stats_.predesigned_min_clearance = placement_.min_clearance;
    stats_.optimised_length = placement_.path_length;
    stats_.min_clearance = placement_.min_clearance;
    if (placement_.status != Status::ok) return placement_.status;
    stats_.windows = kept + placement_.count;
    if (placement_.count == 0) return Status::ok;  // nothing in the way
    if (kept + placement_.count > MaxWindows) return Status::capacity_exceeded;

    for (int w = 0; w < placement_.count; ++w) {
      st = trajectory_.add_window(placement_.start[w], placement_.duration[w], Vector::Zero(n));
      if (st != Status::ok) return st;
    }
    typename Optimiser::Budget budget;
    budget.evaluations_left = settings_.max_evaluations;
    bool all_feasible = true;
    bool iteration_limit = false, evaluation_limit = false;
    for (int i = 0; i < placement_.count; ++i) {
      const int w = kept + i;
      Problem p;
      window_problem(w, p, settings_.coarse_stride);
      const typename Optimiser::Result r =
          Optimiser::run(p, obstacles_, placement_.closest[i], settings_, budget);
      iteration_limit = iteration_limit || r.hit_iteration_limit;
      evaluation_limit = evaluation_limit || r.hit_evaluation_limit;
      if (r.feasible) {
        trajectory_.set_rho(w, r.rho);
      } else {
        all_feasible = false;
      }
    }
    stats_.iterations = budget.iterations;
    stats_.evaluations = budget.evaluations;
    stats_.verifications = budget.verifications;
    stats_.starts = budget.starts;
    stats_.feasible_starts = budget.feasible_starts;
    stats_.optimiser = evaluation_limit  ? OptimiserStatus::evaluation_limit
                       : iteration_limit ? OptimiserStatus::iteration_limit
                                         : OptimiserStatus::converged;
    // The last word: the whole trajectory, every sample, the user's clearance and the limits.
    const Measurement m = measure();
    stats_.optimised_length = m.length;
    stats_.min_clearance = m.min_clearance;
    if (!all_feasible) return Status::no_feasible_solution;
    if (!m.within_limits || !(m.min_clearance >= settings_.clearance))
      return Status::no_feasible_solution;
    return Status::ok;
  }

  RobotType robot_;
  Settings settings_;
  Obstacles obstacles_;
  TrajectoryType trajectory_;
  Placement placement_;
  Statistics stats_;
  Status status_ = Status::ok;
};

}  // namespace sidestep
