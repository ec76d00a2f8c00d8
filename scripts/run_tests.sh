#!/usr/bin/env bash
# Every test: static analysis of lib/ and port/ (cppcheck, clang-tidy), the host build (unit,
# planner, stress, host_sim tests under ctest), the same suite again
# under AddressSanitizer + UndefinedBehaviorSanitizer (any report fails), 45 s of fuzzing per
# libFuzzer target (scripts/run_fuzz.sh), then the firmware images for both Cortex-M targets
# under QEMU when the cross toolchain is present.
set -euo pipefail
cd "$(dirname "$0")/.."
# The firmware workflows' build steps (cmake --workflow takes no -j) build on every core too:
# 58 -> 36 s for the Cortex-M4F workflow on 2 cores (session 30).
export CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}
start=$(date +%s)
bash scripts/run_static_analysis.sh
static_done=$(date +%s)
cmake -S . -B build/host -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build/host -j2
ctest --test-dir build/host --output-on-failure -j2
host_done=$(date +%s)
# The sanitizer build is Clang's: it compiles this code base in about three quarters of GCC's
# time (4.4 against 5.8 min on 2 cores, session 30), the build being most of this stage, and
# it is a second compiler's view of the code (its warnings are errors too).
echo "== sanitizers: asan (Clang, ASan + UBSan, -fno-sanitize-recover=all)"
cmake --preset asan > /dev/null
cmake --build --preset asan -j2
ctest --preset asan -j2
asan_done=$(date +%s)
echo "== fuzzing: the scenario loader, the planner and the C API, ${FUZZ_SECONDS:-45} s each (libFuzzer, ASan + UBSan)"
bash scripts/run_fuzz.sh
fuzz_done=$(date +%s)
if [ -f CMakePresets.json ] && [ -d firmware ] && command -v arm-none-eabi-gcc > /dev/null; then
  for preset in cortex-m7 cortex-m4f; do
    echo "== firmware: $preset"
    cmake --workflow --preset "$preset"
  done
fi
end=$(date +%s)
echo "all tests passed in $(( end - start )) s (static analysis $(( static_done - start )) s, host $(( host_done - static_done )) s, sanitizers $(( asan_done - host_done )) s, fuzzing $(( fuzz_done - asan_done )) s, firmware $(( end - fuzz_done )) s)"
