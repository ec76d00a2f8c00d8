#include "summary.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "checks.hpp"

namespace host_sim {
namespace {

std::string json_text(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "null";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  return v.dump();
}

void print_length(const char* label, const std::optional<double>& length,
                  const std::optional<double>& clearance) {
  std::printf("  %-13s", label);
  if (length && std::isfinite(*length)) {
    std::printf("path length %.6f m", *length);
    if (clearance && std::isfinite(*clearance))
      std::printf(", least tip clearance %.6f m", *clearance);
    std::printf("\n");
  } else {
    std::printf("none\n");
  }
}

void print_scenario(const Scenario& s, const RunResults& r, const SampledTrajectory& pre,
                    const LeastClearance& least) {
  std::printf("scenario %s (%s)\n", s.name.c_str(), s.file.c_str());
  std::printf("  robot %s, %d joints; T = %g s; %zu obstacle%s; %d samples\n",
              s.robot.name.c_str(), s.joints(), s.motion.duration, s.obstacles.size(),
              s.obstacles.size() == 1 ? "" : "s", s.avoidance.samples);
  std::printf("  pre-designed: path length %.6f m", *r.path_length.predesigned);
  if (least.index >= 0 && std::isfinite(least.value)) {
    std::printf(", least tip clearance %.6f m at t = %.3f s (required %g m)\n", least.value,
                pre.t[static_cast<std::size_t>(least.index)], s.avoidance.clearance);
  } else {
    std::printf(", no obstacles\n");
  }
  if (r.rate_limits)
    std::printf("  rate limits: the pre-designed motion needs T >= %.4f s (joint %d, %s)\n",
                r.rate_limits->shortest_duration, r.rate_limits->binding_joint + 1,
                r.rate_limits->binding_limit.c_str());
  if (r.motion.duration_chosen)
    std::printf("  duration: chosen from the limits, T = %.4f s (%.4f s without avoidance; %d plans)\n",
                r.motion.duration, r.motion.duration_without_avoidance.value_or(0.0),
                r.motion.duration_plans);
  const auto cartesian = [](const char* which, const MotionReport::End& e) {
    if (!e.cartesian) return;
    const CartesianEnd& c = *e.cartesian;
    std::printf("  %s: tool point [%.4f, %.4f, %.4f] m%s: inverse kinematics %s, %d iterations, "
                "error %.2g m\n",
                which, c.position.x(), c.position.y(), c.position.z(),
                c.rpy ? " with orientation" : "", sidestep::to_string(c.ik.status),
                c.ik.iterations, c.ik.position_error);
  };
  cartesian("start", r.motion.start);
  cartesian("goal", r.motion.goal);
  std::printf("  status: %s; %zu window%s", r.status.c_str(), r.windows.size(),
              r.windows.size() == 1 ? "" : "s");
  for (const WindowSpan& w : r.windows)
    std::printf(" [%.3f s, +%.3f s]", w.start, w.duration);
  std::printf("\n");
}

void print_replay(const Replay& p) {
  std::printf("  replay at %g Hz, %ld ticks: initial plan (%d obstacle%s known at t = 0) %s; "
              "C2 across replans %s (max error %.3g)\n",
              p.rate_hz, p.ticks, p.initial_obstacles, p.initial_obstacles == 1 ? "" : "s",
              p.initial_status.c_str(), p.c2_ok ? "ok" : "BROKEN", p.c2_max_error);
  for (const ReplayDetection& d : p.detections) {
    std::string ids;
    for (const int i : d.obstacles) ids += (ids.empty() ? "" : ",") + std::to_string(i);
    std::printf("    detection at %.3f s (obstacle %s): replan from %.3f s %s, %d window%s, "
                "%.0f us",
                d.time, ids.c_str(), d.earliest, d.status.c_str(), d.windows_after,
                d.windows_after == 1 ? "" : "s", d.plan_us);
    if (d.least_clearance)
      std::printf("; not avoided: least clearance to it %.6f m at t = %.3f s",
                  *d.least_clearance, d.least_clearance_t ? *d.least_clearance_t : 0.0);
    std::printf("\n");
  }
}

// Baseline, optimised (executed), certified, NLopt and the recorded reference.
void print_figures(const Scenario& s, const RunResults& r) {
  print_length(r.replay ? "baseline (hindsight):" : "baseline:", r.path_length.uniform, r.min_clearance.uniform);
  print_length(r.replay ? "executed:" : "optimised:", r.path_length.optimised, r.min_clearance.optimised);
  if (r.min_clearance.certified && std::isfinite(*r.min_clearance.certified))
    std::printf("  %-13sleast %s clearance %.6f m at every instant, not only the samples\n",
                "certified:", s.avoidance.link_collisions ? "tip and link" : "tip",
                *r.min_clearance.certified);
  if (r.link_clearance) {
    const RunResults::LinkFigures& l = *r.link_clearance;
    const auto least = [](const char* label, const std::optional<RunResults::LinkFigures::Least>& v) {
      if (v && std::isfinite(v->value))
        std::printf("%s %.6f m (joint %d's link, t = %.3f s)", label, v->value, v->joint + 1, v->t);
    };
    std::printf("  links:       least capsule clearance");
    least(" pre-designed", l.predesigned);
    least(l.predesigned ? ", executed" : " executed", l.optimised);
    if (l.checked)
      std::printf("; required %g m\n", l.required);
    else
      std::printf("; NOT kept clear (avoidance.link_collisions is false)\n");
  }
  if (r.path_length.uniform && r.path_length.optimised && *r.path_length.uniform > 0.0)
    std::printf("  optimised / baseline = %.4f\n",
                *r.path_length.optimised / *r.path_length.uniform);
  if (r.nlopt) {
    const NloptFigures& n = *r.nlopt;
    print_length("NLopt:", n.path_length, n.min_clearance);
    std::printf("  NLopt %s from rho = 0: %s%s, %d evaluations, %.0f us; parity gap ",
                n.algorithm.c_str(), n.result.c_str(), n.feasible ? "" : " (INFEASIBLE)",
                n.evaluations, n.time_us);
    if (r.parity_gap)
      std::printf("%+.4f%%\n", 100.0 * *r.parity_gap);
    else
      std::printf("n/a\n");
  }
  double ref = 0.0;
  if (reference_number(s, "optimised", ref)) {
    std::printf("  reference optimised %.6f m; gap ", ref);
    if (r.reference_gap)
      std::printf("%+.4f%%\n", 100.0 * *r.reference_gap);
    else
      std::printf("n/a\n");
  }
}

// Plan time against the budget, the optimiser's counts, notes and checks.
void print_timing_and_checks(const RunResults& r) {
  if (r.timing.clock == "assumed")
    std::printf("  plan time %.1f us (assumed with --assume-plan-us, not measured) vs budget %.0f us: %s\n",
                r.timing.plan_us, r.timing.budget_us, r.timing.within_budget ? "within" : "OVER");
  else
    std::printf("  plan time %.1f us (median of %d, after one untimed plan) vs budget %.0f us: %s\n",
                r.timing.plan_us, r.timing.repeats, r.timing.budget_us,
                r.timing.within_budget ? "within" : "OVER");
  std::printf("  optimiser %s: %d iterations, %d evaluations (worst case %d), %d starts, "
              "%d verifications\n",
              r.optimiser.status.c_str(), r.optimiser.iterations, r.optimiser.evaluations,
              r.optimiser.worst_case_evaluations, r.optimiser.starts, r.optimiser.verifications);
  for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
  std::printf("  checks:\n");
  for (const Check& c : r.checks) {
    std::printf("    %-4s %s: %s (limit %s)%s%s\n", c.skipped ? "SKIP" : c.ok ? "PASS" : "FAIL",
                c.name.c_str(), json_text(c.value).c_str(), json_text(c.limit).c_str(),
                c.note.empty() ? "" : "; ", c.note.c_str());
  }
}

}  // namespace

void print_summary(const Scenario& s, const RunResults& r, const SampledTrajectory& pre,
                   const LeastClearance& least) {
  print_scenario(s, r, pre, least);
  if (r.replay) print_replay(*r.replay);
  print_figures(s, r);
  print_timing_and_checks(r);
}

void print_written(const std::string& dir, bool plots) {
  const std::filesystem::path d(dir);
  std::printf("  wrote %s, %s%s\n", (d / "report.json").string().c_str(),
              (d / "trajectory.csv").string().c_str(),
              plots ? ", plot_data.json, path.png, joints.png, accelerations.png, rates.png, deviation.png, clearance.png"
                    : "");
}

}  // namespace host_sim
