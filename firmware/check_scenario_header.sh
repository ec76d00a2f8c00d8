#!/usr/bin/env bash
# Checks that the committed scenario headers of the firmware are what `host_sim header` writes now
# (the header holds the host's reference results, which change whenever the planner does).
#
#   firmware/check_scenario_header.sh HOST_SIM            exit 0 current, 1 stale, 2 error
#   firmware/check_scenario_header.sh HOST_SIM --update   rewrite the headers
#
# HOST_SIM: a host_sim binary built from the same tree (e.g. build/host/host_sim/host_sim).
# Run from anywhere; the header records the scenario path relative to the repository root.
# The compiler the header names is where its figures came from, not a figure: a build by another
# compiler (the sanitizer build is Clang's) is current when every figure is the same.
set -euo pipefail
if [[ $# -lt 1 || $# -gt 2 || ( $# -eq 2 && "$2" != "--update" ) ]]; then
  echo "usage: $0 HOST_SIM [--update]" >&2
  exit 2
fi
host_sim="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The firmware's scenarios: paper_like (the main image), link_only (the whole-arm image) and the
# double images' further scenarios (firmware/CMakeLists.txt).
status=0
for name in paper_like link_only panda_sphere ellipsoid_exact rate_limits_active; do
  scenario=host_sim/scenarios/$name.json
  header="$root/firmware/scenarios/$name.hpp"
  new="$(mktemp)"
  (cd "$root" && "$host_sim" header "$scenario") > "$new" || { rm -f "$new"; exit 2; }
  if [[ "${2:-}" == "--update" ]]; then
    cp "$new" "$header"
    echo "wrote $header"
  elif diff -u -I "^// library's default capacities and budget settings, compiled by " "$header" "$new"; then
    echo "$header is current"
  else
    echo "$header is stale: run $0 $1 --update, then rebuild the firmware (its reference results changed)" >&2
    status=1
  fi
  rm -f "$new"
done
exit $status
