"""Units of the plotted features: each feature belongs to one kind, each kind has one unit and
one axis.

| kind | features | plotted as | unit |
| --- | --- | --- | --- |
| ``rho`` | ρ of lines and cylinder limbs | ρ (normalised) × Z_d, the distance at the desired depth | cm |
| ``angle`` | θ | degrees | deg |
| ``position`` | x, y, xc, yc | × p_x (px = u − u0) | px |
| ``moment`` | μ, n20, n11, n02 | × p_x² | px² |

A scene whose features fall into more than two kinds is plotted normalised on one axis (and
says so): ρ, x, y in units of the focal length, θ in rad, moments unscaled.
"""
from __future__ import annotations

import numpy as np

from .oracle.features import align_line

KIND_ORDER = ("rho", "position", "angle", "moment")


def base_name(name):
    return name.split(":")[-1]


def feature_kind(name):
    b = base_name(name)
    if b.startswith("rho"):
        return "rho"
    if b.startswith("theta"):
        return "angle"
    if b in ("x", "y", "xc", "yc"):
        return "position"
    if b == "mu" or b in ("n20", "n11", "n02"):
        return "moment"
    return "other"


def kind_scale(kind, px, depth):
    """(scale, axis label) of a kind: the plotted value is scale × the log's value."""
    if kind == "rho":
        return 100.0 * depth, f"ρ × Z_d, Z_d = {depth:.2f} m (cm)"
    if kind == "angle":
        return 180.0 / np.pi, "θ (deg)"
    if kind == "position":
        return px, "image position (px)"
    if kind == "moment":
        return px * px, "moment × p_x² (px²)"
    return 1.0, "normalised"


def unit_of(kind):
    return {"rho": "cm", "angle": "deg", "position": "px", "moment": "px²"}.get(kind, "")


def kinds_of(names):
    """The kinds present, in a fixed order (ρ or positions on the left axis)."""
    present = {feature_kind(n) for n in names}
    return [k for k in KIND_ORDER + ("other",) if k in present]


def feature_errors(s, sd, names):
    """s − s_d per row, a line's (ρ, θ) first brought to the branch of its desired value
    (the tracked (ρ, θ) and (−ρ, θ ± π) are the same line)."""
    e = s - sd
    for i, n in enumerate(names):
        if base_name(n).startswith("rho") and i + 1 < len(names):
            for k in range(len(s)):
                r, t = align_line(s[k, i], s[k, i + 1], sd[k, i], sd[k, i + 1])
                e[k, i], e[k, i + 1] = r - sd[k, i], t - sd[k, i + 1]
    return e


def desired_depth(task_raw, summary=None):
    """Z_d: ``desired_depth`` of the task, else the distance of the desired pose, else 1 m."""
    raw = task_raw or {}
    if raw.get("desired_depth") is not None:
        return float(raw["desired_depth"])
    desired = (raw.get("pose") or {}).get("desired")
    if desired:
        return float(np.linalg.norm(np.asarray(desired, float)[:3]))
    return 1.0
