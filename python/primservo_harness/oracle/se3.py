"""SE(3) helpers in plain numpy, with ViSP's conventions.

Poses are ``[tx, ty, tz, ux, uy, uz]``: translation (m) and rotation as θu
(radians here; task files hold degrees and are converted by the caller).
A homogeneous matrix ``cMo`` maps object-frame points to the camera frame.

A camera velocity screw ``v = (V, ω)`` (camera frame, m/s and rad/s) applied
for ``dt`` moves the camera by ``c(t)Mc(t+dt) = expm(v dt)`` so that
``cMo(t+dt) = expm(v dt)^-1 · cMo(t)`` (as ``vpSimulatorCamera`` does).
"""
from __future__ import annotations

import numpy as np


def skew(w):
    """[w]x, the 3x3 matrix with skew(w) @ p == cross(w, p)."""
    wx, wy, wz = w
    return np.array([[0.0, -wz, wy], [wz, 0.0, -wx], [-wy, wx, 0.0]])


def exp_so3(u):
    """Rotation matrix of the rotation vector θu (Rodrigues)."""
    u = np.asarray(u, dtype=float)
    theta = np.linalg.norm(u)
    K = skew(u)
    if theta < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + np.sin(theta) / theta * K + (1.0 - np.cos(theta)) / theta**2 * K @ K


def log_so3(R):
    """θu of a rotation matrix, θ in [0, π]."""
    R = np.asarray(R, dtype=float)
    c = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    theta = np.arccos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if theta < 1e-9:
        return 0.5 * w
    if np.pi - theta < 1e-6:
        # near π: axis from the diagonal of (R + I)/2 = a a^T
        B = (R + np.eye(3)) / 2.0
        i = int(np.argmax(np.diag(B)))
        a = B[:, i] / np.sqrt(max(B[i, i], 1e-300))
        if np.dot(a, w) < 0:
            a = -a
        return theta * a / np.linalg.norm(a)
    return theta / (2.0 * np.sin(theta)) * w


def pose_to_matrix(pose):
    """4x4 homogeneous matrix of a pose vector [tx, ty, tz, ux, uy, uz] (θu in rad)."""
    pose = np.asarray(pose, dtype=float)
    if pose.shape != (6,):
        raise ValueError(f"pose: expected 6 values, got {pose.size}")
    M = np.eye(4)
    M[:3, :3] = exp_so3(pose[3:])
    M[:3, 3] = pose[:3]
    return M


def matrix_to_pose(M):
    """Pose vector [tx, ty, tz, ux, uy, uz] (θu in rad) of a 4x4 matrix."""
    M = np.asarray(M, dtype=float)
    return np.concatenate([M[:3, 3], log_so3(M[:3, :3])])


def inverse(M):
    """Inverse of a rigid transformation."""
    R, t = M[:3, :3], M[:3, 3]
    Mi = np.eye(4)
    Mi[:3, :3] = R.T
    Mi[:3, 3] = -R.T @ t
    return Mi


def exp_se3(v, dt=1.0):
    """Exponential map of the twist v·dt: the displacement c(t)Mc(t+dt).

    ``v = (V, ω)``; translation part is J(θu) V dt with the left Jacobian
    J = sinc I + (1 - sinc)/θ² uu^T + (1 - cos θ)/θ² [u]x, as vpExponentialMap::direct.
    """
    v = np.asarray(v, dtype=float) * dt
    u = v[3:]
    theta = np.linalg.norm(u)
    if theta < 1e-10:
        J = np.eye(3) + 0.5 * skew(u)
    else:
        sinc = np.sin(theta) / theta
        mcosc = (1.0 - np.cos(theta)) / theta**2
        msinc = (1.0 - sinc) / theta**2
        J = sinc * np.eye(3) + msinc * np.outer(u, u) + mcosc * skew(u)
    M = np.eye(4)
    M[:3, :3] = exp_so3(u)
    M[:3, 3] = J @ v[:3]
    return M


def integrate(cMo, v, dt):
    """cMo after the camera moved with velocity v (camera frame) for dt."""
    return inverse(exp_se3(v, dt)) @ np.asarray(cMo, dtype=float)


def transform_point(M, p):
    """M · p for a 3D point (or an (N, 3) array of points)."""
    p = np.asarray(p, dtype=float)
    return p @ M[:3, :3].T + M[:3, 3]


def transform_direction(M, d):
    """Rotation part of M applied to a direction."""
    return np.asarray(d, dtype=float) @ M[:3, :3].T
