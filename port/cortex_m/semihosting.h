/* Arm semihosting calls used by the Cortex-M port (C and C++).
 *
 * On M-profile cores a semihosting call is BKPT 0xAB with the operation in r0 and its argument
 * (a value or a pointer to a parameter block) in r1; the result comes back in r0. A debugger or
 * QEMU (-semihosting-config enable=on) services it. Without either, BKPT escalates to HardFault:
 * an image that uses this must run under one of them. */
#ifndef SIDESTEP_PORT_SEMIHOSTING_H
#define SIDESTEP_PORT_SEMIHOSTING_H

#include <stdint.h>

#define SIDESTEP_SYS_WRITE0 0x04u /* r1: pointer to a NUL-terminated string for the console */
#define SIDESTEP_SYS_EXIT 0x18u   /* r1: reason code (A32/T32 take the value, not a block) */

#define SIDESTEP_ADP_STOPPED_APPLICATION_EXIT 0x20026u /* normal exit: QEMU exits with 0 */
#define SIDESTEP_ADP_STOPPED_RUNTIME_ERROR 0x20023u    /* anything else: QEMU exits with 1 */

static inline uint32_t sidestep_semihost(uint32_t op, uintptr_t arg) {
  uint32_t result;
  /* r0 and r1 are clobbered, so the compiler keeps op and arg out of them. */
  __asm__ volatile("mov r0, %1\n\tmov r1, %2\n\tbkpt 0xab\n\tmov %0, r0"
                   : "=r"(result)
                   : "r"(op), "r"(arg)
                   : "r0", "r1", "memory");
  return result;
}

#endif
