find_package(GTest REQUIRED)
include(GoogleTest)

# The sanitizer build, said once for both compilers: the NLopt comparisons are left to the
# normal build there, and the heap guard must count the C allocator (through ASan's hooks,
# heap_guard.cpp).
if(SIDESTEP_SANITIZE)
  add_compile_definitions(SIDESTEP_SANITIZED=1)
endif()

# -Wmaybe-uninitialized: GCC 12 false positives on Eigen fixed-capacity storage past size().
set(SIDESTEP_TEST_OPTIONS ${SIDESTEP_WARNINGS} ${SIDESTEP_NO_USELESS_CAST} ${SIDESTEP_NO_MAYBE_UNINITIALIZED})

# One precompiled header for every test executable: GoogleTest, Eigen and the library's headers
# take about 4.5 s to parse in each of some 25 test translation units, twice in CI (the host and
# the sanitizer build). Loading the header is not free either: measured, each unit compiles
# 1.2-1.5 s faster with it (test_shapes.cpp 5.3 -> 3.9 s). The first test target builds it, the
# others reuse it (the same compile options, so the same header is valid for all).
set(SIDESTEP_TEST_PCH_OWNER "")
function(sidestep_test_pch name)
  if(SIDESTEP_TEST_PCH_OWNER STREQUAL "")
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Eigenvalues>
                              <Eigen/LU> <sidestep/sidestep.hpp> <random> <vector> <string>)
    set(SIDESTEP_TEST_PCH_OWNER ${name} PARENT_SCOPE)
  else()
    target_precompile_headers(${name} REUSE_FROM ${SIDESTEP_TEST_PCH_OWNER})
  endif()
endfunction()

# One executable per component, discovered test by test so ctest reports each one. (A macro, so
# that sidestep_test_pch's PARENT_SCOPE is this directory's.)
macro(sidestep_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sidestep::sidestep GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${SIDESTEP_TEST_OPTIONS})
  sidestep_test_pch(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
endmacro()

sidestep_test(test_shapes test_shapes.cpp)
sidestep_test(test_sincos test_sincos.cpp)
sidestep_test(test_joint_rotor test_joint_rotor.cpp)
sidestep_test(test_trajectory test_trajectory.cpp)
find_package(Threads REQUIRED)
sidestep_test(test_trajectory_handoff test_trajectory_handoff.cpp)
target_link_libraries(test_trajectory_handoff PRIVATE Threads::Threads)
# The same two-thread race under ThreadSanitizer, which reports the data race of a wrong handoff
# even when the hardware happens to hide the torn read. Header-only (it instantiates its own
# Trajectory), so it needs no instrumented archive; not in the sanitizer build (TSan and ASan do
# not mix).
if(NOT SIDESTEP_SANITIZE)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=thread)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=thread)
  check_cxx_source_compiles("int main() { return 0; }" SIDESTEP_HAVE_TSAN)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(SIDESTEP_HAVE_TSAN)
    add_executable(tsan_trajectory_handoff tsan_trajectory_handoff.cpp)
    target_include_directories(tsan_trajectory_handoff PRIVATE
      $<TARGET_PROPERTY:sidestep::sidestep,INTERFACE_INCLUDE_DIRECTORIES>)
    target_link_libraries(tsan_trajectory_handoff PRIVATE Eigen3::Eigen Threads::Threads)
    target_compile_features(tsan_trajectory_handoff PRIVATE cxx_std_17)
    target_compile_options(tsan_trajectory_handoff PRIVATE ${SIDESTEP_TEST_OPTIONS} -O1 -g
                           -fsanitize=thread)
    target_link_options(tsan_trajectory_handoff PRIVATE -fsanitize=thread)
    add_test(NAME tsan_trajectory_handoff COMMAND tsan_trajectory_handoff)
    set_tests_properties(tsan_trajectory_handoff PROPERTIES LABELS unit
                         ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66")
  endif()
endif()
sidestep_test(test_kinematics test_kinematics.cpp)
sidestep_test(test_obstacles test_obstacles.cpp)
sidestep_test(test_box_qp test_box_qp.cpp)
sidestep_test(test_planner test_planner.cpp)
sidestep_test(test_certificate test_certificate.cpp)
sidestep_test(test_grid_scan test_grid_scan.cpp)
sidestep_test(test_rate_limits test_rate_limits.cpp)
sidestep_test(test_inverse_kinematics test_inverse_kinematics.cpp)
sidestep_test(test_ellipsoid_distance test_ellipsoid_distance.cpp)
sidestep_test(test_segment_distance test_segment_distance.cpp)
sidestep_test(test_arm_bodies test_arm_bodies.cpp)
sidestep_test(test_bad_input test_bad_input.cpp)
# Replaces the global allocator: a binary of its own (under AddressSanitizer it counts through
# the sanitizer's allocation hooks instead, see heap_guard.cpp).
sidestep_test(test_no_heap test_no_heap.cpp heap_guard.cpp)
# Valgrind memcheck over a 6-joint and a 7-joint plan (not in sanitizer builds: the two do not
# mix).
find_program(SIDESTEP_VALGRIND valgrind)
if(SIDESTEP_VALGRIND AND NOT SIDESTEP_SANITIZE)
  add_executable(memcheck_plans memcheck_plans.cpp)
  target_link_libraries(memcheck_plans PRIVATE sidestep::sidestep)
  target_compile_options(memcheck_plans PRIVATE ${SIDESTEP_TEST_OPTIONS})
  add_test(NAME memcheck_plans
           COMMAND ${SIDESTEP_VALGRIND} --tool=memcheck --error-exitcode=3 --leak-check=full
                   --errors-for-leak-kinds=all --track-origins=yes $<TARGET_FILE:memcheck_plans>)
  set_tests_properties(memcheck_plans PROPERTIES LABELS memcheck TIMEOUT 300)
endif()
# host_sim: scenario loader and command line (needs the host_sim targets).
if(TARGET sidestep_host_sim_core AND TARGET host_sim)
  sidestep_test(test_host_sim_loader test_host_sim_loader.cpp)
  target_link_libraries(test_host_sim_loader PRIVATE sidestep_host_sim_core)
  target_compile_definitions(test_host_sim_loader PRIVATE
    HOST_SIM_EXE="$<TARGET_FILE:host_sim>"
    HOST_SIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/host_sim/scenarios")
  add_dependencies(test_host_sim_loader host_sim)
endif()
# Parity with the NLopt reference (needs the reference solver; label parity, not unit).
if(TARGET sidestep_nlopt_reference)
  add_executable(test_parity test_parity.cpp)
  target_link_libraries(test_parity PRIVATE sidestep_nlopt_reference GTest::gtest_main)
  target_compile_options(test_parity PRIVATE ${SIDESTEP_TEST_OPTIONS})
  sidestep_test_pch(test_parity)
  gtest_discover_tests(test_parity DISCOVERY_TIMEOUT 30 PROPERTIES LABELS parity TIMEOUT 300)
endif()
# host_sim batch and the trajectory.csv columns re-derived (needs the host_sim targets).
if(TARGET sidestep_host_sim_core AND TARGET host_sim)
  sidestep_test(test_host_sim_batch test_host_sim_batch.cpp)
  target_link_libraries(test_host_sim_batch PRIVATE sidestep_host_sim_core)
  target_compile_definitions(test_host_sim_batch PRIVATE HOST_SIM_EXE="$<TARGET_FILE:host_sim>"
    HOST_SIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/host_sim/scenarios")
  add_dependencies(test_host_sim_batch host_sim)
endif()
# The shared scenarios against their independent reference figures.
if(TARGET sidestep_host_sim_core)
  sidestep_test(test_shared_scenarios test_shared_scenarios.cpp)
  target_link_libraries(test_shared_scenarios PRIVATE sidestep_host_sim_core)
  target_compile_definitions(test_shared_scenarios PRIVATE
    HOST_SIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/host_sim/scenarios")
endif()
# host_sim run with recorded detections (replay; needs the host_sim targets).
if(TARGET sidestep_host_sim_core AND TARGET host_sim)
  sidestep_test(test_host_sim_replay test_host_sim_replay.cpp)
  target_link_libraries(test_host_sim_replay PRIVATE sidestep_host_sim_core)
  target_compile_definitions(test_host_sim_replay PRIVATE
    HOST_SIM_EXE="$<TARGET_FILE:host_sim>"
    HOST_SIM_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/host_sim/scenarios")
  add_dependencies(test_host_sim_replay host_sim)
endif()
# Every recorded scenario through host_sim batch, plan times assumed (the budget checks are the
# logic's, not the machine's): every expect block must hold. In the sanitizer build this is the
# run of host_sim over every recorded scenario with no report.
if(TARGET host_sim)
  add_test(NAME host_sim_batch_recorded_scenarios
           COMMAND host_sim batch ${PROJECT_SOURCE_DIR}/host_sim/scenarios
                   --out ${CMAKE_CURRENT_BINARY_DIR}/batch_recorded --assume-plan-us 1)
  set_tests_properties(host_sim_batch_recorded_scenarios PROPERTIES LABELS host_sim TIMEOUT 600)
endif()
# The firmware image compares its plan with host results recorded in a generated header: that
# header must be what host_sim writes with this library, or the target test checks stale figures.
if(TARGET host_sim)
  add_test(NAME firmware_scenario_header_current
           COMMAND bash ${PROJECT_SOURCE_DIR}/firmware/check_scenario_header.sh $<TARGET_FILE:host_sim>)
  set_tests_properties(firmware_scenario_header_current PROPERTIES LABELS unit)
endif()
# The repository is self-contained: no tracked file names a path outside it (the problem and the
# formats are docs/algorithm.md and docs/scenario-format.md). Needs git and a work tree.
add_test(NAME repository_self_contained
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/check_self_contained.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repository_self_contained PROPERTIES LABELS unit)
# The C API: a C99 program (-pedantic, the C warnings) that plans paper_like, and a C++ test that
# compares the C API with the C++ planner bit for bit.
add_executable(test_c_api_c c_api/test_c_api.c)
set_target_properties(test_c_api_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(test_c_api_c PRIVATE sidestep::c m)
target_compile_options(test_c_api_c PRIVATE ${SIDESTEP_C_WARNINGS} -pedantic)
add_test(NAME c_api_c99 COMMAND test_c_api_c)
set_tests_properties(c_api_c99 PROPERTIES LABELS unit)
# Calls with out-of-range enum arguments, made from C (c_api/enum_calls.c says why).
add_library(test_c_enum_calls STATIC c_api/enum_calls.c)
set_target_properties(test_c_enum_calls PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(test_c_enum_calls PRIVATE sidestep::c)
target_compile_options(test_c_enum_calls PRIVATE ${SIDESTEP_C_WARNINGS} -pedantic)
sidestep_test(test_c_api test_c_api.cpp test_c_api_bad_input.cpp)
target_link_libraries(test_c_api PRIVATE test_c_enum_calls sidestep::c)
target_include_directories(test_c_api PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The Python module: its unittest suite (paper_like's figures, bad input) and the example script
# with the Agg backend writing into the build tree. Label python: not in the sanitizer run.
if(TARGET sidestep_python)
  add_test(NAME python_unittest
           COMMAND ${SIDESTEP_PYTHON_EXECUTABLE} -m unittest -v test_sidestep
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python_example_plan_and_plot
           COMMAND ${SIDESTEP_PYTHON_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/examples/python/plan_and_plot.py
                   --out ${CMAKE_CURRENT_BINARY_DIR}/python_example)
  set_tests_properties(python_unittest python_example_plan_and_plot PROPERTIES
    LABELS python ENVIRONMENT "PYTHONPATH=${SIDESTEP_PYTHON_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
endif()
# The CMake package three ways (docs/cmake-package.md), each a consumer project that compiles
# only the library, on one core, beside the other tests (they had run alone on two, RUN_SERIAL
# with -j2, and the host suite took 115 s against 104 s now; their configure steps and links
# left a core idle):
# find_package against an install of this build tree (plus
# pkg-config), add_subdirectory and FetchContent of the source tree. Label package: not in the
# sanitizer run (CMakePresets.json); ctest -LE package skips them.
find_program(SIDESTEP_PKG_CONFIG pkg-config)
foreach(mode find_package add_subdirectory fetchcontent)
  add_test(NAME package_${mode}
           COMMAND nice -n 10 ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_${mode}
                   -DSIDESTEP_BUILD_DIR=${PROJECT_BINARY_DIR}
                   -DPKG_CONFIG=${SIDESTEP_PKG_CONFIG} -DC_COMPILER=${CMAKE_C_COMPILER}
                   -DVERSION=${PROJECT_VERSION} -DJOBS=1
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake)
  set_tests_properties(package_${mode} PROPERTIES LABELS package TIMEOUT 900)
endforeach()
# firmware/host_reference.sh (docs/firmware.md): the firmware's program built for the host with a
# plain g++ command line outside CMake; it had stopped linking once when the library's
# instantiations moved to lib/src, unnoticed. Label package: a compile of its own, not in the
# sanitizer run.
if(NOT SIDESTEP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME firmware_host_reference
           COMMAND nice -n 10 bash ${PROJECT_SOURCE_DIR}/firmware/host_reference.sh double)
  set_tests_properties(firmware_host_reference PROPERTIES LABELS package TIMEOUT 300
                       ENVIRONMENT "CXX=${CMAKE_CXX_COMPILER}"
                       PASS_REGULAR_EXPRESSION "sidestep firmware: PASS")
endif()
# Random stress over the whole input space (issue #13): 10,000 scenarios, fewer under the
# sanitizers (several times slower there), each checked for every invariant. Label stress.
add_executable(test_stress test_stress.cpp)
target_link_libraries(test_stress PRIVATE sidestep::sidestep GTest::gtest_main)
target_compile_options(test_stress PRIVATE ${SIDESTEP_TEST_OPTIONS})
sidestep_test_pch(test_stress)
if(SIDESTEP_SANITIZE)
  set(SIDESTEP_STRESS_SCENARIOS 500)
else()
  set(SIDESTEP_STRESS_SCENARIOS 10000)
endif()
gtest_discover_tests(test_stress DISCOVERY_TIMEOUT 30 PROPERTIES LABELS stress TIMEOUT 1200
                     ENVIRONMENT "SIDESTEP_STRESS_SCENARIOS=${SIDESTEP_STRESS_SCENARIOS}")
