// What a run produced and how it is written: DIR/report.json and DIR/trajectory.csv
// (docs/scenario-format.md), both written atomically.
//
// RunResults is filled by the run and is the only input of the report writer. It grows with the
// planner: windows, rho, the baseline (uniform), optimiser statistics, NLopt parity, timing,
// peaks and checks are added as fields here and emitted by report_json().
#pragma once

#include <filesystem>
#include <fstream>
#include <list>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evaluate.hpp"
#include "scenario.hpp"

namespace host_sim {

// One figure for each of the three trajectories; empty is written as null.
struct Figures {
  std::optional<double> predesigned;
  std::optional<double> uniform;    // the non-optimised baseline, where one is feasible
  std::optional<double> optimised;
  // min_clearance only: the library's guaranteed lower bound over every instant of the planned
  // trajectory (not only the samples); ok requires it >= a.
  std::optional<double> certified;
};

struct WindowSpan {
  double start = 0.0;     // s
  double duration = 0.0;  // s
};

struct OptimiserStats {
  std::string status;  // sidestep::OptimiserStatus as a string
  int iterations = 0;
  int evaluations = 0;
  int starts = 0;
  int verifications = 0;
  int worst_case_evaluations = 0;
};

struct Timing {
  double plan_us = 0.0;  // median over the repeats
  int repeats = 1;
  double budget_us = 0.0;
  bool within_budget = false;
  std::string clock = "measured";  // or "assumed" (--assume-plan-us: not measured)
};

// One entry of "checks". A skipped check (nothing to compare with) has ok = null and does not
// affect the exit status.
struct Check {
  std::string name;
  bool skipped = false;
  bool ok = false;
  nlohmann::ordered_json value;  // number, string or null
  nlohmann::ordered_json limit;
  std::string note;  // optional, e.g. why it was skipped
};

using RhoTable = std::vector<std::vector<double>>;  // one row per window, one entry per joint

// The NLopt reference on the same discretised problem (builds with SIDESTEP_WITH_NLOPT).
struct NloptFigures {
  std::string algorithm = "LD_SLSQP";
  std::string result;                  // NLopt's result code ("XTOL_REACHED", ...; "NOT_RUN")
  bool feasible = false;               // re-checked on every sample, whatever NLopt reported
  std::optional<double> path_length;   // whole trajectory, full grid
  std::optional<double> min_clearance; // empty when there is no obstacle
  RhoTable rho;
  int evaluations = 0;
  double time_us = 0.0;
};

// Replay of recorded detections (docs/scenario-format.md section 7).
struct ReplayDetection {
  double detected_at = 0.0;  // the obstacle's recorded detection time, s
  double time = 0.0;         // the control tick that handled it, s
  std::vector<int> obstacles;  // indices into the scenario's obstacles (several may share a tick)
  double earliest = 0.0;     // time + budget.plan_us: where new windows may start
  std::string status;        // the replan's sidestep::Status ("not_reached" after the motion)
  int windows_after = 0;     // windows of the trajectory executed from `time` on
  double plan_us = 0.0;      // the replan's wall time (one call)
  double c2_error = 0.0;     // max |old - new| of q, q', q'' at `time` and `earliest`
  // For a replan that did not succeed: the least tip clearance of the executed path to these
  // obstacles, and when (full N-sample grid).
  std::optional<double> least_clearance;
  std::optional<double> least_clearance_t;
};

struct Replay {
  double rate_hz = 0.0;
  long ticks = 0;
  int initial_obstacles = 0;  // known at t = 0 (detected_at <= 0)
  std::string initial_status;
  std::vector<ReplayDetection> detections;
  bool c2_ok = true;
  double c2_max_error = 0.0;
  double max_tick_step = 0.0;        // max over ticks and joints of |q_{i+1} - q_i|
  double max_tick_step_bound = 0.0;  // max|q'| / rate_hz
  std::optional<double> tick_min_clearance;  // least tip clearance over the ticks
};

// How the motion was resolved: its duration (given, or chosen by the planner from the rate
// limits) and, for a Cartesian end, the inverse kinematics' target and outcome.
struct MotionReport {
  double duration = 0.0;  // T planned (s)
  bool duration_chosen = false;
  int duration_plans = 0;                          // plans the duration search ran
  std::optional<double> duration_without_avoidance;  // T0 of the chosen-duration search
  struct End {
    std::vector<double> joints;
    std::optional<CartesianEnd> cartesian;  // absent: joint angles were given
  };
  End start, goal;
};

struct RunResults {
  std::string scenario;  // scenario name
  std::string status;    // the plan's sidestep::Status as a string: "ok", ...
  std::string robot_name;
  int joints = 0;
  int samples = 0;
  std::vector<WindowSpan> windows;
  Figures path_length;
  Figures min_clearance;  // least tip clearance; empty when there is no obstacle
  // The link capsules' least clearance (from their own radii), present when a joint has a
  // radius and there is an obstacle: of the pre-designed and the executed motion, which joint's
  // link and when; `checked` says whether the plan kept them clear (avoidance.link_collisions),
  // `required` the clearance they had to keep (avoidance.link_clearance).
  struct LinkFigures {
    bool checked = false;
    double required = 0.0;
    struct Least {
      double value = 0.0;
      int joint = -1;  // 0-based, as robot.joints[i]
      double t = 0.0;
    };
    std::optional<Least> predesigned, optimised;
  };
  std::optional<LinkFigures> link_clearance;
  // Present when the scenario has a reference block: (optimised - reference.optimised) /
  // reference.optimised; null until there is an optimised path.
  bool has_reference = false;
  std::optional<double> reference_gap;
  RhoTable rho;
  std::optional<RhoTable> uniform_rho;  // null when no baseline is feasible
  OptimiserStats optimiser;
  std::optional<NloptFigures> nlopt;  // null in builds without NLopt or when it was not run
  // (optimised - nlopt) / nlopt when both are feasible; written only when nlopt is present.
  std::optional<double> parity_gap;
  Timing timing;
  MotionReport motion;
  Peaks peaks;  // of the executed trajectory
  // The robot's velocity and acceleration limits (empty optionals: none), and the shortest
  // duration the pre-designed motion allows with the joint and limit that bind there; absent
  // when no joint has a rate limit.
  struct RateLimits {
    std::vector<std::optional<double>> max_velocity, max_acceleration;
    double shortest_duration = 0.0;
    int binding_joint = -1;
    std::string binding_limit;
  };
  std::optional<RateLimits> rate_limits;
  std::vector<Check> checks;
  std::optional<Replay> replay;    // present when some obstacle has detected_at > 0
  std::vector<std::string> notes;  // free-text remarks
};

// The results as the report.json document (keys in the order of docs/scenario-format.md).
nlohmann::ordered_json report_json(const RunResults& r);

// trajectory.csv: t, q1..qn, qd1..qdn, qdd1..qddn, x, y, z, x0, y0, z0, clearance, and
// link_clearance when the robot has link capsules; one row per sample of `executed`, with
// `predesigned` sampled on the same grid (%.17g everywhere).
void write_trajectory_csv(std::ostream& out, const SampledTrajectory& executed,
                          const SampledTrajectory& predesigned);

// Writes files into one directory so that none is ever seen half-written: each is written to a
// temporary file in the directory and renamed over its final name by commit(). Temporary files
// left when commit() is not reached (an error, an exception) are removed by the destructor.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path dir);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  // Creates the directory (and parents) if needed. False with error() set on failure.
  bool prepare();
  // A stream for the file `name` (a plain file name); nullptr with error() set on failure.
  std::ofstream* open(const std::string& name);
  // Closes every stream, checks it was written, then renames all into place.
  bool commit();
  const std::string& error() const { return error_; }

 private:
  struct Pending {
    std::string name;
    std::filesystem::path temp;
    std::ofstream stream;
  };
  void discard();

  std::filesystem::path dir_;
  std::list<Pending> pending_;  // a list: open() hands out stable stream pointers
  std::string error_;
};

}  // namespace host_sim
