"""Reading and writing primservo task files (YAML), as ARCHITECTURE.md defines them.

Poses in the file are [tx, ty, tz, rx, ry, rz] with θu in DEGREES; in memory
(``Task.desired``, ``Task.initial``) they are 4x4 matrices ``cdMo``, ``cMo``.
The loaded ``Task`` keeps the raw dict (``raw``) so a modified copy can be
written back (sweeps, generated sequences) without losing keys we do not know.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .oracle import se3

FEATURE_NAMES = {
    "point": ["x", "y"],
    "line": ["rho", "theta"],
    "square": [f"{k}{i}" for i in range(1, 5) for k in ("rho", "theta")],
    "cylinder": ["rho1", "theta1", "rho2", "theta2"],
    "sphere": ["xc", "yc", "mu"],
    "ellipse": ["x", "y", "n20", "n11", "n02"],
}

REQUIRED_KEYS = {
    "cylinder": ("axis", "point", "radius"),
    "sphere": ("center", "radius"),
    "square": ("center", "normal", "side"),
    "line": (),
    "point": ("position",),
    "ellipse": (),
}


class TaskError(ValueError):
    """A task file that cannot be used; the message names the key or file."""


def pose_from_file(values, key="pose"):
    """4x4 matrix of a task-file pose [tx, ty, tz, rx, ry, rz] (θu in degrees)."""
    try:
        v = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TaskError(f"{key}: expected 6 numbers, got {values!r}") from exc
    if v.shape != (6,):
        raise TaskError(f"{key}: expected 6 numbers, got {v.size}")
    return se3.pose_to_matrix(np.concatenate([v[:3], np.radians(v[3:])]))


def pose_to_file(M):
    """Task-file pose list (θu in degrees) of a 4x4 matrix."""
    p = se3.matrix_to_pose(M)
    return [float(x) for x in np.concatenate([p[:3], np.degrees(p[3:])])]


@dataclass(frozen=True)
class Camera:
    px: float = 800.0
    py: float = 800.0
    u0: float = 320.0
    v0: float = 240.0
    width: int = 640
    height: int = 480

    def to_pixels(self, x, y):
        return self.u0 + self.px * np.asarray(x), self.v0 + self.py * np.asarray(y)

    def to_normalised(self, u, v):
        return (np.asarray(u) - self.u0) / self.px, (np.asarray(v) - self.v0) / self.py

    def as_dict(self):
        return dict(px=self.px, py=self.py, u0=self.u0, v0=self.v0, width=self.width, height=self.height)


def camera_from_dict(d, key="camera", base_dir=None):
    """Camera of a task's ``camera`` section: inline px, py, u0, v0, or a ViSP XML file
    (``xml``, relative to ``base_dir``: the task file's folder) with ``name``, ``width``, ``height``."""
    d = dict(d or {})
    if "xml" in d:
        from .camera_xml import read_camera_xml
        file = Path(str(d["xml"]))
        if not file.is_absolute() and base_dir is not None:
            file = Path(base_dir) / file
        try:
            d = read_camera_xml(file, str(d.get("name", "Camera")), int(d.get("width", 640)),
                                int(d.get("height", 480)), key=f"{key}.xml")
        except ValueError as exc:
            raise TaskError(str(exc)) from exc
    try:
        return Camera(**{k: (int(v) if k in ("width", "height") else float(v))
                         for k, v in d.items() if k in Camera.__dataclass_fields__})
    except (TypeError, ValueError) as exc:
        raise TaskError(f"{key}: {exc}") from exc


@dataclass
class Task:
    raw: dict
    name: str
    camera: Camera
    scene: list
    desired: np.ndarray | None
    initial: np.ndarray | None
    control: dict = field(default_factory=dict)
    secondary: list = field(default_factory=list)
    path: Path | None = None

    @property
    def render_camera(self):
        """The renderer's camera: ``render.camera`` keys override ``camera`` (sweeps use
        this to give the controller a wrong focal length)."""
        over = (self.raw.get("render") or {}).get("camera")
        if not over:
            return self.camera
        merged = self.camera.as_dict()
        merged.update(over)
        return camera_from_dict(merged, "render.camera")

    @property
    def render_scene(self):
        """The renderer's scene: ``render.scene[i]`` keys override primitive i (sweeps use this to
        give the controller a wrong radius); the ground truth follows the rendered scene."""
        over = (self.raw.get("render") or {}).get("scene")
        if not over:
            return self.scene
        if len(over) != len(self.scene):
            raise TaskError(f"render.scene: expected {len(self.scene)} entries (one per primitive), got {len(over)}")
        return [_normalise_primitive({**p, **(o or {})}, i) for i, (p, o) in enumerate(zip(self.scene, over))]

    def feature_names(self):
        return feature_names(self.scene)


def feature_names(scene):
    """Feature names of a scene as the log and summary.json name them."""
    names = []
    for i, prim in enumerate(scene):
        base = FEATURE_NAMES[prim["type"]]
        names.extend(base if len(scene) == 1 else [f"{i}:{n}" for n in base])
    return names


def feature_unit(name):
    """The SI unit of a feature's value in the files for machines (log.csv, ground_truth.csv,
    summary.json), as `primservo` names it in ``feature_units``: "rad" (θ), "normalised^2"
    (μ, n20, n11, n02), else "normalised" (image coordinates over the focal length)."""
    base = name.split(":")[-1]
    if base.startswith("theta"):
        return "rad"
    return "normalised^2" if base in ("mu", "n20", "n11", "n02") else "normalised"


def _normalise_primitive(p, i):
    key = f"scene[{i}]"
    if not isinstance(p, dict) or "type" not in p:
        raise TaskError(f"{key}.type: missing")
    t = p["type"]
    if t not in FEATURE_NAMES:
        raise TaskError(f"{key}.type: unknown primitive '{t}' (expected one of {', '.join(FEATURE_NAMES)})")
    for k in REQUIRED_KEYS[t]:
        if k not in p:
            raise TaskError(f"{key}.{k}: missing for a {t}")
    q = dict(p)
    for k in ("axis", "point", "center", "normal", "position", "direction"):
        if k in q:
            v = np.asarray(q[k], dtype=float)
            if v.shape != (3,):
                raise TaskError(f"{key}.{k}: expected 3 numbers, got {v.size}")
            q[k] = v
    if t == "line" and "point" in q and "direction" not in q:
        raise TaskError(f"{key}.direction: missing for a line with a point")
    for k in ("axis", "normal", "direction"):
        if k in q:
            q[k] = q[k] / np.linalg.norm(q[k])
    return q


def task_from_dict(raw, path=None, base_dir=None):
    """Task of a parsed task file; ``base_dir`` (default: the file's folder) resolves a relative
    camera ``xml``."""
    if not isinstance(raw, dict):
        raise TaskError(f"{path or 'task'}: not a YAML mapping")
    scene = raw.get("scene")
    if not scene:
        raise TaskError("scene: missing or empty")
    pose = raw.get("pose") or {}
    return Task(
        raw=raw,
        name=str(raw.get("name", Path(path).stem if path else "task")),
        camera=camera_from_dict(raw.get("camera"), base_dir=base_dir or (Path(path).parent if path else None)),
        scene=[_normalise_primitive(p, i) for i, p in enumerate(scene)],
        desired=pose_from_file(pose["desired"], "pose.desired") if "desired" in pose else None,
        initial=pose_from_file(pose["initial"], "pose.initial") if "initial" in pose else None,
        control=dict(raw.get("control") or {}),
        secondary=list(raw.get("secondary") or []),
        path=Path(path) if path else None,
    )


def load_task(path, base_dir=None):
    """Load and validate a task file; TaskError (one line) on a bad file. ``base_dir``: where a
    relative camera ``xml`` is (default: the file's folder; a run's task.yaml copy needs the
    original task's folder)."""
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except FileNotFoundError as exc:
        raise TaskError(f"{path}: no such task file") from exc
    except yaml.YAMLError as exc:
        raise TaskError(f"{path}: not valid YAML ({exc.__class__.__name__})") from exc
    return task_from_dict(raw, path, base_dir)


def _plain(obj):
    if isinstance(obj, np.ndarray):
        return [float(x) for x in obj]
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def write_task(raw, path):
    """Write a task dict as YAML (numpy values made plain)."""
    Path(path).write_text(yaml.safe_dump(_plain(copy.deepcopy(raw)), sort_keys=False, default_flow_style=None))
    return Path(path)


def set_key(raw, dotted, value):
    """Set ``a.b.c`` in a nested dict (creating the levels); ``scene.0.radius`` indexes lists."""
    parts = dotted.split(".")
    cur = raw
    for p in parts[:-1]:
        if isinstance(cur, list):
            cur = cur[int(p)]
        else:
            cur = cur.setdefault(p, {})
    if isinstance(cur, list):
        cur[int(parts[-1])] = value
    else:
        cur[parts[-1]] = value
    return raw
