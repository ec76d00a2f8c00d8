// A small dense Cholesky factorisation, unblocked, for the optimiser's n <= MaxJoints systems.
// Eigen's LLT is blocked for dynamic sizes and keeps a heap fallback for its scratch buffers on
// targets without alloca; at these sizes the plain loop is as fast and needs no scratch at all.
#pragma once

#include <cmath>

#include "sidestep/types.hpp"

namespace sidestep {

template <typename Scalar, int MaxN>
class Cholesky {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxN>;
  using Vector = JointVector<Scalar, MaxN>;

  // Factors A = L L^T. False when A is not (numerically) positive definite.
  [[nodiscard]] bool factor(const Matrix& A) {
    const int n = static_cast<int>(A.rows());
    L_ = A;
    for (int j = 0; j < n; ++j) {
      Scalar d = L_(j, j);
      for (int k = 0; k < j; ++k) d -= L_(j, k) * L_(j, k);
      if (!(d > Scalar(0))) return ok_ = false;
      const Scalar l = std::sqrt(d);
      L_(j, j) = l;
      for (int i = j + 1; i < n; ++i) {
        Scalar s = L_(i, j);
        for (int k = 0; k < j; ++k) s -= L_(i, k) * L_(j, k);
        L_(i, j) = s / l;
      }
      for (int i = 0; i < j; ++i) L_(i, j) = Scalar(0);
    }
    return ok_ = true;
  }

  bool ok() const { return ok_; }

  // x = A^-1 b.
  Vector solve(const Vector& b) const {
    Vector x = b;
    solve_in_place(x);
    return x;
  }
  // x = A^-1 x.
  void solve_in_place(Vector& x) const {
    const int n = static_cast<int>(L_.rows());
    for (int i = 0; i < n; ++i) {  // L y = b
      Scalar s = x[i];
      for (int k = 0; k < i; ++k) s -= L_(i, k) * x[k];
      x[i] = s / L_(i, i);
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T x = y
      Scalar s = x[i];
      for (int k = i + 1; k < n; ++k) s -= L_(k, i) * x[k];
      x[i] = s / L_(i, i);
    }
  }

  // A^-1, column by column.
  Matrix inverse() const {
    Matrix inv;
    inverse(inv);
    return inv;
  }
  // The same into inv, in place: the QP's caller keeps the matrix, so no copy of it sits in the
  // QP's frame.
  void inverse(Matrix& inv) const {
    const int n = static_cast<int>(L_.rows());
    inv.resize(n, n);
    Vector x(n);
    for (int j = 0; j < n; ++j) {
      x.setZero();
      x[j] = Scalar(1);
      solve_in_place(x);
      inv.col(j) = x;
    }
  }

 private:
  Matrix L_;
  bool ok_ = false;
};

}  // namespace sidestep
