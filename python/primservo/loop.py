"""The closed loop on rendered images (simulate) and the open loop on a recorded
sequence (run), in process: the C++ functions ``primservo simulate`` and
``primservo run`` call, writing the same files, read back as a :class:`Result`."""
from __future__ import annotations

import os
import signal
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, Mapping, Optional, Tuple, Union

from . import _core
from ._errors import ConfigError
from .result import Result
from .task import PathLike, Task

TaskLike = Union[Task, PathLike, Mapping]
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextmanager
def keeping_python_signal_handlers() -> Iterator[None]:
    """Python's SIGINT / SIGTERM handlers put back afterwards (main thread only). The C++
    loop catches both while it runs (it ends after the current row, zero velocity, and says
    `interrupted` in the summary) and restores what it found, but loops running in several
    threads at once can leave one another's handler behind."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    saved = {s: signal.getsignal(s) for s in _STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in saved.items():
            if handler is not None:
                signal.signal(s, handler)


def _finish(status: int, folder: Path, keep: bool) -> Result:
    """The run read back; an interruption is raised as Python's own (the files are written)."""
    result = Result.read(folder, status, keep)
    if status == 128 + signal.SIGINT:
        raise KeyboardInterrupt(f"primservo: interrupted by SIGINT after {len(result.log.get('iter', []))} rows"
                                + (f"; the run is in {folder}" if keep else ""))
    if status == 128 + signal.SIGTERM:
        raise SystemExit(status)
    return result


@contextmanager
def _task_file_and_out(task: Task, out: Optional[PathLike]) -> Iterator[Tuple[str, Path]]:
    """The task's file (a dict's YAML written to a temporary one) and the output folder."""
    with tempfile.TemporaryDirectory(prefix="primservo-") as tmp:
        path = str(task.path) if task.path is not None else os.path.join(tmp, "task.yaml")
        if task.path is None:
            Path(path).write_text(task.yaml_text)
        folder = Path(out) if out is not None else Path(tmp) / "out"
        folder.mkdir(parents=True, exist_ok=True)
        try:
            yield path, folder
        except ConfigError as error:
            if task.path is None:  # name the dict's source, not the temporary file
                raise ConfigError(str(error).replace(path, task.source), error.key) from None
            raise


def _whole(value: Optional[int], name: str, minimum: int) -> Optional[int]:
    if value is None:
        return None
    if isinstance(value, bool) or int(value) != value or value < minimum:
        raise ConfigError(f"{name}: expected a whole number >= {minimum}, got {value!r}", name)
    return int(value)


def simulate(task: TaskLike, iterations: Optional[int] = None, out: Optional[PathLike] = None,
             geometric: bool = False, save_frames: int = 0, video: Optional[PathLike] = None,
             force: bool = False) -> Result:
    """Runs the paper's closed loop (Fig. 2, §4) on rendered images: render, track, compute
    T_c = −λ e − ∂ê/∂t (eq. 9–13, with the trajectory-tracking cost of eq. 19–21), move the
    camera; like ``primservo simulate TASK --out OUT``.

    ``iterations`` overrides ``control.iterations``; ``out`` receives log.csv, summary.json,
    task.yaml (and frames with ``save_frames``, a video with ``video``); without it a temporary
    folder is used and removed; an ``out`` that holds a run is refused (ConfigError) unless
    ``force``. A tracking loss, or a non-finite command, is in the result (``tracking_lost``,
    ``exit_status`` 3), not raised; bad input raises :class:`ConfigError`; Ctrl-C ends the
    loop after the current row (zero velocity, ``interrupted`` in the summary) and raises
    KeyboardInterrupt.
    ``geometric=True`` is ``simulate --geometric``: features from the geometry (plus
    ``render.feature_noise``), no rendering and no tracking.
    """
    task = Task.coerce(task)
    iterations = _whole(iterations, "iterations", 1)
    save_frames = _whole(save_frames, "save_frames", 0)
    if geometric and not _core.HAS_GEOMETRIC_SIMULATE:
        raise NotImplementedError("simulate(geometric=True): this primservo has no geometric simulate mode yet "
                                  "(primservo simulate --geometric); use geometric=False")
    with _task_file_and_out(task, out) as (path, folder), keeping_python_signal_handlers():
        status = _core.simulate(path, str(folder), iterations, save_frames, str(video) if video else "",
                                bool(force), bool(geometric))
        return _finish(status, folder, keep=out is not None)


def run(task: TaskLike, images: PathLike, out: Optional[PathLike] = None, first: Optional[int] = None,
        last: Optional[int] = None, step: int = 1, save_frames: int = 0, video: Optional[PathLike] = None,
        skip_missing: bool = False, force: bool = False) -> Result:
    """Runs the task's trackers and control law on a recorded sequence, open loop (nothing
    moves): the features, s − s_d and the velocity a robot would be sent (eq. 12), frame by
    frame; like ``primservo run TASK --images IMAGES --out OUT``.

    ``images`` is a printf pattern (``seq/image.%04d.png``) or a video file; ``first``,
    ``last``, ``step`` choose frames; ``skip_missing`` goes on past a missing numbered frame.
    Losses that re-detection does not recover are in the result (``exit_status`` 3);
    ``force``, bad input and Ctrl-C as in :func:`simulate`.
    """
    task = Task.coerce(task)
    first = _whole(first, "first", 0)
    last = _whole(last, "last", 0)
    step = _whole(step, "step", 1)
    save_frames = _whole(save_frames, "save_frames", 0)
    with _task_file_and_out(task, out) as (path, folder), keeping_python_signal_handlers():
        status = _core.run(path, str(images), str(folder), -1 if first is None else first,
                           -1 if last is None else last, step, save_frames, str(video) if video else "",
                           bool(skip_missing), bool(force))
        return _finish(status, folder, keep=out is not None)
