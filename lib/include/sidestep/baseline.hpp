// The non-optimised baseline of the paper's reference [10] (docs/algorithm.md section 8): one
// common amplitude on a subset of joints. For every non-empty subset and both signs, the smallest common
// |rho| that makes every sample of the window feasible; the shortest of those paths wins.
// A host and diagnostic path: it evaluates up to 2 (2^n - 1) x (kScan + kBisect) full-grid
// checks per window, far beyond a firmware budget, but well under a second on a PC.
#pragma once

#include "sidestep/window_problem.hpp"

namespace sidestep {

template <typename Scalar, int MaxJoints>
struct BaselineResult {
  bool feasible = false;
  JointVector<Scalar, MaxJoints> rho;
  Scalar length = Scalar(0);  // full-grid length of the window's segments
  Scalar min_clearance = Scalar(0);
  unsigned subset = 0;        // bit j set: joint j carries the common amplitude
};

template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
BaselineResult<Scalar, MaxJoints> uniform_baseline(
    const WindowProblem<Scalar, MaxJoints, MaxWindows, MaxObstacles>& p, Scalar rho_max) {
  using Vector = JointVector<Scalar, MaxJoints>;
  constexpr int kScan = 40;    // coarse steps of |rho| in (0, rho_max]
  constexpr int kBisect = 30;  // bisection steps inside the first feasible step
  BaselineResult<Scalar, MaxJoints> best;
  const int n = p.joints();
  best.rho = Vector::Zero(n);
  const unsigned subsets = 1u << static_cast<unsigned>(n);
  for (unsigned subset = 1; subset < subsets; ++subset) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Vector dir = Vector::Zero(n);
      bool useful = true;
      for (int j = 0; j < n; ++j) {
        if (!(subset & (1u << static_cast<unsigned>(j)))) continue;
        if (p.scale()[j] == Scalar(0)) useful = false;  // a joint that cannot move
        dir[j] = Scalar(sign);
      }
      if (!useful) continue;
      Scalar lo = Scalar(0), hi = Scalar(-1);
      for (int i = 1; i <= kScan; ++i) {
        const Scalar r = rho_max * Scalar(i) / Scalar(kScan);
        const Vector rho = dir * r;
        if (!p.within_box(rho)) break;  // past a joint limit: larger |rho| only gets worse
        if (p.verify(rho).feasible) {
          hi = r;
          break;
        }
        lo = r;
      }
      if (hi < Scalar(0)) continue;
      for (int i = 0; i < kBisect; ++i) {
        const Scalar mid = Scalar(0.5) * (lo + hi);
        if (p.verify(dir * mid).feasible) hi = mid; else lo = mid;
      }
      const WindowCheck<Scalar> check = p.verify(dir * hi);
      if (!check.feasible) continue;
      if (!best.feasible || check.length < best.length) {
        best.feasible = true;
        best.rho = dir * hi;
        best.length = check.length;
        best.min_clearance = check.min_clearance;
        best.subset = subset;
      }
    }
  }
  return best;
}

}  // namespace sidestep
