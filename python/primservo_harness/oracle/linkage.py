"""Ker L, rank and the virtual linkage it defines (paper eq. (8), (17), (23)).

A kernel vector is a camera velocity screw T = (V, ω) at the camera origin.
The linkage is classified from the geometry of Ker L: its pure translations,
its rotations, and whether those rotations share a centre (V = p × ω for one p)
or an axis parallel to a free translation.
"""
from __future__ import annotations

import numpy as np

from .se3 import skew


def rank_and_kernel(L, rtol=1e-8):
    """(rank, K) with K (6 x (6 − rank)) an orthonormal basis of Ker L (SVD)."""
    L = np.atleast_2d(np.asarray(L, dtype=float))
    _, sv, Vt = np.linalg.svd(L, full_matrices=True)
    tol = rtol * (sv[0] if sv.size else 1.0)
    rank = int(np.sum(sv > tol))
    return rank, Vt[rank:].T


def same_subspace(A, B, tol=1e-6):
    """True when the column spans of A and B (6 x k) are the same subspace."""
    A = np.atleast_2d(A)
    B = np.atleast_2d(B)
    if A.shape[1] != B.shape[1]:
        return False
    if A.shape[1] == 0:
        return True
    Qa, _ = np.linalg.qr(A)
    Qb, _ = np.linalg.qr(B)
    sv = np.linalg.svd(Qa.T @ Qb, compute_uv=False)
    return bool(np.all(sv > 1.0 - tol))


def _span(M, tol=1e-6):
    if M.size == 0:
        return np.zeros((M.shape[0], 0))
    U, sv, _ = np.linalg.svd(M, full_matrices=False)
    return U[:, sv > tol * max(1.0, sv[0] if sv.size else 1.0)]


def _decompose(K, tol=1e-6):
    """Split Ker into pure translations T (3 x t) and rotation generators R (6 x r)
    whose ω are independent, with their V made orthogonal to the translations."""
    if K.shape[1] == 0:
        return np.zeros((3, 0)), np.zeros((6, 0))
    Wk = K[3:, :]
    # translations: combinations with ω = 0
    _, sv, Vt = np.linalg.svd(Wk)
    null = Vt[np.sum(sv > tol):].T
    T = _span(K[:3, :] @ null, tol) if null.size else np.zeros((3, 0))
    rot_coeffs = Vt[:np.sum(sv > tol)].T
    R = K @ rot_coeffs
    if T.shape[1]:
        R[:3, :] -= T @ (T.T @ R[:3, :])
    return T, R


def _common_centre(R, tol=1e-6):
    """p such that V_i = p x ω_i for every rotation generator, or None."""
    if R.shape[1] == 0:
        return None
    A = np.vstack([-skew(R[3:, i]) for i in range(R.shape[1])])  # p x ω = −[ω]x p
    b = np.concatenate([R[:3, i] for i in range(R.shape[1])])
    p, *_ = np.linalg.lstsq(A, b, rcond=None)
    return p if np.linalg.norm(A @ p - b) < tol * max(1.0, np.linalg.norm(b)) else None


def _axis_aligned(Q):
    """Another orthonormal basis (columns) of span(Q) (3 x m) whose vectors are as near
    camera axes as can be: the axis with the largest part left in the span, in turn."""
    P = Q @ Q.T
    basis = []
    for _ in range(Q.shape[1]):
        best, best_norm = None, -1.0
        for axis in range(3):
            r = P[:, axis].copy()
            for b in basis:
                r -= np.dot(b, r) * b
            n = np.linalg.norm(r)
            if n > best_norm + 1e-9 and n > 1e-12:
                best, best_norm = r / n, n
        basis.append(best)
    return basis


def _dominant_negative(v):
    return v[int(np.argmax(np.abs(v)))] < 0


def _direction(d):
    """'x', 'y', 'z' for a camera axis, else '(dx, dy, dz)' — the phrasing of `primservo linkage`."""
    for i, name in enumerate("xyz"):
        if abs(d[i]) > 0.9999:
            return name
    return "({:.3f}, {:.3f}, {:.3f})".format(*d)


def _point(p):
    return "({:.3f}, {:.3f}, {:.3f}) m".format(*[0.0 if abs(x) < 5e-4 else x for x in p])


def free_motions(K, tol=1e-6):
    """Ker L as (translations: unit directions, rotations: unit twists (v, ω), common centre or
    None), translations and rotations' ω aligned to camera axes where the kernel allows."""
    T, R = _decompose(K, tol)
    translations = [-d if _dominant_negative(d) else d for d in _axis_aligned(T)] if T.shape[1] else []
    rotations = []
    if R.shape[1]:
        W = R[3:, :]
        Q = _span(W, tol)
        W_pinv = np.linalg.pinv(W)
        for w in _axis_aligned(Q):
            twist = R @ (W_pinv @ w)
            twist /= np.linalg.norm(twist)
            rotations.append(-twist if _dominant_negative(twist[3:]) else twist)
    centre = _common_centre(np.array(rotations).T, tol) if len(rotations) >= 2 else None
    return translations, rotations, centre


def describe(translations, rotations, centre, tol=1e-7):
    """The free motions in words, as `primservo linkage` says them: "translation along y",
    "rotation about y through (0.000, 0.000, 1.000) m", "screw about ... through ... m, pitch ... m/rad"."""
    words = [f"translation along {_direction(d)}" for d in translations]
    for twist in rotations:
        v, w = twist[:3], twist[3:]
        w2 = float(np.dot(w, w))
        pitch = float(np.dot(w, v)) / w2
        axis = w / np.sqrt(w2)
        screw = abs(pitch) > tol
        p = centre if (centre is not None and not screw) else np.cross(w, v) / w2
        if screw:
            words.append(f"screw about {_direction(axis)} through {_point(p)}, pitch {pitch:.4f} m/rad")
        else:
            words.append(f"rotation about {_direction(axis)} through {_point(p)}")
    return words


def classify(K, tol=1e-6):
    """(linkage name, list of free-motion descriptions) of a kernel basis K (6 x k)."""
    K = np.atleast_2d(np.asarray(K, dtype=float)).reshape(6, -1)
    k = K.shape[1]
    T, R = _decompose(K, tol)
    t, r = T.shape[1], R.shape[1]
    translations, rotations, _ = free_motions(K, tol)
    centre = _common_centre(R, tol)
    free = describe(translations, rotations, centre if r >= 2 else None)
    if k == 0:
        name = "rigid"
    elif k == 1:
        if t == 1:
            name = "prismatic"
        else:
            name = "revolute" if centre is not None else "helical"
    elif k == 2 and t == 1 and r == 1:
        w = R[3:, 0] / np.linalg.norm(R[3:, 0])
        parallel = abs(abs(np.dot(w, T[:, 0])) - 1.0) < tol
        # the usual name of the mechanism; the paper (§4.1) calls it prismatic/revolute
        name = "cylindrical" if parallel and centre is not None else "prismatic+revolute (skew)"
    elif k == 2 and t == 2:
        name = "planar translation"
    elif k == 2 and r == 2:
        name = "universal" if centre is not None else "two rotations"
    elif k == 3 and r == 3:
        name = "ball-and-socket" if centre is not None else "three rotations"
    elif k == 3 and t == 2 and r == 1:
        w = R[3:, 0] / np.linalg.norm(R[3:, 0])
        normal = np.cross(T[:, 0], T[:, 1])
        name = "planar" if abs(abs(np.dot(w, normal)) - 1.0) < tol else "two translations + rotation"
    elif k == 3 and t == 3:
        name = "translation"
    elif k == 4 and t == 1 and r == 3:
        name = "linear annular" if centre is not None else "translation + three rotations"
    elif k == 4 and t == 2 and r == 2:
        name = "linear rectilinear"
    elif k == 5:
        name = "point contact"
    elif k == 6:
        name = "free"
    else:
        name = f"{t} translations + {r} rotations"
    return name, free


def analyse(L, rtol=1e-8):
    """dict(rank, kernel (list of 6-vectors), linkage, free_motions) like `primservo linkage --json`."""
    rank, K = rank_and_kernel(L, rtol)
    name, free = classify(K)
    return {"rank": rank, "kernel": K.T.tolist(), "linkage": name, "free_motions": free}
