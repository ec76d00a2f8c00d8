// Host benchmarks of the hot paths, side by side in one run: one servo-tick sample(t), one FK,
// one FK + Jacobian (whole plans: bench_plan.cpp).
#include <benchmark/benchmark.h>

#include "paper_like.hpp"
#include "sidestep/sidestep.hpp"

namespace {

using namespace sidestep;
using bench::kGoal;
using bench::require_ok;
using bench::kStart;
using Vec = bench::Vec;


template <typename S>
void BM_Sample(benchmark::State& state) {
  Trajectory<S, kMaxJoints, kMaxWindows> traj;
  require_ok(traj.configure(kStart.cast<S>(), kGoal.cast<S>(), S(15)));
  require_ok(traj.add_window(S(4.926), S(5.148), Vec::Constant(6, 0.1).cast<S>()));
  S t = S(4.0);
  typename Trajectory<S, kMaxJoints, kMaxWindows>::State out;
  for (auto _ : state) {
    traj.sample(t, out);
    benchmark::DoNotOptimize(out);
    t += S(0.001);
    if (t > S(10)) t = S(4.0);
  }
}
BENCHMARK(BM_Sample<double>);
BENCHMARK(BM_Sample<float>);

template <typename S>
void BM_TipPosition(benchmark::State& state) {
  const Robot<S, kMaxJoints> robot = melfa_rv1a<S, kMaxJoints>();
  JointVector<S, kMaxJoints> q = kStart.cast<S>();
  for (auto _ : state) {
    benchmark::DoNotOptimize(tip_position(robot, q));
    q[0] += S(1e-4);
  }
}
BENCHMARK(BM_TipPosition<double>);
BENCHMARK(BM_TipPosition<float>);

template <typename S>
void BM_TipJacobian(benchmark::State& state) {
  const Robot<S, kMaxJoints> robot = melfa_rv1a<S, kMaxJoints>();
  JointVector<S, kMaxJoints> q = kStart.cast<S>();
  Vec3<S> tip;
  PositionJacobian<S, kMaxJoints> J;
  for (auto _ : state) {
    tip_jacobian(robot, q, tip, J);
    benchmark::DoNotOptimize(J);
    q[0] += S(1e-4);
  }
}
BENCHMARK(BM_TipJacobian<double>);
BENCHMARK(BM_TipJacobian<float>);

// Whole plans are in bench_plan.cpp, beside the NLopt reference.

}  // namespace

BENCHMARK_MAIN();
