// A small dense convex QP, solved exactly by the dual active-set method of Goldfarb and Idnani:
//
//   minimise  1/2 d^T H d + g^T d   subject to  lo <= d <= hi,  a_i^T d >= b_i  (i < m)
//
// H must be positive definite. The method starts at the unconstrained minimum and adds the most
// violated constraint in turn, dropping active ones whose multiplier would turn negative, so the
// multipliers stay dual feasible and every step is exact (no tolerance-driven sweeps: conditioning
// of H does not slow it down). Each constraint is added at most a bounded number of times; the
// loop is capped so the worst case is fixed. The returned d is always inside the box.
#pragma once

#include <cmath>
#include <limits>

#include "sidestep/cholesky.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

template <typename Scalar, int MaxN, int MaxM>
struct BoxQp {
  using Vector = JointVector<Scalar, MaxN>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxN, MaxN>;
  static constexpr int kMaxRows = MaxM + 2 * MaxN;  // general rows, then lower and upper bounds

  // solved: d is the exact minimiser. infeasible: the linearised constraints contradict each
  // other (or the box); step_limit: the step cap was reached. In both, d is the last iterate,
  // clamped into the box: a direction that reduces the violation, for the caller's line search.
  // not_positive_definite: H (or an active set's projected matrix) could not be factored; d = 0.
  enum class Outcome : std::uint8_t { solved, infeasible, step_limit, not_positive_definite };

  // The solver's matrices (about 2 KB for double, 7 joints): the caller keeps them, so that a
  // firmware caller's stack holds none of them (the planner keeps one inside itself).
  struct Workspace {
    Cholesky<Scalar, MaxN> chol, mk;
    Matrix Hinv, M;
    // The active set's data, kept in step with it as constraints come and go (the set changes by
    // one constraint a step, so nothing is formed again): hn[i] = Hinv n_i, and
    // gram[i][j] = n_i . Hinv n_j, the matrix N^T Hinv N of the dual step.
    Vector hn[static_cast<std::size_t>(MaxN)];
    Scalar gram[static_cast<std::size_t>(MaxN)][static_cast<std::size_t>(MaxN)] = {};
  };

  // mu[i] receives the multiplier of general constraint i (0 when inactive). At most MaxM
  // general rows: more are refused as infeasible (d = 0), never read past the arrays.
  [[nodiscard]] static Outcome solve(const Matrix& H, const Vector& g, const Vector& lo, const Vector& hi,
                       const Vector* a, const Scalar* b, int m, Vector& d, Scalar* mu) {
    Workspace w;
    return solve(H, g, lo, hi, a, b, m, d, mu, w);
  }

  [[nodiscard]] static Outcome solve(const Matrix& H, const Vector& g, const Vector& lo, const Vector& hi,
                       const Vector* a, const Scalar* b, int m, Vector& d, Scalar* mu,
                       Workspace& w) {
    const int n = static_cast<int>(g.size());
    if (m < 0 || m > MaxM) {
      d = Vector::Zero(n);
      return Outcome::infeasible;
    }
    const int rows = m + 2 * n;
    for (int i = 0; i < m; ++i) mu[i] = Scalar(0);
    if (!w.chol.factor(H)) {
      d = Vector::Zero(n);
      return Outcome::not_positive_definite;
    }
    w.chol.inverse(w.Hinv);
    const Matrix& Hinv = w.Hinv;
    d.noalias() = -(Hinv * g);
    int active[static_cast<std::size_t>(MaxN)];
    bool is_active[static_cast<std::size_t>(kMaxRows)] = {};
    Scalar u[static_cast<std::size_t>(MaxN) + 1];
    // |n_r| of the general rows (a bound's normal is a unit vector): violations compare scaled.
    Scalar general_scale[static_cast<std::size_t>(MaxM) + 1];  // + 1: MaxM may be 0
    for (int r = 0; r < m; ++r) general_scale[r] = a[r].norm();
    const auto scale = [&general_scale, m](int r) { return r < m ? general_scale[r] : Scalar(1); };
    int k = 0;  // active count
    Outcome outcome = Outcome::step_limit;
    const Scalar eps = Scalar(1e3) * std::numeric_limits<Scalar>::epsilon();
    const int max_steps = 4 * kMaxRows;
    for (int step = 0; step < max_steps; ++step) {
      // Most violated constraint, scaled by its normal's length. A row counts as violated beyond
      // the rounding of its own terms, n_r . d and its right-hand side: eps (1 + |rhs|), as
      // before, was an absolute 1.2e-4 in float, and clearance rows tens of micrometres short
      // were taken as met (float descents then stalled beside the shell).
      int p = -1;
      Scalar worst = Scalar(0);
      const Scalar d_norm = d.norm();
      for (int r = 0; r < rows; ++r) {
        if (is_active[r]) continue;
        const Scalar s = slack(r, d, a, b, lo, hi, m, n);
        const Scalar tol = eps * (std::abs(rhs(r, b, lo, hi, m, n)) + scale(r) * d_norm);
        if (s < -tol && s / scale(r) < worst) {
          worst = s / scale(r);
          p = r;
        }
      }
      if (p < 0) {
        outcome = Outcome::solved;
        break;
      }
      // Primal direction z = Hinv (n_p - N r) and dual direction r = (N' Hinv N)^-1 N' Hinv n_p:
      // hp = Hinv n_p (a column of Hinv for a bound) and N' hp do not change while constraints
      // are dropped for p, and N' Hinv N loses a row and column with each drop.
      const Vector hp = hinv_normal(p, Hinv, a, m, n);
      const Scalar np_hp = dot_normal(p, hp, a, m, n);
      Scalar nt_hp[static_cast<std::size_t>(MaxN)];
      for (int i = 0; i < k; ++i) nt_hp[i] = dot_normal(active[i], hp, a, m, n);
      u[k] = Scalar(0);
      bool added = false;
      for (int inner = 0; inner < max_steps && !added; ++inner) {
        Vector r = Vector::Zero(k);
        Vector z = hp;
        if (k > 0) {
          w.M.resize(k, k);
          for (int i = 0; i < k; ++i)
            for (int j = 0; j < k; ++j) w.M(i, j) = w.gram[i][j];
          // The active normals are independent, so M is positive definite; rounding can still
          // break that for a nearly dependent set, and then the step is not defined.
          if (!w.mk.factor(w.M)) {
            outcome = Outcome::not_positive_definite;
            step = max_steps;
            break;
          }
          for (int i = 0; i < k; ++i) r[i] = nt_hp[i];
          w.mk.solve_in_place(r);
          Vector back = Vector::Zero(n);  // N r, summed as a matrix-vector product sums
          for (int i = 0; i < k; ++i) back += r[i] * w.hn[i];
          z = hp - back;
        }
        // n independent active constraints span the space: no primal move is left, only a
        // change of active set (rounding could otherwise leave a tiny z and overflow the set).
        if (k >= n) z.setZero();
        // Partial step: the first active multiplier to reach zero.
        Scalar t1 = std::numeric_limits<Scalar>::infinity();
        int drop = -1;
        for (int i = 0; i < k; ++i)
          if (r[i] > eps && u[i] / r[i] < t1) {
            t1 = u[i] / r[i];
            drop = i;
          }
        // Full step: constraint p becomes satisfied.
        const Scalar zn = dot_normal(p, z, a, m, n);
        const Scalar t2 = zn > eps * (p < m ? a[p].squaredNorm() : Scalar(1))
                              ? -slack(p, d, a, b, lo, hi, m, n) / zn
                              : std::numeric_limits<Scalar>::infinity();
        const Scalar t = t1 < t2 ? t1 : t2;
        if (!std::isfinite(t)) {
          outcome = Outcome::infeasible;
          step = max_steps;
          break;
        }
        if (std::isfinite(t2)) d += t * z;
        for (int i = 0; i < k; ++i) u[i] -= t * r[i];
        u[k] += t;
        // A full step needs z != 0, which needs k < n <= MaxN (above): the set never overflows.
        if (t2 <= t1) {
          if (k >= MaxN) {  // unreachable by the argument above; refused rather than written
            outcome = Outcome::step_limit;
            step = max_steps;
            break;
          }
          // p joins the set: its column of N' Hinv N is N' hp, its row n_p . Hinv n_i.
          for (int i = 0; i < k; ++i) {
            w.gram[i][k] = nt_hp[i];
            w.gram[k][i] = dot_normal(p, w.hn[i], a, m, n);
          }
          w.gram[k][k] = np_hp;
          w.hn[k] = hp;
          active[k++] = p;
          is_active[p] = true;
          added = true;
        } else {  // drop the constraint whose multiplier reached zero (t1 finite: drop >= 0)
          // u has one entry more than active: u[k] is p's multiplier so far, and it moves down
          // with the others. active stops at k - 1 (with a full set, active[k] is past its end).
          is_active[active[drop]] = false;
          for (int i = drop; i + 1 < k; ++i) {
            active[i] = active[i + 1];
            w.hn[i] = w.hn[i + 1];
            nt_hp[i] = nt_hp[i + 1];
          }
          for (int i = 0; i < k; ++i)
            for (int j = drop; j + 1 < k; ++j) w.gram[i][j] = w.gram[i][j + 1];
          for (int i = drop; i + 1 < k; ++i)
            for (int j = 0; j + 1 < k; ++j) w.gram[i][j] = w.gram[i + 1][j];
          for (int i = drop; i < k; ++i) u[i] = u[i + 1];
          --k;
        }
      }
      if (!added && outcome != Outcome::solved) break;
    }
    for (int i = 0; i < k; ++i)
      if (active[i] >= 0 && active[i] < m) mu[active[i]] = u[i];
    d = d.cwiseMax(lo).cwiseMin(hi);
    return outcome;
  }

 private:
  // Row r's normal n_r: a[r] for a general row, e_j (d_j >= lo_j) or -e_j (-d_j >= -hi_j) for a
  // bound. Its products: Hinv n_r (a signed column of Hinv for a bound) and n_r . v (a signed
  // entry). r is a row index in [0, m + 2n) by construction; the r >= 0 test is for the
  // compiler's bounds analysis, which cannot see that through the active-set array.
  static Vector hinv_normal(int r, const Matrix& Hinv, const Vector* a, int m, int n) {
    if (r >= 0 && r < m) return Hinv * a[r];
    if (r < m + n) return Hinv.col(r - m);
    return -Hinv.col(r - m - n);
  }
  static Scalar dot_normal(int r, const Vector& v, const Vector* a, int m, int n) {
    if (r >= 0 && r < m) return a[r].dot(v);
    return r < m + n ? v[r - m] : -v[r - m - n];
  }
  static Scalar rhs(int r, const Scalar* b, const Vector& lo, const Vector& hi, int m, int n) {
    if (r < m) return b[r];
    return r < m + n ? lo[r - m] : -hi[r - m - n];
  }
  static Scalar slack(int r, const Vector& d, const Vector* a, const Scalar* b, const Vector& lo,
                      const Vector& hi, int m, int n) {
    if (r < m) return a[r].dot(d) - b[r];
    return r < m + n ? d[r - m] - lo[r - m] : hi[r - m - n] - d[r - m - n];
  }
};

}  // namespace sidestep
