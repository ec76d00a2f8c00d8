/* Startup for Cortex-M images built with newlib's rdimon crt0 (--specs=rdimon.specs).
 *
 * The core loads the initial stack pointer and the reset vector from the table below (placed at
 * address 0 by mps2.ld). Reset_Handler turns the FPU on and hands over to crt0's _start, which
 * zeroes .bss (__bss_start__ .. __bss_end__), sets up the semihosting console, runs the static
 * constructors, calls main and passes its result to exit(). Written in C so that _start and the
 * handler names are not mangled. .data needs no copy: QEMU (and the MPS2 boards' loader) put every
 * section of the ELF file at its run address, code and data RAM alike. */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t __stack; /* mps2.ld: top of data RAM */
extern void _start(void); /* newlib rdimon crt0 */

void Reset_Handler(void);
void Default_Handler(void);

/* Weak: a program (the port's SysTick counter, for one) defines the ones it uses. */
void NMI_Handler(void) __attribute__((weak, alias("Default_Handler")));
void HardFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void MemManage_Handler(void) __attribute__((weak, alias("Default_Handler")));
void BusFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SVC_Handler(void) __attribute__((weak, alias("Default_Handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("Default_Handler")));
void PendSV_Handler(void) __attribute__((weak, alias("Default_Handler")));
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

typedef void (*sidestep_handler)(void);

/* The 16 system entries; no device interrupt is ever enabled, so none has a vector. */
struct sidestep_vector_table {
  uint32_t* initial_sp;
  sidestep_handler handlers[15];
};

__attribute__((section(".vectors"), used)) const struct sidestep_vector_table sidestep_vectors = {
    &__stack,
    {
        Reset_Handler,      /*  1 */
        NMI_Handler,        /*  2 */
        HardFault_Handler,  /*  3 */
        MemManage_Handler,  /*  4 */
        BusFault_Handler,   /*  5 */
        UsageFault_Handler, /*  6 */
        0, 0, 0, 0,         /*  7-10 reserved */
        SVC_Handler,        /* 11 */
        DebugMon_Handler,   /* 12 */
        0,                  /* 13 reserved */
        PendSV_Handler,     /* 14 */
        SysTick_Handler,    /* 15 */
    },
};

void Reset_Handler(void) {
  /* CPACR: full access to CP10 and CP11 (the FPU). Any floating-point instruction before this
   * faults, so nothing here may use one. */
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  _start();
  for (;;) {
  }
}

/* Any exception without a handler: say which (IPSR holds its number) and stop with a failure
 * status, so that a fault ends the run instead of hanging it. */
void Default_Handler(void) {
  uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  ipsr &= 0x1FFu;
  char msg[] = "\nsidestep: unexpected exception 000\n";
  const unsigned digits = sizeof msg - 5; /* index of the first of the three digits */
  msg[digits] = (char)('0' + ipsr / 100u);
  msg[digits + 1] = (char)('0' + ipsr / 10u % 10u);
  msg[digits + 2] = (char)('0' + ipsr % 10u);
  sidestep_semihost(SIDESTEP_SYS_WRITE0, (uintptr_t)msg);
  sidestep_semihost(SIDESTEP_SYS_EXIT, SIDESTEP_ADP_STOPPED_RUNTIME_ERROR);
  for (;;) {
  }
}
