// The NLopt reference solver (host only): LD_SLSQP on exactly the planner's discretised window
// problem (docs/algorithm.md section 6), with analytic gradients. It is the yardstick the library's
// own optimiser is measured against (tests/test_parity.cpp, host_sim's "nlopt" and "parity").
//
// Per window w of the planner's last plan:
//   variables   rho (n); joints that cannot move (lower = upper) are held, not passed to NLopt
//   bounds      p.lower() <= rho <= p.upper()  (|rho| <= rho_max and the joint limits, exact)
//   objective   sum over the full-grid segments from sample first-1 to last+1 of |x_k - x_{k-1}|
//               + joint_motion_weight * sum_j (scale_j rho_j)^2
//   constraints a + margin - clearance(x_k) <= 0 at every window sample (one vector constraint;
//               with link collisions the least over every body: ArmBodies)
// Whatever NLopt reports, the answer is re-checked with p.verify() on the full grid.
//
// Host code: it allocates and NLopt may throw; exceptions are caught and reported as a failed
// result. The library never includes this file.
#pragma once

#include <string>
#include <vector>

#include "sidestep/planner.hpp"

namespace sidestep::reference {

using PlannerD = Planner<double>;
using VectorD = PlannerD::Vector;

struct NloptOptions {
  int max_evaluations = 2000;  // maxeval: objective evaluations (each with its gradient)
  double xtol_rel = 1e-8;
  double ftol_rel = 1e-12;
  double constraint_tol = 1e-10;  // per clearance constraint (well below Planner::margin())
  // solve_plan_nlopt only: further starts per window, uniform in the box (seeded, repeatable).
  int random_starts = 0;
  unsigned seed = 1;
};

struct NloptResult {
  bool success = false;   // NLopt returned a success code (> 0)
  bool feasible = false;  // p.verify(rho).feasible: every window sample, and the box
  std::string result;     // nlopt_result as NLopt spells it: "XTOL_REACHED", "ROUNDOFF_LIMITED", ...
  std::string message;    // what an exception said, empty otherwise
  int evaluations = 0;    // objective evaluations NLopt made
  double time_us = 0.0;   // wall time of the solve
  double objective = 0.0; // at rho (length + weight term)
  double length = 0.0;    // p.verify(rho).length: full-grid length of the window's segments
  double min_clearance = 0.0;
  VectorD rho;            // the point returned (NLopt's best point even after an exception)
};

// The window problem as NLopt sees it: free variables only, objective and constraint values with
// gradients, the tips of the last point cached so the objective and the constraints share them.
class WindowNlp {
 public:
  WindowNlp(const PlannerD& planner, int w);

  int variables() const { return static_cast<int>(free_.size()); }
  int constraints() const { return last_ - first_ + 1; }
  int first_sample() const { return first_; }
  int last_sample() const { return last_; }
  const PlannerD::Problem& problem() const { return problem_; }

  // x: free variables. grad (may be null): d f / d x.
  double objective(const double* x, double* grad);
  // result[i] = target - clearance(x_{first+i}); grad (may be null): row-major m x variables().
  void constraint_values(double* result, const double* x, double* grad);

  // Full rho from free variables, and back (held joints take their fixed value).
  VectorD expand(const double* x) const;
  std::vector<double> restrict(const VectorD& rho) const;
  std::vector<double> lower() const;
  std::vector<double> upper() const;

 private:
  void update(const double* x, bool need_gradient);

  const PlannerD* planner_;
  PlannerD::Problem problem_;
  int first_ = 0, last_ = -1, n_ = 0;
  double target_ = 0.0, lambda_ = 0.0;
  std::vector<int> free_;  // joint index of each free variable
  VectorD held_;           // value of every joint (used for the held ones)
  Vec3<double> before_, after_;
  // Cache of the last point.
  bool cached_ = false, cached_gradient_ = false;
  std::vector<double> x_;
  std::vector<Vec3<double>> tip_;
  std::vector<PositionJacobian<double, kMaxJoints>> jac_;
};

// Solves window w of the planner's last plan from x0 (clamped into the box).
NloptResult solve_window_nlopt(const PlannerD& planner, int w, const VectorD& x0,
                               const NloptOptions& options);
inline NloptResult solve_window_nlopt(const PlannerD& planner, int w, const VectorD& x0,
                                      int max_evaluations = 2000) {
  NloptOptions o;
  o.max_evaluations = max_evaluations;
  return solve_window_nlopt(planner, w, x0, o);
}

struct NloptPlanResult {
  bool feasible = false;      // every window feasible and the whole trajectory feasible_at_samples()
  std::string result;         // the windows' results ("XTOL_REACHED", or "A,B" when they differ;
                              // "NOT_RUN" when there is no window)
  std::vector<NloptResult> windows;  // the chosen result of each window
  std::vector<int> chosen_start;     // per window: 0 = from rho = 0, 1 = from the extra start,
                                     // 2 + i = from random start i
  double path_length = 0.0;   // whole trajectory, full grid (Planner::measure)
  double min_clearance = 0.0;
  // The certificate's bound on the clearance at every instant of the whole trajectory, as the
  // library's last check computes it for its own answers. NLopt's constraints are the samples
  // alone, so a feasible answer may dip below a between them (at N = 401 mostly): `certified`
  // says whether it would pass the check the library's answers pass.
  double certified_clearance = 0.0;
  bool certified = false;     // feasible and certified_clearance >= a
  int evaluations = 0;        // over every window and every start
  double time_us = 0.0;       // over every window and every start
};

// Every window of the planner's last plan, in order, on a copy of the planner: each solved from
// rho = 0 (the pre-designed point) and, when extra_starts is given (one rho per window), also
// from extra_starts[w] and from options.random_starts random points of the box; the shortest
// feasible answer is kept and installed before the next window.
NloptPlanResult solve_plan_nlopt(const PlannerD& planner, const NloptOptions& options,
                                 const std::vector<VectorD>* extra_starts = nullptr);
inline NloptPlanResult solve_plan_nlopt(const PlannerD& planner, int max_evaluations = 2000,
                                        const std::vector<VectorD>* extra_starts = nullptr) {
  NloptOptions o;
  o.max_evaluations = max_evaluations;
  return solve_plan_nlopt(planner, o, extra_starts);
}

}  // namespace sidestep::reference
