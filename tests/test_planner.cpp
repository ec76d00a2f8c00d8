// The planner (docs/algorithm.md 6-9): analytic gradients of the window problem against finite
// differences, the QP against random feasible points, window placement by hand, the paper-like
// scenario against its independent reference figures, and seeded random scenarios whose every
// "ok" must be feasible at every sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "paper_like_fixture.hpp"
#include "test_support.hpp"

namespace sidestep::test {
namespace {

using PlannerD = Planner<double>;
using ProblemD = PlannerD::Problem;

using fixture::PaperLike;

PlannerD make_paper_planner() {
  PlannerD p;
  EXPECT_EQ(configure_paper_like(p), Status::ok);
  return p;
}

// evaluate() at rho + h and rho - h along joint j: the central differences' two points.
struct Shifted {
  ProblemD::Evaluation plus, minus;
};
Shifted evaluate_shifted(const ProblemD& p, const Vec& rho, int j, double h) {
  Vec rp = rho, rm = rho;
  rp[j] += h;
  rm[j] -= h;
  Shifted out;
  p.evaluate(rp, out.plus);
  p.evaluate(rm, out.minus);
  return out;
}

TEST(WindowProblem, GradientsMatchFiniteDifferences) {
  const PaperLike s;
  PlannerD planner = make_paper_planner();
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::ok);
  Rng rng(61);
  for (int coarse : {0, 40}) {
    ProblemD p;
    planner.window_problem(0, p, coarse);
    for (int trial = 0; trial < 5; ++trial) {
      const Vec rho = rng.vector(6, -0.6, 0.6);
      ProblemD::Evaluation e;
      ProblemD::Evaluation::Matrix curvature;
      p.evaluate(rho, e, &curvature);
      for (int j = 0; j < 6; ++j) {
        const double h = 1e-6;
        Vec rp = rho, rm = rho;
        rp[j] += h;
        rm[j] -= h;
        const Shifted d = evaluate_shifted(p, rho, j, h);
        EXPECT_NEAR(e.gradient[j], (d.plus.objective - d.minus.objective) / (2 * h), 1e-6) << "coarse " << coarse << " j " << j;
        // Each constraint is the smooth dip (parabolic vertex of one obstacle's distance over
        // three samples): its gradient against differences of the dip value itself, and the
        // dip against the plain distance at its samples (the vertex is never above them).
        for (int i = 0; i < e.constraints; ++i) {
          const int k = e.site[i].sample, m = e.site[i].obstacle, b = e.site[i].body;
          const double fd = (p.dip(k, m, b, rp, nullptr) - p.dip(k, m, b, rm, nullptr)) / (2 * h);
          EXPECT_NEAR(e.constraint_gradient[i][j], fd, 1e-6) << "constraint " << i;
          EXPECT_NEAR(p.dip_gradient(k, m, b, rho)[j], e.constraint_gradient[i][j], 1e-12);
          for (int kk = std::max(k - 1, p.first_sample()); kk <= std::min(k + 1, p.last_sample()); ++kk) {
            Vec3<double> x;
            p.tip_at(kk, rho, x, nullptr);
            EXPECT_LE(e.value[i], planner.obstacles().distance_to(m, x) - p.target() + 1e-12);
          }
        }
      }
      // The curvature estimate is symmetric positive semi-definite.
      EXPECT_LT((curvature - curvature.transpose()).norm(), 1e-9 * (1 + curvature.norm()));
      const Eigen::SelfAdjointEigenSolver<ProblemD::Evaluation::Matrix> eig(curvature);
      EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-9 * (1 + curvature.norm()));
    }
  }
}

// The probes' dips on the coarse samples themselves (WindowProblem::set_coarse_dips): each row's
// gradient against differences of that row's value, the row never above the tip's distance at
// its own sample, and full_grid_violation() the violation evaluate() finds without coarse dips,
// to the bit. paper_like's sphere, then a second sphere on the path, so that dips of two
// obstacles sit in one window; then exact ellipsoids, one far from the path (its coarse figure
// a bound: the pre-fix rows took it for the dip's value and failed here).
TEST(WindowProblem, CoarseDipsMatchFiniteDifferencesAndTheFullGridViolation) {
  const PaperLike s;
  PlannerD planner = make_paper_planner();
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::ok);
  Rng rng(71);
  int rows = 0, violated = 0;
  const auto& w = planner.trajectory().window(0);
  const auto tip_at_fraction = [&](double f) {
    return tip_position(planner.robot(), planner.trajectory().position(w.start + f * w.duration));
  };
  for (int stage = 1; stage <= 3; ++stage) {
    if (stage == 2) {
      ASSERT_EQ(planner.obstacles().add(Obstacle<double>::sphere(tip_at_fraction(0.3) + Vec3<double>(0, 0, 0.05), 0.03)), Status::ok);
    }
    if (stage == 3) {
      // Exact ellipsoids beside paper_like's sphere: one next to the path, and one far enough
      // from it that the coarse pass takes its bounding sphere's bound for its distance (the
      // rows must still hold the distances their gradients are of). Without the second sphere,
      // so that the far one's dip is among the rows kept.
      ASSERT_EQ(planner.obstacles().truncate(1), Status::ok);
      ASSERT_EQ(planner.obstacles().add(Obstacle<double>::ellipsoid(tip_at_fraction(0.7) + Vec3<double>(0, 0.04, 0.06),
                                                                    Vec3<double>(0.05, 0.02, 0.03), Vec3<double>(0.3, 0.2, 0.1))),
                Status::ok);
      ASSERT_EQ(planner.obstacles().add(Obstacle<double>::ellipsoid(tip_at_fraction(0.5) + Vec3<double>(0, 0, 0.45),
                                                                    Vec3<double>(0.04, 0.02, 0.03), Vec3<double>(0.1, -0.2, 0.4))),
                Status::ok);
      ASSERT_EQ(planner.obstacles().set_model(EllipsoidModel::exact), Status::ok);
    }
    const int obstacles = planner.obstacles().size();
    for (int coarse : {24, 40}) {
      ProblemD p;
      planner.window_problem(0, p, coarse);
      for (int trial = 0; trial < 8; ++trial) {
        const Vec rho = p.clamp(rng.vector(6, -0.6, 0.6));
        // From trial 4 on, pins: one inside the window, one at its first sample (pins are
        // walked and deduplicated against the candidates' sites as well).
        if (trial == 4) {
          ASSERT_TRUE(p.pin((p.first_sample() + p.last_sample()) / 2, 0, 0));
          ASSERT_TRUE(p.pin(p.first_sample(), obstacles - 1, 0));
        }
        p.set_coarse_dips(false);
        ProblemD::Evaluation full;
        p.evaluate(rho, full);
        p.set_coarse_dips(true);
        ASSERT_TRUE(p.coarse_dips());
        ProblemD::Evaluation e;
        p.evaluate(rho, e);
        EXPECT_EQ(p.full_grid_violation(rho), full.violation()) << "trial " << trial;
        violated += full.violation() > 0;
        // The coarse rows (from trial 4 on, the last two rows are the pins': the full-grid model).
        const int coarse_rows = trial >= 4 ? e.constraints - 2 : e.constraints;
        for (int i = 0; i < coarse_rows; ++i, ++rows) {
          const int k = e.site[i].sample, m = e.site[i].obstacle;
          Vec3<double> x;
          p.tip_at(k, rho, x, nullptr);
          EXPECT_LE(e.value[i], planner.obstacles().distance_to(m, x) - p.target() + 1e-12);
        }
        for (int j = 0; j < 6; ++j) {
          const double h = 1e-6;
          const Shifted d = evaluate_shifted(p, rho, j, h);
          for (int i = 0; i < coarse_rows; ++i) {
            const auto row = [&](const ProblemD::Evaluation& f) {
              for (int r = 0; r < f.constraints; ++r)
                if (f.site[r] == e.site[i]) return f.value[r];
              return std::numeric_limits<double>::quiet_NaN();
            };
            const double fd = (row(d.plus) - row(d.minus)) / (2 * h);
            ASSERT_TRUE(std::isfinite(fd)) << "the dip left its coarse sample at rho +- h";
            EXPECT_NEAR(e.constraint_gradient[i][j], fd, 1e-6) << "row " << i << " j " << j;
          }
        }
      }
    }
  }
  EXPECT_GE(rows, 32);     // the rows checked
  EXPECT_GE(violated, 4);  // and points where the verdicts have something to agree on
}

// The window problem moves one window's amplitudes on top of the trajectory's own terms: its tip
// points are the trajectory's, bit for bit, at any rho (both amplitude conventions), and its
// A failed check that names no obstacle (it failed on the box: worst_obstacle -1, worst_sample
// -1) must not become a constraint: found by fuzz_planner under UBSan, an evaluation then read
// obstacle -1.
TEST(WindowProblem, PinRefusesSitesThatNameNoSampleObstacleOrBody) {
  const PaperLike s;
  PlannerD planner = make_paper_planner();
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::ok);
  ProblemD p;
  planner.window_problem(0, p, 40);
  const int k = p.first_sample();
  EXPECT_FALSE(p.pin(-1, -1, 0));
  EXPECT_FALSE(p.pin(k, -1, 0));
  EXPECT_FALSE(p.pin(k, planner.obstacles().size(), 0));
  EXPECT_FALSE(p.pin(p.first_sample() - 1, 0, 0));
  EXPECT_FALSE(p.pin(p.last_sample() + 1, 0, 0));
  EXPECT_FALSE(p.pin(k, 0, -1));
  EXPECT_FALSE(p.pin(k, 0, p.bodies().count()));
  ASSERT_TRUE(p.pin(k, 0, 0));  // a real site is still taken
  ProblemD::Evaluation e;
  p.evaluate(PlannerD::Vector::Zero(p.joints()), e);
  ASSERT_GE(e.constraints, 1);
  for (int i = 0; i < e.constraints; ++i) EXPECT_TRUE(std::isfinite(e.value[i]));
}

// full-grid check measures the same least clearance as a scan of that trajectory.
TEST(WindowProblem, TipPointsAreTheTrajectorysBitForBit) {
  const PaperLike s;
  for (Amplitude mode : {Amplitude::relative, Amplitude::absolute}) {
    PlannerSettings<double> settings;
    settings.amplitude = mode;
    PlannerD planner;
    ASSERT_EQ(plan_paper_like(planner, settings), Status::ok);
    ASSERT_GE(planner.trajectory().window_count(), 1);
    ProblemD p;
    planner.window_problem(0, p);
    const SampleGrid<double> grid{settings.samples, s.duration};
    Rng rng(67);
    for (int trial = 0; trial < 4; ++trial) {
      const Vec rho = p.clamp(rng.vector(6, -0.3, 0.3));
      TrajD traj = planner.trajectory();
      traj.set_rho(0, rho);
      double least = std::numeric_limits<double>::infinity();
      for (int k = p.first_sample(); k <= p.last_sample(); ++k) {
        Vec3<double> x;
        p.tip_at(k, rho, x, nullptr);
        const Vec3<double> expected = tip_position(planner.robot(), traj.position(grid.time(k)));
        ASSERT_EQ(x, expected) << to_string(mode) << " sample " << k;
        least = std::min(least, planner.obstacles().clearance(x));
      }
      EXPECT_EQ(p.verify(rho).min_clearance, least);
    }
  }
}

// A planar-ish check of placement: a straight pre-designed sweep past one sphere.
TEST(WindowPlacement, CentredOnEntryMergedAndEndPoints) {
  const PaperLike s;
  PlannerD planner = make_paper_planner();
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::ok);
  const auto& P = planner.placement();
  // Reference block of paper_like.json: one window, start 4.926 s, 5.148 s long.
  ASSERT_EQ(P.count, 1);
  EXPECT_NEAR(P.window[0].start, 4.926, 1e-9);
  EXPECT_NEAR(P.window[0].duration, 5.148, 1e-9);
  EXPECT_NEAR(P.min_clearance, 0.025395, 1e-6);

  // on_entry: starts at the hazard's first sample and lasts T_w.
  PlannerSettings<double> st;
  st.window_policy = WindowPolicy::on_entry;
  PlannerD entry;
  EXPECT_EQ(entry.configure(melfa_rv1a<double, J>(), st), Status::ok);
  EXPECT_EQ(entry.obstacles().add(Obstacle<double>::sphere(s.centre, s.radius)), Status::ok);
  // Only the placement is checked here (the paper's 4 s window does not solve paper_like).
  (void)entry.plan(s.start, s.goal, s.duration);
  ASSERT_EQ(entry.placement().count, 1);
  EXPECT_NEAR(entry.placement().window[0].duration, 4.0, 1e-12);
  // Centred duration is 1.2 (t_e - t_s) = 5.148, so t_s = t_c - ...; on_entry starts at t_s < t_c.
  EXPECT_LT(entry.placement().window[0].start, P.window[0].start + P.window[0].duration / 2);

  // A second sphere next to the first: overlapping windows merge into one that covers both.
  PlannerD two = make_paper_planner();
  Trajectory<double, J, W> pre;
  EXPECT_EQ(pre.configure(s.start, s.goal, s.duration), Status::ok);
  const Vec3<double> x9 = tip_position(two.robot(), pre.position(12.0));
  EXPECT_EQ(two.obstacles().add(Obstacle<double>::sphere(x9 + Vec3<double>(0, 0, 0.06), 0.01)), Status::ok);
  (void)two.plan(s.start, s.goal, s.duration);  // the placement is what is checked
  ASSERT_EQ(two.placement().hazards, 2);
  ASSERT_EQ(two.placement().count, 1);
  EXPECT_LE(two.placement().window[0].start, P.window[0].start + 1e-12);
  EXPECT_GT(two.placement().window[0].start + two.placement().window[0].duration, 12.0);

  // An obstacle at the start tip: no window can help.
  PlannerD blocked = make_paper_planner();
  EXPECT_EQ(blocked.obstacles().add(Obstacle<double>::sphere(tip_position(blocked.robot(), s.start), 0.02)), Status::ok);
  EXPECT_EQ(blocked.plan(s.start, s.goal, s.duration), Status::start_in_collision);
}

TEST(Planner, PaperLikeReproducesItsReferenceFigures) {
  const PaperLike s;
  PlannerD planner = make_paper_planner();
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::ok);
  const auto& st = planner.statistics();
  EXPECT_NEAR(st.predesigned_length, 0.532605, 1e-6);
  EXPECT_LE(st.optimised_length, 0.581477 * 1.01);  // reference.optimised, within 1 % or shorter
  EXPECT_GE(st.min_clearance, 0.1);
  EXPECT_TRUE(planner.feasible());
  EXPECT_LE(st.evaluations, planner.worst_case_evaluations());
  // The baseline is a feasible point of the same problem; the optimiser must not do worse.
  ProblemD p;
  planner.window_problem(0, p);
  const auto base = uniform_baseline(p, 2.0);
  ASSERT_TRUE(base.feasible);
  const double optimised = st.optimised_length;
  PlannerD copy = planner;
  copy.set_window_rho(0, base.rho);
  double base_len = 0, base_c = 0;
  copy.measure(base_len, base_c);
  EXPECT_GE(base_c, 0.1);
  EXPECT_LE(base_len, 1.052005 * 1.01);  // reference.uniform
  EXPECT_LT(optimised / base_len, 0.67);  // the paper's 373 / 560
  // C2 across the window edges of the returned trajectory.
  const auto& w = planner.trajectory().window(0);
  for (double t : {w.start, w.start + w.duration / 2, w.end()}) {
    const auto lo = planner.trajectory().sample(t - 1e-9), hi = planner.trajectory().sample(t + 1e-9);
    EXPECT_LT((lo.q - hi.q).norm(), 1e-7);
    EXPECT_LT((lo.qd - hi.qd).norm(), 1e-7);
    EXPECT_LT((lo.qdd - hi.qdd).norm(), 1e-5);
  }
  std::printf("paper_like: predesigned %.6f baseline %.6f optimised %.6f ratio %.3f sizeof(Planner<double>) %zu\n",
              st.predesigned_length, base_len, optimised, optimised / base_len, sizeof(PlannerD));
}

// Seeded random scenarios: an obstacle placed on the pre-designed tip path. Every ok plan must
// be feasible on every sample, within limits, no longer than the baseline, and C2.
TEST(Planner, RandomScenariosOnMelfaAreFeasibleWheneverOk) {
  Rng rng(63);
  const RobotD robot = melfa_rv1a<double, J>();
  int ok = 0, tried = 0;
  for (int trial = 0; trial < 24; ++trial) {
    Vec start(6), goal(6);
    for (int j = 0; j < 6; ++j) {
      const double lo = robot.joint(j).lower + 0.1, hi = robot.joint(j).upper - 0.1;
      start[j] = rng.uniform(lo, hi);
      goal[j] = rng.uniform(lo, hi);
    }
    Trajectory<double, J, W> pre;
    EXPECT_EQ(pre.configure(start, goal, 15.0), Status::ok);
    const double tc = rng.uniform(5.0, 10.0);
    const Vec3<double> x = tip_position(robot, pre.position(tc));
    const double r = rng.uniform(0.02, 0.06);
    const Vec3<double> centre = x + rng.offset(0.0, 0.5 * (r + 0.1));
    PlannerD planner;
    EXPECT_EQ(planner.configure(robot, PlannerSettings<double>{}), Status::ok);
    EXPECT_EQ(planner.obstacles().add(Obstacle<double>::sphere(centre, r)), Status::ok);
    const Status st = planner.plan(start, goal, 15.0);
    if (st == Status::start_in_collision || st == Status::goal_in_collision) continue;
    ++tried;
    if (st != Status::ok) continue;
    ++ok;
    EXPECT_TRUE(planner.feasible()) << trial;
    EXPECT_GE(planner.statistics().min_clearance, 0.1) << trial;
    // C2 at every window edge and apex of what is returned.
    for (int w = 0; w < planner.trajectory().window_count(); ++w) {
      const auto& win = planner.trajectory().window(w);
      for (double t : {win.start, win.start + win.duration / 2, win.end()}) {
        const auto lo = planner.trajectory().sample(t - 1e-9), hi = planner.trajectory().sample(t + 1e-9);
        EXPECT_LT((lo.q - hi.q).norm(), 1e-7);
        EXPECT_LT((lo.qd - hi.qd).norm(), 1e-6);
        EXPECT_LT((lo.qdd - hi.qdd).norm(), 1e-4);
      }
    }
  }
  EXPECT_GT(tried, 10);
  // How many of these are truly feasible needs the NLopt reference (parity suite, to come);
  // here only: most plans succeed, and every success is safe.
  EXPECT_GE(ok, tried / 2);
  std::printf("random melfa: %d of %d ok\n", ok, tried);
}

// worst_case_evaluations() is a true bound, and the cap is honoured to the evaluation: a plan
// with no feasible answer (a sphere on the middle of the path and amplitudes capped far below
// what it takes to pass it) spends everything it may. With max_iterations and the tolerances set so that no descent
// converges, every start runs its probe and its descent. Each descent ends short of its coarse
// constraints, so only the last start's is repaired (WindowOptimiser::finish: the others leave
// the budget to the next start). The count must stay within the bound for one window (probe +
// (1 + repairs) descents per start, plus the certificate's retries), and a smaller cap must stop
// it at exactly the cap.
TEST(Planner, WorstCaseEvaluationsIsATrueBoundAndTheCapIsExact) {
  const PaperLike s;
  PlannerSettings<double> settings;
  settings.max_starts = 3;
  settings.probe_iterations = 2;
  settings.max_iterations = 3;
  settings.max_repairs = 1;
  settings.step_tolerance = 1e-300;
  settings.objective_tolerance = 0;
  settings.max_evaluations = 1000000;
  settings.rho_max = 0.01;
  PlannerD planner;
  ASSERT_EQ(planner.configure(melfa_rv1a<double, J>(), settings), Status::ok);
  Trajectory<double, J, W> pre;
  ASSERT_EQ(pre.configure(s.start, s.goal, s.duration), Status::ok);
  ASSERT_EQ(planner.obstacles().add(Obstacle<double>::sphere(tip_position(planner.robot(), pre.position(7.5)), 0.05)),
            Status::ok);
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::no_feasible_solution);
  const auto& st = planner.statistics();
  ASSERT_EQ(st.windows, 1);
  const long long one_window = PlannerD::Optimiser::worst_case_evaluations(settings) +
                               2 * PlannerD::Optimiser::worst_case_refine_evaluations(settings);
  EXPECT_LE(st.evaluations, one_window);
  EXPECT_LE(st.evaluations, planner.worst_case_evaluations());
  // Every start was probed and then descended (nothing feasible was ever found).
  EXPECT_EQ(st.starts, settings.max_starts);
  EXPECT_GE(st.iterations, settings.max_starts * (settings.probe_iterations + settings.max_iterations));
  const int used = st.evaluations;
  std::printf("worst case: %d evaluations used, bound for one window %lld, for the plan %d\n", used,
              one_window, planner.worst_case_evaluations());

  // A cap below what the search wants stops it at exactly the cap.
  settings.max_evaluations = used / 2;
  ASSERT_EQ(planner.configure(melfa_rv1a<double, J>(), settings), Status::ok);
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::no_feasible_solution);
  EXPECT_EQ(planner.statistics().evaluations, used / 2);
  EXPECT_EQ(planner.statistics().optimiser, OptimiserStatus::evaluation_limit);
  EXPECT_EQ(planner.worst_case_evaluations(), used / 2);
}

// Once an answer is feasible, more descents only shorten it: run() then leaves the budget's
// reserve untouched (it is the later windows' and the certificate refinements' share); before
// that it may spend everything. paper_like's first feasible answer comes from the pre-designed
// point's descent, the first final.
TEST(Planner, OptionalDescentsLeaveTheBudgetsReserve) {
  using Optimiser = PlannerD::Optimiser;
  PlannerD planner;
  ASSERT_EQ(configure_paper_like(planner), Status::ok);
  ASSERT_EQ(plan_paper_like(planner), Status::ok);
  ProblemD p;
  planner.window_problem(0, p, planner.settings().coarse_samples);
  const int hazard = planner.placement().window[0].closest;
  static Optimiser::Workspace ws;  // 7 KB: not on the test's stack
  const auto run = [&](int reserve, Optimiser::Budget& budget) {
    budget.evaluations_left = 1000;
    budget.reserve = reserve;
    return Optimiser::run(p, planner.obstacles(), hazard, planner.settings(), budget, ws);
  };
  Optimiser::Budget unlimited;
  const auto all = run(0, unlimited);
  ASSERT_TRUE(all.feasible);
  EXPECT_FALSE(all.hit_evaluation_limit);
  EXPECT_EQ(unlimited.floor, 0);

  // Reserve everything: nothing is spent after the first feasible answer.
  Optimiser::Budget none;
  const auto first = run(1000, none);
  ASSERT_TRUE(first.feasible);
  EXPECT_TRUE(first.hit_evaluation_limit);
  EXPECT_LT(none.evaluations, unlimited.evaluations);
  EXPECT_LE(all.objective, first.objective);  // the extra descents were worth something
  EXPECT_EQ(none.floor, 0);                   // the floor is run()'s only while it runs

  // A reserve that allows ten more: the next descent stops there, and its answer stays feasible.
  Optimiser::Budget some;
  const int reserve = 1000 - none.evaluations - 10;
  const auto cut = run(reserve, some);
  ASSERT_TRUE(cut.feasible);
  EXPECT_EQ(some.evaluations_left, reserve);
  EXPECT_LE(cut.objective, first.objective);
  std::printf("reserve: %d evaluations free, %d to the first feasible answer (%.6f m -> %.6f m)\n",
              unlimited.evaluations, none.evaluations, first.length, all.length);
}

// Once an answer is feasible, a finalist's descent that comes within kMerge rho_max of a finished
// descent's checked answer, no lower and at most kMergeGap above its objective, stops there
// (optimiser.hpp, merges()). On paper_like the finalist slides into the pre-designed point's
// minimum at some sample counts (which ones depends on the last bits of the arithmetic, so all
// four are run and at least one merge is asked for). Every merged start must meet the rule, and
// a descent continued from where it stopped must find the plan's answer again.
TEST(Planner, AFinalistReachingAFinishedBasinStopsThere) {
  using Optimiser = PlannerD::Optimiser;
  static Optimiser::Workspace ws;  // 7 KB: not on the test's stack
  int merges = 0;
  for (const int samples : {401, 751, 1501, 3001}) {
    PlannerSettings<double> settings;
    settings.samples = samples;
    PlannerD planner;
    ASSERT_EQ(plan_paper_like(planner, settings), Status::ok);
    ProblemD p;
    planner.window_problem(0, p, settings.coarse_samples);
    const int hazard = planner.placement().window[0].closest;
    Optimiser::Budget budget;
    budget.evaluations_left = 1000;  // no budget floor: every finalist descends
    const auto answer = Optimiser::run(p, planner.obstacles(), hazard, settings, budget, ws);
    ASSERT_TRUE(answer.feasible) << samples;
    const double best = answer.objective;
    const double rho_max = settings.rho_max;
    // The stopped points, copied: refine() below reuses the workspace. A merged start is a
    // finished one that is no basin and ended feasible (finite score).
    std::vector<Vec> stopped;
    for (int i = 0; i < Optimiser::kMaxStarts; ++i) {
      if (!ws.finished[i] || ws.basin[i] || ws.score[i] == -std::numeric_limits<double>::infinity())
        continue;
      bool near = false;
      for (int k = 0; k < Optimiser::kMaxStarts; ++k)
        near = near || (ws.basin[k] && ws.score[i] >= ws.score[k] &&
                        ws.score[i] <= ws.score[k] + Optimiser::kMergeGap &&
                        (ws.starts[i] - ws.starts[k]).cwiseAbs().maxCoeff() <
                            Optimiser::kMerge * rho_max);
      EXPECT_TRUE(near) << "N = " << samples << ": start " << i << " stopped outside every basin";
      stopped.push_back(ws.starts[i]);
    }
    EXPECT_EQ(static_cast<int>(stopped.size()), budget.merged_descents) << samples;
    merges += budget.merged_descents;
    for (const Vec& from : stopped) {
      Optimiser::Budget more;
      more.evaluations_left = 1000;
      const auto went_on = Optimiser::refine(p, settings, more, from, ws);
      ASSERT_TRUE(went_on.feasible) << samples;
      std::printf("N = %d: a merged descent, continued, ends at %.9f; the answer %.9f\n", samples,
                  went_on.objective, best);
      // Within 1 um of path (the descents' objective tolerance is 1e-6 m): the same minimum.
      EXPECT_NEAR(went_on.objective, best, 1e-6) << samples;
    }
  }
  EXPECT_GE(merges, 1);
}

// Under a tight max_evaluations a plan with several windows shares it: the first window's
// optional descents leave the later windows and the certificate's refinements their share.
// Seeded scenarios with two or three spheres along the pre-designed path (several hazards); of
// the multi-window ones the default cap plans, a cap of 200 must plan two thirds. Measured over
// 900 such trials (three seeds): before the budget was shared 99 of 250 planned at a cap of 200
// (143 at 300), after 204 of 257 (225 at 300); the default cap planned 250, now 257.
TEST(Planner, ATightEvaluationCapIsSharedByTheWindows) {
  Rng rng(2027);
  const RobotD robots[3] = {melfa_rv1a<double, J>(), panda<double, J>(), ur5e<double, J>()};
  int planned = 0, planned_tight = 0;
  static PlannerD roomy, tight;  // 16 KB each: not on the test's stack
  PlannerSettings<double> tight_settings;
  tight_settings.max_evaluations = 200;
  for (int trial = 0; trial < 120; ++trial) {
    const RobotD& robot = robots[trial % 3];
    const int n = robot.joints();
    Vec start(n), goal(n);
    random_ends(rng, robot, 0.1, std::numeric_limits<double>::infinity(), start, goal);
    TrajD pre;
    ASSERT_EQ(pre.configure(start, goal, 15.0), Status::ok);
    ASSERT_EQ(roomy.configure(robot, PlannerSettings<double>{}), Status::ok);
    ASSERT_EQ(tight.configure(robot, tight_settings), Status::ok);
    roomy.obstacles().clear();
    tight.obstacles().clear();
    const int spheres = rng.integer(2, 3);
    for (int i = 0; i < spheres; ++i) {
      const double t = 2.0 + (11.0 / spheres) * (i + rng.uniform(0.3, 0.7));
      const Vec3<double> centre = tip_position(robot, pre.position(t)) + rng.offset(0.0, 0.05);
      const Obstacle<double> o = Obstacle<double>::sphere(centre, rng.uniform(0.02, 0.06));
      ASSERT_EQ(roomy.obstacles().add(o), Status::ok);
      ASSERT_EQ(tight.obstacles().add(o), Status::ok);
    }
    if (roomy.plan(start, goal, 15.0) != Status::ok || roomy.statistics().windows < 2) continue;
    ++planned;
    const Status st = tight.plan(start, goal, 15.0);
    EXPECT_LE(tight.statistics().evaluations, 200) << trial;
    if (st != Status::ok) continue;
    ++planned_tight;
    EXPECT_TRUE(tight.feasible()) << trial;
  }
  std::printf("tight cap: %d of the %d multi-window plans the default cap makes are ok at 200\n",
              planned_tight, planned);
  ASSERT_GE(planned, 20);
  EXPECT_GE(planned_tight, planned * 2 / 3);
}

}  // namespace
}  // namespace sidestep::test

namespace sidestep::test {
namespace {

// Replanning on a detection (docs/scenario-format.md section 7): windows that started stay, new
// ones start at or after detection + budget, and the motion before that is untouched, so it
// stays C2.
TEST(Planner, ReplanKeepsThePastAndPlacesNewWindowsLater) {
  const PaperLike s;
  PlannerD planner;
  ASSERT_EQ(planner.configure(melfa_rv1a<double, J>(), PlannerSettings<double>{}), Status::ok);
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::ok);  // nothing known yet
  ASSERT_EQ(planner.trajectory().window_count(), 0);
  const TrajD before = planner.trajectory();

  // The sphere is reported at t = 1.5 s; planning may take until 2.0 s.
  EXPECT_EQ(planner.obstacles().add(Obstacle<double>::sphere(s.centre, s.radius)), Status::ok);
  ASSERT_EQ(planner.replan(2.0), Status::ok);
  ASSERT_EQ(planner.trajectory().window_count(), 1);
  EXPECT_GE(planner.trajectory().window(0).start, 2.0);
  EXPECT_TRUE(planner.feasible());
  for (double t = 0; t < 2.0; t += 0.01) {
    const auto a = before.sample(t), b = planner.trajectory().sample(t);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.qdd, b.qdd);
  }

  // A second detection once the first window has started keeps that window exactly; an
  // obstacle that causes no new hazard adds no window.
  const TrajD once = planner.trajectory();
  const double earliest = once.window(0).start + 0.5;
  EXPECT_EQ(planner.obstacles().add(Obstacle<double>::sphere({2.0, 2.0, 2.0}, 0.1)), Status::ok);
  ASSERT_EQ(planner.replan(earliest), Status::ok);
  ASSERT_EQ(planner.trajectory().window_count(), 1);
  EXPECT_EQ(planner.trajectory().window(0).start, once.window(0).start);
  EXPECT_EQ(planner.trajectory().window(0).rho, once.window(0).rho);
  for (double t = 0; t < s.duration; t += 0.01) EXPECT_EQ(once.sample(t).q, planner.trajectory().sample(t).q);

  // A detection before the window starts: the window is not kept but placed again, now for
  // both obstacles (a second one just beside the first), still after the detection.
  PlannerD early;
  EXPECT_EQ(early.configure(melfa_rv1a<double, J>(), PlannerSettings<double>{}), Status::ok);
  EXPECT_EQ(early.obstacles().add(Obstacle<double>::sphere(s.centre, s.radius)), Status::ok);
  ASSERT_EQ(early.plan(s.start, s.goal, s.duration), Status::ok);
  const TrajD first = early.trajectory();
  EXPECT_EQ(early.obstacles().add(Obstacle<double>::sphere(s.centre + Vec3<double>(0.0, 0.0, 0.05), 0.03)), Status::ok);
  const Status st = early.replan(3.0);
  ASSERT_TRUE(st == Status::ok || st == Status::no_feasible_solution) << to_string(st);
  ASSERT_EQ(early.trajectory().window_count(), 1);
  EXPECT_GE(early.trajectory().window(0).start, 3.0);
  if (st == Status::ok) {
    EXPECT_TRUE(early.feasible());
  }
  for (double t = 0; t < 3.0; t += 0.01) EXPECT_EQ(first.sample(t).q, early.trajectory().sample(t).q);
}

// A refused replan changes nothing a controller sees: the trajectory samples bitwise as before
// (q, q', q'' at every 10 ms), the windows, the statistics and the status of the last plan.
template <typename P>
class Committed {
 public:
  explicit Committed(const P& p)
      : traj_(p.trajectory()), stats_(p.statistics()), status_(p.status()) {}
  void expect_unchanged(const P& p, const char* what) const {
    SCOPED_TRACE(what);
    EXPECT_EQ(p.status(), status_);
    ASSERT_EQ(p.trajectory().window_count(), traj_.window_count());
    for (int w = 0; w < traj_.window_count(); ++w) {
      EXPECT_EQ(p.trajectory().window(w).start, traj_.window(w).start);
      EXPECT_EQ(p.trajectory().window(w).rho, traj_.window(w).rho);
    }
    double worst = 0.0;
    for (int i = 0; i <= 1500; ++i) {
      const double t = 0.01 * i;
      const auto a = traj_.sample(t), b = p.trajectory().sample(t);
      worst = std::max({worst, (a.q - b.q).cwiseAbs().maxCoeff(), (a.qd - b.qd).cwiseAbs().maxCoeff(),
                        (a.qdd - b.qdd).cwiseAbs().maxCoeff()});
    }
    EXPECT_EQ(worst, 0.0);
    EXPECT_EQ(p.statistics().windows, stats_.windows);
    EXPECT_EQ(p.statistics().evaluations, stats_.evaluations);
    EXPECT_EQ(p.statistics().optimised_length, stats_.optimised_length);
    EXPECT_EQ(p.statistics().min_clearance, stats_.min_clearance);
  }

 private:
  typename P::TrajectoryType traj_;
  PlanStatistics<double> stats_;
  Status status_;
};

// The tip of paper_like's planned motion at time t.
template <typename P>
Vec3<double> tip_at(const P& p, double t) {
  return tip_position(p.robot(), p.trajectory().position(t));
}

TEST(Planner, RefusedReplanLeavesTheRunningMotionForEveryStatus) {
  const PaperLike s;
  // One window of capacity: the issue's own case (a second hazard cannot get a window).
  using Small = Planner<double, J, 1, O>;
  const auto fresh = [&](Small& p) {
    ASSERT_EQ(p.configure(melfa_rv1a<double, J>(), PlannerSettings<double>{}), Status::ok);
    ASSERT_EQ(p.obstacles().add(Obstacle<double>::sphere(s.centre, s.radius)), Status::ok);
    ASSERT_EQ(p.plan(s.start, s.goal, s.duration), Status::ok);
    ASSERT_EQ(p.trajectory().window_count(), 1);
  };
  {
    Small p;
    fresh(p);
    const Committed<Small> c(p);
    for (double bad : {std::nan(""), -1.0, std::numeric_limits<double>::infinity()}) {
      EXPECT_EQ(p.replan(bad), Status::invalid_value);
      c.expect_unchanged(p, "invalid earliest");
    }
  }
  // A small sphere (1 cm) at the planned tip's position at time `at`, replanned from `earliest`.
  const auto refused_by_sphere_at = [&](double at, double earliest, Status expected) {
    Small p;
    fresh(p);
    const Committed<Small> c(p);
    ASSERT_EQ(p.obstacles().add(Obstacle<double>::sphere(tip_at(p, at), 0.01)), Status::ok);
    EXPECT_EQ(p.replan(earliest), expected);
    EXPECT_EQ(p.attempt().status, expected);
    c.expect_unchanged(p, to_string(expected));
  };
  refused_by_sphere_at(s.duration, 2.0, Status::goal_in_collision);
  refused_by_sphere_at(0.0, 2.0, Status::start_in_collision);
  // Detected when the first window has already started and the new hazard is under way.
  refused_by_sphere_at(8.0, 8.0, Status::late_detection);
  {
    // Two short hazards 3 s apart (tiny spheres on the path at 6 s and 9 s, a = 2 cm, 1 s
    // windows): each needs a window of its own, and there is capacity for one.
    Small p;
    PlannerSettings<double> tight;
    tight.clearance = 0.02;
    tight.window = 1.0;
    ASSERT_EQ(p.configure(melfa_rv1a<double, J>(), tight), Status::ok);
    ASSERT_EQ(p.plan(s.start, s.goal, s.duration), Status::ok);
    const Vec3<double> at6 = tip_at(p, 6.0), at9 = tip_at(p, 9.0);
    ASSERT_EQ(p.obstacles().add(Obstacle<double>::sphere(at6, 0.001)), Status::ok);
    ASSERT_EQ(p.replan(2.0), Status::ok);
    ASSERT_EQ(p.trajectory().window_count(), 1);
    const Committed<Small> c(p);
    ASSERT_EQ(p.obstacles().add(Obstacle<double>::sphere(at9, 0.001)), Status::ok);
    EXPECT_EQ(p.replan(2.0), Status::capacity_exceeded);
    EXPECT_EQ(p.attempt().placement.hazards, 2);
    c.expect_unchanged(p, "capacity_exceeded");
    // The obstacle taken back, the same replan is ok again.
    ASSERT_EQ(p.obstacles().truncate(1), Status::ok);
    EXPECT_EQ(p.replan(2.0), Status::ok);
    EXPECT_EQ(p.trajectory().window_count(), 1);
  }
  {
    // A sphere that swallows the middle of the path, just clear of both end points: no
    // amplitudes within rho_max get around it.
    Small p;
    fresh(p);
    const Committed<Small> c(p);
    const Vec3<double> centre = tip_at(p, 7.5);
    const double reach = std::min((tip_at(p, 0.0) - centre).norm(), (tip_at(p, s.duration) - centre).norm());
    ASSERT_EQ(p.obstacles().add(Obstacle<double>::sphere(centre, reach - 0.1 - 0.02)), Status::ok);
    const Status st = p.replan(2.0);
    EXPECT_EQ(st, Status::no_feasible_solution) << to_string(st);
    c.expect_unchanged(p, "no_feasible_solution");
  }
  {
    // Before any successful plan there is nothing to replan.
    Small p;
    EXPECT_EQ(p.replan(1.0), Status::not_planned);
    ASSERT_EQ(p.configure(melfa_rv1a<double, J>(), PlannerSettings<double>{}), Status::ok);
    EXPECT_EQ(p.replan(1.0), Status::not_planned);
    ASSERT_EQ(p.obstacles().add(Obstacle<double>::sphere(s.centre, s.radius)), Status::ok);
    Vec outside = s.start;
    outside[1] = 10.0;  // past joint 2's limit
    EXPECT_EQ(p.plan(outside, s.goal, s.duration), Status::start_outside_limits);
    EXPECT_EQ(p.replan(1.0), Status::not_planned);
  }
}

// The settings split into the problem and the budget; cast<T>() converts both, field by field,
// and the flat spelling reads the same fields.
TEST(Planner, SettingsSplitAndCast) {
  PlannerSettings<double> s;
  s.clearance = 0.07;
  s.samples = 401;
  s.window_policy = WindowPolicy::on_entry;
  s.max_starts = 3;
  s.step_tolerance = 1e-6;
  s.coarse_samples = 20;
  EXPECT_EQ(s.problem().clearance, 0.07);
  EXPECT_EQ(s.budget().max_starts, 3);
  const PlannerSettings<float> f = s.cast<float>();
  EXPECT_EQ(f.clearance, 0.07f);
  EXPECT_EQ(f.samples, 401);
  EXPECT_EQ(f.window_policy, WindowPolicy::on_entry);
  EXPECT_EQ(f.max_starts, 3);
  EXPECT_EQ(f.step_tolerance, 1e-6f);
  EXPECT_EQ(f.coarse_samples, 20);
  EXPECT_EQ(f.rho_max, 2.0f);  // defaults travel too
  const PlannerSettings<double> only_problem(s.problem());
  EXPECT_EQ(only_problem.clearance, 0.07);
  EXPECT_EQ(only_problem.max_starts, OptimiserBudget<double>{}.max_starts);
}

// A budget setting past its capacity is refused like every other bad value, not clamped.
TEST(Planner, ConfigureRefusesSettingsPastTheirCapacity) {
  PlannerD p;
  PlannerSettings<double> s;
  s.max_starts = PlannerD::Optimiser::kMaxStarts + 1;
  EXPECT_EQ(p.configure(melfa_rv1a<double, J>(), s), Status::invalid_value);
  s.max_starts = PlannerD::Optimiser::kMaxStarts;
  EXPECT_EQ(p.configure(melfa_rv1a<double, J>(), s), Status::ok);
  s.max_starts = 0;
  EXPECT_EQ(p.configure(melfa_rv1a<double, J>(), s), Status::invalid_value);
  s.max_starts = 1;
  s.coarse_samples = 2;  // a coarse grid needs its two ends and one sample between
  EXPECT_EQ(p.configure(melfa_rv1a<double, J>(), s), Status::invalid_value);
}

TEST(Planner, ReplanTooLateSaysSoAndLeavesTheTrajectory) {
  const PaperLike s;
  PlannerD planner;
  EXPECT_EQ(planner.configure(melfa_rv1a<double, J>(), PlannerSettings<double>{}), Status::ok);
  ASSERT_EQ(planner.plan(s.start, s.goal, s.duration), Status::ok);
  const TrajD before = planner.trajectory();
  EXPECT_EQ(planner.obstacles().add(Obstacle<double>::sphere(s.centre, s.radius)), Status::ok);
  // The hazard starts near 5.5 s: a detection whose budget ends at 7 s is too late.
  EXPECT_EQ(planner.replan(7.0), Status::late_detection);
  EXPECT_EQ(planner.trajectory().window_count(), before.window_count());
  EXPECT_EQ(planner.replan(-1.0), Status::invalid_value);
}

}  // namespace
}  // namespace sidestep::test
