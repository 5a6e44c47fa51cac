#!/usr/bin/env bash
# Runs every benchmark and prints one JSON object per benchmark program (Google Benchmark's JSON).
# Figures are medians of repeated runs: the machine is shared and noisy.
set -euo pipefail
build=${1:-build}
for exe in "$build"/tests/bench/bench_*; do
  [ -x "$exe" ] || continue
  echo "== $(basename "$exe")" >&2
  "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true --benchmark_format=json \
    | python3 -c 'import json,sys; d=json.load(sys.stdin); print(json.dumps({"program": sys.argv[1], "results": [{k: b[k] for k in ("name","real_time","cpu_time","time_unit","realtime","track_median_ms") if k in b} for b in d["benchmarks"] if b.get("aggregate_name") == "median"]}))' "$(basename "$exe")"
done
# Recording the 800-frame route, as fast as it goes and at the camera's rate (memory, pace).
echo "== bench_record" >&2
python3 "$(dirname "$0")/bench_record.py" "$build" 3
# The daemon in real time on an 800-frame map (renders and records it the first time: a few minutes).
echo "== bench_daemon" >&2
python3 "$(dirname "$0")/bench_daemon.py" "$build" 3
