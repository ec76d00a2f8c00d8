// The link_only scenario (host_sim/scenarios/link_only.json) as constants: a UR5e whose links
// carry capsules and a sphere only the forearm's capsule comes near (the tip keeps 0.20 m). The
// scenario file stays the source for host_sim; test_host_sim_loader checks that it holds these.
#pragma once

#include "sidestep/sidestep.hpp"

namespace sidestep::fixture {

struct LinkOnly {
  using Vec = JointVector<double, kMaxJoints>;
  static constexpr double kRadius[6] = {0.06, 0.05, 0.045, 0.04, 0.035, 0.03};  // m, per link
  Vec start = joints(-1.4888, -0.5744, 1.4259, 1.8125, -0.2424, 1.5171);
  Vec goal = joints(-0.3732, -1.3954, -1.5920, -1.3327, -1.3583, -0.0862);
  double duration = 12.0;                          // s
  Vec3<double> centre{-0.1795, 0.2652, 0.7359};    // the sphere, m
  double radius = 0.0499;                          // m

  Obstacle<double> sphere() const { return Obstacle<double>::sphere(centre, radius); }

  // The UR5e preset with the scenario's link radii.
  template <typename Scalar = double>
  static Robot<Scalar, kMaxJoints> robot() {
    const Robot<Scalar, kMaxJoints> base = ur5e<Scalar, kMaxJoints>();
    DhJoint<Scalar> t[kMaxJoints];
    for (int i = 0; i < 6; ++i) {
      t[i] = base.joint(i);
      t[i].link_radius = static_cast<Scalar>(kRadius[i]);
    }
    Robot<Scalar, kMaxJoints> r;
    const Status st = r.configure(base.convention(), t, 6, base.tool());
    (void)st;
    return r;
  }

  // The scenario's settings: the library's defaults with link collisions on.
  template <typename Scalar = double>
  static PlannerSettings<Scalar> settings() {
    PlannerSettings<Scalar> s;
    s.link_collisions = true;
    return s;
  }

  static Vec joints(double a, double b, double c, double d, double e, double f) {
    Vec q(6);
    q << a, b, c, d, e, f;
    return q;
  }
};

}  // namespace sidestep::fixture
