// host_sim: runs scenario files on the host (SCENARIOS.md, "host_sim").
//
//   host_sim run SCENARIO.json --out DIR [--plots] [--repeat N]
//   host_sim batch SCENARIO_DIR --out DIR
//   host_sim header SCENARIO.json > scenario.hpp
//
// Exit status: 0 success (every expect and budget held), 1 a check failed, 2 bad input or usage
// (one line on stderr naming the file, the key path and the problem).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "evaluate.hpp"
#include "report.hpp"
#include "scenario.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

struct RunOptions {
  std::string scenario;
  std::string out;
  bool plots = false;
  int repeat = 1;
};

bool has_ellipsoid(const host_sim::Scenario& s) {
  for (const host_sim::ObstacleD& o : s.obstacles)
    if (o.shape == sidestep::ObstacleShape::ellipsoid) return true;
  return false;
}

// reference.<key> when it is a finite number.
bool reference_number(const host_sim::Scenario& s, const char* key, double& out) {
  if (!s.has_reference()) return false;
  const auto it = s.reference.find(key);
  if (it == s.reference.end() || !it->is_number()) return false;
  out = it->get<double>();
  return std::isfinite(out);
}

void print_summary(const host_sim::Scenario& s, const host_sim::RunResults& r,
                   const host_sim::SampledTrajectory& pre, const host_sim::LeastClearance& least,
                   const RunOptions& opt) {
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
  double ref_length = 0.0;
  double ref_clearance = 0.0;
  const bool has_length = reference_number(s, "predesigned", ref_length);
  const bool has_clearance = reference_number(s, "predesigned_min_clearance", ref_clearance);
  if (has_length || has_clearance) {
    std::printf("  reference:   ");
    if (has_length) std::printf(" path length %.6f m", ref_length);
    if (has_clearance) std::printf("%s least tip clearance %.6f m", has_length ? "," : "",
                                   ref_clearance);
    std::printf("\n");
  }
  std::printf("  status: %s (no planner in this build yet: nothing optimised, no checks run)\n",
              r.status.c_str());
  if (opt.plots) std::printf("  --plots: not implemented yet, no plots written\n");
  if (opt.repeat > 1) std::printf("  --repeat %d: nothing to time yet\n", opt.repeat);
}

int run_command(const RunOptions& opt) {
  const host_sim::LoadResult loaded = host_sim::load_scenario(opt.scenario);
  if (!loaded) {
    std::cerr << loaded.error << '\n';
    return kExitBadInput;
  }
  const host_sim::Scenario& s = loaded.scenario;

  host_sim::TrajectoryD traj;
  sidestep::Status st = host_sim::make_trajectory(s, traj);
  if (st != sidestep::Status::ok) {
    std::cerr << s.file << ": motion: rejected by the library: " << sidestep::to_string(st)
              << '\n';
    return kExitBadInput;
  }
  host_sim::ObstacleSetD obstacles;
  st = host_sim::make_obstacle_set(s, obstacles);
  if (st == sidestep::Status::unsupported && !has_ellipsoid(s)) {
    // Spheres are modelled exactly either way: the bounding-sphere set gives the same distances.
    host_sim::Scenario spheres = s;
    spheres.avoidance.ellipsoid_model = sidestep::EllipsoidModel::bounding_sphere;
    st = host_sim::make_obstacle_set(spheres, obstacles);
  }
  if (st == sidestep::Status::unsupported) {
    std::cerr << s.file << ": avoidance.ellipsoid_model: \""
              << sidestep::to_string(s.avoidance.ellipsoid_model)
              << "\" is not supported by this build of the library\n";
    return kExitBadInput;
  }
  if (st != sidestep::Status::ok) {
    std::cerr << s.file << ": obstacles: rejected by the library: " << sidestep::to_string(st)
              << '\n';
    return kExitBadInput;
  }

  const host_sim::SampledTrajectory pre =
      host_sim::sample_trajectory(s.robot.robot, traj, obstacles, s.avoidance.samples);
  const host_sim::LeastClearance least = host_sim::least_clearance(pre);

  host_sim::RunResults r;
  r.scenario = s.name;
  r.status = "predesigned_only";
  r.robot_name = s.robot.name;
  r.joints = s.joints();
  r.samples = s.avoidance.samples;
  r.path_length.predesigned = host_sim::path_length(pre.tip);
  if (!s.obstacles.empty()) r.min_clearance.predesigned = least.value;
  r.has_reference = s.has_reference();

  host_sim::AtomicOutput out(opt.out);
  if (!out.prepare()) {
    std::cerr << out.error() << '\n';
    return kExitBadInput;
  }
  std::ofstream* csv = out.open("trajectory.csv");
  if (csv == nullptr) {
    std::cerr << out.error() << '\n';
    return kExitBadInput;
  }
  // Until the planner exists the executed trajectory is the pre-designed one.
  host_sim::write_trajectory_csv(*csv, pre, pre);
  std::ofstream* report = out.open("report.json");  // renamed last: marks a complete run
  if (report == nullptr) {
    std::cerr << out.error() << '\n';
    return kExitBadInput;
  }
  *report << host_sim::report_json(r).dump(2) << '\n';
  if (!out.commit()) {
    std::cerr << out.error() << '\n';
    return kExitBadInput;
  }

  print_summary(s, r, pre, least, opt);
  const std::filesystem::path dir(opt.out);
  std::printf("  wrote %s, %s\n", (dir / "report.json").string().c_str(),
              (dir / "trajectory.csv").string().c_str());
  return kExitOk;
}

int not_implemented(const char* command) {
  std::cerr << "host_sim " << command << ": not implemented yet\n";
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"host_sim: plans sidestep scenarios on the host and reports the results.\n"
               "Exit status: 0 success, 1 a check failed, 2 bad input or usage."};
  app.require_subcommand(1);

  RunOptions run_opt;
  CLI::App* run = app.add_subcommand(
      "run", "Plan one scenario; write DIR/report.json and DIR/trajectory.csv");
  run->add_option("scenario", run_opt.scenario, "Scenario file (JSON, SCENARIOS.md)")
      ->required()
      ->type_name("SCENARIO.json");
  run->add_option("--out", run_opt.out, "Output directory (created when missing)")
      ->required()
      ->type_name("DIR");
  run->add_flag("--plots", run_opt.plots,
                "Also write path.png, joints.png, accelerations.png, deviation.png");
  run->add_option("--repeat", run_opt.repeat, "Time the plan N times and report the median")
      ->check(CLI::Range(1, 1000000))
      ->type_name("N");

  std::string batch_dir;
  std::string batch_out;
  CLI::App* batch =
      app.add_subcommand("batch", "Run every *.json scenario in a directory; one report each");
  batch->add_option("scenario_dir", batch_dir, "Directory of scenario files")
      ->required()
      ->type_name("SCENARIO_DIR");
  batch->add_option("--out", batch_out, "Output directory (one subdirectory per scenario)")
      ->required()
      ->type_name("DIR");

  std::string header_scenario;
  CLI::App* header = app.add_subcommand(
      "header", "Print the scenario as a C++ header for the firmware image (to stdout)");
  header->add_option("scenario", header_scenario, "Scenario file (JSON)")
      ->required()
      ->type_name("SCENARIO.json");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "host_sim: " << e.what() << " (see host_sim --help)\n";
    return kExitBadInput;
  }

  try {
    if (run->parsed()) return run_command(run_opt);
    if (batch->parsed()) return not_implemented("batch");
    if (header->parsed()) return not_implemented("header");
  } catch (const std::exception& e) {
    std::cerr << "host_sim: " << e.what() << '\n';
    return kExitBadInput;
  }
  return kExitBadInput;
}
