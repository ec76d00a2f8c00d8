// host_sim run: one scenario, planned, measured against the baseline and the NLopt reference,
// checked and written to its output directory (docs/scenario-format.md section 3).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "report.hpp"
#include "sidestep_port/port.hpp"

namespace host_sim {

constexpr int kExitOk = 0;
constexpr int kExitCheckFailed = 1;
constexpr int kExitBadInput = 2;

// How plan times are taken: through the port layer's clock, as on a target (host:
// steady_clock, in ns), or, with --assume-plan-us, as the given figure for every plan and
// replan. The budget logic then sees a reproducible time: tests check it that way, because a
// test must not depend on how loaded the machine is.
struct PlanClock {
  std::optional<double> assumed_us;
  std::uint64_t start() const { return sidestep::port::now(); }
  double elapsed_us(std::uint64_t t0) const {
    if (assumed_us) return *assumed_us;
    return static_cast<double>(sidestep::port::to_units(sidestep::port::now() - t0)) / 1000.0;
  }
};

struct RunOptions {
  std::string scenario;
  std::string out;
  bool plots = false;
  int repeat = 1;
  bool quiet = false;  // batch: no per-run summary on stdout
  PlanClock clock;
};

// What one run leaves for batch: the results (when it got that far) or the bad-input message.
struct RunOutcome {
  std::string error;  // set when the run exited 2
  std::optional<RunResults> results;
};

// host_sim run: returns the exit status. Bad input goes to *outcome when given (batch), else to
// stderr.
int run_command(const RunOptions& opt, RunOutcome* outcome = nullptr);

}  // namespace host_sim
