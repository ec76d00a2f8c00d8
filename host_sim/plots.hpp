// run --plots: DIR/plot_data.json and the figures drawn from it by host_sim/plots.py (python3
// with matplotlib).
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "evaluate.hpp"
#include "report.hpp"
#include "scenario.hpp"

namespace host_sim {

// Empty when python3 and matplotlib are usable, else the reason.
std::string plots_unavailable();

// DIR/plot_data.json: what the plots need beyond trajectory.csv and report.json (with link
// capsules: the arm's pose at its closest instant, pre-designed and executed).
nlohmann::ordered_json plot_data_json(const Scenario& s, const SampledTrajectory& pre,
                                      const std::optional<SampledTrajectory>& uniform,
                                      const SampledTrajectory& executed, const RunResults& r);

// Runs plots.py on dir (its output discarded when quiet). Empty on success, else the message.
std::string draw_plots(const std::string& dir, bool quiet);

}  // namespace host_sim
