"""Visual features of geometrical primitives and their interaction matrices,
written from the paper (Chaumette, Rives, Espiau), not from ViSP.

Everything here works in the camera frame and in normalised image
coordinates (x = X/Z, y = Y/Z). Velocity screws are ``T_c = (V, ω)``.
Interaction matrices ``L`` satisfy ``ds/dt = L @ T_c`` (paper eq. (3)).

Lines use x cos θ + y sin θ = ρ. A line has two equivalent parameterisations
(ρ, θ) ~ (−ρ, θ + π); :func:`align_line` picks the one nearest a reference.
"""
from __future__ import annotations

import numpy as np

from .se3 import skew


def wrap_angle(a):
    """Angle(s) wrapped to (−π, π]."""
    a = np.asarray(a, dtype=float)
    return np.pi - np.mod(np.pi - a, 2.0 * np.pi)


def align_line(rho, theta, rho_ref, theta_ref):
    """(ρ, θ) or (−ρ, θ + π), whichever θ is nearest θ_ref; θ returned within π of θ_ref."""
    d = wrap_angle(theta - theta_ref)
    if abs(d) > np.pi / 2:
        rho, theta = -rho, theta + np.pi
        d = wrap_angle(theta - theta_ref)
    return float(rho), float(theta_ref + d)


def align_lines(s, s_ref):
    """Align every (ρ, θ) pair of a feature vector of lines to a reference vector."""
    s = np.array(s, dtype=float)
    for i in range(0, len(s), 2):
        s[i], s[i + 1] = align_line(s[i], s[i + 1], s_ref[i], s_ref[i + 1])
    return s


# --- point, eq. (4) -------------------------------------------------------

def point_features(p):
    """Normalised image coordinates (x, y) of a camera-frame point."""
    X, Y, Z = p
    return np.array([X / Z, Y / Z])


def point_interaction(x, y, Z):
    """Interaction matrix of an image point, paper eq. (4) (2x6)."""
    return np.array([
        [-1.0 / Z, 0.0, x / Z, x * y, -(1.0 + x * x), y],
        [0.0, -1.0 / Z, y / Z, 1.0 + y * y, -x * y, -x],
    ])


# --- lines ----------------------------------------------------------------

def _line_from_normal(n):
    """(ρ, θ) of the image line n·(x, y, 1) = 0 (n: normal of its interpretation plane)."""
    nxy = np.hypot(n[0], n[1])
    if nxy < 1e-12:
        raise ValueError("degenerate line: its interpretation plane is the image plane")
    return -n[2] / nxy, np.arctan2(n[1], n[0])


def line_rows(rho, theta, lambda_rho, lambda_theta):
    """The two rows of a line's interaction matrix (the structure of paper eq. (7)).

    L_ρ = (λρ c, λρ s, −λρ ρ, (1+ρ²) s, −(1+ρ²) c, 0)
    L_θ = (λθ c, λθ s, −λθ ρ, −ρ c, −ρ s, −1)
    """
    c, s = np.cos(theta), np.sin(theta)
    alpha = 1.0 + rho * rho
    return np.array([
        [lambda_rho * c, lambda_rho * s, -lambda_rho * rho, alpha * s, -alpha * c, 0.0],
        [lambda_theta * c, lambda_theta * s, -lambda_theta * rho, -rho * c, -rho * s, -1.0],
    ])


def line_interaction(rho, theta, plane):
    """Interaction matrix (2x6) of an image line whose 3D line lies in the plane
    A x + B y + C z + D = 0 (D ≠ 0): λρ = (A ρ c + B ρ s + C)/D, λθ = (A s − B c)/D."""
    A, B, C, D = plane
    c, s = np.cos(theta), np.sin(theta)
    return line_rows(rho, theta, (A * rho * c + B * rho * s + C) / D, (A * s - B * c) / D)


def _nearest_axis_point(point, direction):
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    p = np.asarray(point, dtype=float)
    return p - np.dot(p, d) * d, d


def line3d_features(point, direction):
    """(ρ, θ) of the image of the 3D line {point + t direction} (camera frame).
    Branch: from the interpretation-plane normal point × direction."""
    x0, d = _nearest_axis_point(point, direction)
    return np.array(_line_from_normal(np.cross(x0, d)))


def line3d_interaction(point, direction, rho=None, theta=None):
    """Interaction matrix (2x6) of a 3D line's image, using the plane through the line
    perpendicular to its interpretation plane: x0·p = |x0|² (x0: the line's point nearest
    the optical centre). (ρ, θ) default to :func:`line3d_features`'s branch."""
    x0, d = _nearest_axis_point(point, direction)
    if rho is None:
        rho, theta = line3d_features(point, direction)
    return line_interaction(rho, theta, (x0[0], x0[1], x0[2], -np.dot(x0, x0)))


# --- cylinder, eq. (5)-(7) ------------------------------------------------

def _cylinder_terms(point, direction, radius):
    x0, d = _nearest_axis_point(point, direction)
    A2 = np.dot(x0, x0) - radius**2
    if A2 <= 0:
        raise ValueError("the camera is inside the cylinder")
    A = np.sqrt(A2)
    abg = np.cross(x0, d)  # (α, β, γ) = (c y0 − b z0, a z0 − c x0, b x0 − a y0)
    return x0, A, abg


def cylinder_features(point, direction, radius):
    """(ρ1, θ1, ρ2, θ2) of the two limbs of a cylinder, paper eq. (6).

    The limb i lies in the plane through the optical centre with normal
    n_i = r x0/A ∓ (α, β, γ); cos θ_i, sin θ_i are the paper's c_i, s_i and
    ρ_i = −(r z0/A ∓ γ)/‖·‖. Two corrections to the printed eq. (6), both
    checked against the tangent-plane geometry in the tests: c2 has
    (r x0/A + α) in its numerator (printed: r y0/A + β), and ρ carries a minus
    sign, so that the desired cylinder of §4.1 gives s_d = (ρ_d, 0, ρ_d, π)
    with ρ_d = −r/√(z_d² − r²) (eq. (15)).
    """
    x0, A, abg = _cylinder_terms(point, direction, radius)
    out = []
    for sign in (-1.0, 1.0):
        n = radius * x0 / A + sign * abg
        out.extend(_line_from_normal(n))
    return np.array(out)


def cylinder_interaction(point, direction, radius, s=None):
    """Interaction matrix (4x6) of (ρ1, θ1, ρ2, θ2), paper eq. (7):
    λρi = −(x0 ρi ci + y0 ρi si + z0)/A², λθi = (y0 ci − x0 si)/A², αi = 1 + ρi².
    ``s`` (another branch of the features, e.g. aligned to s_d) defaults to eq. (6)."""
    x0, A, _ = _cylinder_terms(point, direction, radius)
    if s is None:
        s = cylinder_features(point, direction, radius)
    rows = []
    for rho, theta in ((s[0], s[1]), (s[2], s[3])):
        c, si = np.cos(theta), np.sin(theta)
        lam_rho = -(x0[0] * rho * c + x0[1] * rho * si + x0[2]) / A**2
        lam_theta = (x0[1] * c - x0[0] * si) / A**2
        rows.append(line_rows(rho, theta, lam_rho, lam_theta))
    return np.vstack(rows)


# --- sphere, §4.2 and eq. (22) -------------------------------------------

def sphere_moments(center, radius):
    """Centre (Xc, Yc) and normalised centred moments (μ20, μ11, μ02) of a sphere's image.

    The image is the conic (x X0 + y Y0 + Z0)² = (x² + y² + 1)(‖c‖² − r²). With
    D = Z0² − r²:  Xc = X0 Z0/D, Yc = Y0 Z0/D and, in the paper's normalisation
    (μ_ij = 4 × area-normalised moment, so a circle of radius R has μ20 = μ02 = R²),
    [μ20 μ11; μ11 μ02] = r²/D (I + (X0, Y0)(X0, Y0)^T / D).
    ViSP's n_ij (vpFeatureEllipse) are these divided by 4.
    """
    X0, Y0, Z0 = center
    D = Z0 * Z0 - radius * radius
    if D <= 0 or Z0 <= 0:
        raise ValueError("the sphere is not entirely in front of the camera")
    k = radius * radius / D
    return (np.array([X0 * Z0 / D, Y0 * Z0 / D]),
            np.array([k * (1 + X0 * X0 / D), k * X0 * Y0 / D, k * (1 + Y0 * Y0 / D)]))


def sphere_features(center, radius):
    """s = (Xc, Yc, μ), μ = (μ20 + μ02)/2 = r²/D + r²(X0² + Y0²)/(2 D²)."""
    xc, mu = sphere_moments(center, radius)
    return np.array([xc[0], xc[1], 0.5 * (mu[0] + mu[2])])


def sphere_interaction(center, radius):
    """Exact interaction matrix (3x6) of (Xc, Yc, μ), derived from :func:`sphere_features`.

    With q = X0² + Y0², D = Z0² − r², the Jacobian J = ∂s/∂c is
      ∂Xc/∂c = (Z0/D, 0, −X0 (Z0² + r²)/D²), ∂Yc/∂c = (0, Z0/D, −Y0 (Z0² + r²)/D²),
      ∂μ/∂c = (r² X0/D², r² Y0/D², −2 Z0 r² (D + q)/D³),
    and the centre moves as dc/dt = −V + [c]x ω, so L = J [−I3, [c]x].
    At s_d = (0, 0, μ_d) this gives eq. (22) with −Z0/D in place of the paper's −1/z_d
    and 2 μ_d Z0/D in place of 2 μ_d / z_d (the paper drops r² terms).
    """
    X0, Y0, Z0 = center
    r2 = radius * radius
    D = Z0 * Z0 - r2
    q = X0 * X0 + Y0 * Y0
    J = np.array([
        [Z0 / D, 0.0, -X0 * (Z0 * Z0 + r2) / D**2],
        [0.0, Z0 / D, -Y0 * (Z0 * Z0 + r2) / D**2],
        [r2 * X0 / D**2, r2 * Y0 / D**2, -2.0 * Z0 * r2 * (D + q) / D**3],
    ])
    return J @ np.hstack([-np.eye(3), skew(center)])


def sphere_ellipse_nij(center, radius):
    """(x, y, n20, n11, n02) of the sphere's image as ViSP's vpFeatureEllipse (n = μ/4)."""
    xc, mu = sphere_moments(center, radius)
    return np.concatenate([xc, mu / 4.0])


# --- square: four edge lines --------------------------------------------

def square_edge_frame(normal):
    """(e1, e2) in the square's plane with e1 x e2 = n:
    seed = x axis if |n_x| < 0.9 else y axis; e2 = normalize(n x seed); e1 = e2 x n."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    seed = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e2 = np.cross(n, seed)
    e2 /= np.linalg.norm(e2)
    e1 = np.cross(e2, n)
    return e1, e2


def square_corners(center, normal, side):
    """Corners centre ± side/2 e1 ± side/2 e2 in the order (+,+), (−,+), (−,−), (+,−)."""
    e1, e2 = square_edge_frame(normal)
    c = np.asarray(center, dtype=float)
    h = side / 2.0
    return np.array([c + h * a * e1 + h * b * e2 for a, b in ((1, 1), (-1, 1), (-1, -1), (1, -1))])
