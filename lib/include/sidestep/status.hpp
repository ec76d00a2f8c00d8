// Status codes: every fallible call returns one; nothing throws.
#pragma once

#include <cstdint>

namespace sidestep {

// [[nodiscard]]: a call whose status is dropped does not compile (warnings are errors).
enum class [[nodiscard]] Status : std::uint8_t {
  ok = 0,
  // Bad input, detected before any work is done.
  invalid_joint_count,     // zero joints, or more than the compile-time capacity
  invalid_duration,        // duration not finite or not > 0
  invalid_window,          // window duration <= 0, or window not inside [0, T]
  invalid_value,           // a non-finite number where a finite one is required (or finite ends
                           // whose motion's rates would overflow)
  invalid_obstacle,        // negative radius / semi-axis, or non-finite geometry
  invalid_limits,          // lower > upper, or a rate limit NaN or <= 0
  start_outside_limits,    // start configuration violates a joint limit
  goal_outside_limits,     // goal configuration violates a joint limit
  duration_too_short,      // the pre-designed motion alone breaks a velocity or acceleration limit
  unreachable,             // inverse kinematics: no posture within the limits reaches the target
  capacity_exceeded,       // more windows / obstacles than the capacity allows
  unsupported,             // reserved (the C API's numbering): no option returns it today
  // Planning outcomes.
  start_in_collision,      // the start tip is closer than the clearance: no window can help
  goal_in_collision,       // the goal tip is closer than the clearance
  no_feasible_solution,    // no amplitudes found that satisfy every constraint
  late_detection,          // replanning: a hazard starts before a new window may start
  not_planned,             // replan() without a successful plan() to start from
  // Later additions keep the numbers above (the C API's values).
  no_link_capsules,        // link collisions on, but no joint has a link radius
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::invalid_joint_count: return "invalid_joint_count";
    case Status::invalid_duration: return "invalid_duration";
    case Status::invalid_window: return "invalid_window";
    case Status::invalid_value: return "invalid_value";
    case Status::invalid_obstacle: return "invalid_obstacle";
    case Status::invalid_limits: return "invalid_limits";
    case Status::start_outside_limits: return "start_outside_limits";
    case Status::goal_outside_limits: return "goal_outside_limits";
    case Status::duration_too_short: return "duration_too_short";
    case Status::unreachable: return "unreachable";
    case Status::capacity_exceeded: return "capacity_exceeded";
    case Status::unsupported: return "unsupported";
    case Status::start_in_collision: return "start_in_collision";
    case Status::goal_in_collision: return "goal_in_collision";
    case Status::no_feasible_solution: return "no_feasible_solution";
    case Status::late_detection: return "late_detection";
    case Status::not_planned: return "not_planned";
    case Status::no_link_capsules: return "no_link_capsules";
  }
  return "unknown";
}

}  // namespace sidestep
