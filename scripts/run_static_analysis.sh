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

# Each clang-tidy run is one file's (or one Cortex-M counter's) and single-threaded: they run two
# at a time, as this machine has two cores (57 -> 34 s for the whole script, session 30). Each
# run's report is printed whole when it ends, under a line naming the run, without clang-tidy's
# "N warnings generated" lines (those count what it did not report: the system headers'); any
# finding fails the script.
tidy_job() {
  local report status=0
  report=$(tidy_run "$@" 2>&1) || status=$?
  printf -- '-- clang-tidy %s\n' "$*"
  printf '%s\n' "$report" | grep -v "warnings\? generated\.$" || true
  return $status
}
tidy_run() {
  case "$1" in
    host)
      # The build's GCC-only flags mean nothing to clang: not findings.
      clang-tidy --quiet -p build/host --extra-arg=-Wno-unknown-warning-option \
        --extra-arg=-Wno-unused-command-line-argument "$2" ;;
    cortex)
      # The counters as port/CMakeLists.txt selects them: QEMU's icount, SysTick, DWT.
      clang-tidy --quiet port/cortex_m/port_cortex_m.cpp -- -std=c++17 --target=arm-none-eabi \
        -mcpu=cortex-m7 -mthumb -Iport/include -Iport/cortex_m -isystem /usr/lib/arm-none-eabi/include \
        -isystem "$ARM_CXX" -isystem "$ARM_CXX/arm-none-eabi" "$2" -DSIDESTEP_PORT_CPU_HZ=25000000u ;;
  esac
}
export -f tidy_job tidy_run

echo "== clang-tidy: lib/ and the host port (build/host/compile_commands.json); the Cortex-M port, each counter (arm-none-eabi headers)"
jobs=()
# c_api.cpp first: it takes 29 s (both planners' instantiations behind the C API), the others
# together about as long on the second core.
for f in lib/src/c_api.cpp lib/src/instantiations_double.cpp lib/src/instantiations_float.cpp \
         port/host/port_host.cpp port/common/format.cpp; do
  jobs+=("host $f")
done
if [ -d /usr/lib/arm-none-eabi/include ]; then
  ARM_CXX=$(ls -d /usr/lib/arm-none-eabi/include/c++/* | head -1)
  export ARM_CXX
  for counter in -DSIDESTEP_PORT_QEMU_ICOUNT -DSIDESTEP_PORT_SYSTICK -DSIDESTEP_PORT_COUNTER_DWT; do
    jobs+=("cortex $counter")
  done
fi
if ! printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 bash -c 'tidy_job "$@"' tidy_job; then
  echo "static analysis: clang-tidy findings (above)" >&2
  exit 1
fi
echo "static analysis: clean"
