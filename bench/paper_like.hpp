// The paper_like scenario (host_sim/scenarios/paper_like.json) as constants for the benchmarks.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "sidestep/sidestep.hpp"

namespace bench {

// Set-up steps of a benchmark must succeed, or its figures measure something else.
inline void require_ok(sidestep::Status s) {
  if (s == sidestep::Status::ok) return;
  std::fprintf(stderr, "benchmark set-up failed: %s\n", sidestep::to_string(s));
  std::abort();
}

using Vec = sidestep::JointVector<double, sidestep::kMaxJoints>;

inline Vec joints6(double a, double b, double c, double d, double e, double f) {
  Vec q(6);
  q << a, b, c, d, e, f;
  return q;
}
inline const Vec kStart = joints6(1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823);
inline const Vec kGoal = joints6(-0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599);
inline const sidestep::Vec3<double> kCentre{0.1957, 0.1401, 0.5738};
constexpr double kRadius = 0.0561;
constexpr double kDuration = 15.0;

}  // namespace bench
