"""What a task constrains: the virtual linkage between camera and object (paper eq. 8, 17, 23)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np
import numpy.typing as npt

from . import _core
from .task import Task


@dataclass
class Linkage:
    """Rank of L, Ker L and the linkage it defines, as ``primservo linkage --json`` reports.

    ``kernel`` is 6×m, one column per free motion (a unit screw (v, ω), camera frame):
    the camera motions T_c with L T_c = 0 (eq. 8). ``name`` is "rigid",
    "cylindrical" (the paper's "prismatic/revolute"), "ball-and-socket", ...; ``free_motions`` says each column in words.
    For a task, ``feature_names``, ``desired_features`` (s_d) and ``L`` (at s_d) are set too.
    """

    rank: int
    kernel: np.ndarray
    name: str
    free_motions: List[str]
    feature_names: List[str] = field(default_factory=list)
    desired_features: Optional[np.ndarray] = None
    L: Optional[np.ndarray] = None


def linkage(L: npt.ArrayLike) -> Linkage:
    """Rank, Ker L (6×m) and linkage name of an interaction matrix L (k×6), eq. (8).

    Singular values below 1e-8 × σ_max count as zero, as in ``primservo linkage``.
    """
    d = _core.analyse_linkage(np.ascontiguousarray(np.atleast_2d(L), dtype=float))
    return Linkage(d["rank"], d["kernel"], d["name"], d["free_motions"])


def linkage_of_task(task: Task) -> Linkage:
    """The linkage of a task at its desired features s_d (eq. 8, 17, 23): what
    ``primservo linkage TASK`` prints."""
    d = _core.task_linkage(Task.coerce(task).model)
    return Linkage(d["rank"], d["kernel"], d["name"], d["free_motions"], d["feature_names"],
                   d["desired_features"], d["L"])
