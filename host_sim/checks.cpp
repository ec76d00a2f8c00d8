#include "checks.hpp"

#include <cmath>
#include <string>

namespace host_sim {

nlohmann::ordered_json optional_number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

bool reference_number(const Scenario& s, const char* key, double& out) {
  if (!s.has_reference()) return false;
  if (!s.reference.contains(key)) return false;
  const nlohmann::json& v = s.reference.at(key);
  if (!v.is_number()) return false;
  out = v.get<double>();
  return std::isfinite(out);
}

void add_checks(const Scenario& s, RunResults& r) {
  const Expect& e = s.expect;
  const std::string want = e.status ? *e.status : "ok";
  r.checks.push_back({"expect.status", false, r.status == want, r.status, want, ""});
  if (e.max_path_length) {
    const std::optional<double>& v = r.path_length.optimised;
    r.checks.push_back({"expect.max_path_length", false, v && *v <= *e.max_path_length,
                        optional_number(v), *e.max_path_length, ""});
  }
  if (e.min_clearance) {
    const std::optional<double>& v = r.min_clearance.optimised;
    r.checks.push_back({"expect.min_clearance", false, v && *v >= *e.min_clearance,
                        optional_number(v), *e.min_clearance, ""});
  }
  if (e.windows) {
    const int n = static_cast<int>(r.windows.size());
    r.checks.push_back({"expect.windows", false, n == *e.windows, n, *e.windows, ""});
  }
  if (e.max_reference_gap) {
    const std::optional<double>& v = r.reference_gap;
    r.checks.push_back({"expect.max_reference_gap", false, v && *v <= *e.max_reference_gap,
                        optional_number(v), *e.max_reference_gap,
                        r.has_reference ? "" : "the scenario has no reference"});
  }
  if (e.max_parity_gap) {
#ifdef HOST_SIM_WITH_NLOPT
    const std::optional<double>& v = r.parity_gap;
    r.checks.push_back({"expect.max_parity_gap", false, v && *v <= *e.max_parity_gap,
                        optional_number(v), *e.max_parity_gap,
                        v ? "" : "no gap: the plan or NLopt found no feasible path"});
#else
    r.checks.push_back({"expect.max_parity_gap", true, false, nullptr, *e.max_parity_gap,
                        "not checked: no NLopt reference in this build"});
#endif
  }
  r.checks.push_back({"budget.plan_us", false, r.timing.within_budget, r.timing.plan_us,
                      r.timing.budget_us, ""});
}

bool all_checks_pass(const RunResults& r) {
  for (const Check& c : r.checks)
    if (!c.skipped && !c.ok) return false;
  return true;
}

}  // namespace host_sim
