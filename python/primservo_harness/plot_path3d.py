"""The camera's path in the object frame (simulate's ``cam_tx..cam_tz``, metres) with equal axes,
the scene's cylinders and spheres drawn as surfaces (other primitives as markers), and the start,
end and desired camera positions in the legend. Draws on a 3D ``ax``; returns what it drew.
"""
from __future__ import annotations

import numpy as np

from .oracle import se3


def _frame(axis):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    t = np.array([1.0, 0, 0]) if abs(a[0]) < 0.9 else np.array([0, 1.0, 0])
    b1 = np.cross(a, t)
    b1 /= np.linalg.norm(b1)
    return a, b1, np.cross(a, b1)


def draw_cylinder(ax, prim, samples=24):
    a, b1, b2 = _frame(prim["axis"])
    h = float(prim.get("length", 0.8)) / 2
    r = float(prim["radius"])
    t, z = np.meshgrid(np.linspace(0, 2 * np.pi, samples), np.linspace(-h, h, 2))
    c = np.asarray(prim["point"], float)
    xyz = [c[k] + z * a[k] + r * (np.cos(t) * b1[k] + np.sin(t) * b2[k]) for k in range(3)]
    return ax.plot_surface(*xyz, color="gray", alpha=0.35, lw=0, label="cylinder")


def draw_sphere(ax, prim, samples=16):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, samples), np.linspace(0, np.pi, samples))
    c, r = np.asarray(prim["center"], float), float(prim["radius"])
    xyz = [c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v), c[2] + r * np.cos(v)]
    return ax.plot_surface(*xyz, color="gray", alpha=0.35, lw=0, label="sphere")


def set_equal(ax, points):
    """Equal scale on the three axes around the points' bounding box."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    return half


def plot_trajectory_3d(ax, log, scene=(), desired=None):
    """``desired``: cdMo (4×4) — its camera position oMcd is marked."""
    cam = log.cam
    drawn, pts = [], []
    drawn += ax.plot(cam[:, 0], cam[:, 1], cam[:, 2], lw=1.2, color="C0", label="camera path")
    drawn.append(ax.scatter(*cam[0, :3], color="g", s=25, label="start (it. 0)"))
    drawn.append(ax.scatter(*cam[-1, :3], color="r", s=25, label=f"end (it. {int(log.iters[-1])})"))
    pts.append(cam[:, :3])
    if desired is not None:
        p = se3.inverse(desired)[:3, 3]
        drawn.append(ax.scatter(*p, marker="x", color="k", s=30, label="desired"))
        pts.append(p[None])
    for prim in scene:
        t = prim["type"]
        if t == "cylinder":
            drawn.append(draw_cylinder(ax, prim))
            pts.append(np.asarray(prim["point"], float)[None])
        elif t == "sphere":
            drawn.append(draw_sphere(ax, prim))
            pts.append(np.asarray(prim["center"], float)[None])
        elif t in ("square", "point"):
            c = np.asarray(prim.get("center", prim.get("position")), float)
            drawn.append(ax.scatter(*c, color="gray", s=40, label=t))
            pts.append(c[None])
    set_equal(ax, np.vstack(pts))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("camera path (object frame, equal axes)")
    ax.legend(fontsize=6, loc="upper left")
    return drawn
