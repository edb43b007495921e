"""Generate speed: ``python -m primservo_harness.bench [--frames 500] [--workers N]``.

Renders the shipped 500-frame cylinder orbit (640x480, noise, blur, lighting gradient)
into a temporary folder and prints frames per second, plus the single-frame render time
of each primitive type.
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from . import render as R
from . import taskfile as tf
from .generate import generate

SPEC = Path(__file__).parent / "specs" / "cylinder_orbit.yaml"
SCENES = {
    "cylinder": [{"type": "cylinder", "axis": [0, 1, 0], "point": [0, 0, 0], "radius": 0.04, "length": 0.8}],
    "sphere": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.05}],
    "square": [{"type": "square", "center": [0, 0, 0], "normal": [0, 0, 1], "side": 0.2}],
}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=500)
    ap.add_argument("--workers", type=int, default=None)
    a = ap.parse_args(argv)
    st = R.RenderSettings(noise_sigma=2.0, blur_sigma=0.6, light_gradient=40)
    for name, scene in SCENES.items():
        task = tf.task_from_dict({"scene": scene, "pose": {"initial": [0.02, 0.01, 0.6, 3, 5, 7]}})
        R.render(task.scene, task.initial, task.camera, st)
        t0 = time.perf_counter()
        for k in range(10):
            R.render(task.scene, task.initial, task.camera, st, k)
        print(f"render {name:8s} 640x480: {(time.perf_counter() - t0) / 10 * 1e3:6.1f} ms/frame (one core)")
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        res = generate(SPEC, d, workers=a.workers, frames=a.frames)
        dt = time.perf_counter() - t0
    w = a.workers or os.cpu_count()
    print(f"generate {res['frames']} frames 640x480 (PNG + ground truth + task) with {w} workers: "
          f"{dt:.1f} s, {res['frames'] / dt:.0f} frames/s")


if __name__ == "__main__":
    main()
