#!/usr/bin/env bash
# Remakes data/reference/real_*.csv: the ground truth of the seven real sequences of Debian's
# visp-images-data, by the harness's OpenCV fit (python/primservo_harness/realref.py),
# independent of ViSP and of primservo's trackers.
set -euo pipefail
cd "$(dirname "$0")/.."
IMAGES=/usr/share/visp-images-data/ViSP-images
H=.venv/bin/primservo-harness
$H reference data/tasks/real_line.yaml --images "$IMAGES/line/image.%04d.pgm" --out data/reference/real_line.csv
$H reference data/tasks/real_ellipse.yaml --images "$IMAGES/ellipse-1/image.%04d.pgm" --out data/reference/real_ellipse.csv
$H reference data/tasks/real_circle.yaml --images "$IMAGES/mire-2/image.%04d.pgm" --out data/reference/real_circle.csv
$H reference data/tasks/real_square_edge.yaml --images "$IMAGES/mire-2/image.%04d.pgm" --dark --out data/reference/real_square_edge.csv
$H reference data/tasks/real_dot.yaml --images "$IMAGES/mire-2/image.%04d.pgm" --out data/reference/real_dot.csv
$H reference data/tasks/real_cube_dot.yaml --images "$IMAGES/cube/image.%04d.pgm" --out data/reference/real_cube_dot.csv
$H reference data/tasks/real_cylinder.yaml --images "$IMAGES/mbt/cube/image%04d.pgm" --dark --out data/reference/real_cylinder.csv
