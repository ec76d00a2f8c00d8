# sidestep::port: counter + text sink for programs built around the library (not for lib/ itself).
#
#   host:           sidestep_port_host      (steady_clock, stdout)
#   cross (Cortex-M): sidestep_port_cortex_m  (SysTick or DWT counter, semihosting, startup code,
#                                             MPS2 linker script, newlib rdimon crt0)

# Compile options for the port's own sources: every warning an error, C++-only ones for C++ only.
set(_sidestep_cxx_only_warnings -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual -Wuseless-cast)
set(SIDESTEP_C_WARNINGS ${SIDESTEP_WARNINGS})
list(REMOVE_ITEM SIDESTEP_C_WARNINGS ${_sidestep_cxx_only_warnings})

if(NOT CMAKE_CROSSCOMPILING)
  add_library(sidestep_port_host STATIC host/port_host.cpp common/format.cpp)
  add_library(sidestep::port ALIAS sidestep_port_host)
  target_include_directories(sidestep_port_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_features(sidestep_port_host PUBLIC cxx_std_17)
  target_compile_options(sidestep_port_host PRIVATE ${SIDESTEP_WARNINGS})
  return()
endif()

# Cortex-M. How now() counts (see port_cortex_m.cpp):
#   qemu_icount  SysTick, reported as instructions (QEMU -icount shift=0: 40 per tick at 25 MHz)
#   systick      SysTick, reported as CPU cycles (real silicon)
#   dwt          DWT CYCCNT, CPU cycles (real silicon; QEMU does not model it)
set(SIDESTEP_PORT_COUNTER qemu_icount CACHE STRING "Cortex-M counter: qemu_icount, systick or dwt")
set_property(CACHE SIDESTEP_PORT_COUNTER PROPERTY STRINGS qemu_icount systick dwt)
set(SIDESTEP_PORT_CPU_HZ 25000000 CACHE STRING "Processor clock in Hz (MPS2 and QEMU: 25 MHz)")

# An object library: the startup file's vector table and handlers must end up in the image
# itself, not in an archive the linker may skip. Extra arguments are compile definitions.
set(SIDESTEP_PORT_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m/mps2.ld)
function(sidestep_add_cortex_m_port name)
  add_library(${name} OBJECT cortex_m/startup.c cortex_m/port_cortex_m.cpp common/format.cpp)
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_features(${name} PUBLIC cxx_std_17)
  target_compile_options(${name} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:${SIDESTEP_WARNINGS}>
    $<$<COMPILE_LANGUAGE:C>:${SIDESTEP_C_WARNINGS}>)
  target_compile_definitions(${name} PRIVATE
    SIDESTEP_PORT_CPU_HZ=${SIDESTEP_PORT_CPU_HZ}u
    $<$<STREQUAL:${SIDESTEP_PORT_COUNTER},qemu_icount>:SIDESTEP_PORT_QEMU_ICOUNT>
    $<$<STREQUAL:${SIDESTEP_PORT_COUNTER},dwt>:SIDESTEP_PORT_COUNTER_DWT>
    ${ARGN})
  set_property(TARGET ${name} PROPERTY C_STANDARD 11)
  # Whatever links the port becomes an MPS2 image started by rdimon's crt0.
  target_link_options(${name} INTERFACE -T${SIDESTEP_PORT_LINKER_SCRIPT} --specs=rdimon.specs)
  set_property(TARGET ${name} APPEND PROPERTY INTERFACE_LINK_DEPENDS ${SIDESTEP_PORT_LINKER_SCRIPT})
endfunction()

sidestep_add_cortex_m_port(sidestep_port_cortex_m)
add_library(sidestep::port ALIAS sidestep_port_cortex_m)

# The same with a 1024-tick SysTick period (40960 instructions under QEMU): wraps happen inside
# measured regions, so a firmware image linked with it tests the wrap counting (firmware/).
sidestep_add_cortex_m_port(sidestep_port_cortex_m_fast_wraps SIDESTEP_PORT_SYSTICK_RELOAD=0x3FFu)
