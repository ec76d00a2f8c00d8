// The handoff race of test_trajectory_handoff under ThreadSanitizer (built with -fsanitize=thread
// by tests/CMakeLists.txt; any report fails the run). Exit 0: no race, no torn or backward read.
#include <cstdio>

#include "handoff_race.hpp"

int main() {
  const sidestep::test::HandoffRace r = sidestep::test::run_handoff_race(20000);
  std::printf("handoff race: %d publications seen, %d torn, %d backwards, last seen: %s\n",
              r.distinct, r.torn, r.backwards, r.saw_last ? "yes" : "no");
  return r.torn == 0 && r.backwards == 0 && r.saw_last ? 0 : 1;
}
