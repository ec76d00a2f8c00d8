/* The calls of fuzz_c_api.cpp that pass enum values, made from C as a C caller makes them: in C
 * any int converts to an enum type, while in C++ merely loading an out-of-range enum value is
 * undefined (and -fsanitize=enum says so in the fuzzer's own code before the API is reached). */
#include "sidestep.h"

sidestep_status fuzz_configure(int f, sidestep_planner* pd, sidestep_plannerf* pf, int convention,
                               const sidestep_dh_joint* rows, int count, const double* tool,
                               const sidestep_settings* settings) {
  const sidestep_dh_convention c = (sidestep_dh_convention)convention;
  return f ? sidestep_f_configure(pf, c, rows, count, tool, settings)
           : sidestep_configure(pd, c, rows, count, tool, settings);
}

sidestep_status fuzz_configure_preset(int f, sidestep_planner* pd, sidestep_plannerf* pf,
                                      int preset, const sidestep_settings* settings) {
  const sidestep_robot_preset r = (sidestep_robot_preset)preset;
  return f ? sidestep_f_configure_preset(pf, r, settings) : sidestep_configure_preset(pd, r, settings);
}

void fuzz_settings_enums(sidestep_settings* s, int amplitude, int policy, int model) {
  s->amplitude = (sidestep_amplitude)amplitude;
  s->window_policy = (sidestep_window_policy)policy;
  s->ellipsoid_model = (sidestep_ellipsoid_model)model;
}

const char* fuzz_status_string(int status) { return sidestep_status_string((sidestep_status)status); }
