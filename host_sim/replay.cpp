#include "replay.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace host_sim {
namespace {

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

// The loop's state between ticks: what is executed, what is still to be detected, and what the
// replans so far have found.
class ControlLoop {
 public:
  ControlLoop(const Scenario& s, PlannerD& planner, std::vector<TimedTrajectory>& pieces,
              sidestep::Status& run_status, double& slowest_replan_us, const PlanClock& clock)
      : s_(s), planner_(planner), pieces_(pieces), run_status_(run_status),
        slowest_replan_us_(slowest_replan_us), clock_(clock) {}

  // Splits the obstacles into those known at t = 0 (counted in rp) and those detected later
  // (pending, by detected_at). False when the planner's model rejects an obstacle.
  bool start(sidestep::EllipsoidModel model, Replay& rp);
  // Ticks over [0, T] on the initial plan. False when the planner rejects an obstacle.
  bool run_ticks(Replay& rp);
  // Detections the motion never reached (after T, or no initial plan to execute).
  void add_unreached(Replay& rp);

 private:
  bool detected_by(double t) const {
    return next_ < pending_.size() && s_.obstacles[pending_[next_]].detected_at <= t + 1e-12;
  }
  bool replan(double t, Replay& rp);

  const Scenario& s_;
  PlannerD& planner_;
  std::vector<TimedTrajectory>& pieces_;
  sidestep::Status& run_status_;
  double& slowest_replan_us_;
  const PlanClock& clock_;
  std::vector<std::size_t> pending_;  // detected later, by detected_at
  std::size_t next_ = 0;
  ObstacleSetD all_;
};

bool ControlLoop::start(sidestep::EllipsoidModel model, Replay& rp) {
  for (std::size_t i = 0; i < s_.obstacles.size(); ++i) {
    if (s_.obstacles[i].detected_at > 0.0) pending_.push_back(i);
    else ++rp.initial_obstacles;
  }
  std::stable_sort(pending_.begin(), pending_.end(), [&](std::size_t a, std::size_t b) {
    return s_.obstacles[a].detected_at < s_.obstacles[b].detected_at;
  });
  if (all_.set_model(model) != sidestep::Status::ok) return false;
  for (const ObstacleD& o : s_.obstacles)
    if (all_.add(o) != sidestep::Status::ok) return false;
  return true;
}

bool ControlLoop::run_ticks(Replay& rp) {
  const double T = s_.motion.duration;
  const double dt = 1.0 / s_.rate_hz;
  const long ticks = static_cast<long>(std::floor(T * s_.rate_hz + 1e-9)) + 1;
  rp.ticks = ticks;
  bool have_prev = false;
  PlannerD::TrajectoryType::State prev, now;
  double max_qd = 0.0, min_clearance = std::numeric_limits<double>::infinity();
  for (long i = 0; i < ticks; ++i) {
    const double t = std::min(static_cast<double>(i) * dt, T);
    pieces_.back().traj.sample(t, now);  // what the robot executes at t
    for (int j = 0; j < now.q.size(); ++j) {
      max_qd = std::max(max_qd, std::abs(now.qd[j]));
      if (have_prev) rp.max_tick_step = std::max(rp.max_tick_step, std::abs(now.q[j] - prev.q[j]));
    }
    min_clearance = std::min(min_clearance, all_.clearance(sidestep::tip_position(s_.robot.robot, now.q)));
    prev = now;
    have_prev = true;
    if (detected_by(t) && !replan(t, rp)) return false;
  }
  rp.max_tick_step_bound = max_qd * dt;
  rp.tick_min_clearance = min_clearance;
  return true;
}

// Every obstacle detected by tick t, in one replan.
bool ControlLoop::replan(double t, Replay& rp) {
  const double T = s_.motion.duration;
  ReplayDetection d;
  d.detected_at = s_.obstacles[pending_[next_]].detected_at;
  d.time = t;
  d.earliest = t + s_.plan_us * 1e-6;
  const int known = planner_.obstacles().size();
  while (detected_by(t)) {
    d.obstacles.push_back(static_cast<int>(pending_[next_]));
    if (planner_.obstacles().add(s_.obstacles[pending_[next_]]) != sidestep::Status::ok)
      return false;
    ++next_;
  }
  const std::uint64_t t0 = clock_.start();
  const sidestep::Status st = planner_.replan(d.earliest);
  d.plan_us = clock_.elapsed_us(t0);
  slowest_replan_us_ = std::max(slowest_replan_us_, d.plan_us);
  d.status = sidestep::to_string(st);
  if (st == sidestep::Status::ok) {
    // C2 across the switch: the new trajectory must agree with the old one where the robot
    // switches (t) and up to where new windows may start (earliest).
    const PlannerD::TrajectoryType& old = pieces_.back().traj;
    d.c2_error = std::max(c2_difference(old, planner_.trajectory(), t),
                          c2_difference(old, planner_.trajectory(), std::min(d.earliest, T)));
    assert(d.c2_error <= kC2Tolerance);
    pieces_.push_back({t, planner_.trajectory()});
  } else {
    // Keep executing the old trajectory: a refused replan leaves the planner's trajectory
    // as it was (replan is transactional). The obstacles it could not avoid are taken back,
    // so that later detections are still planned for.
    const sidestep::Status taken_back = planner_.obstacles().truncate(known);
    assert(taken_back == sidestep::Status::ok);  // known counts the obstacles added before
    static_cast<void>(taken_back);
    if (run_status_ == sidestep::Status::ok) run_status_ = st;
  }
  rp.c2_max_error = std::max(rp.c2_max_error, d.c2_error);
  d.windows_after = pieces_.back().traj.window_count();
  rp.detections.push_back(std::move(d));
  return true;
}

void ControlLoop::add_unreached(Replay& rp) {
  for (; next_ < pending_.size(); ++next_) {
    ReplayDetection d;
    d.detected_at = d.time = s_.obstacles[pending_[next_]].detected_at;
    d.earliest = d.time + s_.plan_us * 1e-6;
    d.obstacles.push_back(static_cast<int>(pending_[next_]));
    d.status = "not_reached";
    d.windows_after = pieces_.back().traj.window_count();
    rp.detections.push_back(std::move(d));
  }
}

}  // namespace

std::optional<Replay> replay_loop(const Scenario& s, sidestep::EllipsoidModel model,
                                  PlannerD& planner, sidestep::Status plan_status,
                                  std::vector<TimedTrajectory>& pieces,
                                  sidestep::Status& run_status, double& slowest_replan_us,
                                  const PlanClock& clock) {
  Replay rp;
  rp.rate_hz = s.rate_hz;
  rp.initial_status = sidestep::to_string(plan_status);
  ControlLoop loop(s, planner, pieces, run_status, slowest_replan_us, clock);
  if (!loop.start(model, rp)) return std::nullopt;
  if (plan_status == sidestep::Status::ok && !loop.run_ticks(rp)) return std::nullopt;
  loop.add_unreached(rp);
  rp.c2_ok = rp.c2_max_error <= kC2Tolerance;
  return rp;
}

void add_missed_clearances(const Scenario& s, sidestep::EllipsoidModel model,
                           const SampledTrajectory& executed, Replay& replay) {
  for (ReplayDetection& d : replay.detections) {
    if (d.status == "ok") continue;
    ObstacleSetD these;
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

}  // namespace host_sim
