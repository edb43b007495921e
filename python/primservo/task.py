"""Task files, loaded and validated by the executable's own parser (app/Task.cpp)."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any, List, Mapping, Optional, Union

import numpy as np
import yaml

from . import _core
from ._errors import ConfigError

PathLike = Union[str, "os.PathLike[str]"]

# keys whose value is a file name relative to the task file
_FILE_KEYS = ("xml",)


def _plain(value: Any, base_dir: Path) -> Any:
    """The dict as YAML can write it: numpy to lists and numbers, file keys made absolute."""
    if isinstance(value, Mapping):
        out = {}
        for k, v in value.items():
            v = _plain(v, base_dir)
            if k in _FILE_KEYS and isinstance(v, str) and not os.path.isabs(v):
                v = str(base_dir / v)
            out[str(k)] = v
        return out
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v, base_dir) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


class Task:
    """One servoing task: scene, camera, poses, control, secondary schedule, tracker and
    render settings — the task file of the README, with the same keys, defaults and
    checks as ``primservo``. Angles in a task are degrees, as in the files.

    Make one with :meth:`load` or :meth:`from_dict`; both raise :class:`ConfigError`
    (a ``ValueError``) naming the key, with the executable's message.
    """

    def __init__(self, model: "_core.TaskModel", yaml_text: str, path: Optional[Path] = None):
        self.model = model
        self.yaml_text = yaml_text
        self.path = path

    @classmethod
    def load(cls, path: PathLike) -> "Task":
        """Loads and validates a task file (YAML)."""
        p = Path(path)
        model = _core.load_task(str(p))
        return cls(model, p.read_text(), p.resolve())

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], base_dir: Optional[PathLike] = None,
                  source: str = "<dict>") -> "Task":
        """A task from a dict with the task file's keys (numpy arrays allowed).

        The dict is written as YAML and parsed like a file named ``source``; relative file
        names (``camera.xml``) are taken from ``base_dir`` (default: the working folder).
        """
        if not isinstance(d, Mapping):
            raise ConfigError(f"{source}: expected a mapping of task keys, got {type(d).__name__}")
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        text = yaml.safe_dump(_plain(d, base.resolve()), sort_keys=False)
        model = _core.parse_task(text, source, str(base))
        return cls(model, text)

    @classmethod
    def coerce(cls, task: Union["Task", PathLike, Mapping[str, Any]]) -> "Task":
        """A Task as it is, a path loaded, a dict parsed."""
        if isinstance(task, Task):
            return task
        if isinstance(task, Mapping):
            return cls.from_dict(task)
        return cls.load(task)

    def to_dict(self) -> dict:
        """The task's keys as written (not with the defaults filled in)."""
        return yaml.safe_load(self.yaml_text) or {}

    @property
    def name(self) -> str:
        return self.model.name

    @property
    def source(self) -> str:
        """The file name (or ``source`` of from_dict) that messages name."""
        return self.model.source

    @property
    def feature_names(self) -> List[str]:
        """Names of the stacked features, as in log.csv's s_* columns' order."""
        return list(self.model.feature_names)

    @property
    def primitives(self) -> List[str]:
        return list(self.model.primitives)

    @property
    def iterations(self) -> int:
        return self.model.iterations

    @property
    def dt(self) -> float:
        return self.model.dt

    def __repr__(self) -> str:
        return f"Task({self.name!r}, source={self.source!r}, primitives={self.primitives})"
