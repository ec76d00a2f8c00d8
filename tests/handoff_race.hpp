// One writer publishing numbered trajectories through a TrajectoryHandoff while one reader takes
// the latest and reads every value of it, as a planning task and a servo loop would. Shared by
// test_trajectory_handoff (GoogleTest) and tsan_trajectory_handoff (the same run under
// ThreadSanitizer, which sees a data race even where the hardware hides the torn read).
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "sidestep/trajectory.hpp"
#include "sidestep/trajectory_handoff.hpp"

namespace sidestep::test {

struct HandoffRace {
  int torn = 0;        // trajectories read with values of two publications
  int backwards = 0;   // a trajectory older than one read before
  int distinct = 0;    // publications the reader saw (of `count`)
  bool saw_last = false;
};

// Trajectory k: every joint starts at k and ends at k + 0.5 over k + 1 s, with one window of
// amplitudes k: a torn copy mixes numbers of two publications.
inline HandoffRace run_handoff_race(int count) {
  using Traj = Trajectory<double, 7, 4>;
  // A fresh handoff each run (on the heap: 2.4 KB, and the test may run repeatedly).
  const auto handoff_storage = std::make_unique<TrajectoryHandoff<Traj>>();
  const auto made_storage = std::make_unique<Traj>();
  TrajectoryHandoff<Traj>& handoff = *handoff_storage;
  Traj& made = *made_storage;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int k = 0; k < count; ++k) {
      const Traj::Vector start = Traj::Vector::Constant(6, k);
      if (made.configure(start, (start.array() + 0.5).matrix(), k + 1.0) != Status::ok ||
          made.add_window(0.0, 0.5, Traj::Vector::Constant(6, k)) != Status::ok)
        break;
      handoff.publish(made);
    }
    done.store(true, std::memory_order_release);
  });
  HandoffRace out;
  double last = -1.0;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    if (const Traj* t = handoff.latest()) {
      const double k = t->start()[0];
      bool same = t->duration() == k + 1.0 && t->window_count() == 1;
      for (int j = 0; j < 6; ++j)
        same = same && t->start()[j] == k && t->goal()[j] == k + 0.5 &&
               t->window(0).rho[j] == k;
      if (!same) ++out.torn;
      if (k < last) ++out.backwards;
      if (k > last) ++out.distinct;
      last = k;
      out.saw_last = k == count - 1;
    }
    if (finished) {
      // One more look after the writer is done: the last publication must be what it gives.
      if (const Traj* t = handoff.latest()) out.saw_last = t->start()[0] == count - 1;
      break;
    }
  }
  writer.join();
  return out;
}

}  // namespace sidestep::test
