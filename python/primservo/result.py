"""What a run leaves: log.csv as numpy columns and summary.json as a dict."""
from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

_INTEGER_COLUMNS = ("iter", "tracked")


def read_log(path: Path) -> Dict[str, np.ndarray]:
    """log.csv as {column: numpy array} in the file's column order."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    values = np.array([[float(x) for x in r] for r in body], dtype=float).reshape(len(body), len(header))
    return {name: (values[:, i].astype(int) if name in _INTEGER_COLUMNS else values[:, i])
            for i, name in enumerate(header)}


@dataclass
class Result:
    """One run of :func:`simulate` or :func:`run`.

    ``log``: the columns of log.csv (``iter, t, tracked, err_norm, s_*, sd_*, v_x … w_z``;
    simulate adds ``gt_*`` and ``cam_*``), one entry per iteration. ``summary``: summary.json.
    ``exit_status``: what the executable would have exited with (0, or 3 for a tracking loss,
    which is reported here rather than raised). ``out``: the folder, or None for a temporary one.
    """

    log: Dict[str, np.ndarray]
    summary: dict
    exit_status: int
    out: Optional[Path]

    @classmethod
    def read(cls, folder: Path, exit_status: int, keep: bool) -> "Result":
        folder = Path(folder)
        log = read_log(folder / "log.csv") if (folder / "log.csv").exists() else {}
        summary = json.loads((folder / "summary.json").read_text())
        return cls(log, summary, exit_status, folder if keep else None)

    @property
    def tracking_lost(self) -> bool:
        return bool(self.summary.get("tracking_lost", False))

    @property
    def converged(self) -> bool:
        return bool(self.summary.get("converged", False))

    @property
    def feature_names(self) -> List[str]:
        return list(self.summary.get("feature_names", []))

    def columns(self, prefix: str) -> np.ndarray:
        """The columns ``prefix0, prefix1, …`` side by side (iterations × n), e.g. ``"s_"``."""
        names = [k for k in self.log if k.startswith(prefix) and k[len(prefix):].isdigit()]
        names.sort(key=lambda k: int(k[len(prefix):]))
        return np.column_stack([self.log[k] for k in names]) if names else np.zeros((len(self.log.get("iter", [])), 0))
