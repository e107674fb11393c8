#!/usr/bin/env bash
# Peak resident memory of a one-hour run at 1 kHz with every step recorded (3.6 million rows),
# for the simulation and for the report step (plots), each measured with /usr/bin/time -v.
# Not a test: a benchmark of the bounded-memory aim (README "Performance").
#   bash tools/bench_memory.sh [BUILD_DIR]     (default build/; needs tools/setup.sh's venv)
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$repo/build}
out=$(mktemp -d /tmp/steerfeel-bench-memory.XXXXXX)
trap 'rm -rf "$out"' EXIT
peak() { sed -n 's/.*Maximum resident set size (kbytes): //p' "$1"; }
/usr/bin/time -v "$build/apps/steerfeel-sim" "$repo/test/bench/scenarios/one_hour_weave.yaml" \
  -o "$out" --no-plots > "$out/sim.txt" 2> "$out/sim.time"
rows=$(($(wc -l < "$out/one_hour_weave/run.csv") - 1))
size=$(du -m "$out/one_hour_weave/run.csv" | cut -f1)
/usr/bin/time -v "$repo/.venv/bin/python" "$repo/tools/report.py" "$out" --plots \
  > "$out/report.txt" 2> "$out/report.time"
sim_kb=$(peak "$out/sim.time"); rep_kb=$(peak "$out/report.time")
echo "run.csv: $rows rows, $size MB"
echo "steerfeel-sim peak RSS: $((sim_kb / 1024)) MB ($(sed -n 's/.*Elapsed (wall clock) time.*: //p' "$out/sim.time") wall)"
echo "report.py --plots peak RSS: $((rep_kb / 1024)) MB ($(sed -n 's/.*Elapsed (wall clock) time.*: //p' "$out/report.time") wall)"
