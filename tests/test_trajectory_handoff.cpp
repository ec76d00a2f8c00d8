// TrajectoryHandoff (trajectory_handoff.hpp): what the reader gets in each order of calls, that
// the trajectory it holds is never written, and a writer and a reader on two threads.
#include <gtest/gtest.h>

#include "handoff_race.hpp"
#include "test_support.hpp"

namespace sidestep::test {
namespace {

using Traj = Trajectory<double, 7, 4>;

Traj numbered(double k) {
  Traj t;
  const Traj::Vector start = Traj::Vector::Constant(3, k);
  EXPECT_EQ(t.configure(start, (start.array() + 1.0).matrix(), 10.0), Status::ok);
  return t;
}

TEST(TrajectoryHandoff, TheReaderGetsTheLatestAndKeepsWhatItHolds) {
  const auto storage = std::make_unique<TrajectoryHandoff<Traj>>();  // fresh on every repeat
  TrajectoryHandoff<Traj>& h = *storage;
  EXPECT_EQ(h.latest(), nullptr);  // nothing published yet
  h.publish(numbered(1));
  const Traj* held = h.latest();
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(held->start()[0], 1.0);
  EXPECT_EQ(h.latest(), held);  // nothing newer: the same one
  // The writer runs ahead: the reader's trajectory stays as it was through any number of
  // publications (they go to the two other slots), until the reader asks again.
  for (int k = 2; k <= 7; ++k) {
    h.publish(numbered(k));
    EXPECT_EQ(held->start()[0], 1.0) << k;
    EXPECT_EQ(held->goal()[2], 2.0) << k;
  }
  const Traj* newest = h.latest();
  ASSERT_NE(newest, nullptr);
  EXPECT_EQ(newest->start()[0], 7.0);  // the latest, not the next in line
  EXPECT_EQ(newest->sample(10.0).q[1], 8.0);
  // Alternating one publication and one read takes every one in turn.
  for (int k = 8; k < 20; ++k) {
    h.publish(numbered(k));
    const Traj* t = h.latest();
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(t->start()[0], k);
  }
}

TEST(TrajectoryHandoff, WriterAndReaderOnTwoThreadsNeverTearATrajectory) {
  const HandoffRace r = run_handoff_race(20000);
  EXPECT_EQ(r.torn, 0);
  EXPECT_EQ(r.backwards, 0);
  EXPECT_TRUE(r.saw_last);
  EXPECT_GE(r.distinct, 1);
}

}  // namespace
}  // namespace sidestep::test
