"""What a plot of a run needs: its log, and the task that made it — the run's own ``task.yaml``
(primservo copies the task file there), so the camera (inline, or a ViSP XML file) is the run's.

Order: an explicit task file (``--task``), else ``RUN_DIR/task.yaml`` (a relative camera ``xml``
is looked for beside the original task file named by summary.json's ``task_file``, then beside
the copy), else a task dict in summary.json (``task``, as the harness's oracle writes it), else
none (the default camera: px = 800, u0 = 320, v0 = 240, 640 × 480, and a warning).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from . import logs as L
from .taskfile import Camera, Task, TaskError, load_task, task_from_dict


@dataclass
class Run:
    log: L.Log
    task: Task | None
    camera: Camera
    task_source: str  # where the task came from, for the figure and the progress line

    @property
    def raw(self):
        return self.task.raw if self.task is not None else {}

    @property
    def name(self):
        return str(self.log.summary.get("name") or (self.task.name if self.task else Path(self.log.path).name))


def _xml_bases(run_dir, summary):
    bases = []
    task_file = summary.get("task_file") if isinstance(summary, dict) else None
    if task_file:
        bases.append(Path(task_file).parent)
    bases.append(Path(run_dir))
    return bases


def task_of_run(run_dir, summary, explicit=None):
    """(Task or None, source text) of a run folder, in the order of the module's docstring."""
    if explicit is not None:
        return (explicit, str(explicit.path or "task")) if hasattr(explicit, "scene") else (load_task(explicit), str(explicit))
    copy = Path(run_dir) / "task.yaml"
    if copy.exists():
        error = None
        for base in _xml_bases(run_dir, summary):
            try:
                return load_task(copy, base_dir=base), str(copy)
            except TaskError as exc:  # a relative camera xml not found from this base
                error = error or exc
        raise error
    if isinstance(summary.get("task"), dict):
        try:
            return task_from_dict(summary["task"]), "summary.json task"
        except TaskError:
            pass
    return None, "none"


def load_run(run_dir, task=None, warn=sys.stderr):
    """The log and task of a run folder; ``task``: a Task or a task-file path that overrides."""
    log = L.read_run(run_dir)
    t, source = task_of_run(run_dir, log.summary, task)
    if t is None and warn is not None:
        warn.write(f"plot: {run_dir}: no task.yaml, no --task: assuming the default camera (px = 800, 640x480)\n")
    return Run(log, t, t.camera if t is not None else Camera(), source)
