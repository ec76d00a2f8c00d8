/* Calls of the C API with enum arguments outside their enums, made from C for the C++ tests
 * (test_c_api_bad_input.cpp). In C an enum is an int and any int value converts to it; in C++
 * loading an enum object whose value is outside the enum's range is undefined (UBSan's
 * -fsanitize=enum reports it), so the C++ test cannot pass such a value itself. */
#include "enum_calls.h"

sidestep_status test_configure_convention(sidestep_planner* planner, int convention,
                                          const sidestep_dh_joint* joints, int count) {
  return sidestep_configure(planner, (sidestep_dh_convention)convention, joints, count, NULL, NULL);
}

sidestep_status test_f_configure_convention(sidestep_plannerf* planner, int convention,
                                            const sidestep_dh_joint* joints, int count) {
  return sidestep_f_configure(planner, (sidestep_dh_convention)convention, joints, count, NULL,
                              NULL);
}

sidestep_status test_configure_preset(sidestep_planner* planner, int preset) {
  return sidestep_configure_preset(planner, (sidestep_robot_preset)preset, NULL);
}

sidestep_status test_f_configure_preset(sidestep_plannerf* planner, int preset) {
  return sidestep_f_configure_preset(planner, (sidestep_robot_preset)preset, NULL);
}
