// sidestep::port: the little a program around the library needs from the platform it runs on.
//
// The library (lib/) does not use this layer: it neither prints nor measures time. Programs
// built around it (the firmware image, benchmarks) do, through these few functions, so that the
// same program source runs on the host and on a bare-metal Cortex-M.
//
// Implementations:
//   port/host/      std::chrono::steady_clock, stdout                       (sidestep_port_host)
//   port/cortex_m/  SysTick or DWT CYCCNT, Arm semihosting, startup code    (sidestep_port_cortex_m)
#pragma once

#include <cstdarg>
#include <cstdint>

#if defined(__GNUC__)
#  define SIDESTEP_PORT_PRINTF(fmt, first) __attribute__((format(printf, fmt, first)))
#else
#  define SIDESTEP_PORT_PRINTF(fmt, first)
#endif

namespace sidestep::port {

// What one tick of now() is.
struct CounterInfo {
  const char* source;              // e.g. "SysTick", "DWT CYCCNT", "steady_clock"
  const char* unit;                // what units_per_tick counts: "instructions", "cycles", "ns"
  std::uint32_t units_per_tick;    // e.g. 40 instructions per SysTick tick under QEMU icount
  std::uint64_t ticks_per_second;  // nominal rate of now()
};

// Starts the counter and the text sink. Call once, before anything else in this header.
void init();

// Monotonic counter: never goes backwards, never wraps in practice (64 bits).
std::uint64_t now();

CounterInfo counter_info();

// Ticks of now() to the counter's unit (instructions, cycles or ns).
inline std::uint64_t to_units(std::uint64_t ticks) { return ticks * counter_info().units_per_tick; }

// Text sink. write() sends the string as is; print() formats first (see format() below).
void write(const char* text);
void print(const char* format, ...) SIDESTEP_PORT_PRINTF(1, 2);

// Ends the program with an exit status the host sees (0 = success). On a semihosting target this
// is SYS_EXIT: QEMU's own exit status becomes 0 for 0 and 1 for anything else.
[[noreturn]] void exit(int status);

// A small printf subset that never allocates (port/common/format.cpp), into buf (always
// terminated; output beyond size - 1 characters is dropped). Returns the number of characters
// written. Supports %%, %c, %s, %d %i %u %x with the h/l/ll/z length modifiers, a minimum field
// width, the '-', '0' and '+' flags, and %f / %e with a precision (default 6) for doubles, which
// are printed for display: the last of 17 significant digits may be off by one.
int vformat(char* buf, std::uint32_t size, const char* format, std::va_list args);
int format(char* buf, std::uint32_t size, const char* format, ...) SIDESTEP_PORT_PRINTF(3, 4);

}  // namespace sidestep::port
