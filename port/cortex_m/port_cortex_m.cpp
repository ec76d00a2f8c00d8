// sidestep::port on a bare-metal Cortex-M (M3/M4/M7) with Arm semihosting for output and exit.
//
// Counter, chosen at compile time:
//   default                      SysTick on the processor clock, 24-bit, extended to 64 bits by
//                                counting its wraps in SysTick_Handler. One tick = one CPU clock.
//   SIDESTEP_PORT_QEMU_ICOUNT    the same SysTick, reported in instructions: under QEMU with
//                                -icount shift=0 each instruction advances virtual time by
//                                exactly 1 ns, and the MPS2 machines clock SysTick at 25 MHz,
//                                so one tick = 1e9 / 25e6 = 40 instructions, repeatably.
//   SIDESTEP_PORT_COUNTER_DWT    the DWT cycle counter (CYCCNT), for real silicon: exact cycles.
//                                QEMU does not model it (it reads 0). 32 bits, extended in now():
//                                now() must run at least once per 2^32 cycles (21 s at 200 MHz),
//                                from one execution context only.
// SIDESTEP_PORT_CPU_HZ (default 25000000, the MPS2 boards' and QEMU's clock) is the processor
// clock rate.
#include <cstdint>

#include "semihosting.h"
#include "sidestep_port/port.hpp"

#ifndef SIDESTEP_PORT_CPU_HZ
#  define SIDESTEP_PORT_CPU_HZ 25000000u
#endif

namespace sidestep::port {
namespace {

constexpr std::uint32_t kCpuHz = SIDESTEP_PORT_CPU_HZ;

// A memory-mapped register: the integer-to-pointer cast is what MMIO is (hence the NOLINT).
inline volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);  // NOLINT(performance-no-int-to-ptr)
}

#if defined(SIDESTEP_PORT_COUNTER_DWT)

constexpr std::uintptr_t kDemcr = 0xE000EDFCu;     // Debug Exception and Monitor Control
constexpr std::uintptr_t kDwtCtrl = 0xE0001000u;
constexpr std::uintptr_t kDwtCyccnt = 0xE0001004u;
constexpr std::uintptr_t kDwtLar = 0xE0001FB0u;    // lock access (Cortex-M7)

std::uint32_t g_last = 0;
std::uint64_t g_high = 0;

void start_counter() {
  reg(kDemcr) |= 1u << 24;  // TRCENA: power the DWT
  reg(kDwtLar) = 0xC5ACCE55u;
  reg(kDwtCyccnt) = 0;
  reg(kDwtCtrl) |= 1u;      // CYCCNTENA
}

std::uint64_t read_counter() {
  const std::uint32_t c = reg(kDwtCyccnt);
  if (c < g_last) g_high += std::uint64_t{1} << 32;
  g_last = c;
  return g_high | c;
}

constexpr CounterInfo kInfo{"DWT CYCCNT", "cycles", 1, kCpuHz};

#else  // SysTick

constexpr std::uintptr_t kSystCsr = 0xE000E010u;  // control and status
constexpr std::uintptr_t kSystRvr = 0xE000E014u;  // reload value
constexpr std::uintptr_t kSystCvr = 0xE000E018u;  // current value
constexpr std::uintptr_t kIcsr = 0xE000ED04u;     // interrupt control and state
constexpr std::uint32_t kPendStSet = 1u << 26;    // ICSR: SysTick exception pending
// The full 24 bits. Tests override it (SIDESTEP_PORT_SYSTICK_RELOAD) to make wraps frequent.
#  ifdef SIDESTEP_PORT_SYSTICK_RELOAD
constexpr std::uint32_t kReload = SIDESTEP_PORT_SYSTICK_RELOAD;
#  else
constexpr std::uint32_t kReload = 0x00FFFFFFu;
#  endif
static_assert(kReload > 0 && kReload <= 0x00FFFFFFu, "SysTick reload is 24 bits");
constexpr std::uint64_t kPeriod = std::uint64_t{kReload} + 1;

// Times the counter has reached 0, plus one, so that the formulas below never go below zero.
volatile std::uint32_t g_wraps = 1;

void start_counter() {
  reg(kSystCsr) = 0;
  reg(kSystRvr) = kReload;
  reg(kSystCvr) = 0;                // any write clears the count and COUNTFLAG
  reg(kSystCsr) = (1u << 2)         // CLKSOURCE: the processor clock
                  | (1u << 1)       // TICKINT: SysTick_Handler at each wrap
                  | (1u << 0);      // ENABLE
}

// The counter runs kReload, ..., 1, 0, then reloads; the exception is raised on reaching 0.
// Within one period the ticks elapsed are kReload - value, so
//   ticks = wraps * kPeriod + (kReload - value),
// except in the last tick of a period (value 0) once its wrap is counted: wraps * kPeriod - 1.
// Interrupts are masked while reading, so g_wraps cannot change under us, and a pending SysTick
// exception means a wrap that g_wraps does not count yet.
std::uint64_t read_counter() {
  std::uint32_t primask = 0;
  __asm__ volatile("mrs %0, primask\n\tcpsid i" : "=r"(primask)::"memory");
  std::uint64_t wraps = g_wraps;
  std::uint32_t value = reg(kSystCvr);
  std::uint64_t ticks = 0;
  if ((reg(kIcsr) & kPendStSet) != 0) {
    // Reached 0 before the ICSR read. Read again: 0 is still the last tick of that period,
    // anything else is the next period.
    value = reg(kSystCvr);
    if (value != 0) ++wraps;
    ticks = wraps * kPeriod + (kReload - value);
  } else if (value == 0) {
    ticks = wraps * kPeriod - 1;
  } else {
    ticks = wraps * kPeriod + (kReload - value);
  }
  __asm__ volatile("msr primask, %0" ::"r"(primask) : "memory");
  return ticks;
}

#  if defined(SIDESTEP_PORT_QEMU_ICOUNT)
// 1 instruction = 1 ns of virtual time at -icount shift=0.
constexpr CounterInfo kInfo{"SysTick (QEMU -icount shift=0)", "instructions",
                            1000000000u / kCpuHz, kCpuHz};
#  else
constexpr CounterInfo kInfo{"SysTick", "cycles", 1, kCpuHz};
#  endif

#endif

}  // namespace

void init() { start_counter(); }

std::uint64_t now() { return read_counter(); }

CounterInfo counter_info() { return kInfo; }

void write(const char* text) {
  sidestep_semihost(SIDESTEP_SYS_WRITE0, reinterpret_cast<std::uintptr_t>(text));
}

void exit(int status) {
  sidestep_semihost(SIDESTEP_SYS_EXIT, status == 0 ? SIDESTEP_ADP_STOPPED_APPLICATION_EXIT
                                                   : SIDESTEP_ADP_STOPPED_RUNTIME_ERROR);
  for (;;) {
  }
}

}  // namespace sidestep::port

#if !defined(SIDESTEP_PORT_COUNTER_DWT)
extern "C" void SysTick_Handler() {
  sidestep::port::g_wraps = sidestep::port::g_wraps + 1;  // the only writer
}
#endif
