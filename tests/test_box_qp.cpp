// The optimiser's linear algebra: the unblocked Cholesky against Eigen, and the dual active-set
// QP (box_qp.hpp) against random feasible points, hand-solved cases that fill its active set
// (the case that once read past the end of the active-set array), and factorisation failures.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace sidestep::test {
namespace {

using Qp = BoxQp<double, J, kMaxActiveConstraints>;

TEST(Cholesky, SolvesAndInvertsLikeEigen) {
  using Ch = Cholesky<double, J>;
  Rng rng(64);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = rng.integer(1, J);
    Ch::Matrix A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = rng.uniform(-1, 1);
    const Ch::Matrix H = A * A.transpose() + 1e-3 * Ch::Matrix::Identity(n, n);
    Ch c;
    ASSERT_TRUE(c.factor(H));
    const Vec b = rng.vector(n, -1, 1);
    const Vec x = c.solve(b);
    EXPECT_LT((H * x - b).norm(), 1e-9 * (1 + b.norm()) * (1 + H.norm()) * 1e3);
    EXPECT_LT((c.inverse() - H.inverse()).norm(), 1e-8 * (1 + H.inverse().norm()));
    Vec in_place = b;
    c.solve_in_place(in_place);
    EXPECT_EQ(in_place, x);  // the same arithmetic
    Ch::Matrix inv;
    c.inverse(inv);
    EXPECT_EQ(inv, c.inverse());
  }
  Ch c;
  Ch::Matrix bad = -Ch::Matrix::Identity(3, 3);
  EXPECT_FALSE(c.factor(bad));
}

TEST(BoxQp, BeatsEveryRandomFeasiblePoint) {
  Rng rng(62);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = rng.integer(1, 6), m = rng.integer(0, 3);
    Qp::Matrix A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = rng.uniform(-1, 1);
    Qp::Matrix H = A * A.transpose();
    H.diagonal().array() += rng.uniform(1e-4, 1.0);
    const Vec g = rng.vector(n, -1, 1);
    const Vec lo = rng.vector(n, -1.0, -0.05), hi = rng.vector(n, 0.05, 1.0);
    Vec a[kMaxActiveConstraints];
    double b[kMaxActiveConstraints], mu[kMaxActiveConstraints];
    for (int i = 0; i < m; ++i) {
      a[i] = rng.vector(n, -1, 1);
      b[i] = rng.uniform(-0.5, 0.0);  // d = 0 is feasible, so the QP is
    }
    Vec d;
    ASSERT_EQ(Qp::solve(H, g, lo, hi, a, b, m, d, mu), Qp::Outcome::solved);
    auto f = [&](const Vec& x) { return 0.5 * x.dot(H * x) + g.dot(x); };
    for (int i = 0; i < m; ++i) {
      EXPECT_GE(a[i].dot(d) - b[i], -1e-9);
      EXPECT_GE(mu[i], 0.0);
    }
    EXPECT_TRUE((d.array() >= lo.array() - 1e-12).all() && (d.array() <= hi.array() + 1e-12).all());
    for (int k = 0; k < 300; ++k) {
      Vec x(n);
      for (int j = 0; j < n; ++j) x[j] = rng.uniform(lo[j], hi[j]);
      bool ok = true;
      for (int i = 0; i < m; ++i) ok = ok && a[i].dot(x) >= b[i];
      if (ok) {
        EXPECT_LE(f(d), f(x) + 1e-9);
      }
    }
  }
}


// H = I, unconstrained minimum d0 = -2 everywhere, d >= -1, and d_1 - d_2 >= 1/2. The dual
// method first makes all J lower bounds active (each violated by 1, the general row by less),
// which fills the active set to its capacity, then adds the general row, which has to drop the
// bound on d_1: the drop from a full set. Solution by hand: d_1 = -1/2, every other d_j = -1;
// the general row's multiplier is d_1 - d0_1 = 3/2.
TEST(BoxQp, FullActiveSetThenDropIsSolvedByHand) {
  const int n = J;
  const Qp::Matrix H = Qp::Matrix::Identity(n, n);
  const Vec g = Vec::Constant(n, 2.0);
  const Vec lo = Vec::Constant(n, -1.0), hi = Vec::Constant(n, 1.0);
  Vec a[kMaxActiveConstraints];
  double b[kMaxActiveConstraints], mu[kMaxActiveConstraints];
  a[0] = Vec::Zero(n);
  a[0][0] = 1.0;
  a[0][1] = -1.0;
  b[0] = 0.5;
  Vec d;
  ASSERT_EQ(Qp::solve(H, g, lo, hi, a, b, 1, d, mu), Qp::Outcome::solved);
  Vec expected = Vec::Constant(n, -1.0);
  expected[0] = -0.5;
  EXPECT_LT((d - expected).norm(), 1e-12) << d.transpose();
  EXPECT_NEAR(mu[0], 1.5, 1e-12);
}

// The same shape with the general rows spread over every joint pair and random signs: every
// solve fills the set and drops from it; the answer must satisfy the KKT conditions.
TEST(BoxQp, RandomFullSetCasesSatisfyKkt) {
  Rng rng(65);
  const int n = J;
  for (int trial = 0; trial < 200; ++trial) {
    const Qp::Matrix H = Qp::Matrix::Identity(n, n);
    const Vec g = rng.vector(n, 1.5, 3.0);  // d0 in [-3, -1.5]: every lower bound violated
    const Vec lo = Vec::Constant(n, -1.0), hi = Vec::Constant(n, 1.0);
    const int m = rng.integer(1, 3);
    Vec a[kMaxActiveConstraints];
    double b[kMaxActiveConstraints], mu[kMaxActiveConstraints];
    for (int i = 0; i < m; ++i) {
      a[i] = Vec::Zero(n);
      // j < k: the rows order the joints one way, so they never contradict each other (a
      // chain of at most three rows needs a spread of 1.2 < 2, the box's width).
      const int j = rng.integer(0, n - 2), k = rng.integer(j + 1, n - 1);
      a[i][j] = 1.0;
      a[i][k] = -1.0;
      b[i] = rng.uniform(0.05, 0.4);
    }
    Vec d;
    ASSERT_EQ(Qp::solve(H, g, lo, hi, a, b, m, d, mu), Qp::Outcome::solved) << "trial " << trial;
    // Primal feasibility, dual feasibility, stationarity with the box multipliers recovered
    // from the residual, complementarity.
    Vec residual = d + g;  // H d + g
    for (int i = 0; i < m; ++i) {
      EXPECT_GE(a[i].dot(d) - b[i], -1e-9);
      EXPECT_GE(mu[i], 0.0);
      EXPECT_LT(mu[i] * std::abs(a[i].dot(d) - b[i]), 1e-9);
      residual -= mu[i] * a[i];
    }
    for (int j = 0; j < n; ++j) {
      EXPECT_GE(d[j], lo[j] - 1e-12);
      EXPECT_LE(d[j], hi[j] + 1e-12);
      // residual_j = lambda_lo - lambda_hi: positive only at the lower bound, negative only at
      // the upper bound.
      if (residual[j] > 1e-9) {
        EXPECT_NEAR(d[j], lo[j], 1e-9) << "joint " << j;
      }
      if (residual[j] < -1e-9) {
        EXPECT_NEAR(d[j], hi[j], 1e-9) << "joint " << j;
      }
    }
  }
}

TEST(BoxQp, IndefiniteMetricIsRefusedNotUsed) {
  const int n = 3;
  Qp::Matrix H = Qp::Matrix::Identity(n, n);
  H(1, 1) = -1.0;
  const Vec g = Vec::Constant(n, 1.0), lo = Vec::Constant(n, -1.0), hi = Vec::Constant(n, 1.0);
  Vec a[kMaxActiveConstraints];
  double b[kMaxActiveConstraints], mu[kMaxActiveConstraints] = {7.0};
  Vec d;
  EXPECT_EQ(Qp::solve(H, g, lo, hi, a, b, 0, d, mu), Qp::Outcome::not_positive_definite);
  EXPECT_EQ(d, Vec::Zero(n));
  a[0] = Vec::Ones(n);
  b[0] = 0.0;
  EXPECT_EQ(Qp::solve(H, g, lo, hi, a, b, 1, d, mu), Qp::Outcome::not_positive_definite);
  EXPECT_EQ(mu[0], 0.0);
}

// Contradictory rows (d_1 >= 1/2 and -d_1 >= 0) are reported, and d stays inside the box.
TEST(BoxQp, ContradictoryRowsAreReportedInfeasible) {
  const int n = 2;
  const Qp::Matrix H = Qp::Matrix::Identity(n, n);
  const Vec g = Vec::Zero(n), lo = Vec::Constant(n, -1.0), hi = Vec::Constant(n, 1.0);
  Vec a[kMaxActiveConstraints];
  double b[kMaxActiveConstraints], mu[kMaxActiveConstraints];
  a[0] = Vec::Zero(n);
  a[0][0] = 1.0;
  b[0] = 0.5;
  a[1] = Vec::Zero(n);
  a[1][0] = -1.0;
  b[1] = 0.0;
  Vec d;
  EXPECT_EQ(Qp::solve(H, g, lo, hi, a, b, 2, d, mu), Qp::Outcome::infeasible);
  EXPECT_TRUE((d.array() >= lo.array()).all() && (d.array() <= hi.array()).all());
}

// More general rows than the QP holds are refused, not read past its arrays (the sanitizer
// builds run this).
TEST(BoxQp, MoreRowsThanItHoldsAreRefused) {
  const int n = 2;
  const Qp::Matrix H = Qp::Matrix::Identity(n, n);
  const Vec g = Vec::Constant(n, 1.0), lo = Vec::Constant(n, -1.0), hi = Vec::Constant(n, 1.0);
  Vec a[kMaxActiveConstraints + 1];
  double b[kMaxActiveConstraints + 1], mu[kMaxActiveConstraints + 1];
  for (int i = 0; i <= kMaxActiveConstraints; ++i) {
    a[i] = Vec::Zero(n);
    a[i][i % n] = 1.0;
    b[i] = -1.0;
  }
  Vec d;
  EXPECT_EQ(Qp::solve(H, g, lo, hi, a, b, kMaxActiveConstraints + 1, d, mu), Qp::Outcome::infeasible);
  EXPECT_EQ(d, Vec::Zero(n));
  EXPECT_EQ(Qp::solve(H, g, lo, hi, a, b, kMaxActiveConstraints, d, mu), Qp::Outcome::solved);
}

// A clearance row violated by tens of micrometres is a violation in float too. The rows' tolerance
// was 1e3 epsilons absolute (1.2e-4 in float): at d = 0 the row d_0 >= 4e-5 below looked met, the
// QP returned d = 0 as solved, and float descents stalled beside the shell. The answer by hand:
// d = (4e-5, 0), the least move that meets the row.
template <typename S>
void small_violation_is_enforced() {
  using Q = BoxQp<S, J, kMaxActiveConstraints>;
  using V = typename Q::Vector;
  const int n = 2;
  const typename Q::Matrix H = Q::Matrix::Identity(n, n);
  const V g = V::Zero(n), lo = V::Constant(n, S(-1)), hi = V::Constant(n, S(1));
  V a[kMaxActiveConstraints];
  S b[kMaxActiveConstraints], mu[kMaxActiveConstraints];
  a[0] = V::Zero(n);
  a[0][0] = S(1);
  b[0] = S(4e-5);
  V d;
  ASSERT_EQ(Q::solve(H, g, lo, hi, a, b, 1, d, mu), Q::Outcome::solved);
  EXPECT_NEAR(static_cast<double>(d[0]), 4e-5, 4e-5 * 1e-5);
  EXPECT_NEAR(static_cast<double>(d[1]), 0.0, 1e-9);
  EXPECT_GT(static_cast<double>(mu[0]), 0.0);
}
TEST(BoxQp, SmallViolationIsEnforcedInFloatAndDouble) {
  small_violation_is_enforced<float>();
  small_violation_is_enforced<double>();
}

}  // namespace
}  // namespace sidestep::test
