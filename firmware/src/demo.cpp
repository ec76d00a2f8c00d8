// The firmware's program (see demo.hpp): MELFA RV-1A, the paper_like motion with one avoidance
// window, a simulated 1 kHz servo loop, instruction counts, and a check against host figures.
#include "demo.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "heap_wrap.hpp"
#include "reference.hpp"
#include "sidestep/sidestep.hpp"
#include "sidestep_port/port.hpp"

#ifndef SIDESTEP_FIRMWARE_SCALAR
#  error "define SIDESTEP_FIRMWARE_SCALAR to float or double"
#endif
#ifndef SIDESTEP_FIRMWARE_TARGET
#  define SIDESTEP_FIRMWARE_TARGET "host"
#endif

namespace sidestep::firmware {
namespace {

using port::print;

constexpr int kGridSegments = 1500;  // path length grid: t_k = k T / 1500, k = 0..1500
constexpr int kServoHz = 1000;       // servo loop rate
constexpr int kOverheadSamples = 1000;

// Compiler barriers that keep the measured work between its two now() reads: after opaque(v)
// the compiler must assume v changed (nothing depending on it moves above); escape(p) makes *p
// observable (everything writing it stays above).
template <typename T>
inline void opaque(T& value) {
  __asm__ volatile("" : "+m"(value));
}
inline void escape(const void* p) { __asm__ volatile("" : : "r"(p) : "memory"); }

// Integer arguments for %lu / %llu without casts whose uselessness depends on the target
// (uint32_t is unsigned long on arm-none-eabi, unsigned int on x86-64 Linux).
inline unsigned long ul(std::uint32_t v) { return v; }
inline unsigned long long ull(std::uint64_t v) { return v; }

// Readings of one measured region, in ticks of port::now().
struct Stats {
  std::uint64_t sum = 0;
  std::uint64_t min = ~std::uint64_t{0};
  std::uint64_t max = 0;
  std::uint32_t count = 0;

  void add(std::uint64_t ticks) {
    sum += ticks;
    if (ticks < min) min = ticks;
    if (ticks > max) max = ticks;
    ++count;
  }
};

// The same in the counter's unit (instructions, cycles or ns), less the cost of the reads.
struct Figure {
  double mean;
  double min;
  double max;
};

Figure in_units(const Stats& s, double overhead) {
  const double unit = static_cast<double>(port::counter_info().units_per_tick);
  return {static_cast<double>(s.sum) * unit / static_cast<double>(s.count) - overhead,
          static_cast<double>(s.min) * unit - overhead,
          static_cast<double>(s.max) * unit - overhead};
}

void print_figure(const char* what, const Figure& f, std::uint32_t count) {
  print("%-36s mean %9.1f  min %7.0f  max %7.0f %s (n = %lu)\n", what, f.mean, f.min, f.max,
        port::counter_info().unit, ul(count));
}

template <typename Scalar>
constexpr Scalar lit(double v) {
  return static_cast<Scalar>(v);
}

template <typename Scalar>
struct Motion {
  using Vector = JointVector<Scalar, kMaxJoints>;
  Robot<Scalar, kMaxJoints> robot;
  Trajectory<Scalar, kMaxJoints, kMaxWindows> predesigned;  // the 3-4-5 move alone
  Trajectory<Scalar, kMaxJoints, kMaxWindows> modified;     // with the avoidance window(s)
};

// The one place that decides the motion. The planner does not exist yet, so one fixed window
// (start 4.926 s, 5.148 s long, rho = 0.1 on every joint) stands in for its output. Once it does,
// the add_window() call below becomes the plan() call that fills m.modified's windows.
template <typename Scalar>
Status prepare_motion(Motion<Scalar>& m) {
  using Vector = typename Motion<Scalar>::Vector;
  m.robot = melfa_rv1a<Scalar, kMaxJoints>();
  Vector start(6);
  Vector goal(6);
  start << lit<Scalar>(1.521), lit<Scalar>(0.227), lit<Scalar>(2.3258), lit<Scalar>(1.6777),
      lit<Scalar>(-0.2054), lit<Scalar>(1.0823);
  goal << lit<Scalar>(-0.4935), lit<Scalar>(-0.2382), lit<Scalar>(1.9635), lit<Scalar>(-1.6169),
      lit<Scalar>(0.3592), lit<Scalar>(1.3599);
  Status s = m.predesigned.configure(start, goal, lit<Scalar>(15.0));
  if (s != Status::ok) return s;
  m.modified = m.predesigned;
  s = m.modified.add_window(lit<Scalar>(4.926), lit<Scalar>(5.148),
                            Vector::Constant(6, lit<Scalar>(0.1)));
  return s;
}

// Length of the tip's polyline over t_k = k T / segments, k = 0..segments.
template <typename Scalar, typename Traj>
Scalar path_length(const Robot<Scalar, kMaxJoints>& robot, const Traj& traj, int segments) {
  Vec3<Scalar> previous = tip_position(robot, traj.position(Scalar(0)));
  Scalar length = Scalar(0);
  for (int k = 1; k <= segments; ++k) {
    const Scalar t = static_cast<Scalar>(k) * traj.duration() / static_cast<Scalar>(segments);
    const Vec3<Scalar> tip = tip_position(robot, traj.position(t));
    length += (tip - previous).norm();
    previous = tip;
  }
  return length;
}

template <typename Scalar>
bool matches_reference(double value, double reference) {
  if constexpr (std::is_same_v<Scalar, float>) {
    return std::abs(value - reference) <= reference::kAbsoluteToleranceFloat;
  } else {
    return std::abs(value - reference) <= reference::kRelativeToleranceDouble * std::abs(reference);
  }
}

// Under QEMU's -icount the counter counts instructions: check that against a loop whose length
// is known (2 instructions per iteration). Returns false if the count is off by more than 1 %.
bool check_counter(double overhead) {
#if defined(__arm__) && defined(__thumb2__)
  if (std::strcmp(port::counter_info().unit, "instructions") != 0) return true;
  constexpr std::uint32_t kIterations = 500000;
  std::uint32_t n = kIterations;
  const std::uint64_t t0 = port::now();
  __asm__ volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc");
  const std::uint64_t t1 = port::now();
  const double measured = static_cast<double>(port::to_units(t1 - t0)) - overhead;
  const double expected = 2.0 * kIterations;
  print("counter check: a %.0f-instruction loop measures %.0f instructions\n", expected, measured);
  return std::abs(measured - expected) <= 0.01 * expected;
#else
  (void)overhead;
  return true;
#endif
}

template <typename Scalar>
int run_with() {
  using Traj = Trajectory<Scalar, kMaxJoints, kMaxWindows>;
  const port::CounterInfo counter = port::counter_info();
  print("sidestep firmware on %s, scalar %s, capacity %d joints / %d windows\n",
        SIDESTEP_FIRMWARE_TARGET, std::is_same_v<Scalar, float> ? "float" : "double", kMaxJoints,
        kMaxWindows);
  print("counter: %s, 1 tick = %lu %s, %llu ticks/s\n", counter.source,
        ul(counter.units_per_tick), counter.unit, ull(counter.ticks_per_second));

  bool ok = true;
  auto fail = [&ok](const char* why) {
    print("FAIL: %s\n", why);
    ok = false;
  };

  // Cost of the measurement itself: two now() reads around nothing.
  Stats overhead_stats;
  for (int i = 0; i < kOverheadSamples; ++i) {
    int dummy = i;
    const std::uint64_t t0 = port::now();
    opaque(dummy);
    escape(&dummy);
    const std::uint64_t t1 = port::now();
    overhead_stats.add(t1 - t0);
  }
  const double overhead = in_units(overhead_stats, 0.0).mean;
  print("now() pair overhead: mean %.1f %s (subtracted from the figures below)\n", overhead,
        counter.unit);
  if (!check_counter(overhead)) fail("the counter does not count instructions as documented");

  Motion<Scalar> motion;
  const Status status = prepare_motion(motion);
  if (status != Status::ok) {
    print("FAIL: prepare_motion: %s\n", to_string(status));
    return 1;
  }
  const Robot<Scalar, kMaxJoints>& robot = motion.robot;
  const Traj& traj = motion.modified;

  // Everything from here to the end of the measurements must not touch the heap.
  const HeapCalls heap_before = heap_calls();

  const Scalar length_pre = path_length(robot, motion.predesigned, kGridSegments);
  const Scalar length_mod = path_length(robot, traj, kGridSegments);

  // The servo loop: one tick per millisecond over [0, T], sample + tip each tick.
  const int ticks = static_cast<int>(std::lround(static_cast<double>(traj.duration()) * kServoHz));
  Stats tick_stats;
  typename Traj::State state;
  Vec3<Scalar> tip;
  Vec3<Scalar> previous_tip = tip_position(robot, traj.position(Scalar(0)));
  Scalar length_servo = Scalar(0);
  bool all_finite = true;
  for (int k = 0; k <= ticks; ++k) {
    Scalar t = static_cast<Scalar>(k) / static_cast<Scalar>(kServoHz);
    const std::uint64_t t0 = port::now();
    opaque(t);
    traj.sample(t, state);
    tip = tip_position(robot, state.q);
    escape(&state);
    escape(&tip);
    const std::uint64_t t1 = port::now();
    tick_stats.add(t1 - t0);
    all_finite = all_finite && tip.allFinite() && state.q.allFinite() && state.qd.allFinite() &&
                 state.qdd.allFinite() && state.qddd.allFinite();
    length_servo += (tip - previous_tip).norm();
    previous_tip = tip;
  }

  // The pieces on their own, at the configurations of the path-length grid.
  Stats sample_stats;
  Stats tip_stats;
  Stats jacobian_stats;
  PositionJacobian<Scalar, kMaxJoints> jacobian;
  for (int k = 0; k <= kGridSegments; ++k) {
    Scalar t = static_cast<Scalar>(k) * traj.duration() / static_cast<Scalar>(kGridSegments);
    std::uint64_t t0 = port::now();
    opaque(t);
    traj.sample(t, state);
    escape(&state);
    std::uint64_t t1 = port::now();
    sample_stats.add(t1 - t0);

    typename Traj::Vector q = state.q;
    t0 = port::now();
    opaque(q);
    tip = tip_position(robot, q);
    escape(&tip);
    t1 = port::now();
    tip_stats.add(t1 - t0);

    t0 = port::now();
    opaque(q);
    tip_jacobian(robot, q, tip, jacobian);
    escape(&tip);
    escape(&jacobian);
    t1 = port::now();
    jacobian_stats.add(t1 - t0);
    all_finite = all_finite && jacobian.allFinite();
  }

  const HeapCalls heap_after = heap_calls();

  // Figures.
  const double pre = static_cast<double>(length_pre);
  const double mod = static_cast<double>(length_mod);
  const double servo = static_cast<double>(length_servo);
  const char* tolerance = std::is_same_v<Scalar, float> ? "1e-4 m" : "1e-9 relative";
  print("path length pre-designed (1501 samples): %.16e m  host %.16e  diff %.2e (tol %s)\n", pre,
        reference::kPathPredesigned, pre - reference::kPathPredesigned, tolerance);
  print("path length modified     (1501 samples): %.16e m  host %.16e  diff %.2e (tol %s)\n", mod,
        reference::kPathModified, mod - reference::kPathModified, tolerance);
  print("path length modified at %d Hz (%d samples): %.16e m\n", kServoHz, ticks + 1, servo);
  print_figure("servo tick (sample + tip_position)", in_units(tick_stats, overhead),
               tick_stats.count);
  print_figure("Trajectory::sample", in_units(sample_stats, overhead), sample_stats.count);
  print_figure("tip_position (FK, tip only)", in_units(tip_stats, overhead), tip_stats.count);
  print_figure("tip_jacobian (FK + Jacobian)", in_units(jacobian_stats, overhead),
               jacobian_stats.count);
  if (counter.units_per_tick > 1)
    print("(each reading is a multiple of %lu %s: min/max are +-%lu, means are finer)\n",
          ul(counter.units_per_tick), counter.unit, ul(counter.units_per_tick));
  const HeapCalls heap_total = heap_calls();
  print("heap calls: %lu in the measured region, %lu since start\n",
        ul(heap_after.total() - heap_before.total()), ul(heap_total.total()));

  // Checks.
  if (!all_finite) fail("a sampled state, tip or Jacobian is not finite");
  if (!std::isfinite(pre) || !std::isfinite(mod) || !std::isfinite(servo) || !(pre > 0.0))
    fail("a path length is not finite and positive");
  if (!matches_reference<Scalar>(pre, reference::kPathPredesigned))
    fail("pre-designed path length differs from the host reference");
  if (!matches_reference<Scalar>(mod, reference::kPathModified))
    fail("modified path length differs from the host reference");
  // The 1 kHz polyline passes through every grid point, so it is at least as long, and close.
  if (!(servo >= mod - reference::kAbsoluteToleranceFloat && servo - mod <= 1e-3 * mod))
    fail("1 kHz path length disagrees with the 1501-sample one");
  if (heap_after.total() != heap_before.total()) fail("heap calls in the measured region");
  if (!(tick_stats.sum > 0) || !(jacobian_stats.sum > 0))
    fail("the counter did not advance (DWT under QEMU?)");
  print("sidestep firmware: %s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

}  // namespace

int run() { return run_with<SIDESTEP_FIRMWARE_SCALAR>(); }

}  // namespace sidestep::firmware
