# Cortex-M7 with the double-precision FPU (FPv5-D16): the firmware uses double.
# Runs on QEMU's mps2-an500 (Arm MPS2 FPGA image AN500, Cortex-M7).
set(SIDESTEP_CPU_NAME cortex-m7)
set(SIDESTEP_CPU_FLAGS -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16)
set(SIDESTEP_QEMU_MACHINE mps2-an500 CACHE STRING "qemu-system-arm machine that runs the firmware")
set(SIDESTEP_FIRMWARE_SCALAR double CACHE STRING "Scalar the firmware uses: float or double")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
