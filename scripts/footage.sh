#!/usr/bin/env bash
# make footage: every table of the README's "Fast footage" section, in one
# run, written under out/footage/ and printed with the commit, the date and
# the machine they were measured on. Figures, not pass/fail: the tests in
# tests/python/test_footage_tracking.py hold the bounds.
#
#   scripts/footage.sh [build/primservo] [build/tools/bare_me_track]
#   OUT=out/footage   QUICK=1 (the full-size table and castle-edges only)
#   (compare_cameras.md: the real sequences as six other cameras record them;
#   each one's errors in compare_noise8.md, compare_contrast0.4.md, ...)
set -euo pipefail
# Paths given relative to the caller's folder, before moving to the checkout.
absolute() { case "$1" in /*) echo "$1" ;; *) echo "$PWD/$1" ;; esac; }
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PRIMSERVO=$(absolute "${1:-$ROOT/build/primservo}")
BARE=$(absolute "${2:-$(dirname "$PRIMSERVO")/tools/bare_me_track}")
OUT=$(absolute "${OUT:-$ROOT/out/footage}")
cd "$ROOT"
HARNESS=.venv/bin/primservo-harness
for exe in "$PRIMSERVO" "$BARE" "$HARNESS"; do
  [ -x "$exe" ] || { echo "footage: $exe is missing or not executable (make build makes them)" >&2; exit 2; }
done
if [ ! -d /usr/share/visp-images-data/ViSP-images ]; then
  echo "footage: the real sequences need Debian's visp-images-data (scripts/setup.sh installs it)" >&2
  exit 2
fi
mkdir -p "$OUT"
# The executables are copied: a rebuild while the runs go on would break them.
cp "$PRIMSERVO" "$OUT/primservo"
cp "$BARE" "$OUT/bare_me_track"
compare() { "$HARNESS" compare-trackers --primservo "$OUT/primservo" --bare "$OUT/bare_me_track" "$@"; }
start=$(date -u +%s)
{
  echo "commit: $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- app visp_ext || echo ' (with uncommitted changes to app/ or visp_ext/)')"
  echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(uname -sr)"
} > "$OUT/machine.txt"
compare --out "$OUT" --variants 8 > /dev/null
if [ -z "${QUICK:-}" ]; then
  compare --out "$OUT/fresh" --variants 8 --variants-from 9 > /dev/null
  compare --out "$OUT" --step 3 --variants 8 > /dev/null
  compare --out "$OUT" --resize 0.5 > /dev/null
  compare --out "$OUT" --resize 2 > /dev/null
  # Other cameras: the real sequences noisier, duller, lifted, compressed, defocused, flickering.
  compare --out "$OUT" --degrade noise:8 --degrade contrast:0.4 --degrade gamma:0.45 --degrade jpeg:30 \
    --degrade blur:2 --degrade flicker:0.3 > /dev/null
fi
"$HARNESS" castle-edges --out "$OUT/castle_edges" --primservo "$OUT/primservo" > /dev/null
echo "elapsed: $(( $(date -u +%s) - start )) s" >> "$OUT/machine.txt"
cat "$OUT/machine.txt"
for table in compare.md fresh/compare.md compare_step3.md compare_size0.5.md compare_size2.md compare_cameras.md \
    castle_edges/castle_edges.md; do
  [ -f "$OUT/$table" ] || continue
  printf '\n## %s\n\n' "$table"
  cat "$OUT/$table"
done
