// Handing a planned trajectory to the servo loop while it runs.
//
// plan() writes the planner's trajectory in place, and a successful replan() commits with a plain
// copy of it (about 0.8 KB). A servo interrupt or thread that samples planner.trajectory() while
// either runs can read a trajectory half old and half new. TrajectoryHandoff is the usual
// remedy, a triple buffer: the planning side publishes a copy of each trajectory it will execute,
// the servo side takes the latest at the start of each tick and samples that copy, and neither
// ever waits for the other or sees a torn one. One writer and one reader (an interrupt and the
// main loop on one core, or two threads on two cores); lock-free, no heap: three slots and four
// bytes of indices (2,360 B for the default Trajectory<double> on x86-64).
//
//   writer (planning task):  if (planner.replan(t) == Status::ok)
//                              handoff.publish(planner.trajectory());
//   reader (servo tick):     if (const auto* traj = handoff.latest()) traj->sample(t, state);
#pragma once

#include <atomic>
#include <cstdint>

namespace sidestep {

template <typename Trajectory>
class TrajectoryHandoff {
 public:
  // Writer side: copies `trajectory` into the writer's own slot, then makes that slot the
  // latest. The slot the reader is sampling is never written.
  void publish(const Trajectory& trajectory) {
    slot_[back_] = trajectory;
    // Release: the copy above happens-before the reader's acquire of this index.
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
  }

  // Reader side: the latest published trajectory, or nullptr before the first publish. The
  // pointer stays valid, and what it points to unchanged, until the reader's next latest().
  const Trajectory* latest() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0u) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = previous & kIndex;
      has_front_ = true;
    }
    return has_front_ ? &slot_[front_] : nullptr;
  }

 private:
  // middle_ holds the index of the slot between the two sides, and kFresh when the writer has
  // put a newer trajectory there than the reader last took.
  static constexpr std::uint8_t kIndex = 0x3u;
  static constexpr std::uint8_t kFresh = 0x4u;
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free,
                "the handoff must not need a lock (an interrupt cannot wait for one)");

  Trajectory slot_[3];
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;   // the writer's slot (only the writer touches it)
  std::uint8_t front_ = 2;  // the reader's slot (only the reader touches it)
  bool has_front_ = false;  // the reader has taken a published trajectory
};

}  // namespace sidestep
