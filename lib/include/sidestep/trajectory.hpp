// The modified joint trajectory (docs/algorithm.md section 3, paper eqs. 9-10):
//
//   q_j(t) = qI_j + D_j S(t / T) + sum_w A_wj B(u_w(t)),   u_w(t) = 4 (t - t_w) / T_w
//
// with A_wj = D_j rho_wj (relative, the paper's eq. 10) or A_wj = rho_wj (absolute, erratum E4).
// Storage is fixed at compile time: MaxJoints joints and MaxWindows windows. sample() costs one
// polynomial plus one sin/cos pair per window that contains t: a 1 kHz servo loop can call it
// directly.
#pragma once

#include <cmath>

#include "sidestep/bump.hpp"
#include "sidestep/platform.hpp"
#include "sidestep/profile.hpp"
#include "sidestep/status.hpp"
#include "sidestep/types.hpp"

namespace sidestep {

enum class Amplitude : std::uint8_t { relative, absolute };

constexpr const char* to_string(Amplitude a) {
  return a == Amplitude::relative ? "relative" : "absolute";
}

template <typename Scalar, int MaxJoints>
struct Window {
  Scalar start = Scalar(0);     // t_w (s)
  Scalar duration = Scalar(0);  // T_w (s)
  JointVector<Scalar, MaxJoints> rho;        // the optimisation variables
  JointVector<Scalar, MaxJoints> amplitude;  // A_w: rho scaled by D (relative) or rho itself

  Scalar end() const { return start + duration; }
  // u_w(t); outside [0, 4] the bump is zero.
  Scalar phase(Scalar t) const { return Scalar(4) * (t - start) / duration; }
};

// Joint position and its first three time derivatives.
template <typename Scalar, int MaxJoints>
struct JointState {
  JointVector<Scalar, MaxJoints> q;
  JointVector<Scalar, MaxJoints> qd;
  JointVector<Scalar, MaxJoints> qdd;
  JointVector<Scalar, MaxJoints> qddd;
};

template <typename Scalar, int MaxJoints, int MaxWindows>
class Trajectory {
 public:
  using Vector = JointVector<Scalar, MaxJoints>;
  using WindowType = Window<Scalar, MaxJoints>;
  using State = JointState<Scalar, MaxJoints>;
  static constexpr int kMaxJoints = MaxJoints;
  static constexpr int kMaxWindows = MaxWindows;

  // Sets the pre-designed motion and removes every window.
  Status configure(const Vector& start, const Vector& goal, Scalar duration,
                   Amplitude amplitude = Amplitude::relative) {
    if (start.size() < 1 || start.size() > MaxJoints) return Status::invalid_joint_count;
    if (goal.size() != start.size()) return Status::invalid_joint_count;
    if (!start.allFinite() || !goal.allFinite()) return Status::invalid_value;
    if (!std::isfinite(duration) || !(duration > Scalar(0))) return Status::invalid_duration;
    // Finite ends can still make a motion whose rates overflow (|D| near the largest Scalar, or
    // T tiny): its peak jerk |D| max|S'''| / T^3 (max|S'''| = 60) must be a number, or sample()
    // would hand a servo loop infinities (found by fuzzing).
    const Scalar jerk_scale = Scalar(60) / (duration * duration * duration);
    for (int j = 0; j < start.size(); ++j)
      if (!std::isfinite((goal[j] - start[j]) * jerk_scale)) return Status::invalid_value;
    start_ = start;
    goal_ = goal;
    delta_ = goal - start;
    duration_ = duration;
    amplitude_mode_ = amplitude;
    window_count_ = 0;
    return Status::ok;
  }

  // Adds a window [start, start + duration] with amplitudes rho. The window must lie inside
  // [0, T] (a small relative tolerance absorbs rounding of computed window bounds).
  Status add_window(Scalar start, Scalar duration, const Vector& rho) {
    if (window_count_ >= MaxWindows) return Status::capacity_exceeded;
    const Status s = check_window(start, duration, rho);
    if (s != Status::ok) return s;
    // Snap a window that pokes out by rounding back inside, so nothing moves outside [0, T].
    if (duration > duration_) duration = duration_;
    if (start < Scalar(0)) start = Scalar(0);
    if (start + duration > duration_) start = duration_ - duration;
    WindowType& w = windows_[window_count_];
    w.start = start;
    w.duration = duration;
    ++window_count_;
    set_rho(window_count_ - 1, rho);
    return Status::ok;
  }

  // Replaces the amplitudes of window w (the optimiser's inner loop calls this).
  void set_rho(int w, const Vector& rho) {
    SIDESTEP_ASSERT(w >= 0 && w < window_count_ && rho.size() == joints());
    WindowType& win = windows_[w];
    win.rho = rho;
    if (amplitude_mode_ == Amplitude::relative) {
      win.amplitude = delta_.cwiseProduct(rho);
    } else {
      win.amplitude = rho;
    }
  }

  void clear_windows() { window_count_ = 0; }

  // Keeps windows [0, count) and drops the rest (replanning keeps windows already started).
  void truncate_windows(int count) {
    if (count >= 0 && count < window_count_) window_count_ = count;
  }

  // q, q', q'', q''' of every joint at time t. Before 0 the start is held, after T the goal.
  State sample(Scalar t) const {
    State out;
    sample(t, out);
    return out;
  }

  void sample(Scalar t, State& out) const {
    if (!(t > Scalar(0)) || t >= duration_) {  // hold exactly (NaN t holds the start)
      out.q = t >= duration_ ? goal_ : start_;
      out.qd.setZero(joints());
      out.qdd.setZero(joints());
      out.qddd.setZero(joints());
      return;
    }
    // One pass per joint, scale factors formed once: this runs every servo tick.
    const ShapeValue<Scalar> s = time_profile(t);
    const int n = joints();
    out.q.resize(n);
    out.qd.resize(n);
    out.qdd.resize(n);
    out.qddd.resize(n);
    for (int j = 0; j < n; ++j) {
      const Scalar d = delta_[j];
      out.q[j] = start_[j] + d * s.value;
      out.qd[j] = d * s.d1;
      out.qdd[j] = d * s.d2;
      out.qddd[j] = d * s.d3;
    }
    for (int w = 0; w < window_count_; ++w) {
      const Scalar u = windows_[w].phase(t);
      if (!(u >= Scalar(0) && u < Scalar(4))) continue;  // outside: B and all derivatives are 0
      const ShapeValue<Scalar> b = shape_rates(windows_[w], u);
      for (int j = 0; j < n; ++j) {
        const Scalar a = windows_[w].amplitude[j];
        out.q[j] += a * b.value;
        out.qd[j] += a * b.d1;
        out.qdd[j] += a * b.d2;
        out.qddd[j] += a * b.d3;
      }
    }
  }

  // Position only: the cheapest query, used where the derivatives are not needed.
  Vector position(Scalar t) const {
    Vector q;
    position(t, q);
    return q;
  }
  // The same into q (no copy where q is kept elsewhere, e.g. in a scan's workspace).
  void position(Scalar t, Vector& q) const {
    if (!(t > Scalar(0))) {
      q = start_;
      return;
    }
    if (t >= duration_) {
      q = goal_;
      return;
    }
    q = start_ + delta_ * profile345(t / duration_).value;  // predesigned(t)
    for (int w = 0; w < window_count_; ++w) {
      const Scalar u = windows_[w].phase(t);
      if (u > Scalar(0) && u < Scalar(4)) q += windows_[w].amplitude * bump_value(u);
    }
  }

  // The two terms of q(t), for code that moves one window's amplitudes and keeps the rest (the
  // window problem): q(t) = predesigned(t) + sum_w A_w window_shape(w, t), bit for bit as
  // position() forms it. predesigned: qI + D S(t / T), for 0 < t < T.
  Vector predesigned(Scalar t) const {
    return start_ + delta_ * profile345(t / duration_).value;
  }
  // B(u_w(t)): 0 outside window w.
  Scalar window_shape(int w, Scalar t) const { return bump_value(windows_[w].phase(t)); }

  // The same terms with their time derivatives, as sample() forms them: S(t / T) and its
  // derivatives by t (q0^(i) = D times these), and B(u_w(t)) and its derivatives by t (window
  // w's term is A_w times these; 0 outside the window).
  ShapeValue<Scalar> time_profile(Scalar t) const {
    const Scalar inv_t = Scalar(1) / duration_;
    const ShapeValue<Scalar> s = profile345(t / duration_);
    return {s.value, s.d1 * inv_t, s.d2 * inv_t * inv_t, s.d3 * inv_t * inv_t * inv_t};
  }
  ShapeValue<Scalar> window_shape_rates(int w, Scalar t) const {
    return shape_rates(windows_[w], windows_[w].phase(t));
  }

  int joints() const { return static_cast<int>(start_.size()); }
  int window_count() const { return window_count_; }
  const WindowType& window(int w) const { return windows_[w]; }
  const Vector& start() const { return start_; }
  const Vector& goal() const { return goal_; }
  const Vector& delta() const { return delta_; }
  Scalar duration() const { return duration_; }
  Amplitude amplitude_mode() const { return amplitude_mode_; }

 private:
  // B and its time derivatives at phase u of window win.
  static ShapeValue<Scalar> shape_rates(const WindowType& win, Scalar u) {
    const ShapeValue<Scalar> b = bump(u);
    const Scalar k = Scalar(4) / win.duration;  // du/dt
    return {b.value, b.d1 * k, b.d2 * k * k, b.d3 * k * k * k};
  }

  Status check_window(Scalar start, Scalar duration, const Vector& rho) const {
    if (!std::isfinite(start) || !std::isfinite(duration) || !rho.allFinite())
      return Status::invalid_value;
    if (rho.size() != joints()) return Status::invalid_joint_count;
    const Scalar tol = duration_ * Scalar(1e-5);
    if (!(duration > Scalar(0)) || start < -tol || start + duration > duration_ + tol)
      return Status::invalid_window;
    return Status::ok;
  }

  Vector start_;
  Vector goal_;
  Vector delta_;
  Scalar duration_ = Scalar(1);
  Amplitude amplitude_mode_ = Amplitude::relative;
  int window_count_ = 0;
  WindowType windows_[static_cast<std::size_t>(MaxWindows)];
};

}  // namespace sidestep
