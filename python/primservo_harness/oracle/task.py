"""Task function and control law, paper eq. (9)-(13), and the trajectory-tracking
secondary cost, eq. (19)-(21).

Dimensions: k features, L (k x 6) the interaction matrix at s_d, W (m x 6) with
Ker W = Ker L (default W = L), velocities (6,) camera frame.
"""
from __future__ import annotations

import numpy as np

AXES = ("vx", "vy", "vz", "wx", "wy", "wz")


def axis_index(axis):
    """Index 0..5 of 'vx'..'wz' (or an int)."""
    if isinstance(axis, (int, np.integer)):
        return int(axis)
    try:
        return AXES.index(axis)
    except ValueError as exc:
        raise ValueError(f"axis: expected one of {', '.join(AXES)}, got {axis!r}") from exc


def projector(W):
    """I − W⁺W: the projection onto Ker W (6x6)."""
    return np.eye(6) - np.linalg.pinv(W) @ W


def task_function(L_sd, s, s_d, W=None, g_s=None):
    """e = W⁺ e1 + (I − W⁺W) g_s with e1 = W L⁺ (s − s_d)  (eq. (9), (11)). Returns (e, e1)."""
    L_sd = np.asarray(L_sd, dtype=float)
    W = L_sd if W is None else np.asarray(W, dtype=float)
    e1 = W @ np.linalg.pinv(L_sd) @ (np.asarray(s, dtype=float) - np.asarray(s_d, dtype=float))
    e = np.linalg.pinv(W) @ e1
    if g_s is not None:
        e = e + projector(W) @ np.asarray(g_s, dtype=float)
    return e, e1


def tracking_weight(W, axis):
    """β of eq. (19) so that the free motion has the commanded speed at e = 0:
    β = 1/[(I − W⁺W)]_aa (paper: β_x = β/α_d² for the cylinder)."""
    a = axis_index(axis)
    Paa = projector(W)[a, a]
    if Paa < 1e-9:
        raise ValueError(f"axis {AXES[a]} is constrained by the vision task (no free motion along it)")
    return 1.0 / Paa


def tracking_gradient(beta, axis, tracking_error, speed):
    """g_s and ∂g_s/∂t of eq. (20): g_s = β (x(t) − x0 − V t) e_a, ∂g_s/∂t = −β V e_a."""
    a = axis_index(axis)
    g = np.zeros(6)
    dg = np.zeros(6)
    g[a] = beta * tracking_error
    dg[a] = -beta * speed
    return g, dg


def control_velocity(L_sd, s, s_d, lam, W=None, secondary=None, de1_dt=None):
    """T_c = −λ e − ∂ê/∂t  (eq. (12), (13)).

    ``secondary``: None, or dict(axis=..., speed=V, tracking_error=x − x0 − V t (default 0),
    beta=... (default :func:`tracking_weight`)). ``de1_dt``: estimated target-motion term.
    """
    L_sd = np.asarray(L_sd, dtype=float)
    W = L_sd if W is None else np.asarray(W, dtype=float)
    Wp = np.linalg.pinv(W)
    P = np.eye(6) - Wp @ W
    g_s = np.zeros(6)
    de_dt = np.zeros(6)
    if secondary is not None:
        beta = secondary.get("beta") or tracking_weight(W, secondary["axis"])
        g_s, dg = tracking_gradient(beta, secondary["axis"], secondary.get("tracking_error", 0.0),
                                    secondary["speed"])
        de_dt = de_dt + P @ dg
    if de1_dt is not None:
        de_dt = de_dt + Wp @ np.asarray(de1_dt, dtype=float)
    e, _ = task_function(L_sd, s, s_d, W, g_s)
    return -lam * e - de_dt
