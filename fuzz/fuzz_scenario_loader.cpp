// libFuzzer target: the scenario loader (host_sim/scenario.hpp) on arbitrary bytes. Every input
// is either refused with a one-line message naming the file and the key, or loads into a
// scenario whose robot, obstacles, trajectory and settings the library accepts or refuses with
// a named status. Crashes, sanitizer reports and a load that is ok but inconsistent abort.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "fuzz_support.hpp"
#include "scenario.hpp"
#include "sidestep/sidestep.hpp"



extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const host_sim::LoadResult r = host_sim::parse_scenario(text, "fuzz.json");
  if (!r.ok) {
    // A refusal names the file, then what is wrong: one line.
    SIDESTEP_FUZZ_REQUIRE(r.error.rfind("fuzz.json: ", 0) == 0);
    SIDESTEP_FUZZ_REQUIRE(r.error.find('\n') == std::string::npos);
    return 0;
  }
  const host_sim::Scenario& s = r.scenario;
  SIDESTEP_FUZZ_REQUIRE(s.joints() >= 1 && s.joints() <= sidestep::kMaxJoints);
  host_sim::ObstacleSetD obstacles;
  const sidestep::Status so = host_sim::make_obstacle_set(s, obstacles);
  SIDESTEP_FUZZ_REQUIRE(sidestep::fuzz::named(so));
  host_sim::TrajectoryD traj;
  const sidestep::Status st = host_sim::make_trajectory(s, traj);
  SIDESTEP_FUZZ_REQUIRE(sidestep::fuzz::named(st));
  // What the loader accepted, the planner takes (or refuses by name).
  static auto planner = std::make_unique<sidestep::Planner<double>>();
  const sidestep::Status sc = planner->configure(s.robot.robot, host_sim::planner_settings(s));
  SIDESTEP_FUZZ_REQUIRE(sidestep::fuzz::named(sc));
  return 0;
}
