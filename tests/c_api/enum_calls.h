/* C API calls with an enum argument given as any int (enum_calls.c, compiled as C). */
#ifndef SIDESTEP_TEST_ENUM_CALLS_H
#define SIDESTEP_TEST_ENUM_CALLS_H

#include "sidestep.h"

#ifdef __cplusplus
extern "C" {
#endif

sidestep_status test_configure_convention(sidestep_planner* planner, int convention,
                                          const sidestep_dh_joint* joints, int count);
sidestep_status test_f_configure_convention(sidestep_plannerf* planner, int convention,
                                            const sidestep_dh_joint* joints, int count);
sidestep_status test_configure_preset(sidestep_planner* planner, int preset);
sidestep_status test_f_configure_preset(sidestep_plannerf* planner, int preset);

#ifdef __cplusplus
}
#endif

#endif
