// host_sim batch: every scenario of a directory, run as `run` would, with one summary.
#pragma once

#include <string>

#include "run.hpp"

namespace host_sim {

// host_sim batch SCENARIO_DIR --out DIR: every *.json of the directory (sorted by file name),
// each run as `run` would into DIR/<file stem>/, then DIR/summary.csv and DIR/summary.json.
// Exit: 2 when the directory is unusable (nothing run) or when any scenario was bad input (it is
// reported in its summary row and the batch goes on), else 1 when any scenario's checks failed,
// else 0.
int batch_command(const std::string& scenario_dir, const std::string& out_dir,
                  const PlanClock& clock);

}  // namespace host_sim
