#!/usr/bin/env bash
# Static analysis of lib/ and port/: cppcheck and clang-tidy, configurations committed
# (.clang-tidy; cppcheck's options below), every finding an error. Exceptions are inline, each
# with its reason next to it (grep NOLINT / cppcheck-suppress); nothing is suppressed wholesale.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/host -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > /dev/null

echo "== cppcheck: lib/ and port/"
# lib/src instantiates every template of lib/include; port/ is checked as C and C++ by extension.
cppcheck --std=c++17 --enable=warning,style,performance,portability --inline-suppr --quiet \
  --error-exitcode=1 --template='{file}:{line}: {severity}: {message} [{id}]' \
  -Ilib/include -Ibuild/host/lib/generated/include -Iport/include -Iport/cortex_m \
  -DSIDESTEP_PORT_CPU_HZ=25000000 lib/src port

# clang-tidy without its "N warnings generated" lines (those count what it did not report: the
# system headers'); its status is kept.
quiet() {
  local out
  if ! out=$("$@" 2>&1); then
    printf '%s\n' "$out" | grep -v "warnings\? generated\.$" || true
    return 1
  fi
  printf '%s\n' "$out" | grep -v "warnings\? generated\.$" || true
}

echo "== clang-tidy: lib/ and the host port (build/host/compile_commands.json)"
# The build's GCC-only flags mean nothing to clang: not findings.
tidy=(clang-tidy --quiet -p build/host --extra-arg=-Wno-unknown-warning-option
      --extra-arg=-Wno-unused-command-line-argument)
for f in lib/src/instantiations_double.cpp lib/src/instantiations_float.cpp lib/src/c_api.cpp \
         port/host/port_host.cpp port/common/format.cpp; do
  quiet "${tidy[@]}" "$f"
done

echo "== clang-tidy: the Cortex-M port, each counter (arm-none-eabi headers)"
if [ -d /usr/lib/arm-none-eabi/include ]; then
  cxx=$(ls -d /usr/lib/arm-none-eabi/include/c++/* | head -1)
  # The counters as port/CMakeLists.txt selects them: QEMU's icount, SysTick, DWT.
  for counter in -DSIDESTEP_PORT_QEMU_ICOUNT -DSIDESTEP_PORT_SYSTICK -DSIDESTEP_PORT_COUNTER_DWT; do
    quiet clang-tidy --quiet port/cortex_m/port_cortex_m.cpp -- -std=c++17 --target=arm-none-eabi \
      -mcpu=cortex-m7 -mthumb -Iport/include -Iport/cortex_m -isystem /usr/lib/arm-none-eabi/include \
      -isystem "$cxx" -isystem "$cxx/arm-none-eabi" "$counter" -DSIDESTEP_PORT_CPU_HZ=25000000u
  done
fi
echo "static analysis: clean"
