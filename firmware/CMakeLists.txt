# sidestep_firmware: a bare-metal Cortex-M image (only configured when cross-compiling, see
# toolchains/). It plans the scenario of SIDESTEP_FIRMWARE_SCENARIO (a header written by
# `host_sim header`, committed under scenarios/) with sidestep::Planner (and, in double, once
# more through the C API, sidestep.h, compared bit for bit), runs a simulated servo
# loop over the planned motion, prints instruction counts and memory figures, and compares its
# results with the host's reference results recorded in the header.
#
# Tests (ctest):
#   firmware_run              runs the image under QEMU (CMAKE_CROSSCOMPILING_EMULATOR), which
#                             prints its figures and exits 0 only if the plan is ok and matches
#                             the host reference, and nothing touched the heap
#   firmware_run_systick_wraps  the same image with SysTick wrapping every 1024 ticks (tests
#                             the port's 64-bit extension of the 24-bit counter)
#   firmware_run_whole_arm    the same program on scenarios/link_only.hpp (link capsules kept
#                             clear), against that scenario's host reference
#   firmware_run_<scenario>   (double only) the same on panda_sphere (7 joints), ellipsoid_exact
#                             (the exact ellipsoid distance) and rate_limits_active (joint rate
#                             limits in the box): the host agreement on more kinds of problem
#   firmware_no_heap_symbols  nm -C on the library archive: no malloc/free/new/delete/__cxa_/_Unwind_
#   firmware_no_heap_symbols_c_api  the same on the C API's archive (sidestep_c)
#   firmware_memory_report    code in the image by origin (library, libm, newlib, ...), from the map
#   firmware_stack_static     worst static stack depth of plan() from GCC's call graphs
#                             (-fcallgraph-info=su, set by the toolchain files)
# The scenario header is generated on the host and committed; check_scenario_header.sh checks
# that it is current (the cross build does not build host_sim).
set(SIDESTEP_FIRMWARE_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper_like.hpp CACHE FILEPATH
  "Scenario header (host_sim header SCENARIO.json) the firmware image plans")
if(NOT SIDESTEP_FIRMWARE_SCALAR MATCHES "^(float|double)$")
  message(FATAL_ERROR "SIDESTEP_FIRMWARE_SCALAR must be float or double (set by the toolchain file)")
endif()

function(sidestep_add_firmware name port scenario)
  add_executable(${name} src/main.cpp src/demo.cpp src/heap_wrap.cpp)
  set_target_properties(${name} PROPERTIES SUFFIX .elf)
  target_link_libraries(${name} PRIVATE sidestep::sidestep ${port})
  target_compile_options(${name} PRIVATE ${SIDESTEP_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    SIDESTEP_FIRMWARE_SCALAR=${SIDESTEP_FIRMWARE_SCALAR}
    "SIDESTEP_FIRMWARE_SCENARIO_HEADER=\"${scenario}\""
    "SIDESTEP_FIRMWARE_TARGET=\"${SIDESTEP_CPU_NAME} (QEMU ${SIDESTEP_QEMU_MACHINE})\"")
  # Link check: every heap entry point goes through the counters of src/heap_wrap.cpp.
  target_link_options(${name} PRIVATE
    -Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc
    -Wl,--wrap=_malloc_r,--wrap=_free_r,--wrap=_calloc_r,--wrap=_realloc_r
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
  # The double images also plan once through the C API (sidestep.h) and compare the result with
  # the C++ plan (a float image would run the double planner in software floating point).
  if(SIDESTEP_FIRMWARE_SCALAR STREQUAL "double")
    target_link_libraries(${name} PRIVATE sidestep::c)
    target_compile_definitions(${name} PRIVATE SIDESTEP_FIRMWARE_C_API=1)
  endif()
endfunction()

sidestep_add_firmware(sidestep_firmware sidestep_port_cortex_m ${SIDESTEP_FIRMWARE_SCENARIO})
# The same program with SysTick wrapping every 1024 ticks: tests the port's wrap counting.
sidestep_add_firmware(sidestep_firmware_fast_wraps sidestep_port_cortex_m_fast_wraps
                      ${SIDESTEP_FIRMWARE_SCENARIO})
# Whole-arm clearance: the same program on link_only (a UR5e whose link capsules are kept clear
# of a sphere only the forearm comes near), against its own host reference.
sidestep_add_firmware(sidestep_firmware_whole_arm sidestep_port_cortex_m
                      ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/link_only.hpp)

# Sizes, printed at build time: the image, and the library archive per object.
get_filename_component(_sidestep_bin_dir "${CMAKE_CXX_COMPILER}" DIRECTORY)
find_program(SIDESTEP_SIZE NAMES arm-none-eabi-size HINTS "${_sidestep_bin_dir}")
if(SIDESTEP_SIZE)
  add_custom_command(TARGET sidestep_firmware POST_BUILD
    COMMAND ${SIDESTEP_SIZE} -B $<TARGET_FILE:sidestep_firmware>
    COMMAND ${SIDESTEP_SIZE} -B -t $<TARGET_FILE:sidestep>
    COMMENT "Sizes (${SIDESTEP_CPU_NAME}): image, then library archive"
    VERBATIM)
endif()

# Memory figures from the build's own files: code in the image by origin (linker map), and the
# worst static stack depth of plan() (GCC call graphs of the library and the firmware objects).
find_package(Python3 COMPONENTS Interpreter)
find_program(SIDESTEP_CXXFILT NAMES arm-none-eabi-c++filt HINTS "${_sidestep_bin_dir}")
if(Python3_Interpreter_FOUND AND SIDESTEP_CXXFILT)
  add_test(NAME firmware_memory_report
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/memory_report.py code $<TARGET_FILE_DIR:sidestep_firmware>/sidestep_firmware.map --cxxfilt ${SIDESTEP_CXXFILT}
      --library-text-target 49152)
  # The certificate's halving recurses at most kCertificateDepth levels below its first call:
  # that many + 1 frames of it can be on the stack at once (read from the header, so the figure
  # follows the constant).
  file(STRINGS ${PROJECT_SOURCE_DIR}/lib/include/sidestep/certificate.hpp _sidestep_depth_line
    REGEX "constexpr int kCertificateDepth = [0-9]+;")
  string(REGEX REPLACE ".*= ([0-9]+);.*" "\\1" _sidestep_certificate_depth "${_sidestep_depth_line}")
  math(EXPR _sidestep_halving_levels "${_sidestep_certificate_depth} + 1")
  add_test(NAME firmware_stack_static
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/memory_report.py
      stack --cxxfilt ${SIDESTEP_CXXFILT}
      --recursion "detail::halve\\(=${_sidestep_halving_levels}"
      --root "Planner<Scalar, MaxJoints, MaxWindows, MaxObstacles>::plan\\(.*Scalar = ${SIDESTEP_FIRMWARE_SCALAR}; int MaxJoints = 7; int MaxWindows = 4; int MaxObstacles = 8"
      ${CMAKE_BINARY_DIR}/lib ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/sidestep_firmware.dir)
  set_tests_properties(firmware_memory_report firmware_stack_static PROPERTIES LABELS firmware)
endif()

add_test(NAME firmware_run COMMAND sidestep_firmware)
add_test(NAME firmware_run_systick_wraps COMMAND sidestep_firmware_fast_wraps)
add_test(NAME firmware_run_whole_arm COMMAND sidestep_firmware_whole_arm)
set(_sidestep_firmware_runs firmware_run firmware_run_systick_wraps firmware_run_whole_arm)
# More scenarios against the host, in double only: there the target must agree with the host to
# 1e-9 (replay) and 1e-6 (plan) relative, so each one checks the same arithmetic on another path
# through the library (7 joints, the exact ellipsoid distance and its rotation, rate limits).
# In float the agreement is to a millimetre and paper_like and link_only cover it.
if(SIDESTEP_FIRMWARE_SCALAR STREQUAL "double")
  foreach(_scenario panda_sphere ellipsoid_exact rate_limits_active)
    sidestep_add_firmware(sidestep_firmware_${_scenario} sidestep_port_cortex_m
                          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/${_scenario}.hpp)
    add_test(NAME firmware_run_${_scenario} COMMAND sidestep_firmware_${_scenario})
    list(APPEND _sidestep_firmware_runs firmware_run_${_scenario})
  endforeach()
endif()
# plan() runs the optimiser under QEMU: generous time-out (a run takes well under a minute).
set_tests_properties(${_sidestep_firmware_runs} PROPERTIES TIMEOUT 300 LABELS firmware)

add_test(NAME firmware_no_heap_symbols
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DFILE=$<TARGET_FILE:sidestep>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_no_heap_symbols.cmake)
add_test(NAME firmware_no_heap_symbols_c_api
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DFILE=$<TARGET_FILE:sidestep_c>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_no_heap_symbols.cmake)
set_tests_properties(firmware_no_heap_symbols firmware_no_heap_symbols_c_api PROPERTIES
  LABELS firmware)

# The cross-compiled package consumed as a host project would consume it: this build tree
# installed into a prefix, tests/package/consumer configured with the same toolchain file and
# built against it with find_package (built, not run). Label package.
add_test(NAME package_find_package_cross
  COMMAND ${CMAKE_COMMAND} -DMODE=find_package -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_find_package_cross
          -DSIDESTEP_BUILD_DIR=${PROJECT_BINARY_DIR} -DTOOLCHAIN_FILE=${CMAKE_TOOLCHAIN_FILE}
          -P ${PROJECT_SOURCE_DIR}/tests/package/run_consumer.cmake)
set_tests_properties(package_find_package_cross PROPERTIES LABELS package TIMEOUT 600 RUN_SERIAL ON)
