// host_sim: runs scenario files on the host (docs/scenario-format.md section 3).
//
//   host_sim run SCENARIO.json --out DIR [--plots] [--repeat N]
//   host_sim batch SCENARIO_DIR --out DIR [--jobs N] [--shard K/N]
//   host_sim merge BATCH_OUT_DIR... --out DIR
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
  int jobs = 0;  // 0: every core
  std::string shard;
};

struct MergeCli {
  CLI::App* app = nullptr;
  std::vector<std::string> inputs;
  std::string out;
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
                  "Also write path.png, joints.png, accelerations.png, rates.png, deviation.png, clearance.png");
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
  c.app->add_option("--jobs,-j", c.jobs,
                    "Scenarios run at once, a thread each (default: every core, " +
                        std::to_string(host_sim::default_jobs()) + " here)")
      ->check(CLI::Range(1, 4096))
      ->type_name("N");
  c.app->add_option("--shard", c.shard,
                    "Run only shard K of N: the files whose place in the sorted listing is K "
                    "modulo N (merge the shards' summaries with host_sim merge)")
      ->type_name("K/N");
}

void add_merge(CLI::App& app, MergeCli& c) {
  c.app = app.add_subcommand("merge", "Merge the summaries of several batches (e.g. the shards "
                                      "of a sweep) into one summary.csv and summary.json");
  c.app->add_option("summaries", c.inputs, "Output directories of host_sim batch")
      ->required()
      ->type_name("DIR...");
  c.app->add_option("--out", c.out, "Where to write the merged summary.csv and summary.json")
      ->required()
      ->type_name("DIR");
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
  MergeCli merge;
  add_run(app, run);
  add_batch(app, batch);
  add_merge(app, merge);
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
      host_sim::Shard shard;
      if (!batch.shard.empty() && !host_sim::parse_shard(batch.shard, shard)) {
        std::cerr << "host_sim: --shard " << batch.shard << ": expected K/N with 0 <= K < N\n";
        return host_sim::kExitBadInput;
      }
      return host_sim::batch_command(batch.dir, batch.out, clock, batch.jobs, shard);
    }
    if (merge.app->parsed()) return host_sim::merge_command(merge.inputs, merge.out);
    if (header.app->parsed()) return host_sim::header_command(header.scenario, header.ns);
  } catch (const std::exception& e) {
    std::cerr << "host_sim: " << e.what() << '\n';
    return host_sim::kExitBadInput;
  }
  return host_sim::kExitBadInput;
}
