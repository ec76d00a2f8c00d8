// host_sim header SCENARIO.json: prints the scenario as a C++ header of constexpr data for the
// firmware image, with the host's reference results (sidestep::Planner<double>, and <float> for
// information) so that the target can compare its own plan against them.
//
// The header holds plain doubles, enums of the library and three small row structs; it includes
// only library headers that do not allocate. Everything is in one namespace (default
// sidestep_scenario). Numbers are printed with the fewest digits that read back to the same
// double, so the target converts exactly what the host used (static_cast<float> for float).
// The output is deterministic: the same scenario and library give the same bytes, so a
// committed header can be checked by regenerating it and comparing.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "header.hpp"
#include "scenario.hpp"
#include "sidestep/planner.hpp"

namespace host_sim {
namespace {

// Shortest decimal that reads back as v (%.17g at most); "kInf" / "-kInf" for infinities.
std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "kInf" : "-kInf";
  char buf[40];
  // Whole numbers as such ("1000.0", not "1e+03").
  if (std::abs(v) < 1e15 && std::floor(v) == v) {
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  // Keep it a floating-point literal: "2" -> "2.0" (exponents stay as they are).
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string list(const double* v, int n) {
  std::string s = "{";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "}";
}

std::string vec3(const Vec3d& v) {
  const double a[3] = {v[0], v[1], v[2]};
  return list(a, 3);
}

std::string joints(const JointVec& v) {
  std::string s = "{";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "}";
}

// A C++ string literal (escapes quotes, backslashes and control characters).
std::string literal(const std::string& text) {
  std::string s = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x\"\"", static_cast<unsigned>(c));
      s += buf;
    } else {
      s += c;
    }
  }
  return s + "\"";
}

// The description as comment lines of at most about 96 characters.
std::string comment_block(const std::string& text, const std::string& prefix) {
  std::string out, line;
  std::istringstream words(text);
  std::string w;
  while (words >> w) {
    if (!line.empty() && line.size() + 1 + w.size() > 96) {
      out += prefix + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) out += prefix + line + "\n";
  return out;
}

// One plan of the scenario in Scalar, everything converted from the loaded doubles the way the
// firmware converts the header's (static_cast).
template <typename Scalar>
struct Outcome {
  sidestep::Status status = sidestep::Status::ok;  // of configure/add/plan, whichever failed
  const char* stage = "plan";
  std::unique_ptr<sidestep::Planner<Scalar>> planner;
};

template <typename Scalar>
Outcome<Scalar> plan_in(const Scenario& s, sidestep::EllipsoidModel model) {
  using P = sidestep::Planner<Scalar>;
  Outcome<Scalar> out;
  out.planner = std::make_unique<P>();
  typename P::RobotType robot;
  out.status = s.robot.robot.cast_into(robot);
  out.stage = "robot";
  if (out.status != sidestep::Status::ok) return out;
  out.status = out.planner->configure(robot, planner_settings(s, model).cast<Scalar>());
  out.stage = "avoidance";
  if (out.status != sidestep::Status::ok) return out;
  out.stage = "obstacles";
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    // Built in double from the file (rotation included), then converted: as the firmware does.
    out.status = out.planner->obstacles().add(s.obstacles[i].template cast<Scalar>());
    if (out.status != sidestep::Status::ok) return out;
  }
  const typename P::Vector start = s.motion.start.cast<Scalar>();
  const typename P::Vector goal = s.motion.goal.cast<Scalar>();
  out.stage = "plan";
  out.status = s.motion.duration_given
                   ? out.planner->plan(start, goal, sidestep::convert<Scalar>(s.motion.duration))
                   : out.planner->plan(start, goal);
  return out;
}

std::string status_name(sidestep::Status st) {
  return std::string("sidestep::Status::") + sidestep::to_string(st);
}

template <typename Scalar>
void print_results(std::ostream& h, const char* suffix, const Outcome<Scalar>& r) {
  const auto& st = r.planner->statistics();
  h << "inline constexpr sidestep::Status kStatus" << suffix << " = " << status_name(r.status)
    << ";\n";
  h << "inline constexpr double kPredesignedLength" << suffix << " = "
    << num(sidestep::convert<double>(st.predesigned_length)) << ";  // m\n";
  h << "inline constexpr double kPredesignedMinClearance" << suffix << " = "
    << num(sidestep::convert<double>(st.predesigned_min_clearance)) << ";  // m\n";
  h << "inline constexpr double kOptimisedLength" << suffix << " = "
    << num(sidestep::convert<double>(st.optimised_length)) << ";  // m\n";
  h << "inline constexpr double kMinClearance" << suffix << " = "
    << num(sidestep::convert<double>(st.min_clearance)) << ";  // m\n";
  h << "inline constexpr int kWindowCount" << suffix << " = "
    << r.planner->trajectory().window_count() << ";\n";
  h << "inline constexpr int kEvaluations" << suffix << " = " << st.evaluations << ";\n";
  h << "inline constexpr int kIterations" << suffix << " = " << st.iterations << ";\n";
  h << "inline constexpr int kStarts" << suffix << " = " << st.starts << ";\n";
  h << "inline constexpr int kVerifications" << suffix << " = " << st.verifications << ";\n";
}

}  // namespace

// Returns the exit status: 0 written, 2 bad input (one line on stderr).
int header_command(const std::string& path, const std::string& ns) {
  const LoadResult loaded = load_scenario(path);
  if (!loaded) {
    std::cerr << loaded.error << '\n';
    return 2;
  }
  Scenario s = loaded.scenario;  // a duration left out is the double planner's choice
  // The firmware image plans once with every obstacle known (it has no replay): a detection
  // time would be written into the header and ignored.
  if (s.has_detections()) {
    std::cerr << s.file << ": obstacles: a detected_at > 0: the firmware image plans with every "
                 "obstacle known from the start (no replay): leave it out or 0 for a header\n";
    return 2;
  }
  if (s.motion.resolution != sidestep::Status::ok) {
    std::cerr << s.file << ": motion: " << sidestep::to_string(s.motion.resolution)
              << ": the firmware header needs a motion that plans\n";
    return 2;
  }

  const sidestep::EllipsoidModel model = s.avoidance.ellipsoid_model;
  const Outcome<double> d = plan_in<double>(s, model);
  if (d.status != sidestep::Status::ok && std::string(d.stage) != "plan") {
    std::cerr << s.file << ": " << d.stage << ": rejected by the library: "
              << sidestep::to_string(d.status) << '\n';
    return 2;
  }
  // The firmware plans with the chosen duration given: the double planner's choice.
  if (!s.motion.duration_given) {
    s.motion.duration = static_cast<double>(d.planner->duration_choice().duration);
    s.motion.duration_given = true;
  }
  const Outcome<float> f = plan_in<float>(s, model);

  const RobotD& robot = s.robot.robot;
  const int n = robot.joints();
  std::ostringstream h;
  h << "// Generated by `host_sim header` from " << s.file << ". Do not edit: regenerate.\n";
  h << "//\n";
  h << "// Scenario \"" << s.name << "\"";
  if (!s.description.empty()) h << ":\n" << comment_block(s.description, "//   ");
  else h << "\n";
  h << "// Host reference: sidestep::Planner<double> (and <float>, for information) with the\n"
       "// library's default capacities and budget settings, compiled by "
#if defined(__clang__)
       "clang "
#elif defined(__GNUC__)
       "g++ "
#endif
    << __VERSION__ << ".\n";
  h << "#pragma once\n\n";
  h << "#include <limits>\n\n";
  h << "#include \"sidestep/obstacles.hpp\"\n";
  h << "#include \"sidestep/robot.hpp\"\n";
  h << "#include \"sidestep/settings.hpp\"\n";
  h << "#include \"sidestep/status.hpp\"\n";
  h << "#include \"sidestep/trajectory.hpp\"\n\n";
  h << "namespace " << ns << " {\n\n";
  h << "inline constexpr double kInf = std::numeric_limits<double>::infinity();\n\n";
  h << "struct DhRow {\n"
       "  double alpha, a, d, offset, lower, upper;  // rad, m, m, rad, rad, rad\n"
       "  double max_velocity, max_acceleration;     // rad/s, rad/s^2 (kInf: none)\n"
       "  double link_radius;                        // m (< 0: no link capsule)\n"
       "};\n";
  h << "struct ObstacleRow {\n"
       "  sidestep::ObstacleShape shape;\n"
       "  double center[3];     // m\n"
       "  double semi_axes[3];  // m (a sphere: the radius three times)\n"
       "  double rpy[3];        // rad, rotation = Rz(yaw) Ry(pitch) Rx(roll); zero for spheres\n"
       "  double detected_at;   // s\n"
       "};\n\n";

  h << "inline constexpr const char* kName = " << literal(s.name) << ";\n\n";

  h << "// Robot\n";
  h << "inline constexpr const char* kRobotName = " << literal(s.robot.name) << ";\n";
  h << "inline constexpr int kJoints = " << n << ";\n";
  h << "inline constexpr sidestep::DhConvention kConvention = sidestep::DhConvention::"
    << sidestep::to_string(robot.convention()) << ";\n";
  h << "inline constexpr DhRow kDh[kJoints] = {\n";
  for (int i = 0; i < n; ++i) {
    const sidestep::DhJoint<double>& j = robot.joint(i);
    const double row[9] = {j.alpha,  j.a,     j.d,           j.offset,         j.lower,
                           j.upper,  j.max_velocity, j.max_acceleration, j.link_radius};
    h << "    " << list(row, 9) << ",\n";
  }
  h << "};\n";
  h << "inline constexpr double kTool[3] = " << vec3(robot.tool()) << ";  // m, in the last frame\n\n";

  h << "// Motion\n";
  h << "inline constexpr double kStart[kJoints] = " << joints(s.motion.start) << ";  // rad\n";
  h << "inline constexpr double kGoal[kJoints] = " << joints(s.motion.goal) << ";  // rad\n";
  h << "inline constexpr double kDuration = " << num(s.motion.duration) << ";  // s\n";
  h << "inline constexpr double kRateHz = " << num(s.rate_hz) << ";  // control.rate_hz\n\n";

  h << "// Obstacles (kObstacles has one unused row when there are none)\n";
  const int count = static_cast<int>(s.obstacles.size());
  h << "inline constexpr int kObstacleCount = " << count << ";\n";
  h << "inline constexpr ObstacleRow kObstacles[kObstacleCount > 0 ? kObstacleCount : 1] = {\n";
  for (int i = 0; i < count; ++i) {
    const ScenarioObstacle& o = s.obstacles[static_cast<std::size_t>(i)];
    h << "    {sidestep::ObstacleShape::"
      << (o.shape == sidestep::ObstacleShape::sphere ? "sphere" : "ellipsoid") << ", "
      << vec3(o.center) << ", " << vec3(o.semi_axes) << ", "
      << vec3(s.obstacle_rpy[static_cast<std::size_t>(i)]) << ", " << num(o.detected_at)
      << "},\n";
  }
  if (count == 0) h << "    {sidestep::ObstacleShape::sphere, {}, {}, {}, 0.0},\n";
  h << "};\n\n";

  const Avoidance& a = s.avoidance;
  h << "// Avoidance settings (sidestep::PlannerSettings; the budget keeps the library defaults)\n";
  h << "inline constexpr double kClearance = " << num(a.clearance) << ";  // a (m)\n";
  h << "inline constexpr double kWindow = " << num(a.window) << ";  // T_w (s)\n";
  h << "inline constexpr int kSamples = " << a.samples << ";  // N\n";
  h << "inline constexpr double kRhoMax = " << num(a.rho_max) << ";\n";
  h << "inline constexpr sidestep::Amplitude kAmplitude = sidestep::Amplitude::"
    << sidestep::to_string(a.amplitude) << ";\n";
  h << "inline constexpr sidestep::WindowPolicy kWindowPolicy = sidestep::WindowPolicy::"
    << sidestep::to_string(a.window_policy) << ";\n";
  h << "inline constexpr sidestep::EllipsoidModel kEllipsoidModel = sidestep::EllipsoidModel::"
    << sidestep::to_string(model) << ";\n";
  h << "inline constexpr double kJointMotionWeight = " << num(a.joint_motion_weight)
    << ";  // lambda (m/rad^2)\n";
  h << "inline constexpr bool kLinkCollisions = " << (a.link_collisions ? "true" : "false")
    << ";  // every link capsule kept clear too\n";
  h << "inline constexpr double kLinkClearance = " << num(a.link_clearance)
    << ";  // m (< 0: kClearance)\n";
  h << "\n";

  h << "// Host reference results. Lengths: tip polyline over the N-sample grid; clearances: least\n"
       "// over the same grid. The *Float figures come from Planner<float> on the host.\n";
  h << "namespace host {\n";
  print_results(h, "", d);
  h << "inline constexpr int kWorstCaseEvaluations = " << d.planner->worst_case_evaluations()
    << ";\n";
  const auto& traj = d.planner->trajectory();
  h << "struct WindowRow {\n  double start, duration;  // s\n  double rho[kJoints];\n};\n";
  h << "inline constexpr WindowRow kWindows[kWindowCount > 0 ? kWindowCount : 1] = {\n";
  for (int w = 0; w < traj.window_count(); ++w)
    h << "    {" << num(traj.window(w).start) << ", " << num(traj.window(w).duration) << ", "
      << joints(traj.window(w).rho) << "},\n";
  if (traj.window_count() == 0) h << "    {0.0, 0.0, {}},\n";
  h << "};\n";
  if (f.status != sidestep::Status::ok && std::string(f.stage) != "plan")
    h << "// Planner<float> rejected the scenario at " << f.stage << ": "
      << sidestep::to_string(f.status) << "\n";
  print_results(h, "Float", f);
  h << "}  // namespace host\n\n";
  h << "}  // namespace " << ns << "\n";

  std::cout << h.str();
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "host_sim header: cannot write the header to stdout\n";
    return 2;
  }
  return 0;
}

}  // namespace host_sim
