"""Visual features of one primitive seen from a pose, with their interaction matrix.

Every function takes ``cMo`` (4×4 homogeneous matrix: object frame to camera frame)
and the primitive in the object frame (metres), and returns ``(s, L)``: the features
(numpy vector, normalised image coordinates, angles in radians) and their interaction
matrix ``L`` (k×6), with ``ds/dt = L @ T_c`` for the camera velocity screw
``T_c = (v, ω)`` in the camera frame (paper eq. 3). Bad arguments raise ``ValueError``
naming the argument.
"""
from __future__ import annotations

from typing import Tuple

import numpy as np
import numpy.typing as npt

from . import _core

ArrayLike = npt.ArrayLike
Features = Tuple[np.ndarray, np.ndarray]


def _f(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float)


def cylinder_features(cMo: ArrayLike, point: ArrayLike, axis: ArrayLike, radius: float) -> Features:
    """The two limbs of a cylinder, s = [ρ1, θ1, ρ2, θ2], and L (4×6), paper eq. (5)–(7).

    The cylinder's axis passes through ``point`` along ``axis``; each limb is the image line
    x cos θi + y sin θi = ρi. Order and (ρ, θ) branch are those of eq. (6) as corrected in
    the README (the convention of eq. (15): at s_d = (ρ_d, 0, ρ_d, π), ρ_d = −r/√(z_d² − r²)).
    L is eq. (7) (ViSP's line rows with the cylinder's polar plane). Raises ValueError when
    the camera is inside the cylinder.
    """
    return _core.cylinder_features(_f(cMo), _f(point), _f(axis), float(radius))


def sphere_features(cMo: ArrayLike, center: ArrayLike, radius: float) -> Features:
    """s = [xc, yc, μ] of a sphere's image and its exact L (3×6), paper §4.2.

    (xc, yc) is the centre of the image ellipse, μ = (μ20 + μ02)/2 its mean centred
    second-order moment (a circle of radius R has μ = R²). At s_d = (0, 0, μ_d) L is the
    paper's eq. (22) up to terms in r²/z_d². Raises ValueError unless the sphere is
    entirely in front of the camera.
    """
    return _core.sphere_features(_f(cMo), _f(center), float(radius))


def line_features(cMo: ArrayLike, point: ArrayLike, direction: ArrayLike) -> Features:
    """s = [ρ, θ] of the image of a 3D line, x cos θ + y sin θ = ρ, and L (2×6).

    L has the structure of one limb of eq. (7); the branch (ρ, θ) is the one whose normal
    (cos θ, sin θ, −ρ) points along p × d in the camera frame (p: ``point``, d: ``direction``).
    """
    return _core.line_features(_f(cMo), _f(point), _f(direction))


def point_features(cMo: ArrayLike, position: ArrayLike) -> Features:
    """s = [x, y], the normalised image coordinates of a point, and L (2×6), paper eq. (4)."""
    return _core.point_features(_f(cMo), _f(position))
