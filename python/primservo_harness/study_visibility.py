"""Is the object fully in view at a pose? (the study specs' visibility condition)

Sphere: its contour (the circle where the viewing cone touches it) inside the image less a margin.
Cylinder: both limbs in front of the camera and crossing the image (less the margin) over at least
half its smaller side. Square: its four corners inside. Points and lines: their points inside.
"""
from __future__ import annotations

import numpy as np

from .oracle import features as F
from .oracle import se3


def primitive_anchor(prim):
    """The point a start pose's depth factor is measured to: axis point, centre or position."""
    for k in ("point", "center", "position"):
        if k in prim:
            return np.asarray(prim[k], float)
    return np.zeros(3)


def _inside(cam, x, y, margin):
    u, v = cam.to_pixels(x, y)
    return bool(np.all((u >= margin) & (u <= cam.width - 1 - margin) & (v >= margin) & (v <= cam.height - 1 - margin)))


def _sphere_in_view(prim, cMo, cam, margin):
    c = se3.transform_point(cMo, prim["center"])
    r = float(prim["radius"])
    d = np.linalg.norm(c)
    if c[2] <= r or d <= r:
        return False
    axis = c / d
    centre = axis * (d * d - r * r) / d           # centre of the contour circle
    rho = r * np.sqrt(d * d - r * r) / d          # its radius
    e1 = np.cross(axis, [1.0, 0, 0] if abs(axis[0]) < 0.9 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    a = np.linspace(0, 2 * np.pi, 72, endpoint=False)
    pts = centre[None, :] + rho * (np.cos(a)[:, None] * e1 + np.sin(a)[:, None] * e2)
    if np.any(pts[:, 2] <= 1e-6):
        return False
    return _inside(cam, pts[:, 0] / pts[:, 2], pts[:, 1] / pts[:, 2], margin)


def _line_length_in_box(rho, theta, cam, margin):
    """Length (px) of the image line x cos θ + y sin θ = ρ (normalised) inside the image less the margin."""
    c, s = np.cos(theta), np.sin(theta)
    # in pixels: (u − u0)/px cos θ + (v − v0)/py sin θ = ρ
    a, b = c / cam.px, s / cam.py
    k = rho + cam.u0 / cam.px * c + cam.v0 / cam.py * s
    lo_u, hi_u, lo_v, hi_v = margin, cam.width - 1 - margin, margin, cam.height - 1 - margin
    pts = []
    for u in (lo_u, hi_u):
        if abs(b) > 1e-12:
            v = (k - a * u) / b
            if lo_v <= v <= hi_v:
                pts.append((u, v))
    for v in (lo_v, hi_v):
        if abs(a) > 1e-12:
            u = (k - b * v) / a
            if lo_u <= u <= hi_u:
                pts.append((u, v))
    if len(pts) < 2:
        return 0.0
    pts = np.asarray(pts)
    return float(max(np.linalg.norm(p - q) for p in pts for q in pts))


def _cylinder_in_view(prim, cMo, cam, margin):
    p = se3.transform_point(cMo, prim["point"])
    d = se3.transform_direction(cMo, prim["axis"])
    p0 = p - np.dot(p, d) * d
    if np.linalg.norm(p0) <= float(prim["radius"]) * 1.5 or p0[2] <= 0:
        return False
    try:
        s = F.cylinder_features(p, d, float(prim["radius"]))
    except (ValueError, FloatingPointError, ZeroDivisionError):
        return False
    s = np.asarray(s, float)
    if not np.all(np.isfinite(s)):
        return False
    need = 0.5 * min(cam.width, cam.height)
    return all(_line_length_in_box(s[2 * k], s[2 * k + 1], cam, margin) >= need for k in range(2))


def _points_in_view(points_o, cMo, cam, margin):
    pts = np.array([se3.transform_point(cMo, q) for q in points_o])
    if np.any(pts[:, 2] <= 1e-6):
        return False
    return _inside(cam, pts[:, 0] / pts[:, 2], pts[:, 1] / pts[:, 2], margin)


def fully_in_view(scene, cMo, cam, margin_px=10.0):
    """Every primitive of the (true) scene fully in the image of `cam` at cMo."""
    for prim in scene:
        t = prim["type"]
        if t == "sphere":
            ok = _sphere_in_view(prim, cMo, cam, margin_px)
        elif t == "cylinder":
            ok = _cylinder_in_view(prim, cMo, cam, margin_px)
        elif t == "square":
            ok = _points_in_view(F.square_corners(prim["center"], prim["normal"], prim["side"]), cMo, cam, margin_px)
        elif t == "point":
            ok = _points_in_view([prim["position"]], cMo, cam, margin_px)
        else:
            ok = True
        if not ok:
            return False
    return True
