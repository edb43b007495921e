"""Features and interaction matrices of task-file primitives seen from a pose.

Primitives are the normalised dicts of :mod:`primservo_harness.taskfile`
(object frame, numpy vectors); ``cMo`` is the 4x4 object-to-camera matrix.
"""
from __future__ import annotations

import numpy as np

from . import features as F
from .se3 import transform_direction, transform_point


def primitive_features(prim, cMo):
    """Exact features of one primitive (natural branch for lines; see align)."""
    t = prim["type"]
    if t == "cylinder":
        return F.cylinder_features(transform_point(cMo, prim["point"]),
                                   transform_direction(cMo, prim["axis"]), prim["radius"])
    if t == "sphere":
        return F.sphere_features(transform_point(cMo, prim["center"]), prim["radius"])
    if t == "point":
        return F.point_features(transform_point(cMo, prim["position"]))
    if t == "line":
        return F.line3d_features(transform_point(cMo, prim["point"]),
                                 transform_direction(cMo, prim["direction"]))
    if t == "square":
        return np.concatenate([F.line3d_features(*edge) for edge in _square_edges(prim, cMo)])
    raise ValueError(f"no geometry for a primitive of type '{t}'")


def primitive_interaction(prim, cMo, s=None):
    """Interaction matrix at cMo; ``s`` gives the (ρ, θ) branch of lines (defaults to natural)."""
    t = prim["type"]
    if t == "cylinder":
        return F.cylinder_interaction(transform_point(cMo, prim["point"]),
                                      transform_direction(cMo, prim["axis"]), prim["radius"], s)
    if t == "sphere":
        return F.sphere_interaction(transform_point(cMo, prim["center"]), prim["radius"])
    if t == "point":
        p = transform_point(cMo, prim["position"])
        return F.point_interaction(p[0] / p[2], p[1] / p[2], p[2])
    if t == "line":
        P, d = transform_point(cMo, prim["point"]), transform_direction(cMo, prim["direction"])
        rho, theta = (None, None) if s is None else s[:2]
        return F.line3d_interaction(P, d, rho, theta)
    if t == "square":
        rows = []
        for i, (P, d) in enumerate(_square_edges(prim, cMo)):
            rho, theta = (None, None) if s is None else s[2 * i:2 * i + 2]
            rows.append(F.line3d_interaction(P, d, rho, theta))
        return np.vstack(rows)
    raise ValueError(f"no geometry for a primitive of type '{t}'")


def _square_edges(prim, cMo):
    corners = transform_point(cMo, F.square_corners(prim["center"], prim["normal"], prim["side"]))
    return [(corners[i], corners[(i + 1) % 4] - corners[i]) for i in range(4)]


def is_line_like(prim):
    return prim["type"] in ("line", "cylinder", "square")


def scene_features(scene, cMo, reference=None):
    """Stacked features of a scene; with ``reference`` (a feature vector), line pairs are
    aligned to it ((ρ, θ) ~ (−ρ, θ + π))."""
    parts, k = [], 0
    for prim in scene:
        s = primitive_features(prim, cMo)
        if reference is not None and is_line_like(prim):
            s = F.align_lines(s, reference[k:k + len(s)])
        parts.append(s)
        k += len(s)
    return np.concatenate(parts)


def scene_interaction(scene, cMo, s=None):
    """Stacked interaction matrix; ``s`` (as from scene_features) selects line branches."""
    rows, k = [], 0
    for prim in scene:
        n = len(primitive_features(prim, cMo))
        rows.append(primitive_interaction(prim, cMo, None if s is None else s[k:k + n]))
        k += n
    return np.vstack(rows)
