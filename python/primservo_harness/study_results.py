"""The tables of a study: DIR/results.csv (one row per run) and DIR/summary.json (the rate with its
95 % Wilson interval, failure classes), as ARCHITECTURE.md's "Studies" defines them."""
from __future__ import annotations

import csv
import json
import math
import os
import platform
from pathlib import Path

from .study_runners import FAILURE_CLASSES
from .study_timing import TIMING_COLUMNS

OUTCOME_COLUMNS = ["converged", "convergence_iteration", "final_err_norm", "pose_error_mm", "pose_error_deg",
                   "tracking_lost", "lost_at", "failure_class", "exit_code", "reason", "wall_s"] + TIMING_COLUMNS
Z95 = 1.959963984540054


def wilson_interval(k, n, z=Z95):
    """95 % Wilson score interval [low, high] of a proportion k/n (n > 0)."""
    if n <= 0:
        return [0.0, 1.0]
    p = k / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return [max(0.0, centre - half), min(1.0, centre + half)]


def value_columns(rows):
    keys = []
    for r in rows:
        for k in r.get("values", {}):
            if k not in keys:
                keys.append(k)
    return keys


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    return v


def write_results_csv(rows, path):
    keys = value_columns(rows)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run"] + keys + ["redraws"] + OUTCOME_COLUMNS)
        for r in rows:
            vals = r.get("values", {})
            w.writerow([r["run"]] + [_cell(vals.get(k)) for k in keys] + [r.get("redraws", 0)]
                       + [_cell(r.get(k)) for k in OUTCOME_COLUMNS])
    return Path(path)


def summarise(rows):
    n = len(rows)
    k = sum(bool(r.get("converged")) for r in rows)
    failures = {c: 0 for c in FAILURE_CLASSES}
    for r in rows:
        c = r.get("failure_class") or ""
        if not r.get("converged"):
            failures[c or "error"] = failures.get(c or "error", 0) + 1
    return {"runs": n, "converged": k, "rate": (k / n) if n else None, "rate_ci95": wilson_interval(k, n),
            "failures": {c: m for c, m in failures.items() if m}}


def write_tables(rows, out, spec, requested, elapsed_s, workers=None, scheduler=None, time_breakdown=None):
    """Writes results.csv and summary.json; returns the summary. ``time_breakdown``
    (study_timing.breakdown of this session's runs) is kept as ``time_breakdown``."""
    out = Path(out)
    previous = 0.0
    try:
        previous = float(json.loads((out / "summary.json").read_text()).get("elapsed_s_total", 0.0))
    except (OSError, ValueError, TypeError):
        pass
    write_results_csv(rows, out / "results.csv")
    summary = summarise(rows)
    walls = [r.get("wall_s") for r in rows if r.get("wall_s") is not None]
    summary.update({
        "requested": requested,
        "complete": len(rows) == requested,
        "spec": str(spec.path),
        "task": spec.base.name,
        "runner": spec.runner,
        "mode": spec.mode,
        "redraws": sum(int(r.get("redraws") or 0) for r in rows),
        "elapsed_s_this_session": round(elapsed_s, 1),
        "elapsed_s_total": round(previous + elapsed_s, 1),
        "run_wall_s_total": round(sum(walls), 1),
        "machine": {"host": platform.node(), "cpus": os.cpu_count(), "platform": platform.platform(),
                    "workers": workers, "scheduler": scheduler or "LocalCluster"},
        "report_map": (spec.raw.get("report") or {}).get("map"),
        "time_breakdown": time_breakdown,
    })
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary
