"""primservo: visual servoing on geometrical primitives (Chaumette, Rives, Espiau), in Python.

numpy in, numpy out; poses are 4×4 homogeneous matrices ``cMo``; the API takes radians
(task files keep degrees). The C++ core (ViSP 3.5.0) is ``primservo._core``.

- features: :func:`cylinder_features`, :func:`sphere_features`, :func:`line_features`,
  :func:`point_features` → ``(s, L)`` (paper eq. 3–7, §4.2);
- linkage: :func:`linkage`, :func:`linkage_of_task` → :class:`Linkage` (eq. 8, 17, 23);
- tasks: :meth:`Task.load`, :meth:`Task.from_dict`, raising :class:`ConfigError`;
- control: :class:`TaskFunction` (eq. 9–13, 19–21) for your own loop;
- loops: :func:`simulate`, :func:`run` → :class:`Result` (log.csv and summary.json).
"""
from ._errors import ConfigError
from .features import cylinder_features, line_features, point_features, sphere_features
from .linkage import Linkage, linkage, linkage_of_task
from .loop import run, simulate
from .result import Result, read_log
from .task import Task
from .task_function import TaskFunction

__all__ = [
    "ConfigError", "Linkage", "Result", "Task", "TaskFunction", "cylinder_features", "line_features",
    "linkage", "linkage_of_task", "point_features", "read_log", "run", "simulate", "sphere_features",
]
__version__ = "0.2.0"
