#include "batch.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <thread>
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
  } catch (...) {
    o.error = "host_sim: unknown exception";
  }
  return kExitBadInput;
}

// The scenarios of a batch run by `jobs` worker threads, each taking the next file not yet
// taken; the caller takes the outcomes in file order (take(i) waits for scenario i), so the
// progress lines, the summary rows and their order are the same whatever the job count. Every
// file is run exactly once: the index handed out is an atomic counter.
class Pool {
 public:
  Pool(const std::vector<fs::path>& files, const std::string& out_dir, const PlanClock& clock,
       int jobs)
      : files_(files), out_dir_(out_dir), clock_(clock), slots_(files.size()) {
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(jobs), files.size());
    for (std::size_t k = 0; k < n; ++k) workers_.emplace_back([this] { work(); });
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool() {
    for (std::thread& t : workers_) t.join();
  }

  // Scenario i's exit code and outcome, once it has run.
  int take(std::size_t i, RunOutcome& o) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this, i] { return slots_[i].done; });
    o = std::move(slots_[i].outcome);
    return slots_[i].code;
  }

 private:
  struct Slot {
    bool done = false;
    int code = kExitBadInput;
    RunOutcome outcome;
  };

  void work() {
    for (std::size_t i = next_++; i < files_.size(); i = next_++) {
      RunOutcome o;
      const int code = run_one(files_[i], out_dir_, clock_, o);
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        slots_[i].outcome = std::move(o);
        slots_[i].code = code;
        slots_[i].done = true;
      }
      done_.notify_all();
    }
  }

  const std::vector<fs::path>& files_;
  const std::string& out_dir_;
  const PlanClock& clock_;
  std::vector<Slot> slots_;
  std::atomic<std::size_t> next_{0};
  std::mutex mutex_;
  std::condition_variable done_;
  std::vector<std::thread> workers_;  // last: started once everything above exists
};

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

// summary.json / summary.csv from the rows (summary.json's, in order), then the closing line.
// shard: written into summary.json when the batch was one shard of a sweep.
int write_summaries(const Json& scenario_dir, const std::string& out_dir, Json rows,
                    const Json& shard) {
  std::string csv = csv_header();
  std::size_t bad = 0, failed = 0;
  for (const Json& row : rows) {
    std::string line;
    for (const Column& c : kColumns) line += (&c == kColumns ? "" : ",") + csv_cell(row[c.name]);
    csv += line + '\n';
    const int exit = row["exit"].get<int>();
    if (exit == kExitBadInput) ++bad;
    else if (exit != kExitOk) ++failed;
  }
  const std::size_t passed = rows.size() - bad - failed;
  const int code = bad > 0 ? kExitBadInput : failed > 0 ? kExitCheckFailed : kExitOk;
  Json summary;
  summary["scenario_dir"] = scenario_dir;
  if (!shard.is_null()) summary["shard"] = shard;
  summary["scenarios"] = rows.size();
  summary["passed"] = passed;
  summary["failed"] = failed;
  summary["errors"] = bad;
  summary["exit"] = code;
  const std::size_t scenarios = rows.size();
  summary["rows"] = std::move(rows);
  const std::string written = write_summary(out_dir, csv, summary);
  if (!written.empty()) {
    std::cerr << written << '\n';
    return kExitBadInput;
  }
  std::printf("%zu scenarios: %zu passed, %zu failed checks, %zu bad input; wrote %s, %s\n",
              scenarios, passed, failed, bad,
              (fs::path(out_dir) / "summary.csv").string().c_str(),
              (fs::path(out_dir) / "summary.json").string().c_str());
  return code;
}

}  // namespace

int default_jobs() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

bool parse_shard(const std::string& text, Shard& shard) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) return false;
  const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
  if (k.find_first_not_of("0123456789") != std::string::npos ||
      n.find_first_not_of("0123456789") != std::string::npos || k.size() > 6 || n.size() > 6)
    return false;
  shard.index = std::stoi(k);
  shard.count = std::stoi(n);
  return shard.count >= 1 && shard.index < shard.count;
}

int batch_command(const std::string& scenario_dir, const std::string& out_dir,
                  const PlanClock& clock, int jobs, const Shard& shard) {
  std::vector<fs::path> all;
  const std::string listing = scenario_files(scenario_dir, all);
  if (!listing.empty()) {
    std::cerr << listing << '\n';
    return kExitBadInput;
  }
  // Shard k of n: the files whose place in the sorted listing is k modulo n.
  std::vector<fs::path> files;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (i % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index))
      files.push_back(all[i]);
  if (jobs < 1) jobs = default_jobs();
  // The output directory once, before the workers create their subdirectories in it.
  std::error_code mkdir_error;
  fs::create_directories(out_dir, mkdir_error);

  Json rows = Json::array();
  Pool pool(files, out_dir, clock, jobs);
  for (std::size_t i = 0; i < files.size(); ++i) {
    RunOutcome o;
    BatchRow w;
    w.stem = files[i].stem().string();
    w.file = files[i].filename().string();
    w.code = pool.take(i, o);
    if (w.code == kExitBadInput || !o.results) {
      w.code = kExitBadInput;
      w.error = o.error;
    } else {
      w.r = &*o.results;
    }
    print_progress(i, files.size(), w);
    rows.push_back(json_row(w));
  }
  const Json shard_json =
      shard.count > 1 ? Json{{"index", shard.index}, {"count", shard.count}} : Json(nullptr);
  return write_summaries(scenario_dir, out_dir, std::move(rows), shard_json);
}

int merge_command(const std::vector<std::string>& inputs, const std::string& out_dir) {
  Json rows = Json::array();
  Json dirs = Json::array();
  int shard_count = 0;
  std::vector<int> shards_seen;
  std::set<std::string> seen;  // scenario directory and file of every row so far
  for (const std::string& in : inputs) {
    const fs::path file = fs::path(in) / "summary.json";
    std::ifstream stream(file);
    if (!stream) {
      std::cerr << file.string() << ": cannot read\n";
      return kExitBadInput;
    }
    Json s;
    try {
      s = Json::parse(stream);
    } catch (const std::exception& e) {
      std::cerr << file.string() << ": " << e.what() << '\n';
      return kExitBadInput;
    }
    if (!s.is_object() || !s.contains("rows") || !s["rows"].is_array()) {
      std::cerr << file.string() << ": not a host_sim batch summary\n";
      return kExitBadInput;
    }
    if (std::find(dirs.begin(), dirs.end(), s["scenario_dir"]) == dirs.end())
      dirs.push_back(s["scenario_dir"]);
    if (s.contains("shard")) {
      const int count = s["shard"]["count"].get<int>();
      if (shard_count != 0 && count != shard_count) {
        std::cerr << file.string() << ": shard of " << count << ", the others of " << shard_count
                  << '\n';
        return kExitBadInput;
      }
      shard_count = count;
      shards_seen.push_back(s["shard"]["index"].get<int>());
    }
    // A file is named by its scenario directory and its name: the same name in two directories
    // is two scenarios, the same in one is the file given twice.
    for (Json& row : s["rows"]) {
      const std::string name = row["file"].is_string() ? row["file"].get<std::string>() : "";
      if (!seen.insert(s["scenario_dir"].dump() + '\n' + name).second) {
        std::cerr << "merge: " << name << " is in two summaries of " << s["scenario_dir"].dump()
                  << '\n';
        return kExitBadInput;
      }
      rows.push_back(std::move(row));
    }
  }
  // Every shard exactly once, every scenario file exactly once: nothing lost, nothing twice.
  std::sort(shards_seen.begin(), shards_seen.end());
  for (std::size_t k = 0; k < shards_seen.size(); ++k)
    if (shards_seen[k] != static_cast<int>(k) ||
        shards_seen.size() != static_cast<std::size_t>(shard_count)) {
      std::cerr << "merge: the shards given are not 0.." << shard_count - 1 << " once each\n";
      return kExitBadInput;
    }
  std::stable_sort(rows.begin(), rows.end(), [](const Json& a, const Json& b) {
    return a["file"].get<std::string>() < b["file"].get<std::string>();
  });
  return write_summaries(dirs.size() == 1 ? dirs[0] : dirs, out_dir, std::move(rows), nullptr);
}

}  // namespace host_sim
