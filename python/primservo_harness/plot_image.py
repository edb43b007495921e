"""The image plane of a run in the run's camera (pixels, the image's own size): each line drawn
as the line itself at a few iterations (over the transient, and the last) (x cos θ + y sin θ = ρ, clipped to the image), the
desired line dashed; centres (sphere, ellipse) and points as their paths, tracked and ground truth,
with the contour (sphere: the circle of radius √μ; ellipse: from n20, n11, n02) at the same
iterations. Draws on ``ax`` and returns what it drew.
"""
from __future__ import annotations

import numpy as np

from .plot_units import base_name


def line_in_image(rho, theta, cam):
    """The two ends (u, v) of the line x cos θ + y sin θ = ρ (normalised) clipped to the image,
    or None when it misses the image. In pixels: a u + b v = c."""
    a, b = np.cos(theta) / cam.px, np.sin(theta) / cam.py
    c = rho + cam.u0 * a + cam.v0 * b
    W, H = float(cam.width), float(cam.height)
    pts = []
    if abs(b) > 1e-15:
        pts += [(u, (c - a * u) / b) for u in (0.0, W)]
    if abs(a) > 1e-15:
        pts += [((c - b * v) / a, v) for v in (0.0, H)]
    inside = [(u, v) for u, v in pts if -1e-9 <= u <= W + 1e-9 and -1e-9 <= v <= H + 1e-9]
    uniq = []
    for p in inside:
        if all(np.hypot(p[0] - q[0], p[1] - q[1]) > 1e-6 for q in uniq):
            uniq.append(p)
    if len(uniq) < 2:
        return None
    uniq.sort()
    return np.array([uniq[0], uniq[-1]])


def feature_groups(names):
    """[(kind, label, first column)] — kind: ``line``, ``sphere``, ``ellipse``, ``point``."""
    out = []
    for i, n in enumerate(names):
        b = base_name(n)
        pre = n[: -len(b)]
        nxt = base_name(names[i + 1]) if i + 1 < len(names) else ""
        if b.startswith("rho") and nxt.startswith("theta"):
            out.append(("line", f"{pre}line {b[3:]}".strip(), i))
        elif b == "xc":
            out.append(("sphere", f"{pre}sphere centre", i))
        elif b == "x" and i + 2 < len(names) and base_name(names[i + 2]) == "n20":
            out.append(("ellipse", f"{pre}ellipse centre", i))
        elif b == "x" and nxt == "y":
            out.append(("point", f"{pre}point", i))
    return out


def snapshot_rows(err_norm, count=5, settled=0.02):
    """Row indices of ``count`` iterations: spread over the transient (up to the first row where
    ‖s − s_d‖ < ``settled`` × its first value, else the whole run), and the last row."""
    n = len(err_norm)
    if n == 0:
        return []
    below = np.nonzero(np.asarray(err_norm) < settled * float(err_norm[0]))[0]
    end = int(below[0]) if len(below) else n - 1
    rows = {int(round(k)) for k in np.linspace(0, end, max(min(count - 1, end + 1), 1))}
    return sorted(rows | {n - 1})


def contour(kind, row, i, cam, samples=60):
    """(u, v) contour of a sphere (circle of radius √μ about the centre) or ellipse (n_ij = μ_ij / area)."""
    t = np.linspace(0, 2 * np.pi, samples)
    xc, yc = row[i], row[i + 1]
    if kind == "sphere":
        r = np.sqrt(max(row[i + 2], 0.0))
        x, y = xc + r * np.cos(t), yc + r * np.sin(t)
    else:
        S = np.array([[row[i + 2], row[i + 3]], [row[i + 3], row[i + 4]]])
        w, V = np.linalg.eigh(S)
        root = V @ np.diag(2.0 * np.sqrt(np.clip(w, 0, None))) @ V.T
        x, y = np.array([[xc], [yc]]) + root @ np.vstack([np.cos(t), np.sin(t)])
    return cam.to_pixels(x, y)


def plot_image_paths(ax, log, cam, snapshots=5):
    names = log.feature_names()
    s, sd, gt = log.s, log.sd, log.gt
    rows = snapshot_rows(log.err_norm, snapshots)
    shades = np.linspace(0.35, 1.0, len(rows)) if rows else []
    drawn = []
    for g, (kind, label, i) in enumerate(feature_groups(names)):
        colour = f"C{g}"
        if kind == "line":
            for k, (r, shade) in enumerate(zip(rows, shades)):
                ends = line_in_image(s[r, i], s[r, i + 1], cam)
                if ends is not None:
                    drawn += ax.plot(ends[:, 0], ends[:, 1], color=colour, alpha=float(shade), lw=1.2,
                                     label=f"{label} at it. {', '.join(str(int(log.iters[q])) for q in rows)}" if k == 0 else None)
            ends = line_in_image(sd[-1, i], sd[-1, i + 1], cam)
            if ends is not None:
                drawn += ax.plot(ends[:, 0], ends[:, 1], "--", color="k", lw=0.9, label=f"{label} desired")
            continue
        u, v = cam.to_pixels(s[:, i], s[:, i + 1])
        line, = ax.plot(u, v, lw=1.2, color=colour, label=f"{label} tracked")
        drawn.append(line)
        if gt is not None:
            ug, vg = cam.to_pixels(gt[:, i], gt[:, i + 1])
            drawn += ax.plot(ug, vg, ":", color=colour, lw=1.0, label=f"{label} ground truth")
        ud, vd = cam.to_pixels(sd[-1, i], sd[-1, i + 1])
        drawn.append(ax.scatter([ud], [vd], marker="+", color="k", s=40, label=f"{label} desired"))
        if kind in ("sphere", "ellipse"):
            for r, shade in zip(rows, shades):
                cu, cv = contour(kind, s[r], i, cam)
                drawn += ax.plot(cu, cv, color=colour, alpha=float(shade) * 0.6, lw=0.8)
    ax.set_xlim(0, cam.width)
    ax.set_ylim(cam.height, 0)
    ax.set_aspect("equal")
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.set_title(f"image plane ({cam.width}×{cam.height}, p_x = {cam.px:g})")
    ax.legend(fontsize=6, loc="best")
    return drawn
