"""Camera trajectories for synthetic sequences: explicit poses or chained smooth segments.

Spec (YAML ``trajectory:``), poses in task-file format ([tx, ty, tz, rx, ry, rz], θu degrees,
cMo)::

    start: [0.05, 0.0, 1.2, 0, 5, 0]        # default: the task's pose.initial
    segments:
      - {type: approach, frames: 100, to: [0, 0, 1, 0, 0, 0]}   # smooth SE(3) interpolation
      - {type: orbit, frames: 300, axis: [0, 1, 0], center: [0, 0, 0], angle: 60}
      - {type: shake, frames: 100, amplitude: [0.005, 0.005, 0.005, 1, 1, 1], frequency: 1.5, dt: 0.04}
      - {type: hold, frames: 20}
    # or: poses: [[...], [...], ...]

``orbit`` turns the camera by ``angle`` degrees about an object-frame axis through ``center``,
so the object keeps its place in the image; ``shake`` adds sinusoidal camera-frame offsets
(each component its own phase) to the pose the segment starts from.
"""
from __future__ import annotations

import numpy as np

from .oracle import se3
from .taskfile import TaskError, pose_from_file


def _smoothstep(n):
    s = np.linspace(0.0, 1.0, n + 1)[1:]
    return s * s * (3.0 - 2.0 * s)


def _approach(cMo, seg):
    if "to" not in seg:
        raise TaskError("trajectory.segments[].to: missing for an approach")
    target = pose_from_file(seg["to"], "trajectory.segments[].to")
    oMa, oMb = se3.inverse(cMo), se3.inverse(target)
    dR = se3.log_so3(oMa[:3, :3].T @ oMb[:3, :3])
    out = []
    for s in _smoothstep(int(seg["frames"])):
        oMc = np.eye(4)
        oMc[:3, :3] = oMa[:3, :3] @ se3.exp_so3(s * dR)
        oMc[:3, 3] = (1 - s) * oMa[:3, 3] + s * oMb[:3, 3]
        out.append(se3.inverse(oMc))
    return out


def _orbit(cMo, seg):
    axis = np.asarray(seg.get("axis", [0, 1, 0]), dtype=float)
    axis /= np.linalg.norm(axis)
    centre = np.asarray(seg.get("center", [0, 0, 0]), dtype=float)
    angle = np.radians(float(seg.get("angle", 90.0)))
    n = int(seg["frames"])
    out = []
    for s in np.linspace(0.0, 1.0, n + 1)[1:]:
        Rm = np.eye(4)
        Rm[:3, :3] = se3.exp_so3(axis * angle * s)
        Rm[:3, 3] = centre - Rm[:3, :3] @ centre
        out.append(se3.inverse(Rm @ se3.inverse(cMo)))
    return out


def _shake(cMo, seg):
    amp = np.asarray(seg.get("amplitude", [0.005, 0.005, 0.005, 1, 1, 1]), dtype=float)
    if amp.shape != (6,):
        raise TaskError("trajectory.segments[].amplitude: expected 6 numbers")
    amp = np.concatenate([amp[:3], np.radians(amp[3:])])
    f = float(seg.get("frequency", 1.0))
    dt = float(seg.get("dt", 0.04))
    phase = np.arange(6) * 1.1
    out = []
    for k in range(1, int(seg["frames"]) + 1):
        delta = amp * np.sin(2 * np.pi * f * k * dt + phase) * np.sin(np.pi * k / int(seg["frames"]))
        out.append(se3.pose_to_matrix(delta) @ cMo)
    return out


SEGMENTS = {"approach": _approach, "orbit": _orbit, "shake": _shake,
            "hold": lambda cMo, seg: [cMo.copy() for _ in range(int(seg["frames"]))]}


def build_trajectory(spec, start=None):
    """List of cMo (4x4) from a ``trajectory:`` spec; ``start`` (cMo) when the spec has none."""
    spec = spec or {}
    if "poses" in spec:
        return [pose_from_file(p, f"trajectory.poses[{i}]") for i, p in enumerate(spec["poses"])]
    if "start" in spec:
        start = pose_from_file(spec["start"], "trajectory.start")
    if start is None:
        raise TaskError("trajectory.start: missing (and the task has no pose.initial)")
    poses = [start]
    for i, seg in enumerate(spec.get("segments", [])):
        kind = seg.get("type")
        if kind not in SEGMENTS:
            raise TaskError(f"trajectory.segments[{i}].type: unknown '{kind}' (expected {', '.join(SEGMENTS)})")
        if "frames" not in seg:
            raise TaskError(f"trajectory.segments[{i}].frames: missing")
        poses.extend(SEGMENTS[kind](poses[-1], seg))
    return poses
