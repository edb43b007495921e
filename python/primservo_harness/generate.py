"""``generate SPEC.yaml --out DIR``: a synthetic image sequence with exact ground truth.

SPEC keys::

    task: ../data/tasks/cylinder.yaml   # a task file (relative to SPEC), or inline
                                         # `camera:`, `scene:`, `pose:`... keys
    trajectory: {...}                    # see primservo_harness.trajectory
    render: {noise_sigma: 2, blur_sigma: 0.6, light_gradient: 40, background: 60,
             albedo: 200, seed: 1, occluder: {rect: [u0, v0, u1, v1], grey: 30, frames: [a, b]},
             exposure: 0.3, exposure_samples: 5,      # motion blur (trajectory.exposure_poses)
             props: [{type: board, ...}]}             # drawn, not tracked (primservo_harness.props)
    desired: [0, 0, 1, 0, 0, 0]          # desired pose of the written task (default: the task's)

Writes ``image.%04d.png`` (frame 0 first), ``mask.%04d.png`` (which pixels show which
primitive: k + 1 for scene primitive k, 0 elsewhere), ``ground_truth.csv`` (``frame``, cMo
pose ``cMo_tx..cMo_rz``, camera pose in the object frame ``cam_tx..cam_rz`` — θu in radians —
the exact features under their task names (θ in radians; every column's unit in
``ground_truth_units.json``), lines aligned frame to frame starting from s_d,
``visible`` (``k:visible`` with several primitives): the fraction of each primitive's contour
inside the image, and ``distractor:rho, distractor:theta`` when a board is a distractor
(see :mod:`primservo_harness.props`); with motion blur every feature is the mid-exposure
one, and the pose columns are that pose), and ``task.yaml``: the task with ``pose.initial`` = frame 0, ``pose.desired``, and
``init`` pixel points per primitive from frame 0's ground truth (cylinder: 2 points on each
limb, [l1a, l1b, l2a, l2b]; sphere: 8 contour points; line: 2 points; square: the 4 corners;
point: its pixel), so that ``primservo run task.yaml --images DIR/image.%04d.png`` accepts it.
"""
from __future__ import annotations

import copy
import csv
import json
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import cv2
import numpy as np
import yaml

from . import taskfile as tf
from .progress import Counter, Steps
from .oracle import features as F
from .oracle import scene as S
from .oracle import se3
from .render import HARNESS_ONLY_KEYS, RenderSettings, owner_mask, render_exposed
from .trajectory import build_trajectory, exposure_poses, mid_exposure_pose
from .visibility import line_edge, visible_fraction


def load_spec(path):
    path = Path(path)
    try:
        spec = yaml.safe_load(path.read_text())
    except FileNotFoundError as exc:
        raise tf.TaskError(f"{path}: no such spec file") from exc
    if not isinstance(spec, dict):
        raise tf.TaskError(f"{path}: not a YAML mapping")
    if "task" in spec:
        tpath = Path(spec["task"])
        if not tpath.is_absolute():
            tpath = path.parent / tpath
        raw = yaml.safe_load(tf.load_task(tpath).path.read_text())
    else:
        raw = {k: v for k, v in spec.items() if k not in ("trajectory", "desired", "render")}
    raw = copy.deepcopy(raw)
    if "render" in spec:
        raw["render"] = {**(raw.get("render") or {}), **spec["render"]}
    if "desired" in spec:
        raw.setdefault("pose", {})["desired"] = spec["desired"]
    return spec, raw


def ground_truth(task, poses, scene=None):
    """(names, (N, n) exact features) along the trajectory, line branches continuous from s_d."""
    scene = scene or task.scene
    ref = S.scene_features(scene, task.desired) if task.desired is not None else None
    rows = []
    for cMo in poses:
        s = S.scene_features(scene, cMo, reference=ref)
        rows.append(s)
        ref = s
    return task.feature_names(), np.array(rows)


def extra_ground_truth(task, scene, poses, cam, props, names, gt):
    """(names, (N, m) values): each primitive's visible contour fraction, then the distractor
    line (ρ, θ), aligned to the line it stands beside."""
    several = len(scene) > 1
    cols = [f"{k}:visible" if several else "visible" for k in range(len(scene))]
    rows = [[visible_fraction(k, prim, cMo, cam, props) for k, prim in enumerate(scene)] for cMo in poses]
    distractors = [b for b in props if b.get("distractor_for") is not None]
    if distractors:
        b = distractors[0]
        k = int(b["distractor_for"])
        prefix = f"{k}:" if several else ""
        i = names.index(f"{prefix}rho")
        cols += ["distractor:rho", "distractor:theta"]
        P, d, _ = b["edge"]
        for row, cMo, s in zip(rows, poses, gt):
            rho, th = F.line3d_features(se3.transform_point(cMo, P), se3.transform_direction(cMo, d))
            row += list(F.align_line(rho, th, s[i], s[i + 1]))
    return cols, np.array(rows, dtype=float).reshape(len(poses), len(cols))


def write_ground_truth_units(path, pose_columns, feature_columns):
    """ground_truth.csv's columns with their units (SI, θ and θu in radians), as summary.json's
    ``log_units`` gives log.csv's."""
    units = {"frame": "frame"}
    for c in pose_columns:
        units[c] = "m" if c[-2] == "t" else "rad (theta u)"
    for c in feature_columns:
        base = c.split(":")[-1]
        units[c] = "fraction of the contour in view" if base == "visible" else tf.feature_unit(c)
    Path(path).write_text(json.dumps(units, indent=1) + "\n")


def init_points(prim, cMo, cam, edge=None):
    """Pixel points [[u, v], ...] that initialise a tracker on this primitive in a frame
    (``edge``: the (point, direction, length) of a line's finite edge, when it has one)."""
    W, H = cam.width, cam.height

    def visible_pair(p0, d, half):
        ts = np.linspace(-half, half, 201)
        pts = p0[None] + ts[:, None] * d[None]
        pts = pts[pts[:, 2] > 1e-3]
        u, v = cam.to_pixels(pts[:, 0] / pts[:, 2], pts[:, 1] / pts[:, 2])
        ok = (u > 15) & (u < W - 16) & (v > 15) & (v < H - 16)
        if ok.sum() < 2:
            raise ValueError("primitive not visible in the first frame")
        u, v = u[ok], v[ok]
        i, j = int(0.2 * (len(u) - 1)), int(0.8 * (len(u) - 1))
        return [[float(u[i]), float(v[i])], [float(u[j]), float(v[j])]]

    t = prim["type"]
    if t == "cylinder":
        P = se3.transform_point(cMo, prim["point"])
        d = se3.transform_direction(cMo, prim["axis"])
        s = F.cylinder_features(P, d, prim["radius"])
        pts = []
        for rho, theta in ((s[0], s[1]), (s[2], s[3])):
            n = np.array([np.cos(theta), np.sin(theta), -rho])
            n /= np.linalg.norm(n)
            pts += visible_pair(P - (n @ P) * n, d, 0.45 * float(prim.get("length", 0.8)))
        return pts
    if t == "sphere":
        (xc, yc), mu = F.sphere_moments(se3.transform_point(cMo, prim["center"]), prim["radius"])
        Sig = np.array([[mu[0], mu[1]], [mu[1], mu[2]]])
        w, V = np.linalg.eigh(Sig)
        root = V @ np.diag(np.sqrt(w)) @ V.T
        a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
        xy = np.array([xc, yc])[:, None] + root @ np.vstack([np.cos(a), np.sin(a)])
        u, v = cam.to_pixels(xy[0], xy[1])
        return [[float(x), float(y)] for x, y in zip(u, v)]
    if t == "line" and edge is not None:
        P, d, length = edge
        return visible_pair(se3.transform_point(cMo, P), se3.transform_direction(cMo, d), 0.5 * length)
    if t == "line":
        return visible_pair(se3.transform_point(cMo, prim["point"]), se3.transform_direction(cMo, prim["direction"]), 2.0)
    if t == "square":
        c = se3.transform_point(cMo, F.square_corners(prim["center"], prim["normal"], prim["side"]))
        u, v = cam.to_pixels(c[:, 0] / c[:, 2], c[:, 1] / c[:, 2])
        return [[float(x), float(y)] for x, y in zip(u, v)]
    if t == "point":
        p = se3.transform_point(cMo, prim["position"])
        u, v = cam.to_pixels(p[0] / p[2], p[1] / p[2])
        return [[float(u), float(v)]]
    return None


INIT_DECIMALS = 4  # init points in pixels: 1e-4 px, far below what a tracker resolves


def rounded(values, decimals):
    """Nested lists of numbers rounded for a file a person reads (no 6.000000000000001)."""
    if isinstance(values, (list, tuple)):
        return [rounded(v, decimals) for v in values]
    x = round(float(values), decimals)
    return 0.0 if x == 0 else x


def _render_chunk(args):
    scene, exposures, cam, settings, frames, pattern = args
    mask_pattern = pattern.replace("image.", "mask.")
    for k, sub in zip(frames, exposures):
        img, owner = render_exposed(scene, sub, cam, settings, k)
        cv2.imwrite(pattern % k, img, [cv2.IMWRITE_PNG_COMPRESSION, 1])
        cv2.imwrite(mask_pattern % k, owner_mask(owner), [cv2.IMWRITE_PNG_COMPRESSION, 1])
    return len(frames)


CHUNK_FRAMES = 10  # frames per rendering job: small enough for a progress line every few seconds


def render_sequence(scene, poses, cam, settings, out_dir, workers=None, progress=None):
    """Render every pose to out_dir/image.%04d.png (and its mask.%04d.png), in parallel over
    chunks of frames; with ``settings.exposure`` each frame integrates the camera over its
    exposure. ``progress``: a :class:`progress.Counter` told the frames done."""
    out_dir = Path(out_dir)
    pattern = str(out_dir / "image.%04d.png")
    workers = workers or os.cpu_count() or 1
    n = len(poses)
    chunks = [list(range(i, min(i + CHUNK_FRAMES, n))) for i in range(0, n, CHUNK_FRAMES)]
    jobs = [(scene, [exposure_poses(poses, k, settings.exposure, settings.exposure_samples) for k in c],
             cam, settings, c, pattern) for c in chunks if c]
    done = (lambda k: progress.add(k)) if progress is not None else (lambda k: None)
    if workers == 1 or n < 8:
        for j in jobs:
            done(_render_chunk(j))
    else:
        with ProcessPoolExecutor(max_workers=workers) as ex:
            for k in ex.map(_render_chunk, jobs):
                done(k)
    return pattern


def generate(spec_path, out_dir, workers=None, frames=None, quiet=True):
    """Run a spec; returns dict(out, frames, task, ground_truth, pattern). Progress lines on
    stderr unless ``quiet``."""
    spec, raw = load_spec(spec_path)
    task = tf.task_from_dict(raw, spec_path)
    traj = copy.deepcopy(spec.get("trajectory") or {})
    for seg in traj.get("segments") or []:
        if seg.get("type") == "handheld":
            seg.setdefault("focal", task.camera.px)  # speeds in px of the task's camera
    poses = build_trajectory(traj, task.initial)
    if frames is not None:
        poses = poses[:frames]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    settings = RenderSettings.from_dict(raw.get("render"))
    cam = task.render_camera
    scene = task.render_scene
    pattern = render_sequence(scene, poses, cam, settings, out, workers, Counter("generate: rendered", len(poses), "frames", quiet))
    steps = Steps("generate", 2, quiet)
    if settings.exposure > 0 and settings.exposure_samples > 1:  # the truth of a blurred frame: mid-exposure
        poses = [mid_exposure_pose(poses, k, settings.exposure) for k in range(len(poses))]

    names, gt = ground_truth(task, poses, scene)
    extra_names, extra = extra_ground_truth(task, scene, poses, cam, settings.props, names, gt)
    with open(out / "ground_truth.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        pose_cols = [f"cMo_{c}" for c in ("tx", "ty", "tz", "rx", "ry", "rz")]
        cam_cols = [f"cam_{c}" for c in ("tx", "ty", "tz", "rx", "ry", "rz")]
        w.writerow(["frame"] + pose_cols + cam_cols + names + extra_names)
        for k, (cMo, s, e) in enumerate(zip(poses, gt, extra)):
            w.writerow([k] + [f"{x:.12g}" for x in np.concatenate(
                [se3.matrix_to_pose(cMo), se3.matrix_to_pose(se3.inverse(cMo)), s, e])])
    write_ground_truth_units(out / "ground_truth_units.json", pose_cols + cam_cols, names + extra_names)
    steps.step(f"wrote {out / 'ground_truth.csv'}")

    out_task = copy.deepcopy(raw)
    if isinstance(out_task.get("render"), dict):  # primservo rejects the harness's own render keys
        for key in HARNESS_ONLY_KEYS:
            out_task["render"].pop(key, None)
    out_task["name"] = f"{task.name}-generated"
    out_task.setdefault("pose", {})["initial"] = rounded(tf.pose_to_file(poses[0]), 6)
    if task.desired is None:
        out_task["pose"]["desired"] = rounded(tf.pose_to_file(poses[-1]), 6)
    for k, (prim_raw, prim) in enumerate(zip(out_task["scene"], scene)):
        pts = init_points(prim, poses[0], cam, line_edge(k, settings.props))
        if pts is not None:
            prim_raw["init"] = rounded(pts, INIT_DECIMALS)
    out_task.setdefault("control", {})["iterations"] = len(poses)
    tf.write_task(out_task, out / "task.yaml")
    steps.step(f"wrote {out / 'task.yaml'}")
    return {"out": out, "frames": len(poses), "task": out / "task.yaml",
            "ground_truth": out / "ground_truth.csv", "pattern": pattern}
