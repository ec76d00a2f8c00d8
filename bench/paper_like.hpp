// The paper_like scenario (host_sim/scenarios/paper_like.json) as constants for the benchmarks.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "paper_like_fixture.hpp"
#include "sidestep/sidestep.hpp"

namespace bench {

// Set-up steps of a benchmark must succeed, or its figures measure something else.
inline void require_ok(sidestep::Status s) {
  if (s == sidestep::Status::ok) return;
  std::fprintf(stderr, "benchmark set-up failed: %s\n", sidestep::to_string(s));
  std::abort();
}

using Vec = sidestep::JointVector<double, sidestep::kMaxJoints>;

// The tests' fixture (tests/paper_like_fixture.hpp) is the one copy of the numbers.
inline const Vec kStart = sidestep::fixture::PaperLike().start;
inline const Vec kGoal = sidestep::fixture::PaperLike().goal;
inline const sidestep::Vec3<double> kCentre = sidestep::fixture::PaperLike().centre;
inline const double kRadius = sidestep::fixture::PaperLike().radius;
inline const double kDuration = sidestep::fixture::PaperLike().duration;

}  // namespace bench
