#!/usr/bin/env bash
# Builds the libFuzzer targets (the fuzz preset: Clang, ASan + UBSan, coverage) and fuzzes each
# from its seed corpus in fuzz/corpus/ for FUZZ_SECONDS (default 45). Any crash, sanitizer report
# or broken invariant fails the run and leaves the input in build/fuzz/findings/<target>/. The
# working corpus grows in build/fuzz/corpus/<target>/ (the seeds in the repo stay as they are).
#
#   scripts/run_fuzz.sh [target ...]     targets: scenario_loader planner c_api (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-45}
targets=("$@")
if [ "${#targets[@]}" -eq 0 ]; then targets=(scenario_loader planner c_api); fi
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz -j2 --target "${targets[@]/#/fuzz_}"
# One target's run: its findings, if any, are printed and fail the run.
fuzz_one() {
  local t=$1 seconds=$2
  local work=build/fuzz/corpus/$t findings=build/fuzz/findings/$t max_len=2048
  mkdir -p "$work" "$findings"
  if [ "$t" = scenario_loader ]; then max_len=8192; fi
  echo "== fuzz: $t for $seconds s"
  # -error_exitcode: any finding fails; -timeout: one input may not take 10 s (the planner's caps
  # bound it far below that).
  if ! ./build/fuzz/fuzz/fuzz_"$t" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" "$work" \
      "fuzz/corpus/$t" 2> "build/fuzz/$t.log"; then
    tail -40 "build/fuzz/$t.log"
    echo "fuzz: $t found a failure; the input is in $findings/"
    return 1
  fi
  grep -E "stat::number_of_executed_units|DONE" "build/fuzz/$t.log" | tail -2 | sed "s/^/$t: /"
}
export -f fuzz_one
# A libFuzzer process uses one core: two targets at a time on this 2-core machine, each for its
# full time (three targets: 135 -> 90 s, session 30).
printf '%s\n' "${targets[@]}" | xargs -P 2 -I{} bash -c 'fuzz_one "$1" "$2"' fuzz_one {} "$seconds"
echo "fuzz: no failure in ${targets[*]}"
