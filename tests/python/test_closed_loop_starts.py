"""Closed loop from random starts (issue 8): the first commanded steps from a close, panned
start move the image faster than the search range; the trackers, placed where the camera's
own motion (L T_c dt, eq. 3) says the primitive will be, must not lose it. Starts are drawn
as in the issue's study: lateral ±10 cm, depth ×0.7–×1.5, camera rotations ±15° about its own
centre, focal-length and radius errors ±20 %, noise σ = 2; only starts with the object fully
in view are kept. Seeded: the same draws every run. The close, panned corner of the
cylinder is where the tracker without a motion model lost 4 of these 20 starts."""
import json
import subprocess

import numpy as np
import pytest
import yaml

from conftest import REPO

RUNS_PER_TASK = 16
ITERATIONS = 60  # the losses of the study came in the first steps


def rotation(rx, ry, rz):
    """Rotation matrix of θu = (rx, ry, rz) radians (Rodrigues)."""
    tu = np.array([rx, ry, rz])
    angle = np.linalg.norm(tu)
    if angle < 1e-12:
        return np.eye(3)
    k = tu / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def theta_u(R):
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    if angle < 1e-12:
        return np.zeros(3)
    return angle / (2 * np.sin(angle)) * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])


def draw_start(rng, depth, hard):
    """cMo of a start: the desired pose (object `depth` ahead) moved sideways, scaled in
    depth, then the camera turned about its own centre. `hard`: the corner where the study
    lost the trackers (close, depth ≤ ×0.9, and panned ≥ 7°)."""
    t = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), depth * rng.uniform(0.7, 0.9 if hard else 1.5)])
    angles = rng.uniform(-15, 15, 3)
    if hard:
        angles[:2] = np.sign(angles[:2]) * rng.uniform(7, 15, 2)
    R = rotation(*np.radians(angles))
    return R, R @ t


def in_view(kind, R, t, radius, cam, margin=15):
    """The object fully in the image: the sphere's disc, or the cylinder's axis band across the image."""
    px, u0, v0, w, h = cam["px"], cam["u0"], cam["v0"], cam["width"], cam["height"]
    if kind == "sphere":
        if t[2] <= 2 * radius:
            return False
        u, v, r = u0 + px * t[0] / t[2], v0 + px * t[1] / t[2], px * radius / t[2]
        return margin + r < u < w - margin - r and margin + r < v < h - margin - r
    # cylinder along the object's y: sample the axis at the image rows' height range
    for s in np.linspace(-0.4, 0.4, 9):
        p = R @ np.array([0, s, 0]) + t
        if p[2] <= 0.2:
            return False
        u, v = u0 + px * p[0] / p[2], v0 + px * p[1] / p[2]
        if 0 <= v < h and not (margin + px * radius / p[2] < u < w - margin - px * radius / p[2]):
            return False
    return True


def start_tasks(kind, rng, n):
    base = yaml.safe_load((REPO / "data" / "tasks" / f"{kind}.yaml").read_text())
    depth = base["pose"]["desired"][2]
    radius = base["scene"][0]["radius"]
    tasks = []
    while len(tasks) < n:
        R, t = draw_start(rng, depth, hard=len(tasks) % 2 == 1)  # every other start in the hard corner
        if not in_view(kind, R, t, radius, base["camera"]):
            continue
        task = json.loads(json.dumps(base))
        task.pop("secondary", None)
        task["pose"]["initial"] = [*map(float, t), *map(float, np.degrees(theta_u(R)))]
        focal, radius_error = rng.uniform(-0.2, 0.2, 2)
        task["render"] = {"noise_sigma": 2.0, "seed": int(rng.integers(1, 10**6)),
                          "camera": {"px": float(base["camera"]["px"] * (1 + focal)),
                                     "py": float(base["camera"]["py"] * (1 + focal))},
                          "scene": [{"radius": radius}]}
        task["scene"][0]["radius"] = float(radius * (1 + radius_error))  # the controller's model is off
        task["control"]["iterations"] = ITERATIONS
        tasks.append(task)
    return tasks


def hard_starts(kind, seed, n):
    """Starts in the close, panned corner only (the hard one of each drawn pair)."""
    rng = np.random.default_rng(seed)
    return [start_tasks(kind, rng, 2)[1] for _ in range(n)]


# (kind, starts): mixed draws for both tasks, and for the cylinder 20 starts in the
# corner where the tracker before issue 8 (no motion model) lost 7 of the first 30
# of these draws at its first steps; with the motion model none is lost.
CASES = [("cylinder", lambda: start_tasks("cylinder", np.random.default_rng(8), RUNS_PER_TASK)),
         ("sphere", lambda: start_tasks("sphere", np.random.default_rng(9), RUNS_PER_TASK)),
         ("cylinder-close-panned", lambda: hard_starts("cylinder", 21, 20))]


@pytest.mark.parametrize("name,starts", CASES, ids=[c[0] for c in CASES])
def test_random_starts_lose_no_tracking_with_default_tracker_settings(primservo_exe, tmp_path, name, starts):
    failures = []
    tasks = starts()
    for k, task in enumerate(tasks):
        task.pop("tracker", None)  # the defaults
        path = tmp_path / f"start{k}.yaml"
        path.write_text(yaml.safe_dump(task))
        out = tmp_path / f"run{k}"
        p = subprocess.run([str(primservo_exe), "simulate", str(path), "--out", str(out), "-q"],
                           capture_output=True, text=True, timeout=300)
        summary = json.loads((out / "summary.json").read_text()) if (out / "summary.json").exists() else {}
        if p.returncode != 0 or summary.get("tracking_lost"):
            failures.append((k, task["pose"]["initial"], p.returncode, summary.get("reason", p.stderr.strip())))
    assert not failures, f"{len(failures)}/{len(tasks)} starts lost: {failures}"
