"""One run of a study, on a Dask worker: write the task, simulate it, read the outcome, classify it.

Runners (spec key ``runner``): ``python`` (the default) calls the in-process API
``primservo.simulate(task, out=..., geometric=...)`` inside the Dask worker, no process per run (the
``primservo`` Python module must be installed on the worker); ``executable`` runs ``primservo
simulate`` (``--geometric`` with ``mode: geometric``). Each outcome carries its wall and CPU time
and its loop's stage times (study_timing.py).
"""
from __future__ import annotations

import csv
import json
import math
import resource
import shutil
import time
from pathlib import Path

from . import taskfile as tf
from .runner import HarnessError, find_primservo, run_primservo
from .study_timing import stage_seconds

FAILURE_CLASSES = ("too slow", "diverged", "segment", "tracker lost", "false alarm", "initialisation", "error")
# A loss is a false alarm when the tracked features were still this close to the ground truth (px, deg).
FALSE_ALARM_PX = 2.0
FALSE_ALARM_DEG = 1.0


def _last_rows(log_path, n=2):
    try:
        with open(log_path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, csv.Error):
        return [], None
    return rows[-n:], (rows[0] if rows else None)


def _tracker_was_right(rows, px):
    """Whether the last tracked row before the loss had s within the false-alarm tolerance of gt."""
    tracked = [r for r in rows if r.get("tracked") in ("1", "true", "True")]
    if not tracked:
        return False
    r = tracked[-1]
    names = [k for k in r if k.startswith("s_")]
    for k in names:
        i = k[2:]
        if f"gt_{i}" not in r:
            return False
        try:
            d = abs(float(r[k]) - float(r[f"gt_{i}"]))
        except ValueError:
            return False
        # angles and positions share a column naming; judge both against the tighter meaning
        if d * px > FALSE_ALARM_PX and math.degrees(d) > FALSE_ALARM_DEG:
            return False
    return True


def classify(exit_code, summary, run_dir, px=800.0):
    """Failure class of a finished run ('' when converged); see FAILURE_CLASSES."""
    if summary is None:
        return "initialisation" if exit_code == 2 else "error"
    if summary.get("converged"):
        return ""
    if exit_code == 2:
        return "initialisation"
    if summary.get("tracking_lost"):
        if summary.get("lost_at") in (0, None):
            return "initialisation"
        rows, _ = _last_rows(Path(run_dir) / "log.csv", 3)
        return "false alarm" if _tracker_was_right(rows, px) else "tracker lost"
    if exit_code not in (0, None):
        return "error"
    phases = summary.get("phases") or []
    if phases and phases[0].get("met") and any(not p.get("met") for p in phases[1:]):
        return "segment"
    final = summary.get("final_err_norm")
    _, first = _last_rows(Path(run_dir) / "log.csv", 1)
    try:
        initial = float(first["err_norm"]) if first else math.nan
    except (KeyError, ValueError):
        initial = math.nan
    if final is None or not math.isfinite(final) or (math.isfinite(initial) and final > initial):
        return "diverged"
    return "too slow"


def _run_executable(task_path, run_dir, mode, timeout, exe):
    exe = Path(exe) if exe and Path(exe).is_file() else find_primservo()
    extra = ["-q"] + (["--geometric"] if mode == "geometric" else [])
    proc = run_primservo(exe, "simulate", task_path, run_dir, timeout=timeout, extra=extra)
    last = (proc.stderr or "").strip().splitlines()
    return proc.returncode, (last[-1] if last else "")


def _run_python(task_path, run_dir, mode, timeout, exe):
    try:
        import primservo  # the in-process API (ARCHITECTURE.md, second round)
    except ImportError as exc:
        raise HarnessError("runner: python needs the primservo Python module on the worker (pip install .)") from exc
    try:
        task = primservo.Task.load(str(task_path))
    except ValueError as exc:  # primservo.ConfigError
        return 2, str(exc)
    try:
        result = primservo.simulate(task, out=str(run_dir), geometric=(mode == "geometric"))
    except ValueError as exc:  # primservo.ConfigError: bad input, as the executable's exit 2
        return 2, str(exc)
    except (KeyboardInterrupt, SystemExit):
        # A Ctrl-C at a terminal reaches the worker too: the loop stopped after its row and wrote
        # `interrupted: true`, which the engine drops (not a result); the sweep itself stops.
        return 130, "interrupted"
    except Exception as exc:  # noqa: BLE001 - recorded with the run, never lost
        return 1, f"{type(exc).__name__}: {exc}"
    summ = getattr(result, "summary", {}) or {}
    status = getattr(result, "exit_status", None)
    return (status if status is not None else (3 if summ.get("tracking_lost") else 0)), summ.get("reason", "")


RUNNERS = {"executable": _run_executable, "python": _run_python}


def _cpu_seconds():
    """CPU time of this thread (the in-process run) plus that of the finished child processes
    (the executable's); a worker runs one run at a time (one thread), so the difference is the run's."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.thread_time() + children.ru_utime + children.ru_stime


def write_result(run_dir, result):
    """Writes a run's result.json whole or not at all (a reader never sees half a file)."""
    path = Path(run_dir) / "result.json"
    partial = path.with_name("result.json.part")
    partial.write_text(json.dumps(result, indent=1))
    partial.replace(path)


def run_one(job):
    """Runs one draw. ``job``: {index, task (dict), run_dir, runner, mode, timeout, exe, values,
    redraws}. Returns the outcome dict and, unless a Ctrl-C cut the run short, writes it as the
    run folder's result.json: a run that finished is kept even when the client stops before it
    hears of it (a resumed study does not run it again)."""
    run_dir = Path(job["run_dir"])
    run_dir.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(run_dir / "run", ignore_errors=True)  # a run cut short earlier starts afresh
    task_path = tf.write_task(job["task"], run_dir / "task.yaml")
    t0, cpu0 = time.time(), _cpu_seconds()
    try:
        code, message = RUNNERS[job.get("runner", "python")](task_path, run_dir / "run", job.get("mode", "rendered"),
                                                               job.get("timeout"), job.get("exe"))
    except HarnessError as exc:
        code, message = None, str(exc)
    wall, cpu = time.time() - t0, _cpu_seconds() - cpu0
    summary = None
    sp = run_dir / "run" / "summary.json"
    if sp.exists():
        try:
            summary = json.loads(sp.read_text())
        except json.JSONDecodeError:
            summary = None
    s = summary or {}
    pose = s.get("pose_error") or {}
    px = float((job["task"].get("camera") or {}).get("px", 800.0))
    result = {
        "run": job["index"],
        "converged": bool(s.get("converged")),
        "convergence_iteration": s.get("convergence_iteration"),
        "final_err_norm": s.get("final_err_norm"),
        "pose_error_mm": pose.get("translation_mm"),
        "pose_error_deg": pose.get("rotation_deg"),
        "tracking_lost": bool(s.get("tracking_lost")),
        "lost_at": s.get("lost_at"),
        "failure_class": classify(code, summary, run_dir / "run", px),
        "exit_code": code,
        "reason": (s.get("reason") or ("" if code == 0 else message) or "")[:200],
        "wall_s": round(wall, 3),
        "cpu_s": round(cpu, 3),
        **stage_seconds(summary),
        "interrupted": bool(s.get("interrupted")),
    }
    if not result["interrupted"]:
        write_result(run_dir, {**result, "values": job.get("values", {}), "redraws": job.get("redraws", 0)})
    return result
