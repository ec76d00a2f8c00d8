// host_sim: runs scenario files on the host (docs/scenario-format.md section 3).
//
//   host_sim run SCENARIO.json --out DIR [--plots] [--repeat N]
//   host_sim batch SCENARIO_DIR --out DIR
//   host_sim header SCENARIO.json > scenario.hpp
//
// Exit status: 0 success (every expect and budget held), 1 a check failed, 2 bad input or usage
// (one line on stderr naming the file, the key path and the problem).
//
// This file is the command line only; the stages are run.cpp (one scenario), replay.cpp (its
// control loop with recorded detections), batch.cpp, summary.cpp, plots.cpp and header.cpp.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "batch.hpp"
#include "header.hpp"
#include "run.hpp"
#include "sidestep_port/port.hpp"

namespace {

const char* const kAssumeHelp =
    "Do not measure plan times: take every plan and replan to have lasted US microseconds "
    "(reproducible budget checks, for tests)";

// Each subcommand's parsed options (CLI11 writes into them while parsing).
struct RunCli {
  CLI::App* app = nullptr;
  host_sim::RunOptions opt;
  double assume = 0.0;
  CLI::Option* assume_opt = nullptr;
};

struct BatchCli {
  CLI::App* app = nullptr;
  std::string dir;
  std::string out;
  double assume = 0.0;
  CLI::Option* assume_opt = nullptr;
};

struct HeaderCli {
  CLI::App* app = nullptr;
  std::string scenario;
  std::string ns = "sidestep_scenario";
};

void add_run(CLI::App& app, RunCli& c) {
  c.app = app.add_subcommand(
      "run", "Plan one scenario; write DIR/report.json and DIR/trajectory.csv");
  c.app->add_option("scenario", c.opt.scenario, "Scenario file (JSON, docs/scenario-format.md)")
      ->required()
      ->type_name("SCENARIO.json");
  c.app->add_option("--out", c.opt.out, "Output directory (created when missing)")
      ->required()
      ->type_name("DIR");
  c.app->add_flag("--plots", c.opt.plots,
                  "Also write path.png, joints.png, accelerations.png, rates.png, deviation.png");
  c.app->add_option("--repeat", c.opt.repeat, "Time the plan N times and report the median")
      ->check(CLI::Range(1, 1000000))
      ->type_name("N");
  c.assume_opt = c.app->add_option("--assume-plan-us", c.assume, kAssumeHelp)
                     ->check(CLI::NonNegativeNumber)
                     ->type_name("US");
}

void add_batch(CLI::App& app, BatchCli& c) {
  c.app = app.add_subcommand("batch", "Run every *.json scenario in a directory; one report each");
  c.app->add_option("scenario_dir", c.dir, "Directory of scenario files")
      ->required()
      ->type_name("SCENARIO_DIR");
  c.app->add_option("--out", c.out, "Output directory (one subdirectory per scenario)")
      ->required()
      ->type_name("DIR");
  c.assume_opt = c.app->add_option("--assume-plan-us", c.assume, kAssumeHelp)
                     ->check(CLI::NonNegativeNumber)
                     ->type_name("US");
}

void add_header(CLI::App& app, HeaderCli& c) {
  c.app = app.add_subcommand(
      "header", "Print the scenario as a C++ header for the firmware image (to stdout)");
  c.app->add_option("scenario", c.scenario, "Scenario file (JSON)")
      ->required()
      ->type_name("SCENARIO.json");
  c.app->add_option("--namespace", c.ns, "C++ namespace of the header's data")
      ->capture_default_str()
      ->type_name("NAME");
}

}  // namespace

int main(int argc, char** argv) {
  sidestep::port::init();
  CLI::App app{"host_sim: plans sidestep scenarios on the host and reports the results.\n"
               "Exit status: 0 success, 1 a check failed, 2 bad input or usage."};
  app.require_subcommand(1);
  RunCli run;
  BatchCli batch;
  HeaderCli header;
  add_run(app, run);
  add_batch(app, batch);
  add_header(app, header);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "host_sim: " << e.what() << " (see host_sim --help)\n";
    return host_sim::kExitBadInput;
  }

  try {
    if (run.app->parsed()) {
      if (run.assume_opt->count() > 0) run.opt.clock.assumed_us = run.assume;
      return host_sim::run_command(run.opt);
    }
    if (batch.app->parsed()) {
      host_sim::PlanClock clock;
      if (batch.assume_opt->count() > 0) clock.assumed_us = batch.assume;
      return host_sim::batch_command(batch.dir, batch.out, clock);
    }
    if (header.app->parsed()) return host_sim::header_command(header.scenario, header.ns);
  } catch (const std::exception& e) {
    std::cerr << "host_sim: " << e.what() << '\n';
    return host_sim::kExitBadInput;
  }
  return host_sim::kExitBadInput;
}
