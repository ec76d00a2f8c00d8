// libFuzzer target: the C API (include/sidestep.h) driven by a fuzzed sequence of calls on one
// double and one float planner, with fuzzed arguments: numbers of every kind, enum values out
// of range, null pointers, counts past the capacities, uninitialised storage. Every call must
// return a named status (never crash, never a sanitizer report), and after an ok plan every
// sample(t), for any t, must be finite.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "fuzz_support.hpp"
#include "sidestep.h"

extern "C" {
sidestep_status fuzz_configure(int f, sidestep_planner* pd, sidestep_plannerf* pf, int convention,
                               const sidestep_dh_joint* rows, int count, const double* tool,
                               const sidestep_settings* settings);
sidestep_status fuzz_configure_preset(int f, sidestep_planner* pd, sidestep_plannerf* pf,
                                      int preset, const sidestep_settings* settings);
void fuzz_settings_enums(sidestep_settings* s, int amplitude, int policy, int model);
const char* fuzz_status_string(int status);
}


namespace {

constexpr auto number = sidestep::fuzz::hostile_number;

void named(sidestep_status s) {
  SIDESTEP_FUZZ_REQUIRE(static_cast<int>(s) >= 0 && static_cast<int>(s) < SIDESTEP_STATUS_COUNT);
  SIDESTEP_FUZZ_REQUIRE(sidestep_status_string(s) != nullptr);
}

// Enum values as a C caller may pass them: out of range too.
int any_enum(FuzzedDataProvider& in) { return in.ConsumeIntegralInRange<int>(-1, 3); }

sidestep_planner planner_d;
sidestep_plannerf planner_f;
sidestep_handoff handoff_d;
sidestep_f_handoff handoff_f;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  // Uninitialised storage first (garbage, not zeros): every call must refuse it by name.
  if (in.ConsumeBool()) {
    std::memset(&planner_d, in.ConsumeIntegral<int>() & 0xff, sizeof planner_d);
    std::memset(&planner_f, in.ConsumeIntegral<int>() & 0xff, sizeof planner_f);
    std::memset(&handoff_d, in.ConsumeIntegral<int>() & 0xff, sizeof handoff_d);
    std::memset(&handoff_f, in.ConsumeIntegral<int>() & 0xff, sizeof handoff_f);
  } else {
    named(sidestep_planner_init(&planner_d));
    named(sidestep_plannerf_init(&planner_f));
    named(sidestep_handoff_init(&handoff_d));
    named(sidestep_f_handoff_init(&handoff_f));
  }
  sidestep_settings settings;
  named(sidestep_settings_default(&settings));
  for (int op = 0; op < 24 && in.remaining_bytes() > 0; ++op) {
    const bool f = in.ConsumeBool();
    sidestep_planner* pd = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : &planner_d;
    sidestep_plannerf* pf = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? nullptr : &planner_f;
    switch (in.ConsumeIntegralInRange<int>(0, 14)) {
      case 0: {  // settings, fuzzed
        settings.clearance = number(in, 0.0, 0.2);
        settings.samples = in.ConsumeIntegralInRange<int>(-2, 301);
        settings.window = number(in, 0.1, 8.0);
        settings.rho_max = number(in, 0.1, 4.0);
        fuzz_settings_enums(&settings, any_enum(in), any_enum(in), any_enum(in));
        settings.link_collisions = in.ConsumeIntegral<int>();
        settings.link_clearance = number(in, -1.0, 0.2);
        settings.coarse_samples = in.ConsumeIntegralInRange<int>(-1, 64);
        settings.max_starts = in.ConsumeIntegralInRange<int>(-1, 17);
        settings.max_evaluations = in.ConsumeIntegralInRange<int>(-1, 100);
        settings.max_iterations = in.ConsumeIntegralInRange<int>(-1, 30);
        break;
      }
      case 1: {
        const int preset = any_enum(in);
        named(fuzz_configure_preset(f, pd, pf, preset, in.ConsumeBool() ? &settings : nullptr));
        break;
      }
      case 2: {
        sidestep_dh_joint rows[SIDESTEP_C_MAX_JOINTS + 1];
        const int count = in.ConsumeIntegralInRange<int>(-1, SIDESTEP_C_MAX_JOINTS + 1);
        for (sidestep_dh_joint& r : rows) {
          named(sidestep_dh_joint_default(&r));
          r.alpha = number(in, -3.2, 3.2);
          r.a = number(in, 0.0, 0.5);
          r.d = number(in, 0.0, 0.5);
          if (in.ConsumeBool()) r.link_radius = number(in, 0.0, 0.1);
          if (in.ConsumeBool()) {
            r.lower = number(in, -3.2, 0.0);
            r.upper = number(in, 0.0, 3.2);
          }
        }
        const double tool[3] = {number(in, 0, 0.2), 0.0, number(in, 0, 0.2)};
        const int conv = any_enum(in);
        const sidestep_dh_joint* table = in.ConsumeBool() ? rows : nullptr;
        named(fuzz_configure(f, pd, pf, conv, table, count, in.ConsumeBool() ? tool : nullptr,
                             &settings));
        break;
      }
      case 3: {
        const double c[3] = {number(in, -0.8, 0.8), number(in, -0.8, 0.8), number(in, -0.2, 1.0)};
        const double r = number(in, 0.0, 0.2);
        named(f ? sidestep_f_add_sphere(pf, c, r) : sidestep_add_sphere(pd, in.ConsumeBool() ? c : nullptr, r));
        break;
      }
      case 4: {
        const double c[3] = {number(in, -0.8, 0.8), number(in, -0.8, 0.8), number(in, -0.2, 1.0)};
        const double s[3] = {number(in, 0.0, 0.2), number(in, 0.0, 0.2), number(in, 0.0, 0.2)};
        const double rpy[3] = {number(in, -4, 4), number(in, -4, 4), number(in, -4, 4)};
        named(f ? sidestep_f_add_ellipsoid(pf, c, s, rpy)
                : sidestep_add_ellipsoid(pd, c, in.ConsumeBool() ? s : nullptr, rpy));
        break;
      }
      case 5:
        named(f ? sidestep_f_truncate_obstacles(pf, in.ConsumeIntegralInRange<int>(-1, 9))
                : sidestep_clear_obstacles(pd));
        break;
      case 6:
      case 7: {
        double start[SIDESTEP_C_MAX_JOINTS + 1], goal[SIDESTEP_C_MAX_JOINTS + 1];
        for (int j = 0; j <= SIDESTEP_C_MAX_JOINTS; ++j) {
          start[j] = number(in, -3.0, 3.0);
          goal[j] = number(in, -3.0, 3.0);
        }
        const int joints = in.ConsumeIntegralInRange<int>(-1, SIDESTEP_C_MAX_JOINTS + 1);
        const double T = number(in, 0.5, 20.0);
        if (in.ConsumeBool())
          named(f ? sidestep_f_plan(pf, start, goal, joints, T) : sidestep_plan(pd, start, goal, joints, T));
        else
          named(f ? sidestep_f_plan_within_limits(pf, start, goal, joints)
                  : sidestep_plan_within_limits(pd, in.ConsumeBool() ? start : nullptr, goal, joints));
        break;
      }
      case 8:
        named(f ? sidestep_f_replan(pf, number(in, 0.0, 20.0)) : sidestep_replan(pd, number(in, 0.0, 20.0)));
        break;
      case 9: {
        double q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS], qdd[SIDESTEP_C_MAX_JOINTS];
        const double t = number(in, -1.0, 25.0);
        const sidestep_status s = f ? sidestep_f_sample(pf, t, q, qd, qdd)
                                    : sidestep_sample(pd, t, q, in.ConsumeBool() ? qd : nullptr,
                                                      in.ConsumeBool() ? qdd : nullptr);
        named(s);
        int joints = 0;
        if (s == SIDESTEP_OK && (f ? sidestep_f_joint_count(pf, &joints) : sidestep_joint_count(pd, &joints)) == SIDESTEP_OK)
          for (int j = 0; j < joints && std::isfinite(t); ++j) SIDESTEP_FUZZ_REQUIRE(std::isfinite(q[j]));
        break;
      }
      case 10: {
        sidestep_statistics st;
        named(f ? sidestep_f_statistics_get(pf, &st) : sidestep_statistics_get(pd, in.ConsumeBool() ? &st : nullptr));
        break;
      }
      case 11: {
        double start = 0, duration = 0, rho[SIDESTEP_C_MAX_JOINTS];
        const int w = in.ConsumeIntegralInRange<int>(-1, SIDESTEP_C_MAX_WINDOWS + 1);
        named(f ? sidestep_f_window(pf, w, &start, &duration, rho)
                : sidestep_window(pd, w, &start, &duration, in.ConsumeBool() ? rho : nullptr));
        int windows = 0;
        named(f ? sidestep_f_window_count(pf, &windows) : sidestep_window_count(pd, &windows));
        break;
      }
      case 12:
        SIDESTEP_FUZZ_REQUIRE(fuzz_status_string(in.ConsumeIntegralInRange<int>(-2, 40)) != nullptr);
        break;
      case 13: {  // the handoff: publish what the planner has, or sample the latest at any t
        if (in.ConsumeBool()) {
          named(f ? sidestep_f_handoff_publish(in.ConsumeBool() ? &handoff_f : nullptr, pf)
                  : sidestep_handoff_publish(&handoff_d, pd));
          break;
        }
        double q[SIDESTEP_C_MAX_JOINTS], qd[SIDESTEP_C_MAX_JOINTS], T = 0;
        const double t = number(in, -1.0, 25.0);
        const sidestep_status s =
            f ? sidestep_f_handoff_sample(&handoff_f, t, q, qd, nullptr, &T)
              : sidestep_handoff_sample(&handoff_d, t, q, in.ConsumeBool() ? qd : nullptr, nullptr,
                                        in.ConsumeBool() ? &T : nullptr);
        named(s);
        if (s == SIDESTEP_OK && f) SIDESTEP_FUZZ_REQUIRE(std::isfinite(q[0]) && T > 0.0);
        break;
      }
      default: {
        double T = 0;
        int count = 0;
        named(f ? sidestep_f_duration(pf, &T) : sidestep_duration(pd, in.ConsumeBool() ? &T : nullptr));
        named(f ? sidestep_f_obstacle_count(pf, &count) : sidestep_obstacle_count(pd, &count));
        break;
      }
    }
  }
  return 0;
}
