"""How much of a primitive's image contour lies inside the image, from the geometry alone.

The contour is what a moving-edge tracker samples: a line's edge segment (the long edge of
the board that carries it, ``edge_of``), a cylinder's two limbs over its length, a sphere's
ellipse. ``visible_fraction`` samples it evenly (in the object frame for segments, by angle
for the ellipse) and counts the samples in front of the camera and inside the image.
"""
from __future__ import annotations

import numpy as np

from .oracle import features as F
from .oracle import se3

SAMPLES = 200


def _inside(cam, pts_c):
    z = pts_c[:, 2]
    ok = z > 1e-6
    u, v = cam.to_pixels(pts_c[:, 0] / np.where(ok, z, 1), pts_c[:, 1] / np.where(ok, z, 1))
    return ok & (u >= 0) & (u <= cam.width - 1) & (v >= 0) & (v <= cam.height - 1)


def _segment(P, d, half):
    t = np.linspace(-half, half, SAMPLES)
    return P[None] + t[:, None] * d[None]


def limb_lines(P, d, radius):
    """The two limbs of a cylinder (camera frame) as 3D lines (point, direction): the
    generatrices along which the interpretation planes of eq. (6) touch it."""
    s = F.cylinder_features(P, d, radius)
    out = []
    for rho, theta in ((s[0], s[1]), (s[2], s[3])):
        n = np.array([np.cos(theta), np.sin(theta), -rho])
        n /= np.linalg.norm(n)
        out.append((P - (n @ P) * n, d))
    return out


def sphere_contour(cMo, prim, cam, samples=SAMPLES):
    """(u, v) pixel samples of a sphere's image ellipse."""
    (xc, yc), mu = F.sphere_moments(se3.transform_point(cMo, prim["center"]), prim["radius"])
    w, V = np.linalg.eigh(np.array([[mu[0], mu[1]], [mu[1], mu[2]]]))
    root = V @ np.diag(np.sqrt(w)) @ V.T
    a = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    xy = np.array([xc, yc])[:, None] + root @ np.vstack([np.cos(a), np.sin(a)])
    return cam.to_pixels(xy[0], xy[1])


def line_edge(k, props):
    """(point, direction, length) of the board edge that carries scene line k, or None."""
    for b in props:
        if b.get("edge_of") == k and b.get("edge") is not None:
            return b["edge"]
    return None


def visible_fraction(k, prim, cMo, cam, props=()):
    """Fraction in [0, 1] of primitive k's contour inside the image (nan: no finite contour)."""
    t = prim["type"]
    if t == "cylinder":
        P, d = se3.transform_point(cMo, prim["point"]), se3.transform_direction(cMo, prim["axis"])
        half = float(prim.get("length", 0.8)) / 2
        pts = np.vstack([_segment(p, dd, half) for p, dd in limb_lines(P, d, prim["radius"])])
        return float(_inside(cam, pts).mean())
    if t == "sphere":
        u, v = sphere_contour(cMo, prim, cam)
        return float(((u >= 0) & (u <= cam.width - 1) & (v >= 0) & (v <= cam.height - 1)).mean())
    if t == "line":
        edge = line_edge(k, props)
        if edge is None:
            return float("nan")
        P, d, length = edge
        pts = _segment(se3.transform_point(cMo, P), se3.transform_direction(cMo, d), length / 2)
        return float(_inside(cam, pts).mean())
    return float("nan")
