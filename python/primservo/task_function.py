"""The paper's task function for people who write their own loop."""
from __future__ import annotations

from typing import Iterable, List, Mapping, Optional, Sequence

import numpy as np
import numpy.typing as npt

from . import _core


def _f(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float)


class TaskFunction:
    """e1 = W L⁺ (s − s_d) (eq. 9), e = W⁺ e1 + (I − W⁺W) g_s (eq. 11) and
    T_c = −λ e − ∂ê/∂t (eq. 12–13), over features you measure yourself.

    Add each feature's desired value and its interaction matrix at s_d (e.g. from
    :func:`primservo.cylinder_features` at the desired pose), then call :meth:`control`
    with the measured features every iteration. ``interaction`` chooses L: ``"desired"``
    (L at s_d, the paper's), ``"current"`` or ``"mean"`` (these need the current L).
    """

    def __init__(self, lambda_: float = 0.5, interaction: str = "desired"):
        self._core = _core.TaskFunction(float(lambda_), interaction)

    def add_feature(self, s_d: npt.ArrayLike, L_d: npt.ArrayLike, angles: Iterable[int] = ()) -> int:
        """Adds a feature block: desired value s_d (n) and L at s_d (n×6). ``angles`` lists the
        components that are angles (θ of a line), wrapped to [−π, π] in s − s_d.
        Returns the index of the block's first row in the stacked s."""
        return self._core.add_feature(_f(s_d), _f(L_d), [int(i) for i in angles])

    def set_adaptive_gain(self, zero: float, infinity: float, slope: float) -> None:
        """A gain that depends on the error instead of a constant λ (task files:
        ``control.lambda: {zero, infinity, slope}``): λ(x) = (λ0 − λ∞) exp(−λ'0 x / (λ0 − λ∞)) + λ∞
        with x = ‖e‖∞, λ0 = ``zero`` (at e = 0), λ∞ = ``infinity``, λ'0 = ``slope``."""
        self._core.set_adaptive_gain(float(zero), float(infinity), float(slope))

    def set_W(self, W: npt.ArrayLike) -> None:
        """W of eq. (10) (m×6, full row rank, Ker W = Ker L at s_d; checked at the next
        control); default W = L, which makes e1 = s − s_d."""
        self._core.set_W(_f(W))

    def set_secondary(self, segments: Sequence[Mapping], dt: float) -> None:
        """Trajectory tracking (eq. 19–21): segments ``{axis: "vx"…"wz", velocity, from, to}``
        (m/s or rad/s, iterations [from, to)) and the sampling time dt (s). Each segment's
        weight β = 1/[(I − W⁺W)]_aa makes the free motion along its axis equal its velocity."""
        self._core.set_secondary([dict(s) for s in segments], float(dt))

    def control(self, s: npt.ArrayLike, L: Optional[npt.ArrayLike] = None, iteration: int = 0,
                de1_dt: Optional[npt.ArrayLike] = None) -> np.ndarray:
        """T_c (6: v in m/s, ω in rad/s, camera frame) from the measured stacked features s
        and, for interaction current or mean, their L (k×6). ``iteration`` selects the
        secondary schedule's segment (the schedule integrates T_c over dt); ``de1_dt`` is an
        estimate of ∂e1/∂t for a moving target (eq. 12–13)."""
        return self._core.control(_f(s), None if L is None else _f(L), int(iteration),
                                  None if de1_dt is None else _f(de1_dt))

    @property
    def lambda_(self) -> float:
        return self._core.lambda_

    @lambda_.setter
    def lambda_(self, value: float) -> None:
        self._core.lambda_ = float(value)

    @property
    def interaction(self) -> str:
        return self._core.interaction

    @property
    def dimension(self) -> int:
        """Number of stacked features k."""
        return self._core.dimension

    @property
    def desired_interaction_matrix(self) -> np.ndarray:
        """L at s_d (k×6)."""
        return self._core.desired_interaction_matrix

    @property
    def free_motion_projector(self) -> np.ndarray:
        """I − W⁺W at s_d (6×6): the motions the vision task leaves free (eq. 11)."""
        return self._core.free_motion_projector

    @property
    def secondary_weights(self) -> List[float]:
        return list(self._core.secondary_weights)

    # results of the last control()
    @property
    def error(self) -> np.ndarray:
        """s − s_d."""
        return self._core.error

    @property
    def e1(self) -> np.ndarray:
        return self._core.e1

    @property
    def e(self) -> np.ndarray:
        return self._core.e

    @property
    def L(self) -> np.ndarray:
        return self._core.L

    @property
    def W(self) -> np.ndarray:
        return self._core.W

    @property
    def rank(self) -> int:
        return self._core.rank
