#include "batch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "checks.hpp"

namespace host_sim {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// One scenario of the batch, as its summary row sees it.
struct BatchRow {
  std::string stem;
  std::string file;  // the file name
  int code = kExitBadInput;
  std::string error;                  // set when it was bad input
  const RunResults* r = nullptr;      // null when it was bad input
};

std::vector<std::string> failed_checks(const RunResults& r) {
  std::vector<std::string> names;
  for (const Check& c : r.checks)
    if (!c.skipped && !c.ok) names.push_back(c.name);
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : " ") + n;
  return s;
}

// The columns of summary.json's rows and of summary.csv, in order: the schema, written once.
// A bad-input row has status "error", its message in error, and every figure null.
struct Column {
  const char* name;
  Json (*value)(const BatchRow& w);
};

const Column kColumns[] = {
    {"name", [](const BatchRow& w) -> Json { return w.r ? w.r->scenario : w.stem; }},
    {"file", [](const BatchRow& w) -> Json { return w.file; }},
    {"status", [](const BatchRow& w) -> Json { return w.r ? w.r->status : "error"; }},
    {"exit", [](const BatchRow& w) -> Json { return w.code; }},
    {"windows", [](const BatchRow& w) { return w.r ? Json(w.r->windows.size()) : nullptr; }},
    {"predesigned_length",
     [](const BatchRow& w) {
       return w.r ? optional_number(w.r->path_length.predesigned) : nullptr;
     }},
    {"uniform_length",
     [](const BatchRow& w) { return w.r ? optional_number(w.r->path_length.uniform) : nullptr; }},
    {"optimised_length",
     [](const BatchRow& w) { return w.r ? optional_number(w.r->path_length.optimised) : nullptr; }},
    {"min_clearance",
     [](const BatchRow& w) {
       return w.r ? optional_number(w.r->min_clearance.optimised) : nullptr;
     }},
    {"parity_gap",
     [](const BatchRow& w) { return w.r ? optional_number(w.r->parity_gap) : nullptr; }},
    {"plan_us", [](const BatchRow& w) { return w.r ? Json(w.r->timing.plan_us) : nullptr; }},
    {"budget_us", [](const BatchRow& w) { return w.r ? Json(w.r->timing.budget_us) : nullptr; }},
    {"checks_ok", [](const BatchRow& w) -> Json { return w.code == kExitOk; }},
    {"failed_checks",
     [](const BatchRow& w) { return w.r ? Json(failed_checks(*w.r)) : Json::array(); }},
    {"error", [](const BatchRow& w) { return w.r ? Json(nullptr) : Json(w.error); }},
};

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (const char c : v) {
    if (c == '"') q += '"';
    q += c == '\n' ? ' ' : c;
  }
  return q + "\"";
}

// A cell of summary.csv: null is empty, numbers %.17g, a list its entries separated by spaces.
std::string csv_cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get<std::string>());
  if (v.is_array()) return csv_field(joined(v.get<std::vector<std::string>>()));
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!std::isfinite(x)) return "";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
  }
  return v.dump();  // integers and booleans
}

Json json_row(const BatchRow& w) {
  Json row;
  for (const Column& c : kColumns) row[c.name] = c.value(w);
  return row;
}

std::string csv_header() {
  std::string line;
  for (const Column& c : kColumns) line += (line.empty() ? "" : ",") + std::string(c.name);
  return line + '\n';
}

std::string csv_row(const BatchRow& w) {
  std::string line;
  for (const Column& c : kColumns) line += (&c == kColumns ? "" : ",") + csv_cell(c.value(w));
  return line + '\n';
}

// "%.4f", or with percent: "%+.3f%%" of 100 v; "n/a" when empty.
std::string short_number(const std::optional<double>& v, bool percent = false) {
  if (!v || !std::isfinite(*v)) return "n/a";
  char buf[40];
  if (percent)
    std::snprintf(buf, sizeof buf, "%+.3f%%", 100.0 * *v);
  else
    std::snprintf(buf, sizeof buf, "%.4f", *v);
  return buf;
}

// The progress line of one scenario: "[i/n] name: ...".
void print_progress(std::size_t i, std::size_t n, const BatchRow& w) {
  std::printf("[%zu/%zu] ", i + 1, n);
  if (w.r == nullptr) {
    std::printf("%s: ERROR: %s\n", w.stem.c_str(), w.error.c_str());
  } else {
    const RunResults& r = *w.r;
    const bool ok = w.code == kExitOk;
    std::printf("%s: %s, optimised %s m (baseline %s m), gap vs NLopt %s, plan %.0f us, "
                "checks %s%s%s\n",
                r.scenario.c_str(), r.status.c_str(), short_number(r.path_length.optimised).c_str(),
                short_number(r.path_length.uniform).c_str(),
                short_number(r.parity_gap, true).c_str(), r.timing.plan_us, ok ? "PASS" : "FAIL",
                ok ? "" : ": ", joined(failed_checks(r)).c_str());
  }
  std::fflush(stdout);
}

// The *.json files of dir, sorted by name. Empty on success, else the message.
std::string scenario_files(const std::string& dir, std::vector<fs::path>& files) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return dir + ": not a directory";
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json" && e.is_regular_file()) files.push_back(e.path());
  if (ec) return dir + ": cannot list: " + ec.message();
  std::sort(files.begin(), files.end());
  if (files.empty()) return dir + ": no *.json scenario files";
  return "";
}

// Runs one scenario quietly into out_dir/<stem>/; an exception is bad input like any other.
int run_one(const fs::path& file, const std::string& out_dir, const PlanClock& clock,
            RunOutcome& o) {
  RunOptions opt;
  opt.scenario = file.string();
  opt.out = (fs::path(out_dir) / file.stem().string()).string();
  opt.quiet = true;
  opt.clock = clock;
  try {
    return run_command(opt, &o);
  } catch (const std::exception& e) {
    o.error = std::string("host_sim: ") + e.what();
  }
  return kExitBadInput;
}

// DIR/summary.csv and DIR/summary.json, atomically. Empty on success, else the message.
std::string write_summary(const std::string& out_dir, const std::string& csv, const Json& summary) {
  AtomicOutput out(out_dir);
  if (!out.prepare()) return out.error();
  std::ofstream* c = out.open("summary.csv");
  std::ofstream* j = c != nullptr ? out.open("summary.json") : nullptr;
  if (j == nullptr) return out.error();
  *c << csv;
  *j << summary.dump(2) << '\n';
  if (!out.commit()) return out.error();
  return "";
}

}  // namespace

int batch_command(const std::string& scenario_dir, const std::string& out_dir,
                  const PlanClock& clock) {
  std::vector<fs::path> files;
  const std::string listing = scenario_files(scenario_dir, files);
  if (!listing.empty()) {
    std::cerr << listing << '\n';
    return kExitBadInput;
  }

  Json rows = Json::array();
  std::string csv = csv_header();
  int bad = 0, failed = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    RunOutcome o;
    BatchRow w;
    w.stem = files[i].stem().string();
    w.file = files[i].filename().string();
    w.code = run_one(files[i], out_dir, clock, o);
    if (w.code == kExitBadInput || !o.results) {
      ++bad;
      w.code = kExitBadInput;
      w.error = o.error;
    } else {
      w.r = &*o.results;
      if (w.code != kExitOk) ++failed;
    }
    print_progress(i, files.size(), w);
    rows.push_back(json_row(w));
    csv += csv_row(w);
  }

  const std::size_t passed = files.size() - static_cast<std::size_t>(bad + failed);
  const int code = bad > 0 ? kExitBadInput : failed > 0 ? kExitCheckFailed : kExitOk;
  Json summary;
  summary["scenario_dir"] = scenario_dir;
  summary["scenarios"] = files.size();
  summary["passed"] = passed;
  summary["failed"] = failed;
  summary["errors"] = bad;
  summary["exit"] = code;
  summary["rows"] = std::move(rows);
  const std::string written = write_summary(out_dir, csv, summary);
  if (!written.empty()) {
    std::cerr << written << '\n';
    return kExitBadInput;
  }
  std::printf("%zu scenarios: %zu passed, %d failed checks, %d bad input; wrote %s, %s\n",
              files.size(), passed, failed, bad,
              (fs::path(out_dir) / "summary.csv").string().c_str(),
              (fs::path(out_dir) / "summary.json").string().c_str());
  return code;
}

}  // namespace host_sim
