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


def classify(K, tol=1e-6):
    """(linkage name, list of free-motion descriptions) of a kernel basis K (6 x k)."""
    K = np.atleast_2d(np.asarray(K, dtype=float)).reshape(6, -1)
    k = K.shape[1]
    T, R = _decompose(K, tol)
    t, r = T.shape[1], R.shape[1]
    free = [f"translation along ({_fmt(T[:, i])})" for i in range(t)]
    centre = _common_centre(R, tol)
    for i in range(r):
        w = R[3:, i] / np.linalg.norm(R[3:, i])
        v = R[:3, i] / np.linalg.norm(R[3:, i])
        pitch = float(np.dot(v, w))
        if abs(pitch) > tol:
            free.append(f"screw about ({_fmt(w)}) with pitch {pitch:.4g} m/rad")
        else:
            p = np.cross(w, v)  # the axis point nearest the camera: v = p x w
            free.append(f"rotation about ({_fmt(w)}) through ({_fmt(p)})")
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
        name = "prismatic/revolute" if parallel and centre is not None else "prismatic+revolute (skew)"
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
        name = "ponctual"
    elif k == 6:
        name = "free"
    else:
        name = f"{t} translations + {r} rotations"
    return name, free


def _fmt(v):
    return ", ".join(f"{x:+.3f}" for x in v)


def analyse(L, rtol=1e-8):
    """dict(rank, kernel (list of 6-vectors), linkage, free_motions) like `primservo linkage --json`."""
    rank, K = rank_and_kernel(L, rtol)
    name, free = classify(K)
    return {"rank": rank, "kernel": K.T.tolist(), "linkage": name, "free_motions": free}
