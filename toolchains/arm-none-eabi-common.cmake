# Shared part of the bare-metal Cortex-M toolchain files (arm-none-eabi GCC + newlib).
#
# Not a toolchain file on its own: a CPU file sets these and then includes this one:
#   SIDESTEP_CPU_FLAGS         -mcpu/-mfpu/-mfloat-abi flags, a list
#   SIDESTEP_CPU_NAME          e.g. cortex-m7, for messages and the firmware banner
#   SIDESTEP_QEMU_MACHINE      (cache) qemu-system-arm -M value that models this CPU
#   SIDESTEP_FIRMWARE_SCALAR   (cache) float or double: the firmware's library instantiation
#
# Flags follow the library's rules on a target: no exceptions, no RTTI, no thread-safe static
# guards (no OS), every function and object in a section of its own so that --gc-sections drops
# what the image does not use. Eigen must never allocate (EIGEN_NO_MALLOC) and has no SIMD unit
# to use on these cores (EIGEN_DONT_VECTORIZE).
#
# No Eigen kernel with a heap fallback is left in the library (its own unblocked Cholesky,
# cholesky.hpp, replaced Eigen::LLT), so the archive references no heap function with Eigen's
# defaults, and its compile-time "object too big for the stack" check stays on (the
# firmware_no_heap_symbols tests check the archives and the image).

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

# There is no OS to run test executables for the compiler checks: try_compile builds archives.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)

# Programs (qemu, nm, size) come from the host; libraries, headers and packages from the target.
# Eigen (headers only) is found with NO_CMAKE_FIND_ROOT_PATH by the top-level CMakeLists.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

list(JOIN SIDESTEP_CPU_FLAGS " " _sidestep_cpu_flags)
# -fstack-usage -fcallgraph-info=su: every object gets a .su (frame sizes) and a .ci (call graph
# with frame sizes) beside it, from which firmware/tools/memory_report.py computes the worst
# static stack depth of plan(). They do not change the code.
set(_sidestep_common_flags
    "${_sidestep_cpu_flags} -ffp-contract=off -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${_sidestep_common_flags}")
set(CMAKE_CXX_FLAGS_INIT
    "${_sidestep_common_flags} -fno-exceptions -fno-rtti -fno-threadsafe-statics -DEIGEN_NO_MALLOC -DEIGEN_DONT_VECTORIZE")
set(CMAKE_ASM_FLAGS_INIT "${_sidestep_cpu_flags}")
# Release at -O2 rather than CMake's -O3: nearly as fast on these cores, and smaller. Cache
# entries, because CMake appends its own -O3 to any *_FLAGS_RELEASE_INIT.
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags used by the C compiler for Release builds")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags used by the C++ compiler for Release builds")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--gc-sections")

# add_test() runs target executables through this. Semihosting carries the image's output and its
# exit status (SYS_EXIT) to the host. -icount shift=0: every instruction advances the virtual clock
# by exactly 1 ns, so SysTick counts instructions, repeatably (see docs/firmware.md).
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-system-arm -M ${SIDESTEP_QEMU_MACHINE} -nographic
    -semihosting-config enable=on,target=native -icount shift=0 -kernel)
