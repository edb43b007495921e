"""Reading a primservo output folder: ``log.csv`` and ``summary.json`` (ARCHITECTURE.md).

log.csv columns: ``iter, t, tracked, err_norm, s_0..s_{n-1}, sd_0..sd_{n-1},
v_x, v_y, v_z, w_x, w_y, w_z`` and, for simulate, ``gt_0..gt_{n-1}`` and
``cam_tx..cam_rz`` (camera pose in the object frame, θu in radians).
"""
from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

VEL = ["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]
CAM = ["cam_tx", "cam_ty", "cam_tz", "cam_rx", "cam_ry", "cam_rz"]


class LogError(ValueError):
    """A run folder that cannot be read (missing file, missing column)."""


@dataclass
class Log:
    columns: dict
    summary: dict = field(default_factory=dict)
    path: Path | None = None

    def __len__(self):
        return len(self.columns.get("iter", []))

    def has(self, name):
        return name in self.columns

    def col(self, name):
        if name not in self.columns:
            raise LogError(f"{self.path or 'log'}: no column '{name}' in log.csv")
        return self.columns[name]

    def block(self, prefix):
        """(rows, n) array of prefix_0..prefix_{n-1}, or None when absent."""
        keys = []
        while f"{prefix}_{len(keys)}" in self.columns:
            keys.append(f"{prefix}_{len(keys)}")
        return np.column_stack([self.columns[k] for k in keys]) if keys else None

    @property
    def s(self):
        return self.block("s")

    @property
    def sd(self):
        return self.block("sd")

    @property
    def gt(self):
        return self.block("gt")

    @property
    def v(self):
        return np.column_stack([self.col(k) for k in VEL])

    @property
    def cam(self):
        return np.column_stack([self.col(k) for k in CAM]) if all(k in self.columns for k in CAM) else None

    @property
    def iters(self):
        return self.col("iter").astype(int)

    @property
    def err_norm(self):
        if "err_norm" in self.columns:
            return self.columns["err_norm"]
        return np.linalg.norm(self.s - self.sd, axis=1)

    def feature_names(self):
        names = self.summary.get("feature_names")
        n = self.s.shape[1] if self.s is not None else 0
        return list(names) if names and len(names) == n else [f"s{i}" for i in range(n)]


def read_log_csv(path):
    path = Path(path)
    try:
        fh = open(path, newline="")
    except FileNotFoundError as exc:
        raise LogError(f"{path}: no such file") from exc
    with fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration as exc:
            raise LogError(f"{path}: empty log") from exc
        rows = [r for r in reader if r and len(r) == len(header)]  # a killed run may leave a partial row
    data = np.array([[_num(x) for x in r] for r in rows], dtype=float).reshape(len(rows), len(header))
    return {h: data[:, i] for i, h in enumerate(header)}


def _num(x):
    x = x.strip().lower()
    if x in ("true", "yes"):
        return 1.0
    if x in ("false", "no"):
        return 0.0
    try:
        return float(x)
    except ValueError:
        return np.nan


def read_run(run_dir):
    """Log of a primservo output folder (summary.json optional)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise LogError(f"{run_dir}: not a directory")
    cols = read_log_csv(run_dir / "log.csv")
    summary = {}
    sp = run_dir / "summary.json"
    if sp.exists():
        try:
            summary = json.loads(sp.read_text())
        except json.JSONDecodeError as exc:
            raise LogError(f"{sp}: not valid JSON ({exc.msg})") from exc
    return Log(cols, summary, run_dir)


def segments_from_summary(summary):
    """Secondary-task segments [(axis, velocity, from, to)] from the task copy in summary.json."""
    task = summary.get("task") if isinstance(summary, dict) else None
    sec = (task or {}).get("secondary") if isinstance(task, dict) else None
    return [(s.get("axis", "vx"), float(s["velocity"]), int(s["from"]), int(s["to"])) for s in sec or []]


def segments_from_task(task_raw):
    return [(s.get("axis", "vx"), float(s["velocity"]), int(s["from"]), int(s["to"]))
            for s in (task_raw or {}).get("secondary") or []]


def segments_from_velocity(log, jump=0.01, min_len=10):
    """Segments where a translational velocity holds a constant non-zero value between two jumps
    (|Δv| > ``jump`` m/s in one iteration): [(axis, velocity, from, to)]."""
    out = []
    it = log.iters
    for j, axis in enumerate(("vx", "vy", "vz")):
        v = log.v[:, j]
        jumps = np.nonzero(np.abs(np.diff(v)) > jump)[0] + 1
        bounds = [0, *jumps.tolist(), len(v)]
        for a, b in zip(bounds[:-1], bounds[1:]):
            if b - a < min_len:
                continue
            seg = v[a + (b - a) // 4: b]
            if abs(np.median(seg)) > jump and np.ptp(seg) < 0.2 * abs(np.median(seg)):
                out.append((axis, float(np.median(seg)), int(it[a]), int(it[b - 1]) + 1))
    return sorted(out, key=lambda s: s[2])


def segments(log, task_raw=None):
    """Secondary segments: primservo's summary.json (its ``secondary`` list is
    authoritative, even empty), else a task copy in it, else the task file, else from v."""
    summary = log.summary if isinstance(log.summary, dict) else {}
    if isinstance(summary.get("secondary"), list):
        return [(s.get("axis", "vx"), float(s["velocity"]), int(s["from"]), int(s["to"])) for s in summary["secondary"]]
    return segments_from_summary(summary) or segments_from_task(task_raw) or segments_from_velocity(log)
