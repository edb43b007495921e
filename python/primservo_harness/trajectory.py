"""Camera trajectories for synthetic sequences: explicit poses or chained smooth segments.

Spec (YAML ``trajectory:``), poses in task-file format ([tx, ty, tz, rx, ry, rz], θu degrees,
cMo)::

    start: [0.05, 0.0, 1.2, 0, 5, 0]        # default: the task's pose.initial
    segments:
      - {type: approach, frames: 100, to: [0, 0, 1, 0, 0, 0]}   # smooth SE(3) interpolation
      - {type: orbit, frames: 300, axis: [0, 1, 0], center: [0, 0, 0], angle: 60}
      - {type: shake, frames: 100, amplitude: [0.005, 0.005, 0.005, 1, 1, 1], frequency: 1.5, dt: 0.04}
      - {type: hold, frames: 20}
      - {type: handheld, focal: 800, legs: [[6, 12, 0], [4, 20, 135], [8, 7, -90]]}
    # or: poses: [[...], [...], ...]

``orbit`` turns the camera by ``angle`` degrees about an object-frame axis through ``center``,
so the object keeps its place in the image; ``shake`` adds sinusoidal camera-frame offsets
(each component its own phase) to the pose the segment starts from. ``handheld`` turns the
camera about its own centre, leg after leg ``[frames, speed, direction]``: the image centre
moves ``speed`` px per frame (focal ``focal`` px) in the image direction ``direction``
degrees (0 = +u, 90 = +v), so the image jumps at 5–25 px a frame and changes direction
abruptly between legs as a hand-held camera's does.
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


def image_shift_rotation(du, dv, focal):
    """Rotation (3x3, camera frame) of the camera about its centre that moves the image
    centre by (du, dv) px: a point on the optical axis goes to x = −tan α (about y),
    y = tan β (about x), hence α = −atan(du/f), β = atan(dv/f)."""
    return se3.exp_so3([np.arctan2(dv, focal), 0.0, 0.0]) @ se3.exp_so3([0.0, -np.arctan2(du, focal), 0.0])


def _handheld(cMo, seg):
    focal = float(seg.get("focal", 800.0))
    legs = seg.get("legs")
    if not legs or any(len(leg) != 3 for leg in legs):
        raise TaskError("trajectory.segments[].legs: expected a list of [frames, speed_px, direction_deg]")
    out = []
    for frames, speed, direction in legs:
        phi = np.radians(float(direction))
        step = np.eye(4)
        step[:3, :3] = image_shift_rotation(float(speed) * np.cos(phi), float(speed) * np.sin(phi), focal)
        for _ in range(int(frames)):
            # camera rotated by R in its own frame: new cMo = R^T cMo
            cMo = se3.inverse(step) @ cMo
            out.append(cMo)
    return out


SEGMENTS = {"handheld": _handheld, "approach": _approach, "orbit": _orbit, "shake": _shake,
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
        if "frames" not in seg and kind != "handheld":
            raise TaskError(f"trajectory.segments[{i}].frames: missing")
        poses.extend(SEGMENTS[kind](poses[-1], seg))
    return poses


def interpolate_pose(A, B, s):
    """cMo a fraction s ∈ [0, 1] of the way from A to B: the camera-frame motion D = B A⁻¹
    scaled (rotation along its geodesic, translation linearly), applied to A."""
    D = B @ se3.inverse(A)
    S = np.eye(4)
    S[:3, :3] = se3.exp_so3(s * se3.log_so3(D[:3, :3]))
    S[:3, 3] = s * D[:3, 3]
    return S @ A


def exposure_poses(poses, k, exposure, samples):
    """Poses of the camera while the shutter of frame k is open: ``samples`` instants over
    the last ``exposure`` frame intervals before frame k's pose, on the straight piece from
    pose k−1 to pose k. Inside one piece the motion is uniform, so the blurred edge's
    mid-grey crossing is the mid-exposure edge (:func:`mid_exposure_pose`); a window across
    a turn would have no such point. Frame 0 has no motion before it and is sharp."""
    if exposure <= 0 or samples <= 1 or k == 0:
        return [poses[k]]
    return [interpolate_pose(poses[k], poses[k - 1], s) for s in np.linspace(0.0, min(exposure, 1.0), samples)]


def mid_exposure_pose(poses, k, exposure):
    """The camera at the middle of frame k's exposure: its ground-truth pose."""
    if exposure <= 0 or k == 0:
        return poses[k]
    return interpolate_pose(poses[k], poses[k - 1], min(exposure, 1.0) / 2)
