#include "report.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace host_sim {

namespace {

nlohmann::ordered_json figure(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

nlohmann::ordered_json figures(const Figures& f) {
  nlohmann::ordered_json j;
  j["predesigned"] = figure(f.predesigned);
  j["uniform"] = figure(f.uniform);
  j["optimised"] = figure(f.optimised);
  return j;
}

nlohmann::ordered_json rho_table(const RhoTable& t) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const std::vector<double>& row : t) {
    nlohmann::ordered_json r = nlohmann::ordered_json::array();
    for (double v : row) r.push_back(figure(v));
    j.push_back(r);
  }
  return j;
}

nlohmann::ordered_json numbers(const std::vector<double>& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (double x : v) j.push_back(figure(x));
  return j;
}

nlohmann::ordered_json vector3(const Vec3d& v) { return {figure(v.x()), figure(v.y()), figure(v.z())}; }

nlohmann::ordered_json motion_end(const MotionReport::End& e) {
  nlohmann::ordered_json j;
  j["joints"] = numbers(e.joints);
  if (!e.cartesian) {
    j["position"] = nullptr;
    return j;
  }
  const CartesianEnd& c = *e.cartesian;
  j["position"] = vector3(c.position);
  j["orientation"] = c.rpy ? vector3(*c.rpy) : nlohmann::ordered_json();
  std::vector<double> seed(static_cast<std::size_t>(c.seed.size()));
  for (int i = 0; i < c.seed.size(); ++i) seed[static_cast<std::size_t>(i)] = c.seed[i];
  j["seed"] = numbers(seed);
  j["ik"] = {{"status", sidestep::to_string(c.ik.status)},
             {"attempts", c.ik.attempts},
             {"iterations", c.ik.iterations},
             {"position_error", figure(c.ik.position_error)},
             {"orientation_error", c.rpy ? figure(c.ik.orientation_error) : nlohmann::ordered_json()}};
  return j;
}

void put(std::ostream& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out << buf;
}

}  // namespace

nlohmann::ordered_json report_json(const RunResults& r) {
  nlohmann::ordered_json j;
  j["scenario"] = r.scenario;
  j["status"] = r.status;
  j["robot"] = {{"name", r.robot_name}, {"joints", r.joints}};
  j["samples"] = r.samples;
  j["motion"] = {{"duration", figure(r.motion.duration)},
                 {"duration_chosen", r.motion.duration_chosen},
                 {"duration_plans", r.motion.duration_plans},
                 {"duration_without_avoidance", figure(r.motion.duration_without_avoidance)},
                 {"start", motion_end(r.motion.start)},
                 {"goal", motion_end(r.motion.goal)}};
  nlohmann::ordered_json windows = nlohmann::ordered_json::array();
  for (const WindowSpan& w : r.windows)
    windows.push_back({{"start", figure(w.start)}, {"duration", figure(w.duration)}});
  j["windows"] = windows;
  j["path_length"] = figures(r.path_length);
  j["min_clearance"] = figures(r.min_clearance);
  j["min_clearance"]["certified"] = figure(r.min_clearance.certified);
  if (r.link_clearance) {
    const RunResults::LinkFigures& l = *r.link_clearance;
    const auto least = [](const std::optional<RunResults::LinkFigures::Least>& v) {
      if (!v) return nlohmann::ordered_json();
      return nlohmann::ordered_json{{"value", figure(v->value)}, {"joint", v->joint}, {"t", figure(v->t)}};
    };
    j["link_clearance"] = {{"checked", l.checked},
                           {"required", figure(l.required)},
                           {"predesigned", least(l.predesigned)},
                           {"optimised", least(l.optimised)}};
  }
  j["rho"] = rho_table(r.rho);
  j["uniform_rho"] = r.uniform_rho ? rho_table(*r.uniform_rho) : nlohmann::ordered_json();
  j["optimiser"] = {{"status", r.optimiser.status},
                    {"iterations", r.optimiser.iterations},
                    {"evaluations", r.optimiser.evaluations},
                    {"starts", r.optimiser.starts},
                    {"verifications", r.optimiser.verifications},
                    {"worst_case_evaluations", r.optimiser.worst_case_evaluations}};
  if (r.nlopt) {
    const NloptFigures& n = *r.nlopt;
    j["nlopt"] = {{"algorithm", n.algorithm},
                  {"result", n.result},
                  {"feasible", n.feasible},
                  {"path_length", figure(n.path_length)},
                  {"min_clearance", figure(n.min_clearance)},
                  {"rho", rho_table(n.rho)},
                  {"evaluations", n.evaluations},
                  {"time_us", figure(n.time_us)}};
    j["parity"] = {{"relative_gap", figure(r.parity_gap)}};
  } else {
    j["nlopt"] = nullptr;  // no NLopt reference in this build, or nothing it could run on
    j["parity"] = nullptr;
  }
  j["timing"] = {{"plan_us", figure(r.timing.plan_us)},
                 {"repeats", r.timing.repeats},
                 {"budget_us", figure(r.timing.budget_us)},
                 {"within_budget", r.timing.within_budget},
                 {"clock", r.timing.clock}};
  j["peaks"] = {{"velocity", numbers(r.peaks.velocity)},
                {"acceleration", numbers(r.peaks.acceleration)},
                {"jerk", numbers(r.peaks.jerk)}};
  if (r.rate_limits) {
    const RunResults::RateLimits& l = *r.rate_limits;
    nlohmann::ordered_json v = nlohmann::ordered_json::array(), a = nlohmann::ordered_json::array();
    for (const std::optional<double>& x : l.max_velocity) v.push_back(figure(x));
    for (const std::optional<double>& x : l.max_acceleration) a.push_back(figure(x));
    j["rate_limits"] = {{"max_velocity", v},
                        {"max_acceleration", a},
                        {"shortest_duration", l.shortest_duration},
                        {"binding_joint", l.binding_joint},
                        {"binding_limit", l.binding_limit}};
  } else {
    j["rate_limits"] = nullptr;
  }
  if (r.has_reference) j["reference_gap"] = figure(r.reference_gap);
  nlohmann::ordered_json checks = nlohmann::ordered_json::array();
  for (const Check& c : r.checks) {
    nlohmann::ordered_json e;
    e["name"] = c.name;
    e["ok"] = c.skipped ? nlohmann::ordered_json() : nlohmann::ordered_json(c.ok);
    e["value"] = c.value;
    e["limit"] = c.limit;
    if (c.skipped) e["skipped"] = true;
    if (!c.note.empty()) e["note"] = c.note;
    checks.push_back(e);
  }
  if (r.replay) {
    const Replay& p = *r.replay;
    nlohmann::ordered_json d = nlohmann::ordered_json::array();
    for (const ReplayDetection& e : p.detections) {
      nlohmann::ordered_json o;
      o["detected_at"] = figure(e.detected_at);
      o["time"] = figure(e.time);
      o["obstacles"] = e.obstacles;
      o["earliest"] = figure(e.earliest);
      o["status"] = e.status;
      o["windows_after"] = e.windows_after;
      o["plan_us"] = figure(e.plan_us);
      o["c2_error"] = figure(e.c2_error);
      o["least_clearance"] = figure(e.least_clearance);
      o["least_clearance_t"] = figure(e.least_clearance_t);
      d.push_back(std::move(o));
    }
    j["replay"] = {{"rate_hz", figure(p.rate_hz)},
                   {"ticks", p.ticks},
                   {"initial_obstacles", p.initial_obstacles},
                   {"initial_status", p.initial_status},
                   {"detections", std::move(d)},
                   {"c2_ok", p.c2_ok},
                   {"c2_max_error", figure(p.c2_max_error)},
                   {"max_tick_step", figure(p.max_tick_step)},
                   {"max_tick_step_bound", figure(p.max_tick_step_bound)},
                   {"tick_min_clearance", figure(p.tick_min_clearance)}};
  }
  j["checks"] = checks;
  if (!r.notes.empty()) j["notes"] = r.notes;
  return j;
}

void write_trajectory_csv(std::ostream& out, const SampledTrajectory& executed,
                          const SampledTrajectory& predesigned) {
  const int n = executed.joints;
  out << "t";
  for (const char* prefix : {"q", "qd", "qdd"})
    for (int j = 1; j <= n; ++j) out << ',' << prefix << j;
  out << ",x,y,z,x0,y0,z0,clearance";
  const bool links = !executed.link_clearance.empty();
  out << (links ? ",link_clearance\n" : "\n");
  for (std::size_t k = 0; k < executed.size(); ++k) {
    put(out, executed.t[k]);
    for (const std::vector<JointVec>* col : {&executed.q, &executed.qd, &executed.qdd}) {
      for (int j = 0; j < n; ++j) {
        out << ',';
        put(out, (*col)[k][j]);
      }
    }
    for (const Vec3d* x : {&executed.tip[k], &predesigned.tip[k]}) {
      for (int i = 0; i < 3; ++i) {
        out << ',';
        put(out, (*x)[i]);
      }
    }
    out << ',';
    put(out, executed.clearance[k]);
    if (links) {
      out << ',';
      put(out, executed.link_clearance[k]);
    }
    out << '\n';
  }
}

AtomicOutput::AtomicOutput(std::filesystem::path dir) : dir_(std::move(dir)) {}

AtomicOutput::~AtomicOutput() { discard(); }

bool AtomicOutput::prepare() {
  std::error_code ec;
  if (std::filesystem::exists(dir_, ec) && !std::filesystem::is_directory(dir_, ec)) {
    error_ = dir_.string() + ": exists and is not a directory";
    return false;
  }
  std::filesystem::create_directories(dir_, ec);
  if (ec) {
    error_ = dir_.string() + ": cannot create directory: " + ec.message();
    return false;
  }
  return true;
}

std::ofstream* AtomicOutput::open(const std::string& name) {
  Pending p;
  p.name = name;
  p.temp = dir_ / ("." + name + ".tmp." + std::to_string(::getpid()));
  p.stream.open(p.temp, std::ios::binary | std::ios::trunc);
  if (!p.stream) {
    error_ = p.temp.string() + ": cannot create: " + std::strerror(errno);
    return nullptr;
  }
  pending_.push_back(std::move(p));
  return &pending_.back().stream;
}

bool AtomicOutput::commit() {
  for (Pending& p : pending_) {
    p.stream.flush();
    const bool good = p.stream.good();
    p.stream.close();
    if (!good || p.stream.fail()) {
      error_ = (dir_ / p.name).string() + ": write failed";
      discard();
      return false;
    }
  }
  // Everything is on disk under temporary names: rename in order (the caller puts the file that
  // marks a complete run, report.json, last).
  for (Pending& p : pending_) {
    std::error_code ec;
    std::filesystem::rename(p.temp, dir_ / p.name, ec);
    if (ec) {
      error_ = (dir_ / p.name).string() + ": cannot rename into place: " + ec.message();
      discard();
      return false;
    }
    p.temp.clear();
  }
  pending_.clear();
  return true;
}

void AtomicOutput::discard() {
  for (Pending& p : pending_) {
    if (p.stream.is_open()) p.stream.close();
    if (!p.temp.empty()) {
      std::error_code ec;
      std::filesystem::remove(p.temp, ec);
    }
  }
  pending_.clear();
}

}  // namespace host_sim
