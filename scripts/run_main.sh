#!/usr/bin/env bash
# The main job: build host_sim and run the paper scenario (baseline vs optimised path, timing vs
# budget). Results land in out/paper_like/ (report.json, trajectory.csv).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build/host -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build/host -j2 --target host_sim
./build/host/host_sim/host_sim run host_sim/scenarios/paper_like.json --out out/paper_like --plots --repeat 21
