// The planner against the NLopt reference, side by side in one run, on paper_like (N = 1501):
// whole plans, the cost of one evaluation of the window problem, and how a plan scales with the
// number of samples and of obstacles. Compare BM_Plan* with BM_Nlopt* of the same run.
#include <benchmark/benchmark.h>

#include "nlopt_reference.hpp"
#include "paper_like.hpp"
#include "sidestep/sidestep.hpp"

namespace {

using namespace sidestep;
using bench::kGoal;
using bench::require_ok;
using bench::kStart;
using Vec = bench::Vec;

using bench::kCentre;
using bench::kRadius;

// paper_like with N samples and `extra` further small spheres placed along the same path (they
// add hazards, windows merge).
template <typename S>
Planner<S> make_planner(int samples, int extra) {
  Planner<S> p;
  PlannerSettings<S> s;
  s.samples = samples;
  require_ok(p.configure(melfa_rv1a<S, kMaxJoints>(), s));
  require_ok(p.obstacles().add(Obstacle<S>::sphere(kCentre.cast<S>(), S(kRadius))));
  Trajectory<double, kMaxJoints, kMaxWindows> pre;
  require_ok(pre.configure(kStart, kGoal, 15.0));
  const Robot<double, kMaxJoints> robot = melfa_rv1a<double, kMaxJoints>();
  for (int i = 0; i < extra; ++i) {
    const Vec3<double> x = tip_position(robot, pre.position(6.0 + 0.6 * i));
    require_ok(p.obstacles().add(Obstacle<S>::sphere((x + Vec3<double>(0.0, 0.0, 0.12)).cast<S>(), S(0.01))));
  }
  return p;
}

template <typename S>
void BM_PlanPaperLike(benchmark::State& state) {
  Planner<S> planner = make_planner<S>(1501, 0);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(kStart.cast<S>(), kGoal.cast<S>(), S(15)));
  state.counters["evaluations"] = planner.statistics().evaluations;
  state.counters["length_mm"] = 1e3 * static_cast<double>(planner.statistics().optimised_length);
  state.counters["sizeof_planner"] = sizeof(Planner<S>);
}
BENCHMARK(BM_PlanPaperLike<double>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanPaperLike<float>)->Unit(benchmark::kMicrosecond);

void BM_NloptPaperLike(benchmark::State& state) {
  Planner<double> planner = make_planner<double>(1501, 0);
  require_ok(planner.plan(kStart, kGoal, 15.0));  // places the window the reference solves in
  reference::NloptPlanResult r;
  for (auto _ : state) {
    r = reference::solve_plan_nlopt(planner);
    benchmark::DoNotOptimize(r.path_length);
  }
  state.counters["evaluations"] = r.evaluations;
  Planner<double> check = planner;
  for (std::size_t w = 0; w < r.windows.size(); ++w)
    check.set_window_rho(static_cast<int>(w), r.windows[w].rho);
  state.counters["length_mm"] = 1e3 * check.measure().length;
  state.counters["feasible"] = r.feasible;
  state.SetLabel(r.result);
}
BENCHMARK(BM_NloptPaperLike)->Unit(benchmark::kMicrosecond);

// One evaluation of the window problem: coarse (what the optimiser iterates on) with and
// without the curvature, and the full-grid check of one point.
void BM_WindowEvaluation(benchmark::State& state) {
  Planner<double> planner = make_planner<double>(1501, 0);
  require_ok(planner.plan(kStart, kGoal, 15.0));
  Planner<double>::Problem p;
  planner.window_problem(0, p, static_cast<int>(state.range(0)));
  const Vec rho = planner.trajectory().window(0).rho;
  Planner<double>::Problem::Evaluation e;
  Planner<double>::Problem::Matrix curvature;
  for (auto _ : state) {
    p.evaluate(rho, e, state.range(1) != 0 ? &curvature : nullptr);
    benchmark::DoNotOptimize(e.objective);
  }
  state.counters["samples"] = static_cast<double>((p.last_sample() - p.first_sample()) / state.range(0) + 1);
}
BENCHMARK(BM_WindowEvaluation)->Args({40, 0})->Args({40, 1})->Args({0, 0})->Unit(benchmark::kMicrosecond);

void BM_WindowVerify(benchmark::State& state) {
  Planner<double> planner = make_planner<double>(1501, 0);
  require_ok(planner.plan(kStart, kGoal, 15.0));
  Planner<double>::Problem p;
  planner.window_problem(0, p);
  const Vec rho = planner.trajectory().window(0).rho;
  for (auto _ : state) benchmark::DoNotOptimize(p.verify(rho).length);
}
BENCHMARK(BM_WindowVerify)->Unit(benchmark::kMicrosecond);

// Scaling: samples N (the window's sample count grows with it) and obstacle count.
void BM_PlanSamples(benchmark::State& state) {
  Planner<double> planner = make_planner<double>(static_cast<int>(state.range(0)), 0);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(kStart, kGoal, 15.0));
  state.counters["evaluations"] = planner.statistics().evaluations;
}
BENCHMARK(BM_PlanSamples)->Arg(751)->Arg(1501)->Arg(3001)->Unit(benchmark::kMicrosecond);

void BM_PlanObstacles(benchmark::State& state) {
  Planner<double> planner = make_planner<double>(1501, static_cast<int>(state.range(0)) - 1);
  Status st = Status::ok;
  for (auto _ : state) benchmark::DoNotOptimize(st = planner.plan(kStart, kGoal, 15.0));
  state.counters["evaluations"] = planner.statistics().evaluations;
  state.counters["windows"] = planner.statistics().windows;
  state.counters["ok"] = st == Status::ok;
}
BENCHMARK(BM_PlanObstacles)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
