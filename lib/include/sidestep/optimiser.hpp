// The rho optimiser of one window (docs/algorithm.md section 9): projected gradient in a
// second-order metric, i.e. each step is the gradient step projected, in the metric of the
// Gauss-Newton curvature, onto the box and the clearance linearised at its local minima (a small
// QP, box_qp), followed by a backtracking line search on the l1 merit f + nu * sum(violation).
//
// Guarantees, all by construction:
// - bounded: at most max_iterations iterations per start, each at most kLineSearch evaluations,
//   and the plan-wide evaluation cap is honoured before any evaluation starts;
// - deterministic: no randomness, fixed iteration order;
// - anytime-feasible: a point is returned only after a full-grid check says it is feasible, and
//   the best such point over every start is kept (a feasible start is a candidate itself);
// - allocation-free: every buffer is a fixed-capacity Eigen object, the large ones in the
//   caller's Workspace (the planner keeps one inside itself), so the stack holds a few vectors.
#pragma once

#include "sidestep/box_qp.hpp"
#include "sidestep/cholesky.hpp"
#include "sidestep/settings.hpp"
#include "sidestep/window_problem.hpp"

namespace sidestep {

template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
class WindowOptimiser {
 public:
  using Problem = WindowProblem<Scalar, MaxJoints, MaxWindows, MaxObstacles>;
  using Vector = JointVector<Scalar, MaxJoints>;
  using Evaluation = typename Problem::Evaluation;
  using Qp = BoxQp<Scalar, MaxJoints, kMaxActiveConstraints>;
  static constexpr int kLineSearch = 6;  // evaluations per iteration at most
  static constexpr int kWidenings = 2;   // trust-region widenings per descent (see descend())

  struct Result {
    bool feasible = false;
    Vector rho;
    Scalar length = Scalar(0);     // full-grid length of the window's segments
    Scalar objective = Scalar(0);  // full-grid length + lambda sum A^2 (what is compared)
    Scalar min_clearance = Scalar(0);
    bool hit_iteration_limit = false;
    bool hit_evaluation_limit = false;
    bool at_target = true;  // its least sample meets the problem's target, not only a
    // A fresh result at rho = 0 (field by field: a fresh Result would be built on the stack).
    void reset(int n) {
      rho.setZero(n);
      feasible = false;
      length = objective = min_clearance = Scalar(0);
      hit_iteration_limit = hit_evaluation_limit = false;
      at_target = true;
    }
  };

  static constexpr int kMaxStarts = 16;

  // The optimiser's working arrays: the starting points, the two evaluations a descent compares,
  // its metric and step, and the QP's matrices (about 7.3 KB for double, 7 joints).
  struct Workspace {
    using Matrix = typename Qp::Matrix;
    // What run() and refine() return a reference to (valid until the next of them on this
    // workspace): returned by value it sat in the planner's frame, under every chain of plan()
    // (Cortex-M7).
    Result result;
    Vector starts[kMaxStarts];
    Scalar score[kMaxStarts] = {};
    // A probe's objective plus kFixedViolationWeight times its violation: what most_promising()
    // compares with a finished descent's objective to tell that the probe lies outside that
    // basin. The score's estimate (violation_weight()) is optimistic there (session 28): in a
    // UR5e scenario then in Parity.FinalistsLeaveTheBasinsAlreadyFound two probes 0.22 and
    // 0.64 mm short scored 4 mm below the objective the pre-designed point's descent had
    // reached, counted as outside its basin, and both finalists merged into it (5.1 % longer
    // than NLopt). On the five seed sets 105 / 69 plans above x1.005 / x1.01 with the score in
    // this test, 103 / 68 with this (session 28's code).
    Scalar basin_score[kMaxStarts] = {};
    bool finished[kMaxStarts] = {};
    Evaluation e, trial;
    Matrix H, H0;
    typename Qp::Workspace qp;
    // The descent's step, its box, the trial point, the correction, the BFGS pair and a
    // constraint's gradient at the trial point, and the multipliers: kept here rather than in
    // descend()'s frame, the deepest on the stack.
    Vector lo, hi, d, candidate, correction, corrected, sk, yk, gradient_at;
    Scalar mu[kMaxActiveConstraints] = {};
    Scalar b[kMaxActiveConstraints] = {};
    Scalar mu_correction[kMaxActiveConstraints] = {};
    // Second-order corrections on (off while probing, see run()).
    bool correct = true;
    // The last step's QP could not meet every linearised constraint inside the trust region.
    bool infeasible_qp = false;
    // The basins a descent may merge into (see merges()): starts k < `basins` (0: merging is
    // off) with basin[k], i.e. whose descent ended feasible and passed the full-grid check.
    bool basin[kMaxStarts] = {};
    int basins = 0;
    bool merged = false;  // the last descent stopped in one of them
    // The largest clearance multiplier of the last QP the descent solved: metres of path per
    // metre of clearance. Infinite when that QP could not meet its linearised constraints (its
    // multipliers then price nothing) or none was solved.
    Scalar multiplier = std::numeric_limits<Scalar>::infinity();
  };

  // Budget shared by every window of one plan.
  struct Budget {
    int evaluations_left = 0;
    int evaluations = 0;
    int iterations = 0;
    int verifications = 0;
    int starts = 0;
    int feasible_starts = 0;
    int merged_descents = 0;  // descents stopped in a basin a finished one converged in
    // What run()'s optional work (the descents it makes once a feasible answer is known) must
    // leave for the windows after this one and for the certificate's refinements; the caller
    // sets it per window (Planner: an even share of what is left, plus a reserve).
    int reserve = 0;
    // Evaluations spend() leaves untouched: `reserve` while optional work runs, else 0.
    int floor = 0;
  };

  // Optimises window w of problem p (already set up). hazard_sample: the pre-designed path's
  // least-clearance sample in this window, used to aim the starting points.
  //
  // Budgeted multi-start: every start is first probed for a few iterations; only the most
  // promising ones (lowest objective plus priced violation, violation_weight()) are then run to
  // convergence. Local minima
  // differ by up to ~10 % here, and which basin a start is in shows after a handful of steps.
  static const Result& run(Problem& p, const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                           int hazard_sample, const PlannerSettings<Scalar>& s, Budget& budget,
                           Workspace& ws) {
    Result& best = ws.result;
    best.reset(p.joints());
    Vector* rho = ws.starts;
    Scalar* score = ws.score;
    bool* finished = ws.finished;
    for (int i = 0; i < kMaxStarts; ++i) finished[i] = ws.basin[i] = false;
    int zero_start = 0;
    const int count = starting_points(p, obstacles, hazard_sample, s, ws, rho, zero_start);
    // Probes rank basins, they need not find the minimum: a sparser grid does that for less.
    const int coarse = p.coarse_samples();
    p.set_coarse_samples(s.probe_samples);
    // Nor do most of them need the dips' full-grid minima: the coarse samples' own parabolas
    // model the tip's dips (WindowProblem::set_coarse_dips; with link capsules every dip keeps
    // the full-grid model), except in the pre-designed point's probe, which follows the basin a
    // local solver started there finds, and goes on to its descent whatever it scores. On the
    // five seed sets (9,925 plans with both ok; docs/design.md, "Dips on the probes' coarse
    // samples") above x1.005 / x1.01 of NLopt
    // 103 / 68 -> 95 / 56 (99.04 % within), the same evaluations, the median time ratio 4-5 %
    // lower at every N. With coarse dips in that probe too: 102 / 65, 8-10 % lower.
    // A probe is never near convergence, where the correction pays (the Maratos effect): on
    // paper_like 1 of the probes' 12 corrections was accepted, against 8 of 13 in the descents.
    ws.correct = false;
    for (int i = 0; i < count; ++i) {
      if (budget.evaluations_left <= 0) {
        best.hit_evaluation_limit = true;
        ws.correct = true;
        // The descents' grid and dips again, as after the probes, for whatever uses the problem
        // next (a certificate retry's refine()); before session 29 it stayed on the probes'.
        p.set_coarse_samples(coarse);
        p.set_coarse_dips(false);
        return best;
      }
      ++budget.starts;
      p.clear_pins();
      p.set_coarse_dips(i != zero_start);
      const Descent d = descend(p, s, budget, ws, rho[i], best, s.probe_iterations, true,
                                i == zero_start ? zero_radius(s) : Scalar(-1));
      score[i] = d.objective + violation_weight(ws.multiplier) * d.violation;
      ws.basin_score[i] = d.objective + Scalar(kFixedViolationWeight) * d.violation;
    }
    p.set_coarse_samples(coarse);
    p.set_coarse_dips(false);
    ws.correct = true;
    // The finalists; then, while nothing feasible is known, the remaining starts in order of
    // promise (a feasible answer beats a short infeasible one), as far as the budget allows.
    for (int f = 0; f < count; ++f) {
      if (f >= s.finalists + 1 && best.feasible) break;
      int pick = -1;
      // The pre-designed point always goes on (the point every reference solver starts from);
      // then the most promising probes.
      if (f == 0 && !finished[zero_start]) pick = zero_start;
      // Once an answer is feasible, a probe that ended next to where a finished descent
      // converged is in that descent's basin: descending it again finds the same minimum. The
      // next finalist is the most promising probe outside every finished basin, and when there
      // is none the search is over.
      if (pick < 0 && best.feasible) {
        pick = most_promising(rho, score, ws.basin_score, finished, count,
                              s.rho_max * Scalar(kBasin));
        if (pick < 0) break;
      }
      if (pick < 0) pick = most_promising(rho, score, ws.basin_score, finished, count, Scalar(-1));
      if (pick < 0) break;
      finished[pick] = true;
      // Once an answer is feasible, more descents only shorten it: they may not eat into what
      // the later windows and the certificate's refinements need (those would otherwise be
      // starved under a tight max_evaluations and the whole plan fail for a shorter first
      // window). While nothing is feasible, every evaluation left is this window's to use.
      budget.floor = best.feasible ? budget.reserve : 0;
      if (budget.evaluations_left <= budget.floor) {
        best.hit_evaluation_limit = true;
        break;
      }
      p.clear_pins();
      // Once an answer is feasible, a descent that reaches a finished descent's basin stops
      // there (merges()): it would only find that minimum again.
      ws.basins = best.feasible ? count : 0;
      const Descent d = descend(p, s, budget, ws, rho[pick], best, s.max_iterations);
      ws.basins = 0;
      // A finished start's score becomes the objective its descent reached (the least of its
      // basin, see most_promising); an infeasible end covers nothing by its value.
      const bool ended_feasible = d.violation <= violation_slack(p, s);
      score[pick] = ended_feasible ? d.objective : -std::numeric_limits<Scalar>::infinity();
      if (ws.merged) {
        ++budget.merged_descents;
        continue;  // not checked: its point is no answer, and the basin's answer is known
      }
      // A basin is a descent's end that passed the full-grid check: its answer is known.
      // A start that may still descend if this one fails. (f + 1 < count says the same, since
      // each pass finishes one start, but GCC then spilled more: the M7's plan() stack bound
      // 2,000 -> 2,016 B, docs/firmware.md.)
      bool others_left = false;
      for (int j = 0; j < count; ++j) others_left = others_left || !finished[j];
      ws.basin[pick] = finish(p, s, budget, ws, rho[pick], best, false, others_left) && ended_feasible;
    }
    budget.floor = 0;
    return best;
  }

  // How near (in rho, max norm, as a fraction of rho_max) a probe's end must be to a finished
  // descent's answer to count as in its basin. Measured on the parity survey (seeds 7 and 11,
  // 600 scenarios per N, N = 401 to 3001) together with the probes' corrections off, against
  // the code before both (finalists by score alone): plans above x1.005 of NLopt 34 -> 28 and
  // 31 -> 24, above x1.01 26 -> 21 and 18 -> 17, median evaluations 129-135 -> 120-125.
  // Basins next to each other are closer than 0.1 rho_max only where the problem is nearly flat
  // between them; 0.05 changed almost nothing, 0.2 skipped probes that led to better minima.
  static constexpr double kBasin = 0.1;

  // The weight w of a probe's violation v in its score, objective + w v (docs/design.md,
  // "Ranking the probes"). w = mu, the largest multiplier of the probe's last QP, clamped to
  // [kMinViolationWeight, kFixedViolationWeight]: mu v is what the probe's own model says
  // reaching the clearance costs in path, so the score is the first-order estimate of the
  // objective at the nearest feasible point. kFixedViolationWeight (metres of path per metre of
  // clearance) is the weight every probe had before session 28; an infinite or NaN mu (the last
  // QP was infeasible: its multipliers price nothing) gets it too; a QP stopped at its step cap
  // keeps the multipliers of its last active set. On the five seed sets (9,925 plans with both
  // ok), against that fixed weight: above x1.005 of NLopt 120 -> 103, above x1.01 82 -> 68,
  // plans more than 1 % longer than the best path known 280 -> 230, for the same evaluations.
  // The factor 1 is the estimate's own: 2 mu and 4 mu gave 109 and 112 above x1.005, a floor of
  // 0.5 gave 107 (those three with this score in the basin test too, where mu itself gave 105).
  // A fixed weight of 2, which ranks infeasible probes first whatever their price, failed 10
  // plans where NLopt succeeds (2 with the others).
  static constexpr double kMinViolationWeight = 2;
  static constexpr double kFixedViolationWeight = 100;
  static Scalar violation_weight(Scalar multiplier) {
    const Scalar lowest = Scalar(kMinViolationWeight), highest = Scalar(kFixedViolationWeight);
    return multiplier < lowest ? lowest : multiplier < highest ? multiplier : highest;
  }

  // A descent that comes within kMerge rho_max (max norm) of the point where a finished descent
  // ended (feasible on the coarse grid, and checked on the full one), feasible itself, with an
  // objective no lower than that descent's and at most kMergeGap (metres of coarse path) above
  // it, is taken to be in its basin and stopped (finalists only, once an answer is feasible;
  // probes never). The finished descent's objective is the one it reached before any repair.
  // On paper_like at N = 1501 the finalist's descent slid 24 iterations into the pre-designed
  // point's minimum. Measured on the parity survey's
  // five seed sets (9,921 plans with both ok; docs/design.md, "Merging descents"): the same
  // 182 plans above x1.005 of NLopt and 115 above x1.01, 111.8 -> 108.2 evaluations (mean of the
  // per-N medians). Nearness alone is no basin: at 0.05 rho_max and no gap the merged descents
  // stood a median 0.6 mm of path above their basin's objective (p90 16 mm), and that saved
  // more but lost plans (184 / 116 at 106.8). Each bound keeps a recorded case: in a UR5e
  // scenario of Parity.FinalistsLeaveTheBasinsAlreadyFound (x1.0127 of NLopt when merged at
  // 0.05 rho_max, 1 mm) the pre-designed point's descent had stopped on a flat stretch that is
  // no minimum, and the finalist passed it 0.05 rho_max away and 0.84 mm above on its way to a
  // path 1.3 % shorter; a whole-arm UR5e plan (5.6 % longer with no gap) passed its basin 7 mm
  // above it. 0.05 rho_max with a 1 mm gap: 182 / 115 at 108.0; with 0.3 mm: 182 / 115 at 108.8.
  static constexpr double kMerge = 0.03;
  static constexpr double kMergeGap = 1e-3;

  // Whether the descent at rho (feasible, objective `objective`) has reached the basin of a
  // finished descent (see kMerge).
  static bool merges(const PlannerSettings<Scalar>& s, const Workspace& ws, const Vector& rho,
                     Scalar objective) {
    for (int k = 0; k < ws.basins; ++k)  // score[k]: the objective that descent reached
      if (ws.basin[k] && objective >= ws.score[k] && objective <= ws.score[k] + Scalar(kMergeGap) &&
          (rho - ws.starts[k]).cwiseAbs().maxCoeff() < s.rho_max * Scalar(kMerge))
        return true;
    return false;
  }

  // The unfinished start with the lowest probe score that no finished start covers; a finished
  // start (whose point is where its descent ended) covers a probe within `basin` of it (max
  // norm) whose basin_score is no lower than the objective that descent reached. basin < 0:
  // any unfinished start. -1 when there is none. Out of line: inlined, its loops'
  // registers spill into run()'s frame, which lies under every evaluation's (Cortex-M4F plan()
  // stack 2,052 bytes inlined, against the 2 KB target).
  SIDESTEP_NOINLINE static int most_promising(const Vector* rho, const Scalar* score,
                                              const Scalar* basin_score, const bool* finished,
                                              int count, Scalar basin) {
    int pick = -1;
    for (int j = 0; j < count; ++j) {
      if (finished[j] || (pick >= 0 && !(score[j] < score[pick]))) continue;
      bool covered = false;
      for (int k = 0; k < count && !covered && basin >= Scalar(0); ++k)
        covered = finished[k] && !(basin_score[j] < score[k]) &&
                  (rho[j] - rho[k]).cwiseAbs().maxCoeff() < basin;
      if (!covered) pick = j;
    }
    return pick;
  }

  // The first trust region of the probe from the pre-designed point: as small as refine()'s, so
  // that its first steps follow the basin next to the pre-designed path (the one a local solver
  // started there finds) rather than jump into one the aimed and random starts cover anyway; its
  // descent to convergence then goes on from there with the usual region. Measured on the parity
  // suites against a quarter of the box for the probe too: within x1.005 of NLopt on 98.5 % of
  // the whole-arm scenarios (was 95.7 %, one UR5e 7 % longer), 99.2 % of the sphere ones (98.4 %),
  // 98.9 % of the exact-ellipsoid ones (97.7 %); paper_like 134 evaluations (141).
  static Scalar zero_radius(const PlannerSettings<Scalar>& s) { return s.rho_max / Scalar(64); }

  // One descent to convergence from `from` (a previous answer, e.g. after the problem's target
  // was raised) with a small first trust region, then the full-grid check. Not feasible when no
  // point it reaches passes that check.
  // Out of line: inlined into the planner, its start point sat in the planner's frame, under
  // every first descent too.
  SIDESTEP_NOINLINE static const Result& refine(Problem& p, const PlannerSettings<Scalar>& s,
                                                Budget& budget, const Vector& from,
                                                Workspace& ws) {
    Result& best = ws.result;
    best.reset(p.joints());
    best.rho = from;  // (from is the trajectory's: never this result's own rho)
    if (budget.evaluations_left <= 0) {
      best.hit_evaluation_limit = true;
      return best;
    }
    ++budget.starts;
    p.clear_pins();
    Vector rho = from;
    descend(p, s, budget, ws, rho, best, s.max_iterations, true, s.rho_max / Scalar(64));
    finish(p, s, budget, ws, rho, best, /*to_target=*/true);
    return best;
  }

  // Worst-case coarse evaluations of run() on one window: known before plan() runs. Every start
  // is probed; while nothing feasible is known every start may go on to a full descent and its
  // repairs.
  // In long long: the caps are ints a caller may set large, and the products must not overflow.
  static long long worst_case_evaluations(const PlannerSettings<Scalar>& s) {
    const long long probe = 1 + static_cast<long long>(s.probe_iterations) * (kLineSearch + 1);
    return s.max_starts * (probe + worst_case_refine_evaluations(s));
  }
  // ... and of refine(): one descent and its repairs.
  static long long worst_case_refine_evaluations(const PlannerSettings<Scalar>& s) {
    // Each descent: one evaluation, then per iteration the line search plus one correction.
    const long long descent = 1 + static_cast<long long>(s.max_iterations) * (kLineSearch + 1);
    return (1 + s.max_repairs) * (descent + kRestorations);
  }

 private:
  static void consider(const Problem& p, const PlannerSettings<Scalar>& s, const Vector& rho,
                       const WindowCheck<Scalar>& check, Result& best, bool at_target = true) {
    const Scalar objective =
        check.length + s.joint_motion_weight * p.scale().cwiseProduct(rho).squaredNorm();
    if (best.feasible && (best.at_target && !at_target)) return;
    if (best.feasible && best.at_target == at_target && !(objective < best.objective)) return;
    best.feasible = true;
    best.at_target = at_target;
    best.rho = rho;
    best.length = check.length;
    best.objective = objective;
    best.min_clearance = check.min_clearance;
  }

  // Full-grid check of a converged point; a violation the coarse grid missed is pinned as a
  // permanent constraint and the descent repeated, at most max_repairs times. to_target: the
  // check also asks for the problem's own target (the certificate retries' refine()).
  // others_left: another start may still descend (run()), see the repairs below. True when a
  // point it checked passed (and was offered to best).
  static bool finish(Problem& p, const PlannerSettings<Scalar>& s, Budget& budget,
                     Workspace& ws, Vector& rho, Result& best, bool to_target = false,
                     bool others_left = false) {
    const bool feasible_before = best.feasible;
    bool found = false;
    for (int repair = 0;; ++repair) {
      restore(p, s, budget, ws, rho);
      const WindowCheck<Scalar> check = p.verify(rho);
      ++budget.verifications;
      // A certificate retry's target sits above a: a feasible end whose least sample is below
      // it is kept, but a point that meets the target beats it, and its least sample (a dip
      // the coarse grid did not see) is pinned and the descent repeated.
      const bool short_of_target =
          to_target && check.feasible && check.min_clearance < p.target() - violation_slack(p, s);
      if (check.feasible) {
        consider(p, s, rho, check, best, !short_of_target);
        found = true;
      }
      if (check.feasible && !short_of_target) break;
      // While nothing is feasible and another start may still descend, a descent that still
      // misses its own coarse constraints after restore() is not repaired: the next start gets
      // the evaluations. The pin a repair adds (a full-grid sample the coarse grid missed) does
      // not address what the coarse constraints refuse; what a repair adds is one more descent
      // of up to max_iterations from the same point, and in the survey's failures those ended
      // where they began. The last start keeps its repairs: nothing else could use the budget.
      // Measured on the parity survey's five seed sets (about 15,600 plans):
      // - 18 plans that spent the whole cap and failed are ok now, 4 of them where NLopt finds a
      //   path (those failures 6 -> 2);
      // - no ok plan failed;
      // - 31 plans changed length; above x1.005 of NLopt 185 -> 186, above x1.01 116 -> 117;
      // - 1.1 % fewer evaluations in all;
      // - the whole arm: 4 of its failures (NLopt fails them too) are ok now, none the other way.
      // Certificate retries (to_target) keep their repairs: their descent from an answer can end
      // a hair short of the raised target and reach it in a repair (a whole-arm plan failed its
      // certificate without them).
      if (!to_target && others_left && !feasible_before && ws.e.violation() > violation_slack(p, s))
        break;
      if (repair >= s.max_repairs || !p.pin(check.worst_sample, check.worst_obstacle, check.worst_body)) break;
      descend(p, s, budget, ws, rho, best, s.max_iterations);
    }
    if (best.feasible && !feasible_before) ++budget.feasible_starts;
    return found;
  }

  // A descent can end short of its constraints (its iteration cap, or a line search that only
  // crawled along a curved constraint): then the nearest point in the metric that meets them,
  // linearised, is taken, at most kRestorations times while the violation falls. Without it the
  // full-grid check refuses the end and the repairs descend again from there, 40 iterations each
  // (a Panda plan spent 525 evaluations so and returned a feasible start 1.46 times as long as
  // NLopt's answer; docs/design.md, "Anytime feasibility").
  static constexpr int kRestorations = 2;
  static void restore(const Problem& p, const PlannerSettings<Scalar>& s, Budget& budget,
                      Workspace& ws, Vector& rho) {
    Evaluation& e = ws.e;
    for (int r = 0; r < kRestorations && e.violation() > violation_slack(p, s); ++r) {
      const int n = p.joints();
      ws.lo = p.lower() - rho;
      ws.hi = p.upper() - rho;
      ws.sk.setZero(n);  // no objective: the least step in the metric
      for (int i = 0; i < e.constraints; ++i) ws.b[i] = -e.value[i];
      // Spent first: when the budget is gone, e may not be rho's (the descent evaluated nothing).
      if (!spend(budget)) return;
      if (Qp::solve(ws.H, ws.sk, ws.lo, ws.hi, e.constraint_gradient, ws.b, e.constraints, ws.d,
                    ws.mu_correction, ws.qp) == Qp::Outcome::not_positive_definite)
        return;
      ws.candidate = rho + ws.d;
      p.clamp_in_place(ws.candidate);
      p.evaluate(ws.candidate, ws.trial);
      if (!(ws.trial.violation() < e.violation())) return;
      rho = ws.candidate;
      e = ws.trial;
    }
  }

  // A violation of the internal target below a tenth of its margin above a is still safe.
  static Scalar violation_slack(const Problem& p, const PlannerSettings<Scalar>& s) {
    return Scalar(0.1) * (p.target() - s.clearance);
  }

  struct Descent {
    Scalar objective = Scalar(0);
    Scalar violation = Scalar(0);
    bool converged = false;
  };

  static Scalar merit(const Evaluation& e, Scalar nu) { return e.objective + nu * e.violation(); }

  // SQP descent from rho (updated in place). The metric starts as the Gauss-Newton curvature of
  // the path length and is then refined by damped BFGS updates of the Lagrangian's Hessian
  // (Powell's damping keeps it positive definite), which brings in the curvature of the
  // clearance constraints that bends the path around the obstacle. Each iteration: the QP step
  // (step_qp), a line search on the merit with one second-order correction (line_search), the
  // metric update (update_metric) and the trust region's (next_radius). Stops on the step
  // tolerance, the iteration cap or the evaluation budget.
  static Descent descend(const Problem& p, const PlannerSettings<Scalar>& s, Budget& budget,
                         Workspace& ws, Vector& rho, Result& best, int max_iterations,
                         bool start_is_candidate = false, Scalar initial_radius = Scalar(-1)) {
    const int n = p.joints();
    Evaluation& e = ws.e;
    p.clamp_in_place(rho);
    ws.merged = false;
    Descent out;
    ws.multiplier = std::numeric_limits<Scalar>::infinity();
    if (!spend(budget)) return out;
    p.evaluate(rho, e, &ws.H);  // the first metric: the Gauss-Newton curvature
    // (Judged by the full-grid dips also where the probe models them on its coarse samples, so
    // that the same starts are answers as without that.)
    if (start_is_candidate &&
        (p.coarse_dips() ? p.full_grid_violation(rho) : e.violation()) <= Scalar(0)) {
      // A start that is already feasible is an answer itself: the result is never longer.
      const WindowCheck<Scalar> check = p.verify(rho);
      ++budget.verifications;
      if (check.feasible) consider(p, s, rho, check, best);
    }
    // The regularisation bounds the metric's condition: at 1e-6 of the mean curvature in
    // double; in float at 1e3 epsilons (1.2e-4), because the QP inverts the metric and a float
    // inverse of a matrix conditioned 1e6 is wrong in its leading digit (a float plan then took
    // solvable QPs for infeasible and stalled with its clearance violated).
    const Scalar reg_ratio = std::max(Scalar(1e-6), Scalar(1e3) * std::numeric_limits<Scalar>::epsilon());
    const Scalar reg = reg_ratio * (ws.H.trace() / Scalar(n)) + Scalar(1e-12);
    ws.H.diagonal().array() += reg;
    ws.H0 = ws.H;  // the metric to fall back to if BFGS updates ever break definiteness
    Scalar nu = Scalar(10);
    // Trust region on the step, rho units: a quarter of the box for a fresh start; a caller
    // that starts next to an answer asks for less, so the first step cannot leave its basin.
    Scalar radius = initial_radius > Scalar(0) ? initial_radius : s.rho_max / Scalar(4);
    int flat = 0;
    int widened = 0;
    const Scalar slack = violation_slack(p, s);
    const Scalar noise = Scalar(16) * std::numeric_limits<Scalar>::epsilon() * p.coarse_base_length();
    for (int it = 0; it < max_iterations; ++it) {
      ++budget.iterations;
      if (!step_qp(p, ws, rho, radius)) return done(e, false);
      Scalar mu_max = Scalar(0);
      for (int i = 0; i < e.constraints; ++i) mu_max = std::max(mu_max, ws.mu[i]);
      ws.multiplier = ws.infeasible_qp ? std::numeric_limits<Scalar>::infinity() : mu_max;
      if (Scalar(2) * mu_max > nu) nu = Scalar(2) * mu_max;
      const Scalar step = ws.d.cwiseAbs().maxCoeff();
      if (step <= s.step_tolerance && e.violation() <= slack) return done(e, true);
      const Scalar slope = e.gradient.dot(ws.d) - nu * e.violation();
      // Converged when, at a feasible point, the step's first-order gain is below the rounding
      // noise of the coarse path length (or the step is no descent at all): the line search
      // could only compare noise. In float that noise is about 1e-6 m on a 0.6 m path, and
      // such steps backtracked six times each (float paper_like: 193 evaluations, 152 with this
      // test alone); in double it is 1e-14 m and the test hardly ever fires.
      if (e.violation() <= Scalar(0) && -slope < noise) return done(e, true);
      const Scalar m0 = merit(e, nu);
      Scalar alpha = Scalar(1);
      const Search searched = line_search(p, budget, ws, rho, nu, m0, slope, alpha);
      if (searched == Search::out_of_budget) {
        best.hit_evaluation_limit = true;
        return done(e, false);
      }
      if (searched == Search::refused) {
        // A refused step from a QP whose linearised clearance could not be met inside the
        // region says the region is too small, not that the model is untrusted: shrinking it
        // only makes the next QP more infeasible, and the descent stalled where it stood
        // (certificate retries, whose first region is small, then failed with their raised
        // target unmet). Widen it instead, at most twice a descent, where it held the step
        // back: the step reached it, and it is narrower than the box (joint and rate limits
        // can make the box itself the narrower one). A QP infeasible with its step well inside
        // the region is infeasible in any region (rate_limits_active: 89 -> 110 evaluations
        // when those were widened too).
        if (ws.infeasible_qp && widened < kWidenings && step >= Scalar(0.99) * radius &&
            radius < box_reach(p, rho)) {
          ++widened;
          radius = std::min(Scalar(8) * radius, s.rho_max);
          continue;
        }
        radius = step * Scalar(0.25);
        if (radius <= s.step_tolerance) return done(e, true);
        continue;
      }
      update_metric(p, ws, rho);
      rho = ws.candidate;
      const Scalar decrease = m0 - merit(ws.trial, nu);
      e = ws.trial;
      // Converged when a feasible iterate stops paying: the objective moves by less than the
      // tolerance (metres of path) twice running.
      if (e.violation() <= slack && decrease < s.objective_tolerance) {
        if (++flat >= 2) return done(e, true);
      } else {
        flat = 0;
      }
      radius = next_radius(radius, alpha, step, s.rho_max);
      if (alpha * step <= s.step_tolerance && e.violation() <= slack) return done(e, true);
      if (ws.basins > 0 && e.violation() <= slack && merges(s, ws, rho, e.objective)) {
        ws.merged = true;
        return done(e, false);
      }
    }
    if (max_iterations >= s.max_iterations) best.hit_iteration_limit = true;
    return done(e, false);
  }

  // The QP step ws.d from rho in the metric ws.H, inside the box and the trust region, with the
  // constraints of ws.e linearised (multipliers in ws.mu). infeasible / step_limit still give a
  // box-feasible d that reduces the violation: the merit line search decides whether it helps.
  // An indefinite metric gives no step at all: restart from the initial one, and false if even
  // that fails. Out of line: the QP's arguments sat in descend()'s frame, under every
  // evaluation (Cortex-M7: 312 -> 288 bytes).
  SIDESTEP_NOINLINE static bool step_qp(const Problem& p, Workspace& ws, const Vector& rho,
                                        Scalar radius) {
    const int n = p.joints();
    const Evaluation& e = ws.e;
    ws.lo = (p.lower() - rho).cwiseMax(Vector::Constant(n, -radius));
    ws.hi = (p.upper() - rho).cwiseMin(Vector::Constant(n, radius));
    for (int i = 0; i < e.constraints; ++i) ws.b[i] = -e.value[i];
    typename Qp::Outcome outcome = Qp::solve(ws.H, e.gradient, ws.lo, ws.hi, e.constraint_gradient,
                                            ws.b, e.constraints, ws.d, ws.mu, ws.qp);
    if (outcome == Qp::Outcome::not_positive_definite) {
      ws.H = ws.H0;
      outcome = Qp::solve(ws.H, e.gradient, ws.lo, ws.hi, e.constraint_gradient, ws.b,
                          e.constraints, ws.d, ws.mu, ws.qp);
    }
    ws.infeasible_qp = outcome == Qp::Outcome::infeasible;
    return outcome != Qp::Outcome::not_positive_definite;
  }

  enum class Search : std::uint8_t { accepted, refused, out_of_budget };

  // Backtracking along ws.d from rho: accepted leaves the new point in ws.candidate and its
  // evaluation in ws.trial, alpha the fraction of the step taken.
  SIDESTEP_ALWAYS_INLINE static Search line_search(const Problem& p, Budget& budget,
                                                   Workspace& ws, const Vector& rho, Scalar nu,
                                                   Scalar m0, Scalar slope, Scalar& alpha) {
    for (int ls = 0; ls < kLineSearch; ++ls) {
      if (!spend(budget)) return Search::out_of_budget;
      ws.candidate = rho + alpha * ws.d;
      p.clamp_in_place(ws.candidate);
      p.evaluate(ws.candidate, ws.trial);
      if (acceptable(p, ws.e, ws.trial, nu, m0, alpha, slope)) return Search::accepted;
      // The correction only mends the constraints' curvature: a full step refused although the
      // violation did not grow was refused for its objective, and the corrected step (the same
      // QP against constraints met as well as before) fares no better. Measured on the parity
      // survey (seeds 2026, 7, 11; 5,367 plans with both ok): the same plans above x1.005 and
      // x1.01 of NLopt (111, 66), 6 -> 4 that NLopt solves and the plan not, 2.6 % fewer
      // evaluations.
      if (ls == 0 && ws.e.constraints > 0 && ws.correct &&
          ws.trial.violation() > ws.e.violation()) {
        const Search corrected = second_order_correction(p, budget, ws, rho, nu, m0, slope);
        if (corrected != Search::refused) return corrected;
      }
      alpha *= Scalar(0.5);
    }
    return Search::refused;
  }

  // Against the Maratos effect: the full step was refused because the curved clearance moved
  // away from its linearisation. Re-solve with each constraint's value at the trial point, i.e.
  // c(x + d) + grad c . (d' - d) >= 0, and try the corrected step once.
  SIDESTEP_ALWAYS_INLINE static Search second_order_correction(const Problem& p, Budget& budget,
                                                               Workspace& ws, const Vector& rho,
                                                               Scalar nu, Scalar m0,
                                                               Scalar slope) {
    const Evaluation& e = ws.e;
    for (int i = 0; i < e.constraints; ++i)
      ws.b[i] = -constraint_at(p, e, i, ws.trial, ws.candidate, nullptr) +
                e.constraint_gradient[i].dot(ws.d);
    if (Qp::solve(ws.H, e.gradient, ws.lo, ws.hi, e.constraint_gradient, ws.b, e.constraints,
                  ws.correction, ws.mu_correction, ws.qp) == Qp::Outcome::not_positive_definite)
      return Search::refused;
    if (!spend(budget)) return Search::out_of_budget;
    ws.corrected = rho + ws.correction;
    p.clamp_in_place(ws.corrected);
    p.evaluate(ws.corrected, ws.trial);
    if (!acceptable(p, e, ws.trial, nu, m0, Scalar(1), slope)) return Search::refused;
    ws.candidate = ws.corrected;
    return Search::accepted;
  }

  // Damped BFGS on the step from rho to ws.candidate, with the Lagrangian's gradient change
  // under the old constraints' multipliers. Out of line: the dips it may evaluate then sit
  // beside descend()'s evaluations, not under its frame.
  SIDESTEP_NOINLINE static void update_metric(const Problem& p, Workspace& ws,
                                              const Vector& rho) {
    const Evaluation& e = ws.e;
    ws.sk = ws.candidate - rho;
    ws.yk = ws.trial.gradient - e.gradient;
    for (int i = 0; i < e.constraints; ++i)
      if (ws.mu[i] > Scalar(0)) {
        constraint_at(p, e, i, ws.trial, ws.candidate, &ws.gradient_at);
        ws.yk -= ws.mu[i] * (ws.gradient_at - e.constraint_gradient[i]);
      }
    bfgs_update(ws.H, ws.sk, ws.yk);
  }

  // How far the box reaches from rho along its widest side: a trust region at least this wide
  // does not narrow the step.
  static Scalar box_reach(const Problem& p, const Vector& rho) {
    return (p.upper() - rho).cwiseMax(rho - p.lower()).maxCoeff();
  }

  // A shortened step says the model is trusted only that far; a full step at the boundary says
  // it may be trusted further; never beyond the box.
  static Scalar next_radius(Scalar radius, Scalar alpha, Scalar step, Scalar rho_max) {
    if (alpha < Scalar(1)) {
      radius = alpha * step;
    } else if (step >= radius * Scalar(0.99)) {
      radius *= Scalar(2);
    }
    return radius > rho_max ? rho_max : radius;
  }

  // e's constraint i at the trial point (value, and gradient when asked): the trial evaluation
  // usually holds the same dip (same sample and obstacle) already; otherwise it is computed.
  static Scalar constraint_at(const Problem& p, const Evaluation& e, int i,
                              const Evaluation& trial, const Vector& at, Vector* gradient) {
    for (int j = 0; j < trial.constraints; ++j)
      if (trial.site[j] == e.site[i]) {
        if (gradient) *gradient = trial.constraint_gradient[j];
        return trial.value[j];
      }
    return p.dip(e.site[i].sample, e.site[i].obstacle, e.site[i].body, at, gradient);
  }

  static Descent done(const Evaluation& e, bool converged) {
    Descent d;
    d.objective = e.objective;
    d.violation = e.violation();
    d.converged = converged;
    return d;
  }

  // Armijo on the l1 merit, or a filter-style acceptance that lets the iterate slide along the
  // curved clearance boundary: objective down while the violation stays tiny.
  static bool acceptable(const Problem& p, const Evaluation& e, const Evaluation& trial, Scalar nu,
                         Scalar m0, Scalar alpha, Scalar slope) {
    const Scalar small = Scalar(1e-6) * p.target();
    if (trial.objective < e.objective && trial.violation() <= std::max(small, e.violation()))
      return true;
    return merit(trial, nu) <= m0 + Scalar(1e-4) * alpha * std::min(slope, Scalar(0));
  }

  // Damped BFGS (Powell): y is blended towards H s so that s^T y >= 0.2 s^T H s. Out of line:
  // its vectors would otherwise sit in update_metric()'s frame, over the dips it evaluates.
  template <typename Matrix>
  SIDESTEP_NOINLINE static void bfgs_update(Matrix& H, const Vector& sk, Vector yk) {
    const Vector Hs = H * sk;
    const Scalar sHs = sk.dot(Hs);
    if (!(sHs > Scalar(0))) return;
    const Scalar sy = sk.dot(yk);
    if (sy < Scalar(0.2) * sHs) {
      const Scalar theta = Scalar(0.8) * sHs / (sHs - sy);
      yk = theta * yk + (Scalar(1) - theta) * Hs;
    }
    const Scalar sy2 = sk.dot(yk);
    if (!(sy2 > Scalar(0))) return;
    H.noalias() += yk * yk.transpose() / sy2 - Hs * Hs.transpose() / sHs;
  }

  static bool spend(Budget& budget) {
    if (budget.evaluations_left <= budget.floor) return false;
    --budget.evaluations_left;
    ++budget.evaluations;
    return true;
  }

  // The aimed starts of starting_points(): for each direction, the rho that moves the body's
  // closest point x (d x / d rho = G) out of every obstacle's shell along it; at most `max`.
  // Its normal matrix and factor are the descent's metric and the QP's factor in ws, which no
  // descent holds yet (in this frame they were 800 bytes on the Cortex-M7). Out of line: its
  // directions would otherwise sit in the frame that calls body_at().
  SIDESTEP_NOINLINE static int aimed_starts(const Problem& p,
                                            const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                                            int body, const Vec3<Scalar>& x,
                                            const PositionJacobian<Scalar, MaxJoints>& G,
                                            const Vec3<Scalar>& tangent, const Vec3<Scalar>& normal,
                                            int max, Workspace& ws, Vector* starts) {
    const int n = p.joints();
    const Vec3<Scalar> binormal = tangent.cross(normal);
    const Scalar h = Scalar(0.7071067811865476);
    const Vec3<Scalar> dirs[6] = {normal, binormal, -binormal, h * (normal + binormal),
                                  h * (normal - binormal), -normal};
    // rho = argmin |G rho - delta|^2 + mu |rho|^2, mu small against G's scale.
    typename Workspace::Matrix& N = ws.H;
    N.noalias() = G.transpose() * G;
    const Scalar mu = Scalar(1e-3) * (N.trace() / Scalar(n)) + Scalar(1e-12);
    N.diagonal().array() += mu;
    Cholesky<Scalar, MaxJoints>& llt = ws.qp.chol;
    // N = G^T G + mu I is positive definite unless G is not finite; then no start is aimed.
    if (!llt.factor(N)) return 0;
    int count = 0;
    for (int i = 0; i < 6 && count < max; ++i) {
      // Move along the direction until clear of every obstacle's shell (the union of shells
      // matters when obstacles sit close together).
      Scalar reach = Scalar(0);
      for (int m = 0; m < obstacles.size(); ++m) {
        const Vec3<Scalar> rel = x - obstacles[m].center;
        const Scalar R = obstacles[m].bounding_radius() + p.target() + p.bodies().radius(body);
        const Scalar bq = rel.dot(dirs[i]), cq = rel.squaredNorm() - R * R;
        const Scalar disc = bq * bq - cq;
        if (disc > Scalar(0)) reach = std::max(reach, -bq + std::sqrt(disc));
      }
      const Vec3<Scalar> delta = reach * dirs[i];
      const Vector rho = llt.solve(G.transpose() * delta);
      starts[count++] = p.clamp(rho);
    }
    return count;
  }

  // Starting points aimed to pass the obstacle on different sides: at the hazard's least-clearance
  // sample, the closest body's closest point (the tip, or a point on a link capsule's axis) is
  // asked to move in a direction e perpendicular to its path until it is clear of every
  // obstacle's clearance shell, and rho is the regularised least-squares answer to that
  // linearised request. Then the pre-designed point, then seeded random points.
  // Out of line: GCC inlined it into run() once run() grew, and its locals then sat under every
  // evaluation (Cortex-M4F plan() stack 2,036 -> 2,268 bytes).
  SIDESTEP_NOINLINE static int starting_points(const Problem& p, const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                             int hazard_sample, const PlannerSettings<Scalar>& s,
                             Workspace& ws, Vector* starts, int& zero_start) {
    const int n = p.joints();
    // configure() refuses max_starts outside [1, kMaxStarts]; the clamp only keeps the arrays safe.
    const int max = s.max_starts < 1 ? 1 : (s.max_starts < kMaxStarts ? s.max_starts : kMaxStarts);
    const Vector zero = Vector::Zero(n);
    int k = hazard_sample;
    if (k < p.first_sample()) k = p.first_sample();
    if (k > p.last_sample()) k = p.last_sample();
    Vec3<Scalar> x, xn;
    PositionJacobian<Scalar, MaxJoints> G(3, n);
    zero_start = 0;
    // The closest (body, obstacle) pair at the hazard sample.
    int body = 0, closest_obstacle = -1;
    Scalar least = std::numeric_limits<Scalar>::infinity();
    for (int b = 0; b < p.bodies().count(); ++b)
      for (int m = 0; m < obstacles.size(); ++m) {
        const Scalar d = p.body_at(k, m, b, zero, nullptr);
        if (d < least) {
          least = d;
          body = b;
          closest_obstacle = m;
        }
      }
    if (closest_obstacle < 0) {
      starts[0] = zero;
      return 1;
    }
    // The closest point x with d x / d rho, and the body's closest point one sample on: the
    // direction it travels.
    p.body_at(k, closest_obstacle, body, zero, nullptr, &x, &G);
    p.body_at(k + 1 <= p.last_sample() ? k + 1 : k - 1, closest_obstacle, body, zero, nullptr, &xn);
    Vec3<Scalar> tangent = xn - x;
    if (tangent.norm() > Scalar(0)) tangent.normalize();
    // The outward normal at x: the distance's gradient with respect to the point.
    const ClearanceValue<Scalar> c = obstacles.distance_gradient(closest_obstacle, x);
    Vec3<Scalar> normal = c.gradient - tangent * tangent.dot(c.gradient);
    if (!(normal.norm() > Scalar(1e-6))) normal = tangent.unitOrthogonal();
    normal.normalize();
    int count = aimed_starts(p, obstacles, body, x, G, tangent, normal, max - 1, ws, starts);
    zero_start = count;
    starts[count++] = zero;  // the pre-designed path itself: the SQP pushes it out
    // The rest: seeded pseudo-random points in the inner half of the box. Aimed starts cover the
    // obvious sides; with obstacles close together the best basin is often none of those.
    std::uint32_t state = 12345u;  // fixed seed: plan() is deterministic
    while (count < max) {
      Vector r(n);
      for (int j = 0; j < n; ++j) {
        state = state * 1664525u + 1013904223u;
        const Scalar u = Scalar(state >> 8) / Scalar(1u << 24);
        r[j] = Scalar(0.5) * (p.lower()[j] + u * (p.upper()[j] - p.lower()[j]));
      }
      starts[count++] = r;
    }
    return count;
  }
};

}  // namespace sidestep
