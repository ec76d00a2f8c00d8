#include "plots.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#ifndef HOST_SIM_PLOTS_PY
#define HOST_SIM_PLOTS_PY "plots.py"
#endif

namespace host_sim {
namespace {

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : std::string(fallback);
}

// The interpreter: $HOST_SIM_PYTHON, else /usr/bin/python3 (Debian's python3-matplotlib).
std::string plots_python() { return env_or("HOST_SIM_PYTHON", "/usr/bin/python3"); }
// The script: $HOST_SIM_PLOTS_SCRIPT, else the source tree's host_sim/plots.py.
std::string plots_script() { return env_or("HOST_SIM_PLOTS_SCRIPT", HOST_SIM_PLOTS_PY); }

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

nlohmann::ordered_json vec3_json(const Vec3d& v) {
  return nlohmann::ordered_json::array({v[0], v[1], v[2]});
}

nlohmann::ordered_json joint_rows(const std::vector<JointVec>& rows) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const JointVec& v : rows) {
    nlohmann::ordered_json r = nlohmann::ordered_json::array();
    for (int j = 0; j < v.size(); ++j) r.push_back(v[j]);
    a.push_back(std::move(r));
  }
  return a;
}

nlohmann::ordered_json sampled_json(const SampledTrajectory& t) {
  nlohmann::ordered_json o;
  o["q"] = joint_rows(t.q);
  o["qd"] = joint_rows(t.qd);
  o["qdd"] = joint_rows(t.qdd);
  nlohmann::ordered_json tip = nlohmann::ordered_json::array();
  for (const Vec3d& x : t.tip) tip.push_back(vec3_json(x));
  o["tip"] = std::move(tip);
  nlohmann::ordered_json c = nlohmann::ordered_json::array();
  for (const double v : t.clearance) c.push_back(std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr);
  o["clearance"] = std::move(c);
  return o;
}

nlohmann::ordered_json obstacle_json(const Scenario& s, std::size_t i) {
  const ScenarioObstacle& o = s.obstacles[i];
  nlohmann::ordered_json j;
  const bool sphere = o.shape == sidestep::ObstacleShape::sphere;
  j["type"] = sphere ? "sphere" : "ellipsoid";
  j["center"] = vec3_json(o.center);
  if (sphere) j["radius"] = o.semi_axes[0];
  j["semi_axes"] = vec3_json(o.semi_axes);
  j["rpy"] = vec3_json(s.obstacle_rpy[i]);
  nlohmann::ordered_json rot = nlohmann::ordered_json::array();
  for (int row = 0; row < 3; ++row)
    rot.push_back({o.rotation(row, 0), o.rotation(row, 1), o.rotation(row, 2)});
  j["rotation"] = std::move(rot);
  j["detected_at"] = o.detected_at;
  return j;
}

}  // namespace

std::string plots_unavailable() {
  const std::string py = plots_python();
  const std::string script = plots_script();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec))
    return "--plots: the plotting script " + script + " is missing";
  const std::string cmd =
      shell_quote(py) + " -c 'import matplotlib' >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0)
    return "--plots: needs " + py + " with matplotlib (Debian: apt-get install python3-matplotlib); '" +
           py + " -c \"import matplotlib\"' failed";
  return "";
}

nlohmann::ordered_json plot_data_json(const Scenario& s, const SampledTrajectory& pre,
                                      const std::optional<SampledTrajectory>& uniform,
                                      const SampledTrajectory& executed, const RunResults& r) {
  nlohmann::ordered_json d;
  d["scenario"] = s.name;
  d["robot"] = s.robot.name;
  d["joints"] = s.joints();
  d["clearance"] = s.avoidance.clearance;
  d["ellipsoid_model"] = sidestep::to_string(s.avoidance.ellipsoid_model);
  nlohmann::ordered_json windows = nlohmann::ordered_json::array();
  for (const WindowSpan& w : r.windows)
    windows.push_back({{"start", w.start}, {"duration", w.duration}});
  d["windows"] = std::move(windows);
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) obstacles.push_back(obstacle_json(s, i));
  d["obstacles"] = std::move(obstacles);
  d["predesigned"] = sampled_json(pre);
  d["uniform"] = uniform ? sampled_json(*uniform) : nlohmann::ordered_json(nullptr);
  // The link capsules: which joints carry one (radius or null), and the arm's pose (frame
  // origins, then the tool point) at the least link clearance of each motion.
  if (!pre.link_clearance.empty()) {
    nlohmann::ordered_json links;
    links["checked"] = s.avoidance.link_collisions;
    links["required"] = s.avoidance.links_clearance();
    nlohmann::ordered_json radii = nlohmann::ordered_json::array();
    for (int j = 0; j < s.joints(); ++j)
      radii.push_back(s.robot.robot.has_capsule(j) ? nlohmann::ordered_json(s.robot.robot.joint(j).link_radius)
                                                   : nlohmann::ordered_json(nullptr));
    links["radius"] = std::move(radii);
    const auto closest = [](const SampledTrajectory& t) {
      const LeastClearance c = least_link_clearance(t);
      nlohmann::ordered_json o;
      if (c.index < 0) return o;
      const std::size_t k = static_cast<std::size_t>(c.index);
      o["t"] = t.t[k];
      o["clearance"] = std::isfinite(c.value) ? nlohmann::ordered_json(c.value) : nullptr;
      o["joint"] = t.link_joint[k];
      nlohmann::ordered_json pts = nlohmann::ordered_json::array();
      for (int i = 0; i <= t.pose[k].joints + 1; ++i) pts.push_back(vec3_json(t.pose[k].point[i]));
      o["points"] = std::move(pts);
      return o;
    };
    links["predesigned"] = closest(pre);
    links["executed"] = closest(executed);
    nlohmann::ordered_json c = nlohmann::ordered_json::array();
    for (const double v : pre.link_clearance)
      c.push_back(std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr);
    links["predesigned_clearance"] = std::move(c);
    d["links"] = std::move(links);
  }
  return d;
}

std::string draw_plots(const std::string& dir, bool quiet) {
  // plots.py writes each PNG to a temporary file and renames it into place.
  const std::string cmd = shell_quote(plots_python()) + " " + shell_quote(plots_script()) + " " +
                          shell_quote(dir) + (quiet ? " >/dev/null" : "");
  if (std::system(cmd.c_str()) != 0)
    return "host_sim: --plots: " + plots_script() + " failed on " + dir +
           " (report.json and trajectory.csv were written)";
  return "";
}

}  // namespace host_sim
