"""Where a study's time goes. Per run: the loop's stages (render, track, control, log: the run's
``summary.json`` ``timing_us`` median × iterations, close to their CPU time since a median skips the
iterations another process interrupted), the run's CPU time and its wall time. Per study, every
worker-second (elapsed × workers) is put in one part: the stages, the rest of the runs' CPU time
(set-up, the first frame's tracker start, files, Python), the waiting for a CPU that other work on
a shared machine causes (a run's wall time above its CPU time), and Dask (cluster start,
scheduling, the idle tail: worker-seconds no run used)."""
from __future__ import annotations

STAGES = ("render", "track", "control", "log")
TIMING_COLUMNS = ["cpu_s"] + [f"{s}_s" for s in STAGES]
REST = "rest of the runs' CPU (set-up, first frame, files)"
WAITING = "waiting for a CPU (other work on the machine)"
DASK = "Dask (cluster start, scheduling, idle tail)"


def stage_seconds(summary):
    """{render_s, track_s, control_s, log_s}: a run's stage medians (µs) × their counts, in s."""
    timing = (summary or {}).get("timing_us") or {}
    out = {}
    for stage in STAGES:
        t = timing.get(stage) or {}
        try:
            out[f"{stage}_s"] = round(float(t["median"]) * int(t["count"]) * 1e-6, 4)
        except (KeyError, TypeError, ValueError):
            out[f"{stage}_s"] = 0.0  # not measured (geometric mode renders nothing; run: no render)
    return out


def _total(rows, key):
    return sum(float(r[key]) for r in rows if r.get(key) not in (None, ""))


def breakdown(rows, elapsed_s, workers, cluster_start_s=0.0):
    """The study's time in seconds and shares of the worker-seconds (elapsed × workers), from the
    runs of this session (``rows``: results with wall_s, cpu_s and the stage columns)."""
    workers = max(int(workers or 1), 1)
    worker_s = max(elapsed_s * workers, 1e-9)
    wall = _total(rows, "wall_s")
    cpu = _total(rows, "cpu_s")
    parts = {s: _total(rows, f"{s}_s") for s in STAGES}
    in_loop = sum(parts.values())
    parts[REST] = max(cpu - in_loop, 0.0)
    parts[WAITING] = max(wall - max(cpu, in_loop), 0.0)
    parts[DASK] = max(worker_s - wall, 0.0)
    return {
        "runs": len(rows),
        "workers": workers,
        "elapsed_s": round(elapsed_s, 2),
        "worker_s": round(worker_s, 2),
        "cluster_start_s": round(cluster_start_s, 2),
        "parts_s": {k: round(v, 2) for k, v in parts.items()},
        "shares": {k: round(v / worker_s, 4) for k, v in parts.items()},
        "run_wall_s": round(wall, 2),
        "run_cpu_s": round(cpu, 2),
        # below 1: the runs waited for a CPU (other work on the machine), wall-clock stages included
        "cpu_per_wall": round(cpu / wall, 3) if wall > 0 else None,
        "per_run_cpu_s": round(cpu / len(rows), 3) if rows else None,
        # what the same runs take on `workers` cores of their own: CPU time only
        "idle_machine_estimate_s": round(cpu / workers, 1),
    }


def format_breakdown(b):
    """The breakdown as the few lines the sweep prints."""
    lines = [f"time: {b['runs']} runs in {b['elapsed_s']:.0f} s on {b['workers']} workers "
             f"({b['worker_s']:.0f} worker-s; cluster start {b['cluster_start_s']:.1f} s)"]
    for k, v in b["parts_s"].items():
        lines.append(f"  {k:<52} {v:9.1f} s  {100 * b['shares'][k]:5.1f} %")
    if b["cpu_per_wall"] is not None:
        lines.append(f"  runs' CPU time {b['run_cpu_s']:.0f} s = {100 * b['cpu_per_wall']:.0f} % of their wall time "
                     f"({b['per_run_cpu_s']:.2f} s a run; on {b['workers']} idle cores about "
                     f"{b['idle_machine_estimate_s'] / 60:.1f} min)")
    return "\n".join(lines)
