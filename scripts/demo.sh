#!/usr/bin/env bash
# make demo: the linkage of the paper's two tasks, then both closed loops on
# rendered images, checked against the paper's §4 and plotted (Fig. 2, Fig. 3).
set -euo pipefail
cd "$(dirname "$0")/.."
PRIMSERVO=${1:-build/primservo}
OUT=${2:-out/demo}
HARNESS=.venv/bin/primservo-harness
mkdir -p "$OUT"

for task in cylinder sphere; do
  echo "== primservo linkage data/tasks/$task.yaml"
  "$PRIMSERVO" linkage "data/tasks/$task.yaml"
  echo
done

status=0
for pair in cylinder:paper-cylinder sphere:paper-sphere; do
  task=${pair%%:*}
  expect=${pair##*:}
  echo "== primservo simulate data/tasks/$task.yaml --out $OUT/$task   (checked against the paper, $expect)"
  "$HARNESS" check "data/tasks/$task.yaml" --expect "$expect" --primservo "$PRIMSERVO" --out "$OUT/$task" || status=1
  "$HARNESS" plot "$OUT/$task" --out "$OUT/$task/plots" > /dev/null
  echo "log:     $OUT/$task/log.csv"
  echo "summary: $OUT/$task/summary.json"
  echo "figures: $(ls "$OUT/$task"/plots/*.png "$OUT/$task"/plots/*.pdf | tr '\n' ' ')"
  echo
done
exit $status
