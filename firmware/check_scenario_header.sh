#!/usr/bin/env bash
# Checks that the committed scenario header of the firmware is what `host_sim header` writes now
# (the header holds the host's reference results, which change whenever the planner does).
#
#   firmware/check_scenario_header.sh HOST_SIM            exit 0 current, 1 stale, 2 error
#   firmware/check_scenario_header.sh HOST_SIM --update   rewrite the header
#
# HOST_SIM: a host_sim binary built from the same tree (e.g. build/host/host_sim/host_sim).
# Run from anywhere; the header records the scenario path relative to the repository root.
set -euo pipefail
if [[ $# -lt 1 || $# -gt 2 || ( $# -eq 2 && "$2" != "--update" ) ]]; then
  echo "usage: $0 HOST_SIM [--update]" >&2
  exit 2
fi
host_sim="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scenario=host_sim/scenarios/paper_like.json
header="$root/firmware/scenarios/paper_like.hpp"
new="$(mktemp)"
trap 'rm -f "$new"' EXIT
(cd "$root" && "$host_sim" header "$scenario") > "$new" || exit 2
if [[ "${2:-}" == "--update" ]]; then
  cp "$new" "$header"
  echo "wrote $header"
  exit 0
fi
if diff -u "$header" "$new"; then
  echo "$header is current"
else
  echo "$header is stale: run $0 $1 --update, then rebuild the firmware (its reference results changed)" >&2
  exit 1
fi
