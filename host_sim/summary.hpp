// The summary of one run on stdout (host_sim run without batch).
#pragma once

#include <string>

#include "evaluate.hpp"
#include "report.hpp"
#include "scenario.hpp"

namespace host_sim {

// The scenario, the three trajectories' figures, replay, NLopt, timing and every check.
void print_summary(const Scenario& s, const RunResults& r, const SampledTrajectory& pre,
                   const LeastClearance& least);

// The files written into dir.
void print_written(const std::string& dir, bool plots);

}  // namespace host_sim
