// The paper_like scenario (host_sim/scenarios/paper_like.json) as constants: the one copy that
// the C++ tests, the benchmarks and memcheck_plans share. The scenario file itself stays the
// source for host_sim; test_host_sim_loader checks that the file holds these numbers.
#pragma once

#include "sidestep/sidestep.hpp"

namespace sidestep::fixture {

struct PaperLike {
  using Vec = JointVector<double, kMaxJoints>;
  Vec start = joints(1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823);
  Vec goal = joints(-0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599);
  double duration = 15.0;                   // s
  Vec3<double> centre{0.1957, 0.1401, 0.5738};  // the sphere, m
  double radius = 0.0561;                   // m

  Obstacle<double> sphere() const { return Obstacle<double>::sphere(centre, radius); }

  static Vec joints(double a, double b, double c, double d, double e, double f) {
    Vec q(6);
    q << a, b, c, d, e, f;
    return q;
  }
};

}  // namespace sidestep::fixture
