// sidestep::port on a hosted system: std::chrono::steady_clock and stdout.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "sidestep_port/port.hpp"

namespace sidestep::port {
namespace {
std::chrono::steady_clock::time_point g_epoch;
}  // namespace

void init() { g_epoch = std::chrono::steady_clock::now(); }

std::uint64_t now() {
  const auto elapsed = std::chrono::steady_clock::now() - g_epoch;
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(elapsed).count());
}

CounterInfo counter_info() { return {"steady_clock", "ns", 1, 1000000000u}; }

void write(const char* text) { std::fputs(text, stdout); }

void exit(int status) {
  std::fflush(stdout);
  std::exit(status);
}

}  // namespace sidestep::port
