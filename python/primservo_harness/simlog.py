"""A reference closed loop on the oracle's exact geometry, writing a primservo-format run
folder (log.csv, summary.json, task.yaml). No images, no tracker: features come from the geometry
(plus optional Gaussian ``feature_noise``), so it is the ideal the C++ loop should approach.
Used by the tests as a fixture and as a fake `primservo simulate`.

    python -m primservo_harness.simlog TASK.yaml --out DIR [--feature-noise SIGMA]
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

from . import taskfile as tf
from .logs import CAM, VEL
from .oracle import linkage, se3
from .oracle import scene as S
from .oracle import task as T


def simulate(task, out_dir, feature_noise=0.0, seed=1, iterations=None, converge=1e-3):
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ctl = task.control
    lam, dt = float(ctl.get("lambda", 0.5)), float(ctl.get("dt", 0.04))
    n_it = int(iterations or ctl.get("iterations", 300))
    if task.desired is None or task.initial is None:
        raise tf.TaskError("pose.desired and pose.initial: both needed to simulate")
    s_d = S.scene_features(task.scene, task.desired)
    L_sd = S.scene_interaction(task.scene, task.desired, s_d)
    info = linkage.analyse(L_sd)
    names = task.feature_names()
    k = len(s_d)
    rng = np.random.default_rng(seed)
    cMo = task.initial.copy()
    header = (["iter", "t", "tracked", "err_norm"] + [f"s_{i}" for i in range(k)] + [f"sd_{i}" for i in range(k)]
              + VEL + [f"gt_{i}" for i in range(k)] + CAM)
    conv_it, track_err, ref = None, 0.0, s_d
    with open(out / "log.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for it in range(n_it):
            gt = S.scene_features(task.scene, cMo, reference=ref)
            ref = gt
            s = gt + feature_noise * rng.standard_normal(k)
            sec = None
            for seg in task.secondary:
                if int(seg["from"]) <= it < int(seg["to"]):
                    sec = {"axis": seg.get("axis", "vx"), "speed": float(seg["velocity"]), "tracking_error": track_err}
            v = T.control_velocity(L_sd, s, s_d, lam, secondary=sec)
            if sec is not None:
                track_err += (v[T.axis_index(sec["axis"])] - sec["speed"]) * dt
            err = float(np.linalg.norm(s - s_d))
            if conv_it is None and err < converge:
                conv_it = it
            w.writerow([it, f"{it * dt:.6f}", 1, f"{err:.9g}"] + [f"{x:.12g}" for x in np.concatenate(
                [s, s_d, v, gt, se3.matrix_to_pose(se3.inverse(cMo))])])
            cMo = se3.integrate(cMo, v, dt)
    summary = {"name": task.name, "mode": "simulate", "iterations": n_it, "feature_names": names,
               "feature_units": [tf.feature_unit(n) for n in names],
               "converged": conv_it is not None, "convergence_iteration": conv_it, "final_err_norm": err,
               "tracking_lost": False, "lost_at": None, "reason": "", "rank": info["rank"],
               "linkage": info["linkage"], "timing_us": {}, "task": tf._plain(task.raw),
               "task_file": str(task.path) if task.path else None}
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    tf.write_task(task.raw, out / "task.yaml")  # as primservo copies its task file
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m primservo_harness.simlog", description=__doc__.splitlines()[0])
    ap.add_argument("task")
    ap.add_argument("--out", required=True)
    ap.add_argument("--feature-noise", type=float, default=0.0)
    a = ap.parse_args(argv)
    try:
        simulate(tf.load_task(a.task), a.out, a.feature_noise)
    except tf.TaskError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
