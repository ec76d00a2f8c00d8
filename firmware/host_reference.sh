#!/usr/bin/env bash
# Builds the firmware's program for the host (port/host: steady_clock, stdout) and runs it: the
# same plan, servo loop and checks as the image, against the reference results of the scenario
# header (default scenarios/paper_like.hpp; SCENARIO=path/to/header.hpp to change).
#
#   firmware/host_reference.sh [double|float]     (default double; needs g++ and Eigen 3)
#
# In double the host compares with its own reference and passes by construction (unless the
# header is stale: see check_scenario_header.sh). Times are nanoseconds of steady_clock, not
# instructions; stack depth is not measured on the host.
set -euo pipefail
scalar="${1:-double}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
eigen="$(pkg-config --cflags-only-I eigen3 2>/dev/null || echo -I/usr/include/eigen3)"
eigen="-isystem ${eigen#-I}"  # Eigen's own warnings are not ours
# shellcheck disable=SC2086
"${CXX:-g++}" -std=c++17 -O2 -DNDEBUG -DEIGEN_NO_MALLOC \
  -DSIDESTEP_FIRMWARE_SCALAR="$scalar" -DSIDESTEP_FIRMWARE_TARGET='"host"' \
  -Wall -Wextra -Wpedantic -Werror -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion \
  -Wold-style-cast -Wuseless-cast -Wformat=2 \
  -DSIDESTEP_FIRMWARE_SCENARIO_HEADER="\"${SCENARIO:-$here/scenarios/paper_like.hpp}\"" \
  -I"$root/lib/include" -I"$root/port/include" $eigen \
  "$here/src/main.cpp" "$here/src/demo.cpp" "$here/src/heap_wrap.cpp" \
  "$root/port/host/port_host.cpp" "$root/port/common/format.cpp" \
  "$root/lib/src/instantiations_double.cpp" "$root/lib/src/instantiations_float.cpp" \
  -Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc \
  -o "$out/sidestep_firmware_host"
"$out/sidestep_firmware_host"
