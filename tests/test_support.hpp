// Shared helpers for the test suite: seeded random inputs and central finite differences.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>  // definiteness in checks
#include <Eigen/LU>  // determinants in checks

#include "paper_like_fixture.hpp"
#include "sidestep/sidestep.hpp"

namespace sidestep::test {

constexpr int J = kMaxJoints;
constexpr int W = kMaxWindows;
constexpr int O = kMaxObstacles;
using Vec = JointVector<double, J>;
using RobotD = Robot<double, J>;
using TrajD = Trajectory<double, J, W>;

class Rng {
 public:
  explicit Rng(std::uint32_t seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  Vec vector(int n, double lo, double hi) {
    Vec v(n);
    for (int i = 0; i < n; ++i) v[i] = uniform(lo, hi);
    return v;
  }
  Vec3<double> vec3(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
  // Two draws in one expression (a call's arguments, an overloaded operator's operands) happen
  // in the compiler's order, and GCC's and Clang's differ: the same seed would draw other
  // scenarios in the Release build (GCC) and the sanitizer build (Clang). These draw one value
  // after the other (a braced list's elements are evaluated in order), as Clang did.
  // Each coordinate in its own range, x first.
  Vec3<double> vec3_in(const Vec3<double>& lo, const Vec3<double>& hi) {
    return {uniform(lo.x(), hi.x()), uniform(lo.y(), hi.y()), uniform(lo.z(), hi.z())};
  }
  // A random direction, then a distance in [lo, hi) along it.
  Vec3<double> offset(double lo, double hi) {
    const Vec3<double> direction = vec3(-1, 1).normalized();
    return direction * uniform(lo, hi);
  }

 private:
  std::mt19937 gen_;
};

// The presets in turn: melfa_rv1a, panda, ur5e.
inline RobotD preset(int i) {
  switch (i % 3) {
    case 0: return melfa_rv1a<double, J>();
    case 1: return panda<double, J>();
    default: return ur5e<double, J>();
  }
}

// A random revolute arm: twists drawn from the values real arms use (0, +-pi/2, pi) and from
// arbitrary angles, so both the exact-zero snapping and the general path are exercised.
inline RobotD random_robot(Rng& rng, DhConvention convention, int joints) {
  DhJoint<double> t[J];
  const double special[4] = {0.0, kPi<double> / 2, -kPi<double> / 2, kPi<double>};
  for (int i = 0; i < joints; ++i) {
    t[i].alpha = rng.integer(0, 1) ? special[rng.integer(0, 3)] : rng.uniform(-3.0, 3.0);
    t[i].a = rng.uniform(-0.4, 0.4);
    t[i].d = rng.uniform(-0.4, 0.4);
    t[i].offset = rng.uniform(-3.0, 3.0);
  }
  RobotD r;
  EXPECT_EQ(r.configure(convention, t, joints, rng.vec3(-0.2, 0.2)), Status::ok);
  return r;
}

// The same robot with a link capsule of radius r on every joint, or on the joints `which`
// selects (bit j: joint j).
inline RobotD with_link_radius(const RobotD& robot, double r, unsigned which = ~0u) {
  DhJoint<double> t[J];
  for (int i = 0; i < robot.joints(); ++i) {
    t[i] = robot.joint(i);
    t[i].link_radius = (which >> i) & 1u ? r : -1.0;
  }
  RobotD out;
  EXPECT_EQ(out.configure(robot.convention(), t, robot.joints(), robot.tool()), Status::ok);
  return out;
}

// Random start and goal inside the joint limits less `margin`, and within [-cap, cap].
inline void random_ends(Rng& rng, const RobotD& robot, double margin, double cap, Vec& start,
                        Vec& goal) {
  const int n = robot.joints();
  start.resize(n);
  goal.resize(n);
  for (int j = 0; j < n; ++j) {
    const double lo = std::max(robot.joint(j).lower + margin, -cap);
    const double hi = std::min(robot.joint(j).upper - margin, cap);
    start[j] = rng.uniform(lo, hi);
    goal[j] = rng.uniform(lo, hi);
  }
}

// `planner` configured afresh for the paper_like scenario: the RV-1A, `settings` (default ones
// unless given), its sphere alone (other obstacles removed).
inline Status configure_paper_like(Planner<double>& planner,
                                   const PlannerSettings<double>& settings = {}) {
  const Status st = planner.configure(melfa_rv1a<double, J>(), settings);
  if (st != Status::ok) return st;
  planner.obstacles().clear();
  return planner.obstacles().add(fixture::PaperLike().sphere());
}

// ... and planned: the known plan the robustness tests compare a reused planner with.
inline Status plan_paper_like(Planner<double>& planner,
                              const PlannerSettings<double>& settings = {}) {
  const fixture::PaperLike pl;
  const Status st = configure_paper_like(planner, settings);
  return st != Status::ok ? st : planner.plan(pl.start, pl.goal, pl.duration);
}

// The same windows bit for bit: their count, starts and amplitudes. `where` names the case.
inline void expect_same_windows(const TrajD& a, const TrajD& b, int where) {
  ASSERT_EQ(a.window_count(), b.window_count()) << where;
  for (int w = 0; w < a.window_count(); ++w) {
    EXPECT_EQ(a.window(w).start, b.window(w).start) << where;
    EXPECT_EQ(a.window(w).rho, b.window(w).rho) << where;
  }
}

// Central difference of a scalar function of one variable.
template <typename F>
double central_difference(F&& f, double x, double h) {
  return (f(x + h) - f(x - h)) / (2 * h);
}

}  // namespace sidestep::test
