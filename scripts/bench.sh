#!/usr/bin/env bash
# make bench: timing figures (medians, not pass/fail) of the per-iteration
# stages and of whole runs. The machine is shared: read medians and ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=$(dirname "${1:-build/primservo}")
if [ -x "$BUILD_DIR/tests/test_renderer" ]; then
  echo "== renderer (median of 60 frames each)"
  "$BUILD_DIR/tests/test_renderer" --gtest_also_run_disabled_tests --gtest_filter='*Benchmark*' | grep -A6 "median render"
  echo
fi
echo "== closed loop (per-iteration medians from summary.json)"
exec python3 - "${1:-build/primservo}" "${RUNS:-5}" <<'PY'
import json, statistics, subprocess, sys, tempfile, time

primservo, runs = sys.argv[1], int(sys.argv[2])
print(f"{'task':<9} {'render_us':>10} {'track_us':>10} {'control_us':>10} {'loop_us':>10} {'run_s':>8} {'per_iter_ms':>12}")
with tempfile.TemporaryDirectory() as out:
    for task in ("cylinder", "sphere", "square"):
        walls, stages = [], {"render": [], "track": [], "control": []}
        for k in range(runs):
            start = time.perf_counter()
            subprocess.run([primservo, "simulate", f"data/tasks/{task}.yaml", "--out", f"{out}/{task}{k}", "--quiet"], check=True)
            walls.append(time.perf_counter() - start)
            summary = json.load(open(f"{out}/{task}{k}/summary.json"))
            for stage in stages:
                stages[stage].append(summary["timing_us"][stage]["median"])
        m = {stage: statistics.median(v) for stage, v in stages.items()}
        wall = statistics.median(walls)
        print(f"{task:<9} {m['render']:10.0f} {m['track']:10.0f} {m['control']:10.0f} {m['track'] + m['control']:10.0f}"
              f" {wall:8.2f} {1000 * wall / summary['iterations']:12.2f}")
print(f"(medians over {runs} runs of each stage's per-iteration median; loop_us = track + control.")
print(" The paper's image processing alone took 40 ms per frame; the target here is loop_us < 1000 at 640x480.)")
PY
