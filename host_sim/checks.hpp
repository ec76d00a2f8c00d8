// The checks of a run (docs/scenario-format.md: every expect key, plus the plan-time budget) and
// the small conversions they share with the batch summary and the printed summary.
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "report.hpp"
#include "scenario.hpp"

namespace host_sim {

// v as a JSON number; null when empty or not finite.
nlohmann::ordered_json optional_number(const std::optional<double>& v);

// reference.<key> when it is a finite number.
bool reference_number(const Scenario& s, const char* key, double& out);

// Appends the expect and budget checks to r.checks.
void add_checks(const Scenario& s, RunResults& r);

// Every check that was not skipped passed.
bool all_checks_pass(const RunResults& r);

}  // namespace host_sim
