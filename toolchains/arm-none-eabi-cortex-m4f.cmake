# Cortex-M4F: single-precision FPU only (double is software-emulated), so the firmware uses float.
# Runs on QEMU's mps2-an386 (Arm MPS2 FPGA image AN386, Cortex-M4).
set(SIDESTEP_CPU_NAME cortex-m4f)
set(SIDESTEP_CPU_FLAGS -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
set(SIDESTEP_QEMU_MACHINE mps2-an386 CACHE STRING "qemu-system-arm machine that runs the firmware")
set(SIDESTEP_FIRMWARE_SCALAR float CACHE STRING "Scalar the firmware uses: float or double")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
