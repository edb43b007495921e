"""Run the trackers and the control law on an image sequence, open loop, and compare the
tracked features with the sequence's ground truth. Without arguments it makes a short
sequence with the harness (a camera approaching and orbiting the paper's cylinder).

    .venv/bin/python python/examples/track_a_sequence.py [SEQUENCE_FOLDER]
        (a folder from `primservo-harness generate`: task.yaml, image.%04d.png, ground_truth.csv)
"""
import csv
import sys
from pathlib import Path

import numpy as np

import primservo
from primservo_harness.generate import generate

if len(sys.argv) > 1:
    seq = Path(sys.argv[1])
else:
    spec = Path(__file__).resolve().parents[1] / "primservo_harness" / "specs" / "cylinder_orbit.yaml"
    seq = Path("out/example-sequence")
    print(f"generating 80 frames of {spec.name} in {seq} ...")
    generate(spec, seq, frames=80)

result = primservo.run(primservo.Task.load(seq / "task.yaml"), seq / "image.%04d.png", out=seq / "run")
names = result.feature_names
print(f"{len(result.log['iter'])} frames, tracking lost: {result.tracking_lost}, "
      f"re-initialised: {result.summary.get('reinitialised_frames', [])}")

truth = np.array([[float(row[n]) for n in names] for row in csv.DictReader(open(seq / "ground_truth.csv"))])
error = result.columns("s_") - truth[: len(result.log["iter"])]
for name, column in zip(names, error.T):
    print(f"  {name:>8}: largest tracking error {np.abs(column).max():.2e}")
v = np.column_stack([result.log[k] for k in ("v_x", "v_y", "v_z", "w_x", "w_y", "w_z")])
print("velocity a robot would be sent at the last frame (m/s, rad/s):", np.array2string(v[-1], precision=4))
