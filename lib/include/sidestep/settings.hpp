// Planner settings and the statistics a plan reports. Every cap that bounds the optimiser's work
// is here, so the worst case is fixed before plan() runs (docs/algorithm.md section 9).
#pragma once

#include "sidestep/obstacles.hpp"
#include "sidestep/trajectory.hpp"

namespace sidestep {

enum class WindowPolicy : std::uint8_t { centred, on_entry };

constexpr const char* to_string(WindowPolicy p) {
  return p == WindowPolicy::centred ? "centred" : "on_entry";
}

// What defines the problem (docs/algorithm.md 6-7; docs/scenario-format.md "avoidance"
// defaults): change one of these and the answer changes.
template <typename Scalar>
struct ProblemSettings {
  Scalar clearance = Scalar(0.1);             // a (m)
  Scalar window = Scalar(4.0);                // T_w (s)
  int samples = 1501;                         // N
  Scalar rho_max = Scalar(2.0);
  Amplitude amplitude = Amplitude::relative;
  WindowPolicy window_policy = WindowPolicy::centred;
  EllipsoidModel ellipsoid_model = EllipsoidModel::bounding_sphere;
  Scalar joint_motion_weight = Scalar(0.001);  // lambda (m/rad^2)
  // Whole-arm clearance (docs/algorithm.md section 5): every link capsule (DhJoint::link_radius)
  // keeps link_clearance from every obstacle too, besides the tool point's a. Self-collision
  // between links is not checked.
  bool link_collisions = false;
  // m; negative: the same as clearance. A value >= 0 without link_collisions does nothing, and
  // configure() refuses it (Status::invalid_value).
  Scalar link_clearance = Scalar(-1);

  // The clearance the links keep.
  Scalar links_clearance() const { return link_clearance < Scalar(0) ? clearance : link_clearance; }

  template <typename T>
  ProblemSettings<T> cast() const {
    return {convert<T>(clearance), convert<T>(window), samples, convert<T>(rho_max), amplitude,
            window_policy, ellipsoid_model, convert<T>(joint_motion_weight), link_collisions,
            convert<T>(link_clearance)};
  }
};

// The optimiser's budget: how hard it may work on the problem, and so its worst case:
// Planner::worst_case_evaluations() counts, per window, every start's probe, the descents and
// their repairs with their line searches, and the certificate's retries, times the window
// capacity, and caps the sum at max_evaluations (docs/design.md, "Bounded").
template <typename Scalar>
struct OptimiserBudget {
  // Window samples the optimiser works on, evenly spread over the window, whatever N is (the
  // full grid where the window has fewer); the full grid checks every answer.
  int coarse_samples = 40;
  int max_starts = 10;        // starting points per window (the problem has several minima)
  int probe_iterations = 4;   // iterations every start gets before the most promising go on
  int probe_samples = 24;     // coarse samples of the probes' grid (sparser than the descents')
  int finalists = 2;          // probed starts run to convergence (besides the rho = 0 start),
                              // each from a basin no finished descent found; 1 plans ~10 %
                              // faster and ends 1.6x as many plans over 1 % longer than the
                              // best path known (docs/design.md, "Two finalists")
  int max_iterations = 40;    // SQP iterations of one descent to convergence
  int max_evaluations = 600;  // cap on coarse evaluations, shared by the plan's windows
  int max_repairs = 2;        // re-optimisations after a full-grid check finds a violation
  Scalar step_tolerance = Scalar(1e-7);       // stop when the step is this small (rho units)
  Scalar objective_tolerance = Scalar(1e-6);  // ... or the path gains less than this (m)
  // A plan without a given duration (Planner::plan(start, goal)): while the bumps push a joint
  // past a rate limit, T grows by a quarter at most duration_growth_steps times, then the
  // bracket between the last refused and the first ok T is halved duration_refine_steps times.
  int duration_growth_steps = 8;  // T up to 1.25^8 = 5.96 times the shortest
  int duration_refine_steps = 6;  // then T is within 0.25 / 64 = 0.4 % of the shortest ok

  template <typename T>
  OptimiserBudget<T> cast() const {
    return {coarse_samples, max_starts, probe_iterations, probe_samples, finalists,
            max_iterations,
            max_evaluations, max_repairs, convert<T>(step_tolerance),
            convert<T>(objective_tolerance), duration_growth_steps, duration_refine_steps};
  }
};

// Everything configure() takes: the problem and the budget, each a type of its own so that a
// firmware engineer sees which is which (settings.clearance and settings.max_starts still read
// as one flat struct).
template <typename Scalar>
struct PlannerSettings : ProblemSettings<Scalar>, OptimiserBudget<Scalar> {
  PlannerSettings() = default;
  // Implicit on purpose: a ProblemSettings is a PlannerSettings with the default budget.
  // cppcheck-suppress noExplicitConstructor
  PlannerSettings(const ProblemSettings<Scalar>& problem,  // NOLINT(google-explicit-constructor)
                  const OptimiserBudget<Scalar>& budget = {})
      : ProblemSettings<Scalar>(problem), OptimiserBudget<Scalar>(budget) {}

  const ProblemSettings<Scalar>& problem() const { return *this; }
  const OptimiserBudget<Scalar>& budget() const { return *this; }

  template <typename T>
  PlannerSettings<T> cast() const {
    return PlannerSettings<T>(problem().template cast<T>(), budget().template cast<T>());
  }
};

// How the optimiser of one plan ended.
enum class OptimiserStatus : std::uint8_t {
  not_run,          // nothing to optimise (no hazard) or planning stopped before it
  converged,        // every start ended on the step tolerance
  iteration_limit,  // some start used all its iterations; the best feasible point is returned
  evaluation_limit, // the cap (or a window's share) stopped the search; best feasible point kept
};

constexpr const char* to_string(OptimiserStatus s) {
  switch (s) {
    case OptimiserStatus::not_run: return "not_run";
    case OptimiserStatus::converged: return "converged";
    case OptimiserStatus::iteration_limit: return "iteration_limit";
    case OptimiserStatus::evaluation_limit: return "evaluation_limit";
  }
  return "unknown";
}

template <typename Scalar>
struct PlanStatistics {
  OptimiserStatus optimiser = OptimiserStatus::not_run;
  int windows = 0;
  int iterations = 0;
  int evaluations = 0;     // coarse-grid evaluations (objective, constraints and gradient)
  int verifications = 0;   // full-grid feasibility checks
  int starts = 0;          // starting points tried
  int feasible_starts = 0; // starts that ended feasible on the full grid
  int merged_descents = 0; // descents stopped in the basin of one already finished (optimiser.hpp)
  Scalar predesigned_length = Scalar(0);
  Scalar optimised_length = Scalar(0);
  Scalar predesigned_min_clearance = Scalar(0);
  Scalar min_clearance = Scalar(0);  // of the returned trajectory, over every sample
  // A lower bound on the clearance at every instant of the returned trajectory, not only at the
  // samples (certificate.hpp); ok requires it >= a.
  Scalar certified_clearance = Scalar(0);
  int certificate_retries = 0;  // re-optimisations with a raised target the certificate asked for
};

}  // namespace sidestep
