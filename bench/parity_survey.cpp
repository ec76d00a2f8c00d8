// The planner against NLopt LD_SLSQP over seeded random scenarios, side by side in one process:
// for each sample count N, the distributions (median, p95, max) of plan time / NLopt time and of
// library length / NLopt length, where NLopt solves the same windows from rho = 0. A benchmark,
// not a test: it reads the wall clock and prints figures (docs/design.md quotes them).
//
//   parity_survey [--scenarios K] [--samples N,N,...] [--seed S | --seeds S:K,S:K,...] [--baseline]
//
// --seeds runs each seed S with K scenarios per robot (for it, instead of --scenarios), prints
// each seed's table, then the table of all of them together and one line of totals. A change is
// judged on several seed sets, seen and unseen: which basin a plan ends in reshuffles from seed
// to seed, and the counts above x1.005 of one set move by about ten per cent with it
// (docs/measurements.md, session 22).
//
// SURVEY_MAX_STARTS, SURVEY_MAX_EVALUATIONS, SURVEY_PROBE_ITERATIONS, SURVEY_FINALISTS, SURVEY_COARSE_SAMPLES,
// SURVEY_MAX_ITERATIONS and SURVEY_OBJECTIVE_TOLERANCE in the
// environment override the optimiser's budget settings; SURVEY_RATE_LIMITS=F gives every joint
// velocity and acceleration limits F times the pre-designed motion's peaks. SURVEY_LINKS=R gives
// every link a capsule of radius R (m) with link collisions on, and puts every other sphere
// beside a random link (of at least 10 cm) instead of the tip's path: the whole-arm survey.
// --baseline also counts plans longer than the one-common-rho baseline (slow: 2^n subsets).
// SURVEY_CSV=FILE appends one row per scenario (N, robot, attempt, the library's status, length,
// time, evaluations and certificate retries, NLopt's feasibility, length and time, the seed,
// and 1 where NLopt's answer also passes the certificate between the samples), so that two
// builds can be compared scenario by scenario: a scenario is named by its draw (seed, robot,
// attempt), which does not depend on what the planner answers. SURVEY_FLOAT=1 also plans
// every scenario with Planner<float> (the same scenario cast, as the Cortex-M4F build plans it)
// and reports its length against NLopt's (double) and its evaluations on a second line per N.
// SURVEY_DUMP=R:A prints draw A of robot R (a CSV row's robot and attempt) at every N: its start,
// goal and spheres, as tests/test_parity.cpp's dumped cases hold them.
//
// Scenarios: melfa_rv1a, panda and ur5e in turn; random start and goal inside the limits, T =
// 15 s, one to three spheres near the pre-designed tip path at random times in [4, 11] s.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "nlopt_reference.hpp"
#include "paper_like.hpp"
#include "sidestep/sidestep.hpp"

namespace {

using namespace sidestep;
using PlannerD = Planner<double>;
using Vec = PlannerD::Vector;
using Clock = std::chrono::steady_clock;
using bench::require_ok;

struct Figures {
  std::vector<double> time_ratio, length_ratio, plan_us, nlopt_us, evaluations;
  // Per plan of length_ratio: whether NLopt's answer also passes the library's certificate
  // between the samples (1) or dips below a there (0): NLopt's constraints are the samples.
  std::vector<double> reference_certified;
  int scenarios = 0, both_ok = 0, library_only = 0, nlopt_only = 0, neither = 0, above_baseline = 0;
  // SURVEY_FLOAT: the float plan's length / NLopt's where both are ok, its evaluations, and the
  // scenarios where NLopt is feasible and the float plan is not ok.
  std::vector<double> float_length_ratio, float_evaluations;
  int float_failed = 0;
};

// The scenario planner holds, planned again in float (robot, settings and obstacles cast).
Status plan_float(const PlannerD& planner, const PlannerSettings<double>& settings,
                  const Vec& start, const Vec& goal, Planner<float>& out) {
  Robot<float, kMaxJoints> robot;
  require_ok(planner.robot().cast_into(robot));
  require_ok(out.configure(robot, settings.cast<float>()));
  out.obstacles().clear();
  for (int i = 0; i < planner.obstacles().size(); ++i)
    require_ok(out.obstacles().add(planner.obstacles()[i].cast<float>()));
  return out.plan(start.cast<float>(), goal.cast<float>(), 15.0f);
}

// b's scenarios added to a's (the same N).
void merge(Figures& a, const Figures& b) {
  const auto append = [](std::vector<double>& to, const std::vector<double>& from) {
    to.insert(to.end(), from.begin(), from.end());
  };
  append(a.time_ratio, b.time_ratio);
  append(a.length_ratio, b.length_ratio);
  append(a.plan_us, b.plan_us);
  append(a.nlopt_us, b.nlopt_us);
  append(a.evaluations, b.evaluations);
  append(a.reference_certified, b.reference_certified);
  append(a.float_length_ratio, b.float_length_ratio);
  append(a.float_evaluations, b.float_evaluations);
  a.scenarios += b.scenarios;
  a.both_ok += b.both_ok;
  a.library_only += b.library_only;
  a.nlopt_only += b.nlopt_only;
  a.neither += b.neither;
  a.above_baseline += b.above_baseline;
  a.float_failed += b.float_failed;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(i == 0 ? 0 : i - 1, v.size() - 1)];
}

double median_time_us(PlannerD& planner, const Vec& start, const Vec& goal, Status& st) {
  double best[3];
  for (double& b : best) {
    const auto t0 = Clock::now();
    st = planner.plan(start, goal, 15.0);
    b = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }
  std::sort(best, best + 3);
  return best[1];
}

Figures survey(int samples, int per_robot, unsigned seed, bool with_baseline, std::FILE* csv) {
  Figures f;
  const Robot<double, kMaxJoints> robots[3] = {melfa_rv1a<double, kMaxJoints>(),
                                               panda<double, kMaxJoints>(),
                                               ur5e<double, kMaxJoints>()};
  std::mt19937 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  PlannerSettings<double> settings;
  settings.samples = samples;
  // Optimiser budget overrides, for trying settings side by side (defaults otherwise).
  const auto env = [](const char* name, int& field) {
    if (const char* v = std::getenv(name)) field = std::atoi(v);
  };
  env("SURVEY_MAX_STARTS", settings.max_starts);
  env("SURVEY_MAX_EVALUATIONS", settings.max_evaluations);
  env("SURVEY_PROBE_ITERATIONS", settings.probe_iterations);
  env("SURVEY_FINALISTS", settings.finalists);
  env("SURVEY_COARSE_SAMPLES", settings.coarse_samples);
  env("SURVEY_PROBE_SAMPLES", settings.probe_samples);
  env("SURVEY_MAX_ITERATIONS", settings.max_iterations);
  if (const char* v = std::getenv("SURVEY_OBJECTIVE_TOLERANCE")) settings.objective_tolerance = std::atof(v);
  auto planner = std::make_unique<PlannerD>();
  auto planner_float = std::make_unique<Planner<float>>();
  const bool with_float = std::getenv("SURVEY_FLOAT") != nullptr;
  for (int r = 0; r < 3; ++r) {
    const Robot<double, kMaxJoints>& robot = robots[r];
    const int n = robot.joints();
    int made = 0, attempts = 0;
    while (made < per_robot && attempts < 50 * per_robot) {
      ++attempts;
      Vec start(n), goal(n);
      for (int j = 0; j < n; ++j) {
        start[j] = uniform(robot.joint(j).lower + 0.1, robot.joint(j).upper - 0.1);
        goal[j] = uniform(robot.joint(j).lower + 0.1, robot.joint(j).upper - 0.1);
      }
      Trajectory<double, kMaxJoints, kMaxWindows> pre;
      require_ok(pre.configure(start, goal, 15.0));
      // SURVEY_RATE_LIMITS=F: every joint limited to F times the pre-designed motion's peak
      // velocity and acceleration (at least 0.05), so the limits narrow the box of every window.
      Robot<double, kMaxJoints> limited = robot;
      const char* links = std::getenv("SURVEY_LINKS");
      if (links) {
        DhJoint<double> rows[kMaxJoints];
        for (int j = 0; j < n; ++j) {
          rows[j] = robot.joint(j);
          rows[j].link_radius = std::atof(links);
        }
        require_ok(limited.configure(robot.convention(), rows, n, robot.tool()));
        settings.link_collisions = true;
      }
      if (const char* v = std::getenv("SURVEY_RATE_LIMITS")) {
        const double factor = std::atof(v);
        DhJoint<double> rows[kMaxJoints];
        for (int j = 0; j < n; ++j) {
          const double d = std::abs(goal[j] - start[j]);
          rows[j] = limited.joint(j);
          rows[j].max_velocity = std::max(0.05, factor * kPeakVelocityFactor * d / 15.0);
          rows[j].max_acceleration = std::max(0.05, factor * kPeakAccelerationFactor * d / 225.0);
        }
        require_ok(limited.configure(robot.convention(), rows, n, robot.tool()));
      }
      require_ok(planner->configure(limited, settings));
      planner->obstacles().clear();  // configure keeps the obstacles: this is a new scenario
      const int obstacles = 1 + static_cast<int>(rng() % 3);
      for (int i = 0; i < obstacles; ++i) {
        Vec3<double> x = tip_position(robot, pre.position(uniform(4.0, 11.0)));
        if (links && i % 2 == 0) {  // beside a link: a point of its axis, off it by the radii
          ArmPose<double, kMaxJoints> pose;
          arm_pose(robot, pre.position(uniform(4.0, 11.0)), pose);
          const int j = static_cast<int>(rng() % static_cast<unsigned>(n));
          const Vec3<double> A = pose.point[j + 1], B = pose.point[j + 2];
          if ((B - A).norm() > 0.1)
            x = A + uniform(0.2, 0.8) * (B - A) +
                (B - A).normalized().unitOrthogonal() * (std::atof(links) + 0.04);
        }
        Vec3<double> dir(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
        dir.normalize();
        require_ok(planner->obstacles().add(
            Obstacle<double>::sphere(x + dir * uniform(0.0, 0.05), uniform(0.02, 0.06))));
      }
      Status st = Status::ok;
      const double us = median_time_us(*planner, start, goal, st);
      // "robot:attempt", as the CSV names a scenario (the draw, not the count of those kept):
      // its numbers.
      if (const char* dump = std::getenv("SURVEY_DUMP")) {
        const char* colon = std::strchr(dump, ':');
        if (colon != nullptr && std::atoi(dump) == r && std::atoi(colon + 1) == attempts) {
          std::printf("dump seed %u robot %d attempt %d samples %d\n", seed, r, attempts, samples);
          for (int j = 0; j < n; ++j) std::printf("%.17g %.17g\n", start[j], goal[j]);
          for (int i = 0; i < planner->obstacles().size(); ++i)
            std::printf("sphere %.17g %.17g %.17g %.17g\n", planner->obstacles()[i].center.x(),
                        planner->obstacles()[i].center.y(), planner->obstacles()[i].center.z(),
                        planner->obstacles()[i].bounding_radius());
        }
      }
      if (st == Status::start_in_collision || st == Status::goal_in_collision ||
          planner->statistics().windows == 0)
        continue;
      ++made;
      ++f.scenarios;
      const reference::NloptPlanResult nl = reference::solve_plan_nlopt(*planner);
      const bool ok = st == Status::ok;
      if (with_float && nl.feasible) {
        if (plan_float(*planner, settings, start, goal, *planner_float) == Status::ok) {
          f.float_length_ratio.push_back(
              static_cast<double>(planner_float->statistics().optimised_length) / nl.path_length);
          f.float_evaluations.push_back(planner_float->statistics().evaluations);
          if (std::getenv("SURVEY_VERBOSE") && f.float_length_ratio.back() > 1.005)
            std::printf("  N %d robot %d attempt %d: float length ratio %.5f (double %.5f), %d "
                        "evaluations, %d windows\n",
                        samples, r, attempts, f.float_length_ratio.back(),
                        ok ? planner->statistics().optimised_length / nl.path_length : 0.0,
                        planner_float->statistics().evaluations,
                        planner_float->statistics().windows);
        } else {
          ++f.float_failed;
        }
      }
      if (csv)
        std::fprintf(csv, "%d,%d,%d,%s,%.12g,%.1f,%d,%d,%d,%.12g,%.1f,%u,%d\n", samples, r,
                     attempts, to_string(st), planner->statistics().optimised_length, us,
                     planner->statistics().evaluations, planner->statistics().certificate_retries,
                     nl.feasible ? 1 : 0, nl.path_length, nl.time_us, seed, nl.certified ? 1 : 0);
      if (ok && nl.feasible) {
        ++f.both_ok;
        f.length_ratio.push_back(planner->statistics().optimised_length / nl.path_length);
        if (std::getenv("SURVEY_VERBOSE") && f.length_ratio.back() > 1.005)
          std::printf("  N %d robot %d attempt %d: length ratio %.5f, %d evaluations, %d windows\n",
                      samples, r, attempts, f.length_ratio.back(), planner->statistics().evaluations,
                      planner->statistics().windows);
        f.time_ratio.push_back(us / nl.time_us);
        f.plan_us.push_back(us);
        f.nlopt_us.push_back(nl.time_us);
        f.evaluations.push_back(planner->statistics().evaluations);
        f.reference_certified.push_back(nl.certified ? 1.0 : 0.0);
      } else if (ok) {
        ++f.library_only;
      } else if (nl.feasible) {
        ++f.nlopt_only;
        if (std::getenv("SURVEY_VERBOSE"))
          std::printf("  N %d robot %d attempt %d: library %s (NLopt feasible), %d certificate "
                      "retries, least clearance %.7f, certified %.7f\n",
                      samples, r, attempts, to_string(st), planner->statistics().certificate_retries,
                      planner->statistics().min_clearance, planner->statistics().certified_clearance);
      } else {
        ++f.neither;
      }
      if (ok && with_baseline) {
        // Window by window: the plan's window length against the best one-common-rho path.
        for (int w = 0; w < planner->trajectory().window_count(); ++w) {
          PlannerD::Problem p;
          planner->window_problem(w, p);
          const auto b = uniform_baseline(p, settings.rho_max);
          if (b.feasible && p.verify(planner->trajectory().window(w).rho).length > b.length * (1 + 1e-9)) {
            ++f.above_baseline;
            break;
          }
        }
      }
    }
  }
  return f;
}

long count_above(const std::vector<double>& v, double x) {
  return static_cast<long>(std::count_if(v.begin(), v.end(), [&](double r) { return r > x; }));
}

// Plans above x of NLopt's length where NLopt's answer passes the certificate too: the same
// problem on both sides, where the rest compare a certified answer with one that may dip
// between the samples.
long count_above_certified(const Figures& f, double x) {
  long count = 0;
  for (std::size_t i = 0; i < f.length_ratio.size(); ++i)
    if (f.length_ratio[i] > x && f.reference_certified[i] > 0.5) ++count;
  return count;
}

void print_header(const char* title) {
  std::printf("%s\n", title);
  std::printf("%6s %5s %6s | %-27s | %-27s | %9s %9s %6s | %s\n", "N", "n", "both", "time ratio med/p95/max",
              "length ratio med/p95/max", "plan us", "nlopt us", "evals",
              "lib-only/nlopt-only/neither, >baseline, >1.005, >1.01; NLopt's answer certified: "
              "of both ok, >1.005, >1.01");
}

void print_row(int N, const Figures& f) {
  std::printf("%6d %5d %6d | %8.4f %8.4f %8.4f | %8.5f %8.5f %8.5f | %9.0f %9.0f %6.0f | %d/%d/%d, "
              "%d, %ld, %ld; %ld, %ld, %ld\n",
              N, f.scenarios, f.both_ok, quantile(f.time_ratio, 0.5), quantile(f.time_ratio, 0.95),
              quantile(f.time_ratio, 1.0), quantile(f.length_ratio, 0.5),
              quantile(f.length_ratio, 0.95), quantile(f.length_ratio, 1.0),
              quantile(f.plan_us, 0.5), quantile(f.nlopt_us, 0.5), quantile(f.evaluations, 0.5),
              f.library_only, f.nlopt_only, f.neither, f.above_baseline,
              count_above(f.length_ratio, 1.005), count_above(f.length_ratio, 1.01),
              count_above(f.reference_certified, 0.5), count_above_certified(f, 1.005),
              count_above_certified(f, 1.01));
  if (!f.float_length_ratio.empty() || f.float_failed > 0) {
    std::printf("%6s float: %d ok, %d not ok where NLopt is feasible | length ratio %8.5f %8.5f "
                "%8.5f | evals %4.0f | >1.005 %ld, >1.01 %ld\n",
                "", static_cast<int>(f.float_length_ratio.size()), f.float_failed,
                quantile(f.float_length_ratio, 0.5), quantile(f.float_length_ratio, 0.95),
                quantile(f.float_length_ratio, 1.0), quantile(f.float_evaluations, 0.5),
                count_above(f.float_length_ratio, 1.005), count_above(f.float_length_ratio, 1.01));
  }
  std::fflush(stdout);
}

// "S:K,S:K,...": seeds and their scenarios per robot; false when malformed.
bool parse_seeds(const char* text, std::vector<std::pair<unsigned, int>>& out) {
  out.clear();
  for (const char* p = text; *p != '\0';) {
    char* end = nullptr;
    const unsigned long seed = std::strtoul(p, &end, 10);
    if (end == p || *end != ':') return false;
    p = end + 1;
    const long count = std::strtol(p, &end, 10);
    if (end == p || count < 1) return false;
    out.emplace_back(static_cast<unsigned>(seed), static_cast<int>(count));
    p = end;
    if (*p == ',') ++p;
    else if (*p != '\0') return false;
  }
  return !out.empty();
}

}  // namespace

int main(int argc, char** argv) {
  int per_robot = 30;
  unsigned seed = 2026;
  std::vector<std::pair<unsigned, int>> seeds;
  std::vector<int> sample_counts = {401, 751, 1501, 3001};
  bool with_baseline = false;
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--baseline") == 0) with_baseline = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--baseline") == 0) {
      --i;
      continue;
    }
    if (std::strcmp(argv[i], "--scenarios") == 0) per_robot = std::atoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--seed") == 0) seed = static_cast<unsigned>(std::atoi(argv[i + 1]));
    else if (std::strcmp(argv[i], "--seeds") == 0) {
      if (!parse_seeds(argv[i + 1], seeds)) {
        std::fprintf(stderr, "parity_survey: --seeds wants S:K[,S:K...], got %s\n", argv[i + 1]);
        return 2;
      }
    } else if (std::strcmp(argv[i], "--samples") == 0) {
      sample_counts.clear();
      for (const char* p = argv[i + 1]; *p != '\0';) {
        sample_counts.push_back(std::atoi(p));
        while (*p != '\0' && *p != ',') ++p;
        if (*p == ',') ++p;
      }
    }
  }
  if (seeds.empty()) seeds.emplace_back(seed, per_robot);
  std::FILE* csv = nullptr;
  if (const char* path = std::getenv("SURVEY_CSV")) {
    csv = std::fopen(path, "a");
    if (!csv) {
      std::fprintf(stderr, "parity_survey: cannot open SURVEY_CSV %s\n", path);
      return 2;
    }
  }
  std::vector<Figures> all(sample_counts.size());
  for (const auto& [s, k] : seeds) {
    char title[128];
    std::snprintf(title, sizeof title,
                  "parity survey: %d scenarios per robot (melfa_rv1a, panda, ur5e), seed %u", k, s);
    print_header(title);
    for (std::size_t i = 0; i < sample_counts.size(); ++i) {
      const Figures f = survey(sample_counts[i], k, s, with_baseline, csv);
      print_row(sample_counts[i], f);
      merge(all[i], f);
    }
  }
  if (seeds.size() > 1) {
    print_header("all seeds together");
    long above5 = 0, above10 = 0, both = 0, nlopt_only = 0, certified = 0, certified5 = 0,
         certified10 = 0;
    double median_evaluations = 0;
    for (std::size_t i = 0; i < sample_counts.size(); ++i) {
      print_row(sample_counts[i], all[i]);
      above5 += count_above(all[i].length_ratio, 1.005);
      above10 += count_above(all[i].length_ratio, 1.01);
      certified += count_above(all[i].reference_certified, 0.5);
      certified5 += count_above_certified(all[i], 1.005);
      certified10 += count_above_certified(all[i], 1.01);
      both += all[i].both_ok;
      nlopt_only += all[i].nlopt_only;
      median_evaluations += quantile(all[i].evaluations, 0.5);
    }
    std::printf("totals: %ld plans with both ok, %ld above x1.005 (%.2f %% within), %ld above x1.01, "
                "%ld NLopt feasible and the plan not, mean of the per-N median evaluations %.1f\n",
                both, above5, both > 0 ? 100.0 * static_cast<double>(both - above5) / static_cast<double>(both) : 0.0,
                above10, nlopt_only, median_evaluations / static_cast<double>(sample_counts.size()));
    std::printf("where NLopt's answer also passes the certificate between the samples: %ld plans "
                "with both ok, %ld above x1.005, %ld above x1.01\n",
                certified, certified5, certified10);
  }
  if (csv) std::fclose(csv);
  return 0;
}
