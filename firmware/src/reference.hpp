// How closely the target must reproduce the host's reference results. The results themselves
// are in the scenario header (namespace sidestep_scenario::host), written by `host_sim header`
// from sidestep::Planner<double> on the host.
//
// Two comparisons, with the same tolerances:
//  - Plan: the target's own plan() result against the host's.
//  - Replay: the host's solution (its windows and amplitudes, from the header) installed in the
//    target's planner and measured there. No optimiser is involved, so this isolates the
//    target's arithmetic of the evaluation chain (profile, bump, kinematics, clearance, grid)
//    from the optimiser's path to its optimum.
// Double (Cortex-M7): path lengths to 1e-9 relative (the replayed least clearance to 1e-9 m).
// Float (Cortex-M4F): path lengths within 1 mm (pre-designed: 0.1 mm), least clearance at
// least a - 0.5 mm.
//
// What the margins are (paper_like, planner of commit c68ab4d): the optimiser converges, and
// rounding moves its optimum little. The M7 plan lands 2.2e-11 m (3.7e-11 relative) from the
// host's; the host itself moves by 5e-11 m when only Eigen's vectorisation is turned off. In
// float the optimum moves by 0.4 mm (M4F) to 0.5 mm (host float). The replay agrees to 1e-15
// relative in double and 1e-6 m in float. An optimiser that stops on its evaluation cap instead
// of converging does not meet the plan tolerances: the previous one (600 evaluations, capped)
// landed 1.2 mm away from the host on both targets.
#pragma once

namespace sidestep::firmware::tolerance {

inline constexpr double kRelativeDouble = 1e-9;         // path lengths, double
inline constexpr double kClearanceDouble = 1e-9;        // m, replayed least clearance, double
inline constexpr double kPathFloat = 1e-3;              // m, path lengths, float
inline constexpr double kPredesignedFloat = 1e-4;       // m, pre-designed path length, float
inline constexpr double kClearanceSlackFloat = 0.5e-3;  // m, least clearance >= a - this, float

}  // namespace sidestep::firmware::tolerance
