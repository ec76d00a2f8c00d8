// The Python module `sidestep` (docs/python.md): Planner<double> at the default capacities, the
// robot presets, obstacles, plan / replan, statistics and whole trajectories as numpy arrays.
// Every status other than ok raises sidestep.SidestepError, whose .status is the Status.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sidestep/sidestep.hpp"
#include "sidestep/version.hpp"

namespace py = pybind11;

namespace {

using sidestep::Status;
using Scalar = double;
using PlannerD = sidestep::Planner<Scalar>;
using RobotD = sidestep::Robot<Scalar, sidestep::kMaxJoints>;
using Vector = PlannerD::Vector;
using Settings = sidestep::PlannerSettings<Scalar>;
using ObstacleD = sidestep::Obstacle<Scalar>;

// sidestep.SidestepError, created at import; raised with (message, status).
PyObject* g_error = nullptr;

[[noreturn]] void raise_status(const std::string& what, Status s) {
  py::object error = py::reinterpret_borrow<py::object>(g_error);
  py::object e = error(what + ": " + sidestep::to_string(s), py::cast(s));
  PyErr_SetObject(g_error, e.ptr());
  throw py::error_already_set();
}

void check(const std::string& what, Status s) {
  if (s != Status::ok) raise_status(what, s);
}

Vector joint_vector(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                    const char* name) {
  if (a.ndim() != 1) throw py::value_error(std::string(name) + " must be one-dimensional");
  const py::ssize_t n = a.shape(0);
  if (n < 1 || n > sidestep::kMaxJoints) raise_status(name, Status::invalid_joint_count);
  Vector v(static_cast<Eigen::Index>(n));
  for (py::ssize_t i = 0; i < n; ++i) v[static_cast<Eigen::Index>(i)] = a.at(i);
  return v;
}

sidestep::Vec3<double> vec3(const std::vector<double>& v, const char* name) {
  if (v.size() != 3) throw py::value_error(std::string(name) + " must have 3 entries");
  return {v[0], v[1], v[2]};
}

py::array_t<double> to_array(const Vector& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  auto w = out.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(static_cast<py::ssize_t>(i)) = v[i];
  return out;
}

RobotD robot_from_dh(const std::vector<py::dict>& rows, const std::string& convention,
                     const std::vector<double>& tool) {
  sidestep::DhConvention c;
  if (convention == "modified") {
    c = sidestep::DhConvention::modified;
  } else if (convention == "standard") {
    c = sidestep::DhConvention::standard;
  } else {
    throw py::value_error("convention must be 'modified' or 'standard'");
  }
  if (rows.empty() || rows.size() > static_cast<std::size_t>(sidestep::kMaxJoints))
    raise_status("Robot.dh", Status::invalid_joint_count);
  sidestep::DhJoint<double> table[sidestep::kMaxJoints];
  const char* keys[] = {"alpha", "a", "d", "offset", "lower", "upper", "max_velocity",
                        "max_acceleration", "link_radius"};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (const auto& item : rows[i]) {
      const std::string k = py::str(item.first);
      bool known = false;
      for (const char* key : keys) known = known || k == key;
      if (!known) throw py::value_error("Robot.dh: unknown DH key '" + k + "'");
    }
    sidestep::DhJoint<double>& j = table[i];
    const auto get = [&rows, i](const char* key, double fallback) {
      return rows[i].contains(key) ? rows[i][key].cast<double>() : fallback;
    };
    j.alpha = get("alpha", j.alpha);
    j.a = get("a", j.a);
    j.d = get("d", j.d);
    j.offset = get("offset", j.offset);
    j.lower = get("lower", j.lower);
    j.upper = get("upper", j.upper);
    j.max_velocity = get("max_velocity", j.max_velocity);
    j.max_acceleration = get("max_acceleration", j.max_acceleration);
    j.link_radius = get("link_radius", j.link_radius);
  }
  RobotD r;
  check("Robot.dh", r.configure(c, table, static_cast<int>(rows.size()), vec3(tool, "tool")));
  return r;
}

// The planner with its own copy of the robot (Python holds it on the heap).
class PyPlanner {
 public:
  PyPlanner(const RobotD& robot, const Settings& settings) {
    check("Planner.configure", planner_.configure(robot, settings));
  }

  void add_obstacle(const ObstacleD& o) { check("Planner.add_obstacle", planner_.obstacles().add(o)); }
  void clear_obstacles() { planner_.obstacles().clear(); }
  void truncate_obstacles(int count) {
    check("Planner.truncate_obstacles", planner_.obstacles().truncate(count));
  }
  int obstacle_count() const { return planner_.obstacles().size(); }

  // duration None: the planner chooses it from the rate limits (Planner::plan(start, goal)).
  Status plan(const py::array_t<double, py::array::c_style | py::array::forcecast>& start,
              const py::array_t<double, py::array::c_style | py::array::forcecast>& goal,
              std::optional<double> duration, bool raise_on_failure) {
    const Vector q0 = joint_vector(start, "start"), q1 = joint_vector(goal, "goal");
    Status s;
    {
      py::gil_scoped_release release;  // plan() touches no Python object
      s = duration ? planner_.plan(q0, q1, *duration) : planner_.plan(q0, q1);
    }
    planned_ = s == Status::ok;
    if (raise_on_failure) check("Planner.plan", s);
    return s;
  }

  Status replan(double earliest, bool raise_on_failure) {
    Status s;
    {
      py::gil_scoped_release release;
      s = planner_.replan(earliest);
    }
    if (raise_on_failure) check("Planner.replan", s);
    return s;
  }

  void require_plan(const char* what) const {
    if (!planned_) raise_status(what, Status::not_planned);
  }

  py::tuple sample(double t) const {
    require_plan("Planner.sample");
    const auto s = planner_.trajectory().sample(t);
    return py::make_tuple(to_array(s.q), to_array(s.qd), to_array(s.qdd));
  }

  // The whole trajectory at the given times (or `samples` evenly spread over [0, T]): a dict of
  // numpy arrays t (n), q, qd, qdd (n x joints) and tip (n x 3).
  py::dict sample_trajectory(py::object times, py::object samples_arg) const {
    require_plan("Planner.sample_trajectory");
    const auto& traj = planner_.trajectory();
    std::vector<double> t;
    if (!times.is_none() && !samples_arg.is_none())
      throw py::value_error("sample_trajectory: give times or samples, not both");
    if (times.is_none()) {
      const int samples = samples_arg.is_none() ? 1501 : samples_arg.cast<int>();
      if (samples < 2) throw py::value_error("samples must be >= 2");
      for (int k = 0; k < samples; ++k)
        t.push_back(traj.duration() * static_cast<double>(k) / static_cast<double>(samples - 1));
    } else {
      const auto a = times.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      for (py::ssize_t k = 0; k < a.size(); ++k) t.push_back(a.data()[k]);
    }
    const py::ssize_t n = static_cast<py::ssize_t>(t.size());
    const py::ssize_t j = traj.joints();
    py::array_t<double> ta(n), q({n, j}), qd({n, j}), qdd({n, j}), tip({n, py::ssize_t{3}});
    auto tw = ta.mutable_unchecked<1>();
    auto qw = q.mutable_unchecked<2>(), qdw = qd.mutable_unchecked<2>(), qddw = qdd.mutable_unchecked<2>();
    auto tipw = tip.mutable_unchecked<2>();
    PlannerD::TrajectoryType::State s;
    for (py::ssize_t k = 0; k < n; ++k) {
      tw(k) = t[static_cast<std::size_t>(k)];
      traj.sample(t[static_cast<std::size_t>(k)], s);
      for (py::ssize_t i = 0; i < j; ++i) {
        const Eigen::Index e = static_cast<Eigen::Index>(i);
        qw(k, i) = s.q[e];
        qdw(k, i) = s.qd[e];
        qddw(k, i) = s.qdd[e];
      }
      const sidestep::Vec3<double> p = sidestep::tip_position(planner_.robot(), s.q);
      for (py::ssize_t c = 0; c < 3; ++c) tipw(k, c) = p[static_cast<Eigen::Index>(c)];
    }
    py::dict out;
    out["t"] = ta;
    out["q"] = q;
    out["qd"] = qd;
    out["qdd"] = qdd;
    out["tip"] = tip;
    return out;
  }

  py::list windows() const {
    require_plan("Planner.windows");
    py::list out;
    const auto& traj = planner_.trajectory();
    for (int w = 0; w < traj.window_count(); ++w) {
      py::dict d;
      d["start"] = traj.window(w).start;
      d["duration"] = traj.window(w).duration;
      d["rho"] = to_array(traj.window(w).rho);
      out.append(d);
    }
    return out;
  }

  double duration() const {
    require_plan("Planner.duration");
    return planner_.trajectory().duration();
  }

  const PlannerD& planner() const { return planner_; }

 private:
  PlannerD planner_;
  bool planned_ = false;
};

}  // namespace

PYBIND11_MODULE(sidestep, m) {
  m.doc() = "sidestep: obstacle-avoiding joint trajectories for robot arms (Planner<double>)";
  m.attr("__version__") = SIDESTEP_VERSION_STRING;
  m.attr("MAX_JOINTS") = sidestep::kMaxJoints;
  m.attr("MAX_WINDOWS") = sidestep::kMaxWindows;
  m.attr("MAX_OBSTACLES") = sidestep::kMaxObstacles;

  py::enum_<Status> status(m, "Status", "Every outcome of a call (sidestep::Status)");
  for (int v = 0;; ++v) {
    const Status s = static_cast<Status>(v);
    const char* name = sidestep::to_string(s);
    if (std::string(name) == "unknown") break;
    status.value(name, s);
  }

  // class SidestepError(RuntimeError) with .status, defined in Python for a plain __init__.
  py::dict scope;
  scope["Status"] = status;
  py::exec(R"(
class SidestepError(RuntimeError):
    """A sidestep call did not return ok: .status is the sidestep.Status."""
    def __init__(self, message, status):
        super().__init__(message)
        self.status = status
)", py::globals(), scope);
  py::object error = scope["SidestepError"];
  error.attr("__module__") = "sidestep";
  m.attr("SidestepError") = error;
  g_error = error.ptr();
  error.inc_ref();  // lives as long as the interpreter

  py::enum_<sidestep::Amplitude>(m, "Amplitude")
      .value("relative", sidestep::Amplitude::relative)
      .value("absolute", sidestep::Amplitude::absolute);
  py::enum_<sidestep::WindowPolicy>(m, "WindowPolicy")
      .value("centred", sidestep::WindowPolicy::centred)
      .value("on_entry", sidestep::WindowPolicy::on_entry);
  py::enum_<sidestep::EllipsoidModel>(m, "EllipsoidModel")
      .value("bounding_sphere", sidestep::EllipsoidModel::bounding_sphere)
      .value("exact", sidestep::EllipsoidModel::exact);
  py::enum_<sidestep::OptimiserStatus>(m, "OptimiserStatus")
      .value("not_run", sidestep::OptimiserStatus::not_run)
      .value("converged", sidestep::OptimiserStatus::converged)
      .value("iteration_limit", sidestep::OptimiserStatus::iteration_limit)
      .value("evaluation_limit", sidestep::OptimiserStatus::evaluation_limit);

  py::class_<RobotD>(m, "Robot", "A revolute arm from a DH table")
      .def_static("melfa_rv1a", &sidestep::melfa_rv1a<double, sidestep::kMaxJoints>)
      .def_static("ur5e", &sidestep::ur5e<double, sidestep::kMaxJoints>)
      .def_static("panda", &sidestep::panda<double, sidestep::kMaxJoints>)
      .def_static("dh", &robot_from_dh, py::arg("rows"), py::arg("convention") = "modified",
                  py::arg("tool") = std::vector<double>{0.0, 0.0, 0.0},
                  "rows: dicts with alpha, a, d, offset, lower, upper, max_velocity, "
                  "max_acceleration, link_radius (m, the capsule of the link after the joint; missing keys: 0, no limits, no capsule)")
      .def_property_readonly("joints", &RobotD::joints)
      .def_property_readonly("lower", [](const RobotD& r) { return to_array(r.lower()); })
      .def_property_readonly("upper", [](const RobotD& r) { return to_array(r.upper()); })
      .def("tip", [](const RobotD& r, const py::array_t<double, py::array::c_style | py::array::forcecast>& q) {
        const Vector v = joint_vector(q, "q");
        if (v.size() != r.joints()) raise_status("Robot.tip", Status::invalid_joint_count);
        const sidestep::Vec3<double> p = sidestep::tip_position(r, v);
        return std::vector<double>{p[0], p[1], p[2]};
      })
      .def("inverse_kinematics",
           [](const RobotD& r, const std::vector<double>& position,
              const py::array_t<double, py::array::c_style | py::array::forcecast>& seed,
              std::optional<std::vector<double>> rpy) {
             if (position.size() != 3 || (rpy && rpy->size() != 3))
               raise_status("Robot.inverse_kinematics", Status::invalid_value);
             sidestep::IkTarget<double> target;
             target.position = {position[0], position[1], position[2]};
             if (rpy) {
               target.has_orientation = true;
               target.orientation = sidestep::rotation_from_rpy<double>({(*rpy)[0], (*rpy)[1], (*rpy)[2]});
             }
             Vector q;
             const sidestep::IkResult<double> res = sidestep::inverse_kinematics(
                 r, target, joint_vector(seed, "seed"), sidestep::IkSettings<double>{}, q);
             check("Robot.inverse_kinematics", res.status);  // unreachable raises, with the status
             return to_array(q);
           },
           py::arg("position"), py::arg("seed"), py::arg("rpy") = py::none(),
           "joint angles within the limits putting the tool point at `position` (and the last "
           "frame at `rpy`); SidestepError with Status.unreachable when none does");

  py::class_<Settings>(m, "Settings", "PlannerSettings<double>: the problem and the budget")
      .def(py::init<>())
      .def_readwrite("clearance", &Settings::clearance)
      .def_readwrite("window", &Settings::window)
      .def_readwrite("samples", &Settings::samples)
      .def_readwrite("rho_max", &Settings::rho_max)
      .def_readwrite("amplitude", &Settings::amplitude)
      .def_readwrite("window_policy", &Settings::window_policy)
      .def_readwrite("ellipsoid_model", &Settings::ellipsoid_model)
      .def_readwrite("joint_motion_weight", &Settings::joint_motion_weight)
      .def_readwrite("link_collisions", &Settings::link_collisions)
      .def_readwrite("link_clearance", &Settings::link_clearance)
      .def_readwrite("coarse_samples", &Settings::coarse_samples)
      .def_readwrite("max_starts", &Settings::max_starts)
      .def_readwrite("probe_iterations", &Settings::probe_iterations)
      .def_readwrite("probe_samples", &Settings::probe_samples)
      .def_readwrite("finalists", &Settings::finalists)
      .def_readwrite("max_iterations", &Settings::max_iterations)
      .def_readwrite("max_evaluations", &Settings::max_evaluations)
      .def_readwrite("max_repairs", &Settings::max_repairs)
      .def_readwrite("step_tolerance", &Settings::step_tolerance)
      .def_readwrite("objective_tolerance", &Settings::objective_tolerance)
      .def_readwrite("duration_growth_steps", &Settings::duration_growth_steps)
      .def_readwrite("duration_refine_steps", &Settings::duration_refine_steps);

  py::class_<ObstacleD>(m, "Obstacle")
      .def_static("sphere", [](const std::vector<double>& c, double r) {
        return ObstacleD::sphere(vec3(c, "centre"), r);
      }, py::arg("centre"), py::arg("radius"))
      .def_static("ellipsoid", [](const std::vector<double>& c, const std::vector<double>& semi,
                                  const std::vector<double>& rpy) {
        return ObstacleD::ellipsoid(vec3(c, "centre"), vec3(semi, "semi_axes"), vec3(rpy, "rpy"));
      }, py::arg("centre"), py::arg("semi_axes"), py::arg("rpy") = std::vector<double>{0, 0, 0})
      .def_property_readonly("centre", [](const ObstacleD& o) {
        return std::vector<double>{o.center[0], o.center[1], o.center[2]};
      })
      .def_property_readonly("semi_axes", [](const ObstacleD& o) {
        return std::vector<double>{o.semi_axes[0], o.semi_axes[1], o.semi_axes[2]};
      })
      .def_property_readonly("is_sphere", [](const ObstacleD& o) {
        return o.shape == sidestep::ObstacleShape::sphere;
      });

  using Stats = sidestep::PlanStatistics<double>;
  py::class_<Stats>(m, "Statistics")
      .def_readonly("optimiser", &Stats::optimiser)
      .def_readonly("windows", &Stats::windows)
      .def_readonly("iterations", &Stats::iterations)
      .def_readonly("evaluations", &Stats::evaluations)
      .def_readonly("verifications", &Stats::verifications)
      .def_readonly("starts", &Stats::starts)
      .def_readonly("feasible_starts", &Stats::feasible_starts)
      .def_readonly("merged_descents", &Stats::merged_descents)
      .def_readonly("predesigned_length", &Stats::predesigned_length)
      .def_readonly("optimised_length", &Stats::optimised_length)
      .def_readonly("predesigned_min_clearance", &Stats::predesigned_min_clearance)
      .def_readonly("min_clearance", &Stats::min_clearance)
      .def_readonly("certified_clearance", &Stats::certified_clearance)
      .def_readonly("certificate_retries", &Stats::certificate_retries);

  py::class_<PyPlanner>(m, "Planner", "Planner<double>; raises SidestepError on a bad robot or settings")
      .def(py::init<const RobotD&, const Settings&>(), py::arg("robot"),
           py::arg("settings") = Settings{})
      .def("add_obstacle", &PyPlanner::add_obstacle, py::arg("obstacle"))
      .def("clear_obstacles", &PyPlanner::clear_obstacles)
      .def("truncate_obstacles", &PyPlanner::truncate_obstacles, py::arg("count"))
      .def_property_readonly("obstacle_count", &PyPlanner::obstacle_count)
      .def("plan", &PyPlanner::plan, py::arg("start"), py::arg("goal"), py::arg("duration") = py::none(),
           py::arg("raise_on_failure") = true,
           "duration None: the shortest T whose plan keeps every rate limit (see duration_choice)")
      .def_property_readonly("duration_choice", [](const PyPlanner& p) {
        const sidestep::DurationChoice<double>& c = p.planner().duration_choice();
        py::dict d;
        d["chosen"] = c.chosen;
        d["duration"] = c.duration;
        d["without_avoidance"] = c.unavoided.duration;
        d["binding_joint"] = c.unavoided.joint;
        d["binding_limit"] = sidestep::to_string(c.unavoided.limit);
        d["plans"] = c.plans;
        return d;
      })
      .def("replan", &PyPlanner::replan, py::arg("earliest"), py::arg("raise_on_failure") = true)
      .def_property_readonly("statistics", [](const PyPlanner& p) { return p.planner().statistics(); })
      .def_property_readonly("status", [](const PyPlanner& p) { return p.planner().status(); })
      .def_property_readonly("duration", &PyPlanner::duration)
      .def_property_readonly("windows", &PyPlanner::windows)
      .def_property_readonly("worst_case_evaluations",
                             [](const PyPlanner& p) { return p.planner().worst_case_evaluations(); })
      .def("feasible", [](const PyPlanner& p) { return p.planner().feasible(); })
      .def("sample", &PyPlanner::sample, py::arg("t"), "(q, qd, qdd) at time t")
      .def("sample_trajectory", &PyPlanner::sample_trajectory, py::arg("times") = py::none(),
           py::arg("samples") = py::none(),
           "dict of numpy arrays t, q, qd, qdd, tip over the given times or `samples` evenly "
           "spread over [0, T] (default 1501; not both)");
}
