// How closely the target must reproduce the host's reference results. The results themselves
// are in the scenario header (namespace sidestep_scenario::host), written by `host_sim header`
// from sidestep::Planner<double> on the host.
//
// Two comparisons:
//  - Plan: the target's own plan() result against the host's.
//  - Replay: the host's solution (its windows and amplitudes, from the header) installed in the
//    target's planner and measured there. No optimiser is involved, so this isolates the
//    target's arithmetic of the evaluation chain (profile, bump, kinematics, clearance, grid)
//    from the optimiser's path to its optimum.
// Double (Cortex-M7): the replayed and the pre-designed path lengths to 1e-9 relative, the
// replayed least clearance to 1e-9 m; the planned path length to 1e-6 relative (below).
// Float (Cortex-M4F): path lengths within 1 mm (pre-designed: 0.1 mm), least clearance at
// least a - 0.5 mm.
//
// Why the plan gets 1e-6 and not 1e-9 in double: the optimiser stops when a step gains less
// than PlannerSettings::objective_tolerance (1e-6 m), so two runs whose rounding differs stop
// at points whose lengths differ by up to about that much, even when both converge to the same
// optimum. Measured on paper_like (M7 minus host): 2.2e-11 m with the planner of commit
// c68ab4d, 6.7e-10 m (1.15e-9 relative) with 2d635e4, -3.2e-10 m with bf4dfc4. 1e-9 relative
// fails on one optimiser version and passes on the next. The replay, which does not depend on the
// optimiser's path, agrees to about 1e-15 relative. An optimiser that stops on its evaluation
// cap instead of converging does not meet even 1e-6: the one before cb6296d (600 evaluations,
// capped) landed 1.2 mm (0.2 %) from the host on both targets.
#pragma once

namespace sidestep::firmware::tolerance {

inline constexpr double kRelativeDouble = 1e-9;         // replayed/pre-designed lengths, double
inline constexpr double kPlanRelativeDouble = 1e-6;     // planned path length, double
inline constexpr double kClearanceDouble = 1e-9;        // m, replayed least clearance, double
inline constexpr double kPathFloat = 1e-3;              // m, path lengths, float
inline constexpr double kPredesignedFloat = 1e-4;       // m, pre-designed path length, float
inline constexpr double kClearanceSlackFloat = 0.5e-3;  // m, least clearance >= a - this, float

}  // namespace sidestep::firmware::tolerance
