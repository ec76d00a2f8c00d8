// The discretised problem of one avoidance window (docs/algorithm.md section 6).
//
// Windows never overlap (placement merges them), so a sample is moved by one window at most and
// the problem separates: window w's amplitudes rho_w change only the samples inside it, the two
// segments at its edges, and the clearance and joint limits there. Each window is therefore
// solved on its own, with n <= MaxJoints variables:
//
//   minimise   f(rho) = p_w(rho) - p_w(0) + lambda sum_j A_j^2       (p_w: length over the window)
//   subject to clearance(x_k) >= a at every window sample k
//              lower_j <= q_j(t_k) <= upper_j, |rho_j| <= rho_max   (together: a box on rho)
//              |q'_j(t_k)| <= max_velocity_j, |q''_j(t_k)| <= max_acceleration_j
//
// The joint limits are an exact box because q_j(t_k) = q0_j(t_k) + scale_j rho_j B(u_k) with
// B in [0, 2] depends on rho_j alone; so do q'_j and q''_j (with B' and B''), so the rate
// limits narrow the same box.
//
// evaluate() works on a coarse sub-grid (a fixed number of window samples, evenly spread, so the
// work per evaluation does not grow with N) and returns f, its
// gradient, a Gauss-Newton curvature estimate of the path length, and the clearance linearised at
// the local minima of clearance, each refined on the full grid. verify() checks the full grid.
#pragma once

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <utility>

#include "sidestep/arm_bodies.hpp"
#include "sidestep/kinematics.hpp"
#include "sidestep/obstacles.hpp"
#include "sidestep/sample_grid.hpp"
#include "sidestep/trajectory.hpp"

namespace sidestep {

// Capacity of linearised clearance constraints per evaluation: local minima of clearance plus
// samples pinned by a failed full-grid check.
inline constexpr int kMaxActiveConstraints = 8;
inline constexpr int kMaxPinned = 4;

// Where a clearance constraint sits: a full-grid sample, the obstacle it keeps away from and the
// body that keeps away (ArmBodies: 0 the tool point, 1 + i capsule i).
struct ConstraintSite {
  int sample = 0;
  int obstacle = 0;
  int body = 0;
  bool operator==(const ConstraintSite& o) const {
    return sample == o.sample && obstacle == o.obstacle && body == o.body;
  }
};

// (The NOLINT: clang-tidy 14 reports the loop variable __i0 of the implicit copy of the array
// members as a reserved identifier declared here; it is the compiler's, not this code's.)
template <typename Scalar, int MaxJoints>
struct WindowEvaluation {  // NOLINT(bugprone-reserved-identifier)
  using Vector = JointVector<Scalar, MaxJoints>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, MaxJoints,
                               MaxJoints>;
  Scalar objective = Scalar(0);
  Vector gradient;
  // (The Gauss-Newton curvature goes where the caller asks, see evaluate(): kept here it was
  // 400 bytes in each of the optimiser's two evaluations, copied at every accepted step.)
  // The linearised constraints: value[i] + constraint_gradient[i] . d >= 0 (the QP's rows, as
  // two arrays because that is the form it reads) and where each one sits.
  int constraints = 0;
  Scalar value[kMaxActiveConstraints] = {};           // clearance - target (>= 0 is feasible)
  Vector constraint_gradient[kMaxActiveConstraints];  // d value / d rho
  ConstraintSite site[kMaxActiveConstraints];
  Scalar violation() const {  // sum of constraint violations (the merit's penalty term)
    Scalar v = Scalar(0);
    for (int i = 0; i < constraints; ++i)
      if (value[i] < Scalar(0)) v -= value[i];
    return v;
  }
};

template <typename Scalar>
struct WindowCheck {
  bool feasible = false;
  Scalar length = Scalar(0);         // path length over the window's segments, full grid
  Scalar min_clearance = Scalar(0);  // least clearance over the window's samples (exact
                                     // ellipsoids: a lower bound where above 2 a)
  int worst_sample = -1;             // least-clearance sample
  int worst_obstacle = -1;           // and the obstacle closest there
  int worst_body = 0;                // and the body
};

template <typename Scalar, int MaxJoints, int MaxWindows, int MaxObstacles>
class WindowProblem {
 public:
  using Vector = JointVector<Scalar, MaxJoints>;
  using Evaluation = WindowEvaluation<Scalar, MaxJoints>;
  using Matrix = typename Evaluation::Matrix;  // n x n, at most MaxJoints square
  using Traj = Trajectory<Scalar, MaxJoints, MaxWindows>;

  // traj holds every window (w among them); points outside window w are read from it as they
  // are, so windows solved earlier are seen at their solution.
  // Out of line: inlined into the planner, its vectors sat in the frame under every chain of
  // plan() (Cortex-M7).
  SIDESTEP_NOINLINE void setup(const Robot<Scalar, MaxJoints>& robot,
                               const ObstacleSet<Scalar, MaxObstacles>& obstacles,
                               const ArmBodies<Scalar, MaxJoints>& bodies, const Traj& traj,
                               int w, int samples, int coarse_samples, Scalar clearance,
                               Scalar margin, Scalar rho_max, Scalar lambda) {
    robot_ = &robot;
    obstacles_ = &obstacles;
    bodies_ = &bodies;
    traj_ = &traj;
    window_ = w;
    grid_ = SampleGrid<Scalar>{samples, traj.duration()};
    const Window<Scalar, MaxJoints>& win = traj.window(w);
    first_ = grid_.first_after(win.start);
    last_ = grid_.last_before(win.end());
    clearance_ = clearance;
    target_ = clearance + margin;
    lambda_ = lambda;
    pinned_ = 0;
    coarse_dips_ = false;
    const int n = traj.joints();
    scale_ = traj.amplitude_mode() == Amplitude::relative ? traj.delta() : Vector::Ones(n);
    // Fixed end points of the window's outer segments.
    before_ = tip_position(robot, traj.position(grid_.time(first_ - 1 < 0 ? 0 : first_ - 1)));
    after_ = tip_position(robot, traj.position(grid_.time(last_ + 1 >= samples ? samples - 1
                                                                                : last_ + 1)));
    build_box(rho_max);
    set_coarse_samples(coarse_samples);
  }

  // Switches the coarse grid evaluate() works on (the optimiser probes its starting points on a
  // sparser one): coarse_samples <= 0 or at least the window's sample count is the full grid.
  void set_coarse_samples(int coarse_samples) {
    const int window_samples = last_ - first_ + 1;
    coarse_ = coarse_samples <= 0 || coarse_samples > window_samples ? window_samples
                                                                      : coarse_samples;
    if (coarse_ < 2) coarse_ = window_samples;
    spacing_ = coarse_ > 1 ? Scalar(last_ - first_) / Scalar(coarse_ - 1) : Scalar(1);
    base_length_ = Scalar(0);
    base_length_ = coarse_length(Vector::Zero(joints()));
  }
  int coarse_samples() const { return coarse_; }
  // Whether evaluate() models the tip's dips on the coarse samples themselves (the vertex of the
  // parabola through a coarse minimum and its coarse neighbours, from the coarse pass's own
  // tips and Jacobians) instead of walking to the full-grid minimum and modelling it there. The
  // optimiser's probes take it: they rank basins, and the walks were a large part of their
  // evaluations' work (docs/design.md, "Dips on the probes' coarse samples"). With link
  // capsules every dip keeps the full-grid model (a capsule's gradient needs its own chain,
  // which the coarse pass does not walk, and the tip's dips alone would leave the capsules'
  // to the walk anyway), and so does a window the coarse grid already covers sample by sample.
  // The start-as-answer test reads full_grid_violation(), which asks what evaluate() would
  // without it.
  void set_coarse_dips(bool on) { coarse_dips_ = on; }
  bool coarse_dips() const { return coarse_dips_ && !bodies_->links() && !full_grid(); }
  // The pre-designed path's length over the window on the coarse grid (what the objective is
  // measured from): the scale of its rounding noise.
  Scalar coarse_base_length() const { return base_length_; }

  bool empty() const { return last_ < first_; }
  int first_sample() const { return first_; }
  int last_sample() const { return last_; }
  int joints() const { return traj_->joints(); }
  const Vector& lower() const { return lower_; }
  const Vector& upper() const { return upper_; }
  const Vector& scale() const { return scale_; }
  Scalar target() const { return target_; }
  const ArmBodies<Scalar, MaxJoints>& bodies() const { return *bodies_; }

  // Pins a full-grid sample as a permanent constraint (after a failed check). False when full,
  // and when the site is not one of the window's samples with an obstacle and a body: a check
  // that failed on the box alone (rho not finite, say) names none, and a pin at obstacle -1
  // would index outside the obstacle set at every later evaluation.
  bool pin(int k, int m, int body = 0) {
    if (k < first_ || k > last_ || m < 0 || m >= obstacles_->size() || body < 0 ||
        body >= bodies_->count())
      return false;
    const ConstraintSite site{k, m, body};
    for (int i = 0; i < pinned_; ++i)
      if (pinned_site_[i] == site) return true;
    if (pinned_ >= kMaxPinned) return false;
    pinned_site_[pinned_++] = site;
    return true;
  }
  void clear_pins() { pinned_ = 0; }

  // Tip position and d tip / d rho (3 x n) at full-grid sample k for amplitudes rho. Out of
  // line: its q sat in the frames of evaluate() and tip_distance_at(), both on plan()'s deepest
  // chain, one above the other.
  // consecutive: k follows the sample before in a walk over consecutive samples (the coarse
  // pass, polyline()), whose joints' sin/cos the rotor turns on from there (joint_rotor.hpp).
  SIDESTEP_NOINLINE void tip_at(int k, const Vector& rho, Vec3<Scalar>& x,
                                PositionJacobian<Scalar, MaxJoints>* G,
                                Scalar* bump_out = nullptr, bool consecutive = false) const {
    // Only window w moves sample k (windows do not overlap); its amplitude A_w = scale rho.
    const Scalar t = grid_.time(k);
    const Scalar b = traj_->window_shape(window_, t);
    Vector q;
    configuration_into(t, b, rho, q);
    if (bump_out) *bump_out = b;
    if (consecutive)
      rotor_.turn(*robot_, q);
    else
      rotor_.direct(*robot_, q);
    const auto angles = rotor_.held();
    if (G == nullptr) {
      x = tip_position(*robot_, q, angles);
      return;
    }
    // d q_j / d rho_j = scale_j b
    tip_jacobian(*robot_, q, x, *G, on_axis_, scale_.data(), b, angles);
  }

  // q at full-grid sample k for amplitudes rho: only window w moves it.
  Vector configuration(int k, const Vector& rho) const {
    const Scalar t = grid_.time(k);
    Vector q;
    configuration_into(t, traj_->window_shape(window_, t), rho, q);
    return q;
  }

  // q at time t, where window w's shape is b: predesigned(t) + scale rho b, joint by joint (the
  // same sums in the same order as that expression; as an Eigen expression of dynamic size its
  // loop cost more than the sums it holds).
  void configuration_into(Scalar t, Scalar b, const Vector& rho, Vector& q) const {
    const Scalar S = profile345(t / traj_->duration()).value;
    const int n = joints();
    q.resize(n);
    const Scalar* q0 = traj_->start().data();
    const Scalar* D = traj_->delta().data();
    for (int j = 0; j < n; ++j) q[j] = (q0[j] + D[j] * S) + (scale_[j] * rho[j]) * b;
  }

  // Body `body`'s distance to obstacle m at full-grid sample k for amplitudes rho, with
  // d distance / d rho, and the body's closest point with d point / d rho (3 x n) when asked.
  // The tip and the capsules each have their own frame below the caller's (a shared one would
  // hold the locals of both on plan()'s deepest chain).
  SIDESTEP_ALWAYS_INLINE Scalar body_at(int k, int m, int body, const Vector& rho, Vector* gradient,
                                        Vec3<Scalar>* closest = nullptr,
                                        PositionJacobian<Scalar, MaxJoints>* closest_jacobian =
                                            nullptr) const {
    return body == 0 ? tip_distance_at(k, m, rho, gradient, closest, closest_jacobian)
                     : capsule_distance_at(k, m, body, rho, gradient, closest, closest_jacobian);
  }

  // body_at() for capsule `body` (>= 1).
  SIDESTEP_NOINLINE Scalar capsule_distance_at(int k, int m, int body, const Vector& rho,
                                               Vector* gradient, Vec3<Scalar>* closest,
                                               PositionJacobian<Scalar, MaxJoints>* closest_jacobian) const {
    const Scalar t = grid_.time(k);
    const Scalar b = traj_->window_shape(window_, t);
    // The configuration, the pose, the frames and the gradient in q live in the problem
    // (scratch), not on the stack: this is the deepest call chain of plan() (evaluate, dip,
    // here, the segment distance).
    Vector& q = capsule_q_;
    configuration_into(t, b, rho, q);
    const int n = joints();
    if (gradient == nullptr && closest == nullptr && closest_jacobian == nullptr) {
      rotor_.direct(*robot_, q);  // (the walk the coarse pass and polyline() compile)
      arm_pose(*robot_, q, pose_, rotor_.held());
      return body_distance(*obstacles_, m, *bodies_, body, pose_).distance;
    }
    Frames<Scalar, MaxJoints>& f = body_frames_;
    // The axes and points body_distance_gradient reads: the joints up to the capsule's far end.
    chain_points(*robot_, q, f, bodies_->capsule(body - 1).to);
    Vector& gq = capsule_gradient_;
    const Scalar d = body_distance_gradient(*obstacles_, m, *bodies_, body, f, n, gq, closest,
                                            closest_jacobian);
    // d q_j / d rho_j = scale_j b, joint by joint.
    if (gradient) {
      gradient->resize(n);
      for (int j = 0; j < n; ++j) (*gradient)[j] = gq[j] * (scale_[j] * b);
    }
    if (closest_jacobian)
      for (int j = 0; j < n; ++j) closest_jacobian->col(j) *= scale_[j] * b;
    return d;
  }

  // body_at() for the tip.
  SIDESTEP_NOINLINE Scalar tip_distance_at(int k, int m, const Vector& rho, Vector* gradient,
                                           Vec3<Scalar>* closest,
                                           PositionJacobian<Scalar, MaxJoints>* closest_jacobian) const {
    Vec3<Scalar> x;
    PositionJacobian<Scalar, MaxJoints>& G = tip_jacobian_;
    G.resize(3, joints());
    const bool jac = gradient != nullptr || closest_jacobian != nullptr;
    tip_at(k, rho, x, jac ? &G : nullptr);
    if (closest) *closest = x;
    if (closest_jacobian) *closest_jacobian = G;
    if (!jac) return obstacles_->distance_to(m, x);
    const ClearanceValue<Scalar> cv = obstacles_->distance_gradient(m, x);
    if (gradient) *gradient = G.transpose() * cv.gradient;
    return cv.distance;
  }

  // The least clearance over every body and obstacle at full-grid sample k (the NLopt
  // reference's constraint), with its gradient (that of the closest pair).
  Scalar sample_clearance(int k, const Vector& rho, Vector* gradient) const {
    ArmPose<Scalar, MaxJoints> pose;
    arm_pose(*robot_, configuration(k, rho), pose);
    const ArmClearance<Scalar> c = arm_clearance(*obstacles_, *bodies_, pose);
    if (gradient && c.obstacle >= 0) body_at(k, c.obstacle, c.body, rho, gradient);
    if (gradient && c.obstacle < 0) gradient->setZero(joints());
    return c.distance;
  }

  // The clearance constraint of the dip around full-grid sample k, as a smooth function of rho:
  // the vertex of the parabola through samples k-1, k, k+1 (the continuous-time minimum between
  // samples), with its exact gradient. The lowest sample of a dip jumps from sample to sample as
  // rho changes, so constraining one sample is only piecewise smooth and stalls an SQP; the
  // vertex moves smoothly, and it is never above the lowest of the three samples, so keeping it
  // at the target keeps every sample there too.
  // With the gradient, the three samples are evaluated into the walk's ring (settle() starts it
  // afresh, and add_constraint() is done with it when it returns), so that their gradients sit
  // in the problem: in this frame they were 192 bytes, under the optimiser's metric update and
  // over a capsule's distance (Cortex-M7).
  // (Also with coarse dips: a constraint the optimiser asks for again at a trial point where no
  // coarse dip sits at its site any more takes the full grid's model there. The coarse one, on
  // the site's coarse neighbours, measured with coarse dips in every probe, took the five seed
  // sets from 102 to 111 plans above x1.005 of NLopt, and paper_like at N = 751 from 158 to 284
  // evaluations.)
  Scalar dip(int k, int m, int body, const Vector& rho, Vector* gradient) const {
    Scalar c[3];
    const Vector* g[3] = {nullptr, nullptr, nullptr};
    int count = 0;
    for (int o = -1; o <= 1; ++o) {
      const int kk = k + o;
      if (kk < first_ || kk > last_) continue;
      if (gradient) {
        const WalkSample& w = walk_into(walk_[count], kk, m, body, rho);
        c[count] = w.c;
        g[count] = &w.g;
      } else {
        c[count] = body_at(kk, m, body, rho, nullptr) - target_;
      }
      ++count;
    }
    return dip_vertex(c, g, count, gradient);
  }

  // The dip model on the in-window samples of k - 1, k, k + 1 (count of them, in order, their
  // distances less the target in c, their gradients at g[i] when gradient is asked for: by
  // pointer, so that add_constraint() reads them where the walk left them).
  static Scalar dip_vertex(const Scalar* c, const Vector* const* g, int count, Vector* gradient) {
    if (count == 3) {
      const Scalar den = c[0] - Scalar(2) * c[1] + c[2];
      const Scalar num = c[2] - c[0];
      // Only a convex dip whose vertex lies between the outer samples is interpolated.
      if (den > Scalar(0) && std::abs(num) < Scalar(2) * den) {
        const Scalar v = c[1] - num * num / (Scalar(8) * den);
        if (gradient)  // d num = g2 - g0, d den = g0 - 2 g1 + g2, as one expression
          *gradient = *g[1] - (Scalar(2) * num * den * (*g[2] - *g[0]) -
                               num * num * (*g[0] - Scalar(2) * *g[1] + *g[2])) /
                                  (Scalar(8) * den * den);
        return v;
      }
    }
    int best = 0;  // otherwise the lowest sample itself
    for (int i = 1; i < count; ++i)
      if (c[i] < c[best]) best = i;
    if (gradient) *gradient = *g[best];
    return c[best];
  }

  Vector dip_gradient(int k, int m, int body, const Vector& rho) const {
    Vector g;
    dip(k, m, body, rho, &g);
    return g;
  }

  // Objective, gradient, curvature and linearised constraints on the coarse grid.
  // curvature (optional): receives the Gauss-Newton estimate of the objective's Hessian (as
  // costly as the gradient; the optimiser needs it once per descent, as its first metric, and
  // BFGS refines it from there).
  void evaluate(const Vector& rho, Evaluation& e, Matrix* curvature = nullptr) const {
    coarse_pass(rho, e, curvature);
    // Refine every candidate minimum on the full grid (unless the coarse pass modelled the dips
    // itself, set_coarse_dips), then add the pinned samples.
    const Candidates& cand = candidates_;
    for (int i = 0; i < cand.count && !coarse_dips(); ++i)
      add_constraint(refine(cand.item[i]), cand.item[i].site.obstacle, cand.item[i].site.body, rho, e);
    for (int i = 0; i < pinned_; ++i)
      add_constraint(pinned_site_[i].sample, pinned_site_[i].obstacle, pinned_site_[i].body, rho, e);
  }

  // Right after evaluate(rho) with coarse dips: the violation evaluate() would have found at rho
  // without them. That evaluation's candidates and the pins, walked to their full-grid minima
  // and deduplicated by site as add_constraint() does, their dips' values the same figures.
  SIDESTEP_NOINLINE Scalar full_grid_violation(const Vector& rho) const {
    const Candidates& cand = candidates_;
    int sites = 0;
    Scalar v = Scalar(0);
    for (int i = 0; i < cand.count + pinned_; ++i) {
      const ConstraintSite from = i < cand.count ? cand.item[i].site : pinned_site_[i - cand.count];
      const int k = i < cand.count ? refine(cand.item[i]) : from.sample;
      const ConstraintSite site{settle(k, from.obstacle, from.body, rho), from.obstacle, from.body};
      if (std::find(full_sites_, full_sites_ + sites, site) != full_sites_ + sites) continue;
      if (sites >= kMaxActiveConstraints) break;
      full_sites_[sites++] = site;
      const Scalar value = settled_dip(site, rho, nullptr);
      if (value < Scalar(0)) v -= value;
    }
    return v;
  }

 private:
  // evaluate()'s walk over the coarse samples: the objective, its gradient and curvature, and
  // the candidate dips (in candidates_). Out of line: its locals and Eigen temporaries then sit
  // above the coarse samples' FK alone, not above the dips' walks, plan()'s deepest chain.
  SIDESTEP_NOINLINE void coarse_pass(const Vector& rho, Evaluation& e, Matrix* curvature) const {
    const int n = joints();
    e.gradient.setZero(n);
    if (curvature) curvature->setZero(n, n);
    e.constraints = 0;
    Scalar length = Scalar(0);
    Vec3<Scalar> prev_x = before_;
    // d tip / d rho at the last three coarse samples, in a ring (no copy; coarse sample i in
    // slot i % 3, coarse dips read all three); zero before the window: the samples outside it
    // do not move.
    PositionJacobian<Scalar, MaxJoints>* jac = coarse_jacobian_;
    jac[2].setZero(3, n);
    jac[0].resize(3, n);
    jac[1].resize(3, n);
    const bool direct = coarse_dips();
    Vec3<Scalar> x;
    // Coarse distance history per (body, obstacle) pair for local-minimum detection: c[k-2],
    // c[k-1] (pair b M + m). Each pair has its own dips: where two distances cross, the least of
    // them has a kink that no smooth model follows, while each distance alone is smooth.
    const int m_count = obstacles_->size();
    const int b_count = bodies_->count();
    const int pairs = m_count * b_count;
    Scalar* c_prev2 = history_[0];
    Scalar* c_prev = history_[1];
    for (int i = 0; i < pairs; ++i) c_prev2[i] = c_prev[i] = std::numeric_limits<Scalar>::infinity();
    int k_prev = -1;
    Candidates& cand = candidates_;
    cand.count = 0;
    ArmPose<Scalar, MaxJoints>& pose = pose_;
    rotor_.reset();
    for (int i = 0; i < coarse_; ++i) {
      const int k = coarse_index(i);
      PositionJacobian<Scalar, MaxJoints>& g = jac[i % 3];
      if (bodies_->links()) {
        pose_at(k, rho, pose, g);
        x = pose.tip();
      } else {
        tip_at(k, rho, x, &g, nullptr, true);
      }
      accumulate_segment(x - prev_x, g, jac[(i + 2) % 3], length, e, curvature);
      prev_x = x;
      coarse_x_[i % 3] = x;
      for (int b = 0; b < b_count; ++b) {
        for (int m = 0; m < m_count; ++m) {
          const int pr = b * m_count + m;
          const Scalar c = coarse_distance(m, b, x, pose) - target_;
          if (k_prev >= 0 && c_prev[pr] <= c && c_prev[pr] <= c_prev2[pr]) {
            cand.add(k_prev, m, b, c_prev[pr], c_prev2[pr], c);
            if (direct) add_coarse_tip_dip(i - 1, k_prev, m, c_prev2[pr], c_prev[pr], c, e);
          }
          c_prev2[pr] = c_prev[pr];
          c_prev[pr] = c;
        }
      }
      k_prev = k;
    }
    // The last coarse sample is a candidate when clearance still falls towards the window end.
    for (int pr = 0; pr < pairs && k_prev >= 0; ++pr)
      if (c_prev[pr] <= c_prev2[pr]) {
        cand.add(k_prev, pr % m_count, pr / m_count, c_prev[pr], c_prev2[pr],
                 std::numeric_limits<Scalar>::infinity());
        if (direct)  // (the tip alone: its pairs are the obstacles)
          add_coarse_tip_dip(coarse_ - 1, k_prev, pr, c_prev2[pr], c_prev[pr],
                             std::numeric_limits<Scalar>::infinity(), e);
      }
    jac[coarse_ % 3].setZero();  // the sample after the window
    accumulate_segment(after_ - prev_x, jac[coarse_ % 3], jac[(coarse_ + 2) % 3], length, e,
                       curvature);
    e.objective = length - base_length_;
    // The amplitudes A = scale rho as an expression, not a vector: a vector here sat in this
    // frame, on plan()'s deepest chain.
    e.objective += lambda_ * scale_.cwiseProduct(rho).squaredNorm();
    e.gradient += Scalar(2) * lambda_ * scale_.cwiseProduct(scale_.cwiseProduct(rho));
    if (curvature) curvature->diagonal() += Scalar(2) * lambda_ * scale_.cwiseProduct(scale_);
  }

 public:
  // Full-grid check of window w at rho: clearance >= a at every sample (joint limits hold by the
  // box). Also returns the full-grid path length over the window's segments.
  // As the scans (grid_scan.hpp), it skips the distances where the clearance at the previous
  // sample less how far the bodies moved since is at least a and at least the least clearance
  // evaluated so far: the least clearance and the verdict are those of an exact check.
  // Out of line: inlined into the optimiser (GCC's choice, by the unit's size), its locals sat
  // in the frames of finish() and descend(), on plan()'s deepest chain.
  SIDESTEP_NOINLINE WindowCheck<Scalar> verify(const Vector& rho) const {
    WindowCheck<Scalar> out;
    out.min_clearance = std::numeric_limits<Scalar>::infinity();
    const Scalar exact_below = Scalar(2) * clearance_;
    Scalar previous = -std::numeric_limits<Scalar>::infinity();  // the clearance at pose_
    const bool skipping = skip_pays(*obstacles_, *bodies_);
    out.length = polyline(rho, last_ - first_ + 1, [this](int i) { return first_ + i; },
                          [&](int k, const ArmPose<Scalar, MaxJoints>& pose) {
                            // pose_ (scratch) holds the previous sample's pose.
                            const Scalar skip_above =
                                out.min_clearance > clearance_ ? out.min_clearance : clearance_;
                            Scalar c = skipping && k > first_
                                           ? clearance_from_previous(*bodies_, pose_, pose, previous, skip_above)
                                           : -std::numeric_limits<Scalar>::infinity();
                            if (!(c >= skip_above)) {
                              const ArmClearance<Scalar> ac =
                                  arm_clearance(*obstacles_, *bodies_, pose, exact_below);
                              c = ac.distance;
                              if (c < out.min_clearance) {
                                out.min_clearance = c;
                                out.worst_sample = k;
                                out.worst_obstacle = ac.obstacle;
                                out.worst_body = ac.body;
                              }
                            }
                            if (!skipping) return;
                            previous = c;
                            // What body_displacement reads: the tip, and with capsules every point.
                            pose_.joints = pose.joints;
                            const int from = bodies_->links() ? 0 : pose.joints + 1;
                            for (int i = from; i <= pose.joints + 1; ++i) pose_.point[i] = pose.point[i];
                          },
                          false);
    out.feasible = !(out.min_clearance < clearance_) && within_box(rho);
    return out;
  }

  bool within_box(const Vector& rho) const {
    for (int j = 0; j < rho.size(); ++j)
      if (!(rho[j] >= lower_[j] && rho[j] <= upper_[j])) return false;
    return true;
  }

  // rho held to the box. In place: the optimiser's trial points are clamped where they lie, so
  // that neither the unclamped point nor the clamped copy sits in a descent's frame.
  void clamp_in_place(Vector& rho) const { rho = rho.cwiseMax(lower_).cwiseMin(upper_); }
  Vector clamp(Vector rho) const {
    clamp_in_place(rho);
    return rho;
  }

 private:
  // A coarse local minimum of one obstacle's distance: its coarse sample, and the distance there
  // and at its coarse neighbours (infinite past the window's ends).
  struct Candidate {
    ConstraintSite site;
    Scalar c = Scalar(0), left = Scalar(0), right = Scalar(0);
  };
  // Up to kMaxActiveConstraints - kMaxPinned of them, the deepest kept.
  struct Candidates {
    int count = 0;
    Candidate item[kMaxActiveConstraints - kMaxPinned];
    void add(int k, int m, int b, Scalar ck, Scalar cl, Scalar cr) {
      int slot = count;
      if (count == kMaxActiveConstraints - kMaxPinned) {  // full: replace the shallowest
        slot = 0;
        for (int i = 1; i < count; ++i)
          if (item[i].c > item[slot].c) slot = i;
        if (!(ck < item[slot].c)) return;
      } else {
        ++count;
      }
      item[slot] = Candidate{ConstraintSite{k, m, b}, ck, cl, cr};
    }
  };

  // The segment d = x_k - x_{k-1} with d x / d rho at its two ends (g, prev). Column by column,
  // in a leaf's frame: as matrix expressions the change g - prev, its sideways part and the
  // n x n product were temporaries, 896 bytes of this frame on the Cortex-M7 and plan()'s
  // deepest stack (the same sums in the same order: the plans are the same to the bit).
  SIDESTEP_NOINLINE void accumulate_segment(const Vec3<Scalar>& d,
                                            const PositionJacobian<Scalar, MaxJoints>& g,
                                            const PositionJacobian<Scalar, MaxJoints>& prev,
                                            Scalar& length, Evaluation& e,
                                            Matrix* curvature) const {
    const Scalar len = d.norm();
    length += len;
    if (!(len > Scalar(0))) return;
    const Vec3<Scalar> u = d / len;
    const int n = joints();
    // Hessian of |d| is (I - u u^T) / |d|: the segment resists sideways change only.
    PositionJacobian<Scalar, MaxJoints> side(3, n);
    for (int j = 0; j < n; ++j) {
      const Vec3<Scalar> dd = g.col(j) - prev.col(j);
      e.gradient[j] += dd.dot(u);
      if (curvature) side.col(j) = dd - u * u.dot(dd);
    }
    if (!curvature) return;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) (*curvature)(i, j) += side.col(i).dot(side.col(j)) / len;
  }

  // x to the nearest integer, halves away from zero (std::lround without its library call,
  // which cost 0.8 % of a plan's instructions on the host; |x| is a few thousand at most).
  static int round_to_int(Scalar x) {
    return static_cast<int>(x >= Scalar(0) ? x + Scalar(0.5) : x - Scalar(0.5));
  }

  // The coarse grid is every window sample (short windows, small N, or asked for).
  bool full_grid() const { return coarse_ == last_ - first_ + 1; }

  // Full-grid index of coarse sample i (0 and coarse_ - 1 are the window's end samples).
  int coarse_index(int i) const {
    if (full_grid()) return first_ + i;
    return first_ + round_to_int(Scalar(i) * spacing_);
  }

  // Full-grid sample nearest the least distance around a coarse candidate: the vertex of the
  // parabola through the candidate and its coarse neighbours (their spacing differs by one
  // sample at most, so the even-spacing vertex is close enough to aim the dip model).
  int refine(const Candidate& cand) const {
    const int k = cand.site.sample;
    if (full_grid()) return k;
    Scalar shift = Scalar(0);
    const Scalar l = cand.left, c = cand.c, r = cand.right;
    if (std::isfinite(l) && std::isfinite(r)) {
      const Scalar den = l - Scalar(2) * c + r;
      if (den > Scalar(0)) shift = Scalar(0.5) * (l - r) / den;  // in units of the stride
    } else if (std::isfinite(r)) {
      shift = Scalar(-0.5);
    } else if (std::isfinite(l)) {
      shift = Scalar(0.5);
    }
    // The dip model then looks at this sample and its two neighbours; the full-grid check
    // after convergence catches a dip that slipped between coarse samples.
    const int centre = k + round_to_int(shift * spacing_);
    return centre < first_ ? first_ : (centre > last_ ? last_ : centre);
  }

  // Coarse dips (set_coarse_dips). The tip's dip at coarse sample i (full-grid k) for obstacle
  // m, from the coarse samples i - 1, i, i + 1 themselves (left, mid, right: the coarse pass's
  // figures, infinite past the window, say which exist) with the tips and Jacobians the coarse
  // pass keeps of them. The values are the distances distance_gradient() gives with the
  // gradients (the coarse pass's own for a sphere, to the bit; for a far exact ellipsoid the
  // pass's figure is its bound, which no gradient goes with).
  void add_coarse_tip_dip(int i, int k, int m, Scalar left, Scalar mid, Scalar right,
                          Evaluation& e) const {
    Scalar c[3];
    const Vector* g[3];
    int count = 0;
    const Scalar v[3] = {left, mid, right};
    for (int o = -1; o <= 1; ++o) {
      if (!std::isfinite(v[o + 1])) continue;
      const int slot = (i + o + 3) % 3;
      const ClearanceValue<Scalar> cv = obstacles_->distance_gradient(m, coarse_x_[slot]);
      walk_[count].k = -1;  // (scratch here: no full-grid sample's)
      walk_[count].g = coarse_jacobian_[slot].transpose() * cv.gradient;
      c[count] = cv.distance - target_;
      g[count] = &walk_[count].g;
      ++count;
    }
    if (count == 0) return;  // (mid is finite wherever a candidate is found)
    // A row of e; when the coarse rows are full, in place of the shallowest where deeper (the
    // candidates' rule, on the dips' values).
    const Scalar value = dip_vertex(c, g, count, nullptr);
    int row = e.constraints;
    if (row >= kMaxActiveConstraints - kMaxPinned) {
      row = 0;
      for (int r = 1; r < e.constraints; ++r)
        if (e.value[r] > e.value[row]) row = r;
      if (!(value < e.value[row])) return;
    } else {
      ++e.constraints;
    }
    e.site[row] = ConstraintSite{k, m, 0};
    e.value[row] = dip_vertex(c, g, count, &e.constraint_gradient[row]);
  }

  // Body b's distance to obstacle m on the coarse grid (x: the tip; pose: filled with link
  // collisions). An exact ellipsoid's iteration is spared where its bounding sphere is already
  // far: farther than the target again (and than the two spheres between which the ellipsoid
  // lies are apart), so no step of the descent makes the pair active; the bound, a lower one,
  // stands in there. Its local minima there are inactive constraints at most.
  Scalar coarse_distance(int m, int b, const Vec3<Scalar>& x,
                         const ArmPose<Scalar, MaxJoints>& pose) const {
    if (obstacles_->exact_ellipsoid(m)) {
      const Scalar bound = b == 0 ? (x - (*obstacles_)[m].center).norm() - (*obstacles_)[m].bounding_radius()
                                  : body_distance_bound(*obstacles_, m, *bodies_, b, pose);
      const Vec3<Scalar>& e = (*obstacles_)[m].semi_axes;
      const Scalar spread = e.maxCoeff() - e.minCoeff();
      if (bound - target_ > (target_ > spread ? target_ : spread)) return bound;
    }
    return b == 0 ? obstacles_->distance_to(m, x)
                  : body_distance(*obstacles_, m, *bodies_, b, pose).distance;
  }

  // The pose at full-grid sample k and d tip / d rho (3 x n), in one walk along the chain.
  // The coarse pass's: the rotor turns on from the coarse sample before.
  void pose_at(int k, const Vector& rho, ArmPose<Scalar, MaxJoints>& pose,
               PositionJacobian<Scalar, MaxJoints>& G) const {
    const Scalar t = grid_.time(k);
    const Scalar b = traj_->window_shape(window_, t);
    Vector q;
    configuration_into(t, b, rho, q);
    rotor_.turn(*robot_, q);
    // d q_j / d rho_j = scale_j b
    arm_pose_jacobian(*robot_, q, pose, G, scale_.data(), b, rotor_.held());
  }

  // Body b's distance to obstacle m less the target, with its gradient, at full-grid sample k:
  // kept in a ring of the last kWalkSlots samples settle() saw, so that the dip model reads the
  // samples the walk evaluated instead of evaluating them again.
  static constexpr int kWalkSlots = 4;
  static_assert(kWalkSlots > 3, "a dip's three samples and one slot more (walk_keeping)");
  struct WalkSample {
    int k = -1;
    Scalar c = Scalar(0);
    Vector g;
  };
  const WalkSample& walk_at(int k, int m, int b, const Vector& rho, int& next_slot) const {
    if (const WalkSample* seen = walked(k)) return *seen;
    WalkSample& w = walk_[next_slot];
    next_slot = (next_slot + 1) % kWalkSlots;
    return walk_into(w, k, m, b, rho);
  }
  // The ring's sample k, or null.
  const WalkSample* walked(int k) const {
    const WalkSample* seen = std::find_if(std::begin(walk_), std::end(walk_),
                                          [k](const WalkSample& w) { return w.k == k; });
    return seen != std::end(walk_) ? seen : nullptr;
  }
  // Sample k evaluated into slot w.
  const WalkSample& walk_into(WalkSample& w, int k, int m, int b, const Vector& rho) const {
    w.k = k;
    w.c = body_at(k, m, b, rho, &w.g) - target_;
    return w;
  }

  // The full-grid local minimum of obstacle m's distance next to sample k: the coarse vertex
  // aims within a few samples of it, and the dip model (three neighbouring samples) only
  // follows the minimum when it brackets it. Walks downhill, at most about one coarse spacing.
  // Every sample it sees is evaluated with its gradient once (walk_at): the dip model at the
  // minimum needs that sample and its two neighbours, the last ones the walk saw.
  int settle(int k, int m, int b, const Vector& rho) const {
    for (WalkSample& w : walk_) w.k = -1;
    int slot = 0;
    if (full_grid()) return k;
    Scalar ck = walk_at(k, m, b, rho, slot).c;
    // Downhill to the right, else to the left, else k is the minimum already.
    int dir = 0;
    const Scalar right = k < last_ ? walk_at(k + 1, m, b, rho, slot).c : ck;
    Scalar cn = right;
    if (right < ck) {
      dir = 1;
    } else if (k > first_) {
      cn = walk_at(k - 1, m, b, rho, slot).c;
      if (cn < ck) dir = -1;
    }
    const int limit = static_cast<int>(spacing_) + 1;
    for (int step = 0; dir != 0 && step < limit; ++step) {
      k += dir;
      ck = cn;
      const int next = k + dir;
      if (next < first_ || next > last_) break;
      cn = walk_at(next, m, b, rho, slot).c;
      if (!(cn < ck)) break;
    }
    return k;
  }

  void add_constraint(int k, int m, int b, const Vector& rho, Evaluation& e) const {
    const ConstraintSite site{settle(k, m, b, rho), m, b};
    for (int i = 0; i < e.constraints; ++i)
      if (e.site[i] == site) return;
    if (e.constraints >= kMaxActiveConstraints) return;
    const int i = e.constraints++;
    e.site[i] = site;
    e.value[i] = settled_dip(site, rho, &e.constraint_gradient[i]);
  }

  // dip() at a site settle() just returned, from the walk's samples (the same figures: one
  // body_at each), read where they lie: copies of their gradients sat in evaluate()'s frame,
  // over the walk. Shared by add_constraint() and full_grid_violation(), and inlined into both,
  // so that their frames stay the ones the firmware's stack bound was measured with.
  SIDESTEP_ALWAYS_INLINE Scalar settled_dip(const ConstraintSite& site, const Vector& rho,
                                            Vector* gradient) const {
    Scalar c[3];
    const Vector* g[3];
    int count = 0;
    for (int kk = site.sample - 1; kk <= site.sample + 1; ++kk) {
      if (kk < first_ || kk > last_) continue;
      const WalkSample& w = walk_keeping(kk, site.obstacle, site.body, rho, site.sample);
      c[count] = w.c;
      g[count] = &w.g;
      ++count;
    }
    return dip_vertex(c, g, count, gradient);
  }

  // walk_at() for the dip around `centre`: a sample the walk did not see is evaluated into a
  // slot that holds none of centre - 1 .. centre + 1 (of kWalkSlots = 4 slots one always does),
  // so the samples of this dip already read stay where they are.
  const WalkSample& walk_keeping(int k, int m, int b, const Vector& rho, int centre) const {
    if (const WalkSample* seen = walked(k)) return *seen;
    WalkSample* free = std::find_if(std::begin(walk_), std::end(walk_),
                                    [centre](const WalkSample& w) {
                                      return w.k < centre - 1 || w.k > centre + 1;
                                    });
    if (free == std::end(walk_)) free = &walk_[0];  // not reached: each k holds one slot at most
    return walk_into(*free, k, m, b, rho);
  }

  // The window's tip polyline at rho: from the fixed point before the window through samples
  // index(0) .. index(count - 1) to the fixed point after it. Returns its length; visit(k, pose)
  // sees each sample's pose (the tip alone is filled without link collisions). (evaluate()
  // walks the coarse samples itself: it needs the Jacobians too.) consecutive: the rotor turns
  // the joints' sin/cos on from one sample to the next (the coarse samples); else each sample's
  // are its own, as tip_at() and sample_clearance() compute them (the full-grid check, whose
  // verdict and worst sample are then theirs to the bit).
  template <typename Index, typename Visit>
  Scalar polyline(const Vector& rho, int count, Index index, Visit&& visit,
                  bool consecutive) const {
    Scalar length = Scalar(0);
    Vec3<Scalar> prev = before_;
    // The pose lives in the problem: in verify()'s frame it sat under the distances of every
    // sample, the deepest chain of a plan with capsules and an exact ellipsoid (Cortex-M7).
    ArmPose<Scalar, MaxJoints>& pose = polyline_pose_;
    pose.joints = joints();
    rotor_.reset();
    for (int i = 0; i < count; ++i) {
      const int k = index(i);
      if (bodies_->links()) {
        const Vector q = configuration(k, rho);
        if (consecutive)
          rotor_.turn(*robot_, q);
        else
          rotor_.direct(*robot_, q);
        arm_pose(*robot_, q, pose, rotor_.held());
      } else {
        tip_at(k, rho, pose.point[pose.joints + 1], nullptr, nullptr, consecutive);
      }
      const Vec3<Scalar>& x = pose.tip();
      length += (x - prev).norm();
      prev = x;
      visit(k, std::as_const(pose));
    }
    return length + (after_ - prev).norm();
  }

  Scalar coarse_length(const Vector& rho) const {
    return polyline(rho, coarse_, [this](int i) { return coarse_index(i); },
                    [](int, const ArmPose<Scalar, MaxJoints>&) {}, true);
  }

  // The exact box from |rho| <= rho_max and the joint limits at every window sample.
  void build_box(Scalar rho_max) {
    const int n = joints();
    lower_ = Vector::Constant(n, -rho_max);
    upper_ = Vector::Constant(n, rho_max);
    // Keep a hair inside so rounding in q = q0 + A B cannot step over a limit.
    const Scalar shrink = Scalar(1) - Scalar(64) * std::numeric_limits<Scalar>::epsilon();
    bool limited = false;
    for (int j = 0; j < n; ++j) {
      if (scale_[j] == Scalar(0)) {  // this joint cannot move (relative amplitude, D_j = 0)
        lower_[j] = upper_[j] = Scalar(0);
      } else if (robot_->has_limits(j) || robot_->has_rate_limits(j)) {
        limited = true;
      }
    }
    if (!limited) return;
    const auto narrow = [this, shrink](int j, Scalar r1, Scalar r2) {
      if (r1 > r2) std::swap(r1, r2);
      if (r1 * shrink > lower_[j]) lower_[j] = r1 * shrink;
      if (r2 * shrink < upper_[j]) upper_[j] = r2 * shrink;
    };
    // Sample by sample (one bump and one profile value each), every limited joint at once.
    for (int k = first_; k <= last_; ++k) {
      const Scalar t = grid_.time(k);
      const Scalar bk = traj_->window_shape(window_, t);
      if (bk == Scalar(0)) continue;
      const Vector q0 = traj_->predesigned(t);
      for (int j = 0; j < n; ++j) {
        if (scale_[j] == Scalar(0) || !robot_->has_limits(j)) continue;
        const Scalar b = bk * scale_[j];
        // lo <= q0 + b rho <= hi
        narrow(j, (robot_->joint(j).lower - q0[j]) / b, (robot_->joint(j).upper - q0[j]) / b);
      }
      if (!robot_->rate_limited()) continue;
      // q'_j = D_j S'/T + scale_j rho_j dB/dt, and q''_j likewise: each affine in rho_j alone,
      // so |q'_j| <= v_j and |q''_j| <= a_j at the sample are exact bounds on rho_j too.
      const ShapeValue<Scalar> s0 = traj_->time_profile(t);
      const ShapeValue<Scalar> bw = traj_->window_shape_rates(window_, t);
      for (int j = 0; j < n; ++j) {
        if (scale_[j] == Scalar(0) || !robot_->has_rate_limits(j)) continue;
        const Scalar d = traj_->delta()[j];
        const Scalar v = robot_->joint(j).max_velocity, acc = robot_->joint(j).max_acceleration;
        const Scalar b1 = scale_[j] * bw.d1, b2 = scale_[j] * bw.d2;
        if (b1 != Scalar(0) && std::isfinite(v)) narrow(j, (-v - d * s0.d1) / b1, (v - d * s0.d1) / b1);
        if (b2 != Scalar(0) && std::isfinite(acc))
          narrow(j, (-acc - d * s0.d2) / b2, (acc - d * s0.d2) / b2);
      }
    }
    for (int j = 0; j < n; ++j) {
      if (lower_[j] > Scalar(0)) lower_[j] = Scalar(0);  // rho = 0 is always inside (q0 is)
      if (upper_[j] < Scalar(0)) upper_[j] = Scalar(0);
    }
  }

  const Robot<Scalar, MaxJoints>* robot_ = nullptr;
  const ObstacleSet<Scalar, MaxObstacles>* obstacles_ = nullptr;
  const ArmBodies<Scalar, MaxJoints>* bodies_ = nullptr;
  const Traj* traj_ = nullptr;
  int window_ = 0;
  SampleGrid<Scalar> grid_;
  int first_ = 0, last_ = -1;
  int coarse_ = 0;             // coarse samples of the window
  Scalar spacing_ = Scalar(1);  // full-grid samples between coarse ones (not an integer)
  Scalar clearance_ = Scalar(0), target_ = Scalar(0), lambda_ = Scalar(0);
  Scalar base_length_ = Scalar(0);
  Vector scale_, lower_, upper_;
  Vec3<Scalar> before_ = Vec3<Scalar>::Zero(), after_ = Vec3<Scalar>::Zero();
  int pinned_ = 0;
  ConstraintSite pinned_site_[kMaxPinned];
  // evaluate()'s distance history per (body, obstacle) pair: here, not on its stack.
  static constexpr int kMaxPairs = MaxObstacles * ArmBodies<Scalar, MaxJoints>::kMaxBodies;
  mutable Scalar history_[2][static_cast<std::size_t>(kMaxPairs)] = {};
  // Scratch of evaluate()'s coarse loop and of body_at(): here, not on plan()'s deepest chain.
  // One pose serves both: the coarse loop calls no body_at(), and nothing it fills outlives
  // its sample (which keeps Planner<double> inside the C API's 16 KB).
  mutable ArmPose<Scalar, MaxJoints> pose_;
  mutable PositionJacobian<Scalar, MaxJoints> coarse_jacobian_[3];
  mutable Vec3<Scalar> coarse_x_[3];
  // full_grid_violation()'s sites so far.
  mutable ConstraintSite full_sites_[kMaxActiveConstraints];
  bool coarse_dips_ = false;
  mutable Frames<Scalar, MaxJoints> body_frames_;
  // settle()'s samples, read again by add_constraint(); add_coarse_tip_dip()'s scratch.
  mutable WalkSample walk_[kWalkSlots];
  // evaluate()'s dips, tip_distance_at()'s Jacobian and the points on the joint axes
  // tip_jacobian() keeps until the tip is known: the bottom of plan()'s deepest chain (evaluate,
  // the walk to a dip, the tip's distance, its Jacobian), 584 bytes of it on the Cortex-M7.
  mutable Candidates candidates_;
  mutable PositionJacobian<Scalar, MaxJoints> tip_jacobian_;
  mutable Vec3<Scalar> on_axis_[static_cast<std::size_t>(MaxJoints)];
  // capsule_distance_at()'s configuration and its distance's gradient in q; polyline()'s pose
  // (verify() keeps the previous sample's in pose_).
  mutable Vector capsule_q_, capsule_gradient_;
  mutable ArmPose<Scalar, MaxJoints> polyline_pose_;
  // The joints' sin/cos of tip_at(), pose_at(), polyline() and capsule_distance_at(): turned on
  // along the coarse pass and the coarse polyline, which call nothing else that uses it; filled
  // directly (and the walk forgotten) everywhere else.
  mutable JointRotor<Scalar, MaxJoints> rotor_;
};

}  // namespace sidestep
