# sidestep_firmware: a bare-metal Cortex-M image (only configured when cross-compiling, see
# toolchains/). For now it exercises trajectory sampling and kinematics in a simulated 1 kHz servo
# loop; the planner call goes into prepare_motion() in src/demo.cpp once it exists.
#
# Tests (ctest):
#   firmware_run              runs the image under QEMU (CMAKE_CROSSCOMPILING_EMULATOR), which
#                             prints its figures and exits 0 only if they are sane and match the
#                             host reference
#   firmware_run_systick_wraps  the same image with SysTick wrapping every 1024 ticks (tests
#                             the port's 64-bit extension of the 24-bit counter)
#   firmware_no_heap_symbols  nm -C on the library archive: no malloc/free/new/delete/__cxa_/_Unwind_
if(NOT SIDESTEP_FIRMWARE_SCALAR MATCHES "^(float|double)$")
  message(FATAL_ERROR "SIDESTEP_FIRMWARE_SCALAR must be float or double (set by the toolchain file)")
endif()

function(sidestep_add_firmware name port)
  add_executable(${name} src/main.cpp src/demo.cpp src/heap_wrap.cpp)
  set_target_properties(${name} PROPERTIES SUFFIX .elf)
  target_link_libraries(${name} PRIVATE sidestep::sidestep ${port})
  target_compile_options(${name} PRIVATE ${SIDESTEP_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    SIDESTEP_FIRMWARE_SCALAR=${SIDESTEP_FIRMWARE_SCALAR}
    "SIDESTEP_FIRMWARE_TARGET=\"${SIDESTEP_CPU_NAME} (QEMU ${SIDESTEP_QEMU_MACHINE})\"")
  # Link check: every heap entry point goes through the counters of src/heap_wrap.cpp.
  target_link_options(${name} PRIVATE
    -Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc
    -Wl,--wrap=_malloc_r,--wrap=_free_r,--wrap=_calloc_r,--wrap=_realloc_r
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
endfunction()

sidestep_add_firmware(sidestep_firmware sidestep_port_cortex_m)
# The same program with SysTick wrapping every 1024 ticks: tests the port's wrap counting.
sidestep_add_firmware(sidestep_firmware_fast_wraps sidestep_port_cortex_m_fast_wraps)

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

add_test(NAME firmware_run COMMAND sidestep_firmware)
add_test(NAME firmware_run_systick_wraps COMMAND sidestep_firmware_fast_wraps)
set_tests_properties(firmware_run firmware_run_systick_wraps PROPERTIES TIMEOUT 120 LABELS firmware)

add_test(NAME firmware_no_heap_symbols
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DFILE=$<TARGET_FILE:sidestep>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_no_heap_symbols.cmake)
set_tests_properties(firmware_no_heap_symbols PROPERTIES LABELS firmware)
