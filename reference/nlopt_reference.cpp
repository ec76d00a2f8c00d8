#include "nlopt_reference.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <random>
#include <stdexcept>

#include <nlopt.hpp>

namespace sidestep::reference {

namespace {

Vec3<double> tip_at_sample(const PlannerD& planner, int k) {
  const SampleGrid<double> grid{planner.settings().samples, planner.trajectory().duration()};
  if (k < 0) k = 0;
  if (k > grid.samples - 1) k = grid.samples - 1;
  return tip_position(planner.robot(), planner.trajectory().position(grid.time(k)));
}

double objective_thunk(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  return static_cast<WindowNlp*>(data)->objective(x, grad);
}

void constraint_thunk(unsigned m, double* result, unsigned n, const double* x, double* grad,
                      void* data) {
  (void)m;
  (void)n;
  static_cast<WindowNlp*>(data)->constraint_values(result, x, grad);
}

}  // namespace

WindowNlp::WindowNlp(const PlannerD& planner, int w) : planner_(&planner) {
  planner.window_problem(w, problem_);
  first_ = problem_.first_sample();
  last_ = problem_.last_sample();
  n_ = problem_.joints();
  target_ = planner.settings().clearance + PlannerD::margin();
  lambda_ = planner.settings().joint_motion_weight;
  held_ = VectorD::Zero(n_);
  for (int j = 0; j < n_; ++j) {
    if (problem_.lower()[j] < problem_.upper()[j]) {
      free_.push_back(j);
    } else {
      held_[j] = problem_.lower()[j];
    }
  }
  // The fixed ends of the window's two outer segments (outside the window: read from the
  // trajectory as it is).
  before_ = tip_at_sample(planner, first_ - 1);
  after_ = tip_at_sample(planner, last_ + 1);
  const std::size_t m = static_cast<std::size_t>(constraints() > 0 ? constraints() : 0);
  tip_.resize(m);
  jac_.assign(m, PositionJacobian<double, kMaxJoints>::Zero(3, n_));
}

VectorD WindowNlp::expand(const double* x) const {
  VectorD rho = held_;
  for (std::size_t i = 0; i < free_.size(); ++i) rho[free_[i]] = x[i];
  return rho;
}

std::vector<double> WindowNlp::restrict(const VectorD& rho) const {
  std::vector<double> x(free_.size());
  for (std::size_t i = 0; i < free_.size(); ++i) x[i] = rho[free_[i]];
  return x;
}

std::vector<double> WindowNlp::lower() const { return restrict(problem_.lower()); }
std::vector<double> WindowNlp::upper() const { return restrict(problem_.upper()); }

void WindowNlp::update(const double* x, bool need_gradient) {
  const std::size_t nf = free_.size();
  if (cached_ && (cached_gradient_ || !need_gradient) &&
      (nf == 0 || std::memcmp(x_.data(), x, nf * sizeof(double)) == 0))
    return;
  x_.assign(x, x + nf);
  const VectorD rho = expand(x);
  for (int k = first_; k <= last_; ++k) {
    const std::size_t i = static_cast<std::size_t>(k - first_);
    problem_.tip_at(k, rho, tip_[i], need_gradient ? &jac_[i] : nullptr);
  }
  cached_ = true;
  cached_gradient_ = need_gradient;
}

double WindowNlp::objective(const double* x, double* grad) {
  update(x, grad != nullptr);
  const std::size_t nf = free_.size();
  VectorD g = VectorD::Zero(n_);  // d f / d rho over every joint
  double length = 0.0;
  const int m = constraints();
  // Segment i joins point i-1 and point i, points -1 and m being the fixed ends.
  for (int i = 0; i <= m; ++i) {
    const Vec3<double>& a = i == 0 ? before_ : tip_[static_cast<std::size_t>(i - 1)];
    const Vec3<double>& b = i == m ? after_ : tip_[static_cast<std::size_t>(i)];
    const Vec3<double> d = b - a;
    const double len = d.norm();
    length += len;
    if (grad == nullptr || !(len > 0.0)) continue;
    const Vec3<double> u = d / len;
    if (i < m) g.noalias() += jac_[static_cast<std::size_t>(i)].transpose() * u;
    if (i > 0) g.noalias() -= jac_[static_cast<std::size_t>(i - 1)].transpose() * u;
  }
  const VectorD rho = expand(x);
  const VectorD amp = problem_.scale().cwiseProduct(rho);
  double weight = 0.0;
  for (int j = 0; j < n_; ++j) weight += amp[j] * amp[j];
  if (grad != nullptr) {
    g += 2.0 * lambda_ * problem_.scale().cwiseProduct(amp);
    for (std::size_t i = 0; i < nf; ++i) grad[i] = g[free_[i]];
  }
  return length + lambda_ * weight;
}

void WindowNlp::constraint_values(double* result, const double* x, double* grad) {
  update(x, grad != nullptr);
  const std::size_t nf = free_.size();
  const ObstacleSet<double, kMaxObstacles>& obstacles = planner_->obstacles();
  if (problem_.bodies().links()) {
    // Whole arm: the least clearance over every body and obstacle at each sample.
    const VectorD rho = expand(x);
    for (int k = first_; k <= last_; ++k) {
      const std::size_t i = static_cast<std::size_t>(k - first_);
      VectorD dc;
      result[i] = target_ - problem_.sample_clearance(k, rho, grad ? &dc : nullptr);
      if (grad != nullptr)
        for (std::size_t v = 0; v < nf; ++v) grad[i * nf + v] = -dc[free_[v]];
    }
    return;
  }
  for (int k = first_; k <= last_; ++k) {
    const std::size_t i = static_cast<std::size_t>(k - first_);
    if (grad == nullptr) {
      result[i] = target_ - obstacles.clearance(tip_[i]);
      continue;
    }
    const ClearanceValue<double> c = obstacles.clearance_gradient(tip_[i]);
    result[i] = target_ - c.distance;
    const VectorD dc = jac_[i].transpose() * c.gradient;  // d clearance / d rho
    for (std::size_t v = 0; v < nf; ++v) grad[i * nf + v] = -dc[free_[v]];
  }
}

NloptResult solve_window_nlopt(const PlannerD& planner, int w, const VectorD& x0,
                               const NloptOptions& options) {
  NloptResult out;
  const auto t0 = std::chrono::steady_clock::now();
  WindowNlp nlp(planner, w);
  const PlannerD::Problem& p = nlp.problem();
  const VectorD start = x0.size() == p.joints() ? p.clamp(x0) : VectorD(VectorD::Zero(p.joints()));
  std::vector<double> x = nlp.restrict(start);
  out.rho = start;
  if (p.empty()) {
    out.result = "NOT_RUN";
    out.message = "empty window";
  } else if (x.empty()) {
    out.result = "NOT_RUN";
    out.message = "no joint can move";
  } else {
    const unsigned nf = static_cast<unsigned>(x.size());
    double f = 0.0;
    std::unique_ptr<nlopt::opt> opt;
    try {
      opt = std::make_unique<nlopt::opt>(nlopt::LD_SLSQP, nf);
      opt->set_lower_bounds(nlp.lower());
      opt->set_upper_bounds(nlp.upper());
      opt->set_min_objective(objective_thunk, &nlp);
      const std::vector<double> tol(static_cast<std::size_t>(nlp.constraints()),
                                    options.constraint_tol);
      opt->add_inequality_mconstraint(constraint_thunk, &nlp, tol);
      opt->set_xtol_rel(options.xtol_rel);
      opt->set_ftol_rel(options.ftol_rel);
      opt->set_maxeval(options.max_evaluations);
      const nlopt::result r = opt->optimize(x, f);
      out.result = nlopt_result_to_string(static_cast<nlopt_result>(r));
      out.success = r > 0;
    } catch (const nlopt::roundoff_limited& e) {
      out.result = "ROUNDOFF_LIMITED";
      out.message = e.what();
    } catch (const nlopt::forced_stop& e) {
      out.result = "FORCED_STOP";
      out.message = e.what();
    } catch (const std::bad_alloc& e) {
      out.result = "OUT_OF_MEMORY";
      out.message = e.what();
    } catch (const std::invalid_argument& e) {
      out.result = "INVALID_ARGS";
      out.message = e.what();
    } catch (const std::exception& e) {
      out.result = "FAILURE";
      out.message = e.what();
    }
    if (opt) {
      try {
        out.evaluations = opt->get_numevals();
      } catch (const std::exception&) {
        out.evaluations = 0;
      }
    }
    // NLopt leaves its best point in x even when it throws.
    bool finite = true;
    for (double v : x) finite = finite && std::isfinite(v);
    if (finite) out.rho = nlp.expand(x.data());
  }
  out.objective = nlp.objective(nlp.restrict(out.rho).data(), nullptr);
  const WindowCheck<double> check = p.verify(out.rho);
  out.feasible = check.feasible;
  out.length = check.length;
  out.min_clearance = check.min_clearance;
  out.time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

NloptPlanResult solve_plan_nlopt(const PlannerD& planner, const NloptOptions& options,
                                 const std::vector<VectorD>* extra_starts) {
  NloptPlanResult out;
  auto copy = std::make_unique<PlannerD>(planner);
  const int windows = copy->trajectory().window_count();
  const int n = copy->trajectory().joints();
  for (int w = 0; w < windows; ++w) copy->set_window_rho(w, VectorD::Zero(n));
  bool all_feasible = true;
  std::mt19937 rng(options.seed);
  for (int w = 0; w < windows; ++w) {
    NloptResult best = solve_window_nlopt(*copy, w, VectorD::Zero(n), options);
    out.evaluations += best.evaluations;
    out.time_us += best.time_us;
    int chosen = 0;
    const auto consider = [&](const VectorD& x0, int index) {
      NloptResult other = solve_window_nlopt(*copy, w, x0, options);
      out.evaluations += other.evaluations;
      out.time_us += other.time_us;
      if (other.feasible && (!best.feasible || other.length < best.length)) {
        best = other;
        chosen = index;
      }
    };
    if (extra_starts != nullptr && static_cast<std::size_t>(w) < extra_starts->size())
      consider((*extra_starts)[static_cast<std::size_t>(w)], 1);
    if (options.random_starts > 0) {
      PlannerD::Problem p;
      copy->window_problem(w, p);
      for (int i = 0; i < options.random_starts; ++i) {
        VectorD x0(n);
        for (int j = 0; j < n; ++j)
          x0[j] = p.lower()[j] < p.upper()[j]
                      ? std::uniform_real_distribution<double>(p.lower()[j], p.upper()[j])(rng)
                      : p.lower()[j];
        consider(x0, 2 + i);
      }
    }
    all_feasible = all_feasible && best.feasible;
    // Installed even when infeasible, so the report shows what NLopt returned.
    copy->set_window_rho(w, best.rho);
    if (out.result.empty()) {
      out.result = best.result;
    } else if (out.result.find(best.result) == std::string::npos) {
      out.result += "," + best.result;
    }
    out.windows.push_back(best);
    out.chosen_start.push_back(chosen);
  }
  if (windows == 0) out.result = "NOT_RUN";
  const PlannerD::Measurement m = copy->measure();
  out.path_length = m.length;
  out.min_clearance = m.min_clearance;
  out.certified_clearance = m.certified_clearance;
  // The reference solves the sampled problem (its constraints are the samples): judged there.
  out.feasible = all_feasible && copy->feasible_at_samples();
  // ... and, apart, by what the library's ok plans pass (Planner::feasible(): the certificate).
  out.certified = out.feasible && copy->feasible();
  return out;
}

}  // namespace sidestep::reference
