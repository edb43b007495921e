"""Render-only props of a synthetic sequence: planar boards drawn by the harness's renderer
but not tracked (``render.props`` in a generate spec; primservo never reads them).

A board is a planar rectangle in the object frame, given either by its centre::

    {type: board, center: [x, y, z], normal: [..], axis: [..], size: [a, b], grey: 120,
     texture: {contrast: 25, scale: 0.004, seed: 2}}

(``axis`` is the in-plane direction of the side of length ``a``), or by one of its long
edges::

    {type: board, edge: {point: [..], direction: [..]}, across: [..], size: [length, width]}

(the edge is the segment point ± length/2 · direction; the board extends ``width`` from it
along ``across`` made orthogonal to the direction). Roles:

- ``edge_of: k``     the edge is the image line of scene primitive k (a ``line``): its pixels
                     count as primitive k's in the masks, its edge gives k's visible extent;
- ``distractor_for: k``  the edge is a second strong edge beside primitive k's line; its
                     (ρ, θ) is written to the ground truth as ``distractor:rho, distractor:theta``.

A texture adds smoothed Gaussian noise of standard deviation ``contrast`` grey levels, one
texel every ``scale`` metres of the board, tiled (periodic), sampled bilinearly.
"""
from __future__ import annotations

import cv2
import numpy as np

from .taskfile import TaskError

TEXTURE_TEXELS = 256


def _vec(p, key, name):
    try:
        v = np.asarray(p[name], dtype=float)
    except KeyError as exc:
        raise TaskError(f"{key}.{name}: missing for a board") from exc
    except (TypeError, ValueError) as exc:
        raise TaskError(f"{key}.{name}: expected 3 numbers") from exc
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise TaskError(f"{key}.{name}: expected 3 numbers")
    return v


def _unit(v, key):
    n = np.linalg.norm(v)
    if n < 1e-12:
        raise TaskError(f"{key}: zero vector")
    return v / n


def make_texture(contrast, seed, texels=TEXTURE_TEXELS):
    """Periodic texels x texels field of zero mean and standard deviation ``contrast``."""
    rng = np.random.default_rng(int(seed))
    t = rng.standard_normal((texels, texels)).astype(np.float32)
    t = cv2.GaussianBlur(np.tile(t, (3, 3)), (0, 0), 2.0)[texels:2 * texels, texels:2 * texels]
    t -= t.mean()
    return t * np.float32(contrast / max(float(t.std()), 1e-9))


def sample_texture(tex, a, b, scale):
    """Bilinear, periodic sample of ``tex`` at board coordinates (a, b) in metres."""
    n = tex.shape[0]
    shape = np.shape(a)
    ua = np.mod(np.ravel(a) / scale, n).astype(np.float32)
    ub = np.mod(np.ravel(b) / scale, n).astype(np.float32)
    cols = 1024  # cv2.remap takes maps below 32767 rows and columns: lay the samples out 2-D
    rows = -(-ua.size // cols)
    pad = rows * cols - ua.size
    ma, mb = np.pad(ua, (0, pad)).reshape(rows, cols), np.pad(ub, (0, pad)).reshape(rows, cols)
    out = cv2.remap(tex, ma, mb, cv2.INTER_LINEAR, borderMode=cv2.BORDER_WRAP)
    return out.ravel()[:ua.size].reshape(shape)


def board(p, key):
    """Normalised board: dict(type='board', C, n, e1, e2, h1, h2, grey, texture, edge, roles)."""
    if not isinstance(p, dict) or p.get("type") != "board":
        raise TaskError(f"{key}.type: expected 'board'")
    size = p.get("size")
    if not (isinstance(size, (list, tuple)) and len(size) == 2
            and all(isinstance(s, (int, float)) and s > 0 for s in size)):
        raise TaskError(f"{key}.size: expected two positive lengths [a, b] in metres")
    a, b = float(size[0]), float(size[1])
    edge = None
    if "edge" in p:
        e = p["edge"] or {}
        P = _vec(e, f"{key}.edge", "point")
        d = _unit(_vec(e, f"{key}.edge", "direction"), f"{key}.edge.direction")
        across = _vec(p, key, "across")
        e2 = _unit(across - (across @ d) * d, f"{key}.across (parallel to the edge)")
        C, e1 = P + 0.5 * b * e2, d
        edge = (P, d, a)
    else:
        C = _vec(p, key, "center")
        n = _unit(_vec(p, key, "normal"), f"{key}.normal")
        ax = _vec(p, key, "axis")
        e1 = _unit(ax - (ax @ n) * n, f"{key}.axis (normal to the board)")
        e2 = np.cross(n, e1)
    q = {"type": "board", "C": C, "e1": e1, "e2": e2, "n": np.cross(e1, e2), "h1": a / 2, "h2": b / 2,
         "grey": float(p.get("grey", 200.0)), "edge": edge, "texture": None,
         "edge_of": p.get("edge_of"), "distractor_for": p.get("distractor_for")}
    for role in ("edge_of", "distractor_for"):
        if q[role] is not None and edge is None:
            raise TaskError(f"{key}.{role}: only a board given by its edge can have this role")
    tx = p.get("texture")
    if tx:
        q["texture"] = (make_texture(float(tx.get("contrast", 20.0)), int(tx.get("seed", 1))),
                        float(tx.get("scale", 0.005)))
    unknown = set(p) - {"type", "size", "edge", "across", "center", "normal", "axis", "grey", "texture",
                        "edge_of", "distractor_for"}
    if unknown:
        raise TaskError(f"{key}.{sorted(unknown)[0]}: unknown key of a board")
    return q


def props_from_render(render_raw):
    """The boards of ``render.props`` (an empty list when there are none)."""
    props = (render_raw or {}).get("props") or []
    if not isinstance(props, list):
        raise TaskError("render.props: expected a list of boards")
    return [board(p, f"render.props[{i}]") for i, p in enumerate(props)]
