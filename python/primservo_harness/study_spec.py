"""Study specs: seeded draws of task files for Monte-Carlo studies (issue 12).

A spec (YAML)::

    task: ../../../data/tasks/cylinder.yaml   # relative to the spec
    runs: 1000                 # draws (with a grid: draws per grid cell)
    seed: 12                   # draw i uses its own generator seeded (seed, i): --runs N keeps the first N
    iterations: 250            # optional control.iterations of every run
    runner: python             # the in-process API (`import primservo`, the default), or executable
    mode: rendered             # or geometric (features from the geometry, no rendering, no tracking)
    timeout: 600               # s per run
    set: {secondary: []}       # fixed overrides, any dotted task key
    start:                     # camera start pose relative to the desired one
      lateral: {uniform: [0, 0.1]}       # m, perpendicular to the optical axis, direction uniform in [0, 360)
      depth_factor: {uniform: [0.8, 1.4]}  # distance to the object × this
      pan: {normal: [0, 8]}              # deg, rotations about the camera's own centre: y,
      tilt: {normal: [0, 8]}             #   x,
      roll: {uniform: [-20, 20]}         #   and the optical axis
    visibility: {margin_px: 10, max_redraws: 200}   # redraw until the object is fully in view at iteration 0
    calibration:
      focal: {normal: [0, 0.03]}         # the true (rendered) px, py = (1 + e) × the controller's
      principal_point: {normal: [0, 5]}  # px: the true u0, v0 = the controller's + (du, dv), drawn apart
      radius: {normal: [0, 0.05]}        # the controller's radius = (1 + e) × the true one
      depth: {loguniform: [0.7, 1.4]}    # desired_depth (depth in L at s_d) = this × the true depth
    parameters:                # any dotted task key
      render.noise_sigma: {uniform: [0, 4]}
      control.lambda: {choice: [0.5, 1.0]}
    grid:                      # optional: every combination, `runs` draws in each cell
      render.noise_sigma: [0, 2, 5]
      control.target_motion: [null, {alpha: 0.5, beta: 0.1, gamma: 0}]   # null: the key removed
    report: {map: [start.depth_factor, start.pan]}   # the failure map's two axes

Distributions: a number (fixed), ``{uniform: [a, b]}``, ``{loguniform: [a, b]}`` (a, b > 0),
``{normal: [mean, sd]}``, ``{choice: [v1, v2, ...]}``. Every run also gets its own
``render.seed`` (drawn first), so no two runs share their image noise.
"""
from __future__ import annotations

import copy
import hashlib
import itertools
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from . import taskfile as tf
from .oracle import se3
from .study_visibility import fully_in_view, primitive_anchor

TOP_KEYS = {"task", "runs", "seed", "iterations", "runner", "mode", "timeout", "set", "start", "visibility",
            "calibration", "parameters", "grid", "report", "out"}
START_KEYS = ("lateral", "depth_factor", "pan", "tilt", "roll")
CALIBRATION_KEYS = ("focal", "principal_point", "radius", "depth")
DISTRIBUTIONS = ("uniform", "loguniform", "normal", "choice")


class SpecError(tf.TaskError):
    """A study spec that cannot be used; the message names the file and key."""


@dataclass
class Draw:
    """One run of a study: its index, the sampled values (flat names) and its task dict."""
    index: int
    values: dict
    task: dict
    redraws: int = 0


@dataclass
class StudySpec:
    path: Path
    raw: dict
    base: tf.Task
    runs: int
    seed: int
    runner: str = "python"
    mode: str = "rendered"
    timeout: float = 600.0
    grid_cells: list = field(default_factory=lambda: [{}])

    @property
    def total(self):
        return self.runs * len(self.grid_cells)

    def fingerprint(self):
        """Changes when anything that decides the draws changes (resuming another spec is refused)."""
        text = json.dumps({k: v for k, v in self.raw.items() if k not in ("runs", "report", "out", "timeout")},
                          sort_keys=True, default=str)
        return hashlib.sha1((text + json.dumps(self.base.raw, sort_keys=True, default=str)).encode()).hexdigest()[:12]

    def draw(self, index):
        return draw_run(self, index)

    def draws(self, limit=None):
        n = self.total if limit is None else min(int(limit), self.total)
        return [self.draw(i) for i in range(n)]


def _fail(path, key, message):
    raise SpecError(f"{path}: {key}: {message}")


def _check_distribution(path, key, d):
    if isinstance(d, (int, float)) and not isinstance(d, bool):
        return
    if not isinstance(d, dict) or len(d) != 1 or next(iter(d)) not in DISTRIBUTIONS:
        _fail(path, key, f"expected a number or one of {{{', '.join(DISTRIBUTIONS)}: ...}}, got {d!r}")
    kind, args = next(iter(d.items()))
    if not isinstance(args, list) or (kind != "choice" and len(args) != 2) or (kind == "choice" and not args):
        _fail(path, key, f"{kind}: expected {'a non-empty list' if kind == 'choice' else '[a, b]'}, got {args!r}")
    if kind != "choice":
        try:
            a, b = float(args[0]), float(args[1])
        except (TypeError, ValueError):
            _fail(path, key, f"{kind}: expected two numbers, got {args!r}")
        if kind == "loguniform" and (a <= 0 or b <= 0):
            _fail(path, key, f"loguniform: bounds must be > 0, got {args!r}")
        if kind == "normal" and b < 0:
            _fail(path, key, f"normal: standard deviation must be >= 0, got {b}")
        if kind in ("uniform", "loguniform") and b < a:
            _fail(path, key, f"{kind}: expected a <= b, got {args!r}")


def sample(rng, d):
    """One value of a distribution (see the module doc)."""
    if not isinstance(d, dict):
        return d
    kind, args = next(iter(d.items()))
    if kind == "uniform":
        return float(rng.uniform(float(args[0]), float(args[1])))
    if kind == "loguniform":
        return float(np.exp(rng.uniform(np.log(float(args[0])), np.log(float(args[1])))))
    if kind == "normal":
        return float(rng.normal(float(args[0]), float(args[1])))
    return args[int(rng.integers(len(args)))]


def load_spec(path):
    """Loads and checks a study spec; SpecError naming the key on a bad one."""
    path = Path(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except FileNotFoundError as exc:
        raise SpecError(f"{path}: no such study spec") from exc
    except yaml.YAMLError as exc:
        raise SpecError(f"{path}: not valid YAML ({exc.__class__.__name__})") from exc
    if not isinstance(raw, dict):
        raise SpecError(f"{path}: not a YAML mapping")
    unknown = sorted(set(raw) - TOP_KEYS)
    if unknown:
        _fail(path, unknown[0], f"unknown key (expected one of {', '.join(sorted(TOP_KEYS))})")
    if "task" not in raw:
        _fail(path, "task", "missing")
    tpath = Path(raw["task"])
    base = tf.load_task(tpath if tpath.is_absolute() else path.parent / tpath)
    try:
        runs = int(raw.get("runs", 1))
        seed = int(raw.get("seed", 1))
    except (TypeError, ValueError):
        _fail(path, "runs" if not isinstance(raw.get("runs", 1), int) else "seed", "expected a whole number")
    if runs < 1:
        _fail(path, "runs", f"expected >= 1, got {runs}")
    if "iterations" in raw and (isinstance(raw["iterations"], bool) or not isinstance(raw["iterations"], int)
                                or raw["iterations"] < 1):
        _fail(path, "iterations", f"expected a whole number >= 1, got {raw['iterations']!r}")
    runner = raw.get("runner", "python")
    if runner not in ("executable", "python"):
        _fail(path, "runner", f"expected executable or python, got {runner!r}")
    mode = raw.get("mode", "rendered")
    if mode not in ("rendered", "geometric"):
        _fail(path, "mode", f"expected rendered or geometric, got {mode!r}")
    for section, allowed in (("start", START_KEYS), ("calibration", CALIBRATION_KEYS), ("parameters", None)):
        block = raw.get(section) or {}
        if not isinstance(block, dict):
            _fail(path, section, "expected a mapping")
        for k, d in block.items():
            if allowed is not None and k not in allowed:
                _fail(path, f"{section}.{k}", f"unknown (expected one of {', '.join(allowed)})")
            _check_distribution(path, f"{section}.{k}", d)
    if "depth" in (raw.get("calibration") or {}) and base.desired is None:
        _fail(path, "calibration.depth", "needs pose.desired in the task")
    if raw.get("start") and (base.desired is None):
        _fail(path, "start", "needs pose.desired in the task (the start pose is relative to it)")
    vis = raw.get("visibility")
    if vis is not None and (not isinstance(vis, dict) or set(vis) - {"margin_px", "max_redraws"}):
        _fail(path, "visibility", "expected {margin_px: N, max_redraws: N}")
    grid = raw.get("grid") or {}
    if not isinstance(grid, dict) or any(not isinstance(v, list) or not v for v in grid.values()):
        _fail(path, "grid", "expected a mapping of keys to non-empty lists")
    cells = [dict(zip(grid, combo)) for combo in itertools.product(*grid.values())] if grid else [{}]
    for cell in cells:  # grid keys are dotted task keys, or start./calibration. helpers
        for k in cell:
            head = k.split(".")[0]
            if head in ("start", "calibration") and k.split(".", 1)[-1] not in START_KEYS + CALIBRATION_KEYS:
                _fail(path, f"grid.{k}", "unknown helper")
    try:
        timeout = float(raw.get("timeout", 600))
    except (TypeError, ValueError):
        _fail(path, "timeout", "expected a number of seconds")
    spec = StudySpec(path=path, raw=raw, base=base, runs=runs, seed=seed, runner=runner, mode=mode,
                     timeout=timeout, grid_cells=cells)
    spec.draw(0)  # a spec whose first draw cannot be made fails now, naming the key
    return spec


# --- one draw ----------------------------------------------------------------------------------
def _rotation(pan, tilt, roll):
    """Rotation about the camera's own centre: roll (z) ∘ pan (y) ∘ tilt (x), degrees."""
    def about(axis, deg):
        u = np.zeros(3)
        u["xyz".index(axis)] = np.radians(deg)
        return se3.exp_so3(u)
    return about("z", roll) @ about("y", pan) @ about("x", tilt)


def start_pose(cdMo, anchor_o, lateral=0.0, direction_deg=0.0, depth_factor=1.0, pan=0.0, tilt=0.0, roll=0.0):
    """cMo at iteration 0 from the desired pose: the camera's centre moved along the line to the
    object's anchor point (distance × depth_factor) and sideways by `lateral` (m) in the desired
    image plane towards `direction_deg`, then turned about its own centre."""
    p = se3.transform_point(cdMo, anchor_o)                 # the anchor in the desired camera frame
    c = (1.0 - depth_factor) * p                            # camera centre in the desired camera frame
    a = np.radians(direction_deg)
    c = c + lateral * np.array([np.cos(a), np.sin(a), 0.0])
    cdMc = np.eye(4)
    cdMc[:3, :3] = _rotation(pan, tilt, roll)
    cdMc[:3, 3] = c
    return se3.inverse(cdMc) @ cdMo


def _desired_depth(task, cdMo):
    """The true depth of the first primitive at the desired pose: distance to a cylinder's axis,
    to a sphere's centre, to a square's centre along the optical axis."""
    prim = task.scene[0]
    p = se3.transform_point(cdMo, primitive_anchor(prim))
    if prim["type"] == "cylinder":
        d = se3.transform_direction(cdMo, prim["axis"])
        return float(np.linalg.norm(p - np.dot(p, d) * d))
    if prim["type"] == "sphere":
        return float(np.linalg.norm(p))
    return float(p[2])


def apply_calibration(raw, base, values):
    """Writes the calibration errors of `values` (flat names calibration.*) into the task dict."""
    cam = base.camera
    render = raw.setdefault("render", {}) or {}
    raw["render"] = render
    focal = values.get("calibration.focal")
    du, dv = values.get("calibration.principal_point.u"), values.get("calibration.principal_point.v")
    if focal is not None or du is not None:
        over = dict(render.get("camera") or {})
        if focal is not None:
            over.update(px=cam.px * (1 + focal), py=cam.py * (1 + focal))
        if du is not None:
            over.update(u0=cam.u0 + du, v0=cam.v0 + dv)
        render["camera"] = over
    radius = values.get("calibration.radius")
    if radius is not None:
        truth = []
        for p in raw["scene"]:
            if "radius" in p:
                truth.append({"radius": float(p["radius"])})
                p["radius"] = float(p["radius"]) * (1 + radius)
            else:
                truth.append({})
        render["scene"] = truth
    depth = values.get("calibration.depth")
    if depth is not None:
        raw["desired_depth"] = depth * _desired_depth(base, base.desired)


def _draw_values(spec, rng, cell):
    """The sampled values of one attempt (flat names), grid cell values taking precedence."""
    raw = spec.raw
    values = {}
    for section in ("start", "calibration", "parameters"):
        for k, d in (raw.get(section) or {}).items():
            name = k if section == "parameters" else f"{section}.{k}"
            v = cell[name] if name in cell else sample(rng, d)
            if name == "calibration.principal_point":
                values["calibration.principal_point.u"] = v
                values["calibration.principal_point.v"] = cell.get(name, sample(rng, d))
                continue
            values[name] = v
    for name, v in cell.items():
        values.setdefault(name, v)
    if any(k.startswith("start.") for k in values) and "start.lateral" in values:
        values["start.direction_deg"] = float(rng.uniform(0.0, 360.0))
    return values


def build_task(spec, values, render_seed):
    """The task dict of one run from the sampled values."""
    base = spec.base
    raw = copy.deepcopy(base.raw)
    for k, v in (spec.raw.get("set") or {}).items():
        tf.set_key(raw, k, copy.deepcopy(v))
    if "iterations" in spec.raw:
        raw.setdefault("control", {})["iterations"] = int(spec.raw["iterations"])
    start = {k.split(".", 1)[1]: v for k, v in values.items() if k.startswith("start.")}
    if start:
        cMo = start_pose(base.desired, primitive_anchor(base.scene[0]), **start)
        raw.setdefault("pose", {})["initial"] = tf.pose_to_file(cMo)
    apply_calibration(raw, base, values)
    for k, v in values.items():
        if not k.startswith(("start.", "calibration.")):
            try:
                if v is None:  # null: the key removed (e.g. a grid with and without control.target_motion)
                    parent = raw
                    for part in k.split(".")[:-1]:
                        parent = parent.get(part, {}) if isinstance(parent, dict) else {}
                    if isinstance(parent, dict):
                        parent.pop(k.split(".")[-1], None)
                    continue
                tf.set_key(raw, k, copy.deepcopy(v))
            except (KeyError, IndexError, ValueError, TypeError) as exc:
                raise SpecError(f"{spec.path}: parameters.{k}: cannot set it in the task ({exc})") from exc
    raw.setdefault("render", {})["seed"] = int(render_seed)
    return raw


def draw_run(spec, index):
    """Draw `index` of the study: sampled values and task dict, redrawn while the object is not
    fully in view at iteration 0 (the count is kept)."""
    if not 0 <= index < spec.total:
        raise IndexError(index)
    cell = spec.grid_cells[index // spec.runs]
    rng = np.random.default_rng([spec.seed, index])
    render_seed = int(rng.integers(1, 2**31 - 1))
    vis = spec.raw.get("visibility")
    margin = float((vis or {}).get("margin_px", 10))
    limit = int((vis or {}).get("max_redraws", 200))
    redraws = 0
    while True:
        values = _draw_values(spec, rng, cell)
        raw = build_task(spec, values, render_seed)
        if vis is None:
            break
        task = tf.task_from_dict(copy.deepcopy(raw))
        if fully_in_view(task.render_scene, task.initial, task.render_camera, margin):
            break
        redraws += 1
        if redraws > limit:
            raise SpecError(f"{spec.path}: visibility: draw {index} still not in view after {limit} redraws "
                            "(narrow the start distributions or raise max_redraws)")
    values = {"render.seed": render_seed, **values}
    return Draw(index=index, values=values, task=raw, redraws=redraws)
