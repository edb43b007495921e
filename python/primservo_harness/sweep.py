"""``sweep SPEC.yaml [--out DIR] [--jobs N]``: many `primservo simulate` runs over a grid or random
draws, in parallel, collected into one CSV, with summary plots. Resumable: a run whose
``runs/<id>/result.json`` exists is not run again; a failed run is recorded with its reason.

SPEC::

    task: ../data/tasks/cylinder.yaml     # relative to SPEC
    mode: grid                            # or: random (with runs: N, seed: S)
    out: out/sweep-cylinder               # default; --out overrides
    iterations: 300                       # optional control.iterations for every run
    parameters:                           # grid: lists; random: {uniform: [a, b]} | {normal: [m, s]} | list
      initial_offset: [[0, 0, 0, 0, 0, 0], [0.05, 0, 0, 0, 0, 10]]  # added to pose.initial (m, deg)
      noise_sigma: [0, 2, 5]      # render.noise_sigma (grey levels)
      focal_error: [0, 0.05]      # relative: the RENDERER's px, py = (1 + e) x camera.px, py
      radius_error: [0, 0.1]      # relative: the CONTROLLER's radii = (1 + e) x true radii
      dt: [0.04]                  # control.dt
      gain: [0.5, 1.0]            # control.lambda
      set: {control.interaction: [desired, current]}   # any dotted key

Controller vs renderer. The controller uses the task's ``camera`` and ``scene``. To perturb
one against the other, the written task files carry overrides for the RENDERER only:
``render: {camera: {px: .., py: ..}}`` (focal-length error) and ``render: {scene: [{radius: r}, ..]}``
(the true radius per primitive, while ``scene[i].radius`` is the controller's wrong one).
These two keys are assumed of the C++ side (ARCHITECTURE.md does not define them yet):
``render.camera`` overrides the renderer's intrinsics key by key; ``render.scene[i]``
overrides primitive i's keys for rendering (and ground truth) only.
"""
from __future__ import annotations

import copy
import csv
import hashlib
import itertools
import json
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

import numpy as np
import yaml

from . import taskfile as tf
from .runner import run_primservo

RESULT_COLUMNS = ["run", "status", "exit_code", "converged", "convergence_iteration", "final_err_norm",
                  "tracking_lost", "lost_at", "reason", "duration_s"]
PARAMS = ("initial_offset", "noise_sigma", "focal_error", "radius_error", "dt", "gain")


def load_sweep(path):
    path = Path(path)
    try:
        spec = yaml.safe_load(path.read_text())
    except FileNotFoundError as exc:
        raise tf.TaskError(f"{path}: no such sweep spec") from exc
    if not isinstance(spec, dict) or "task" not in spec:
        raise tf.TaskError(f"{path}: task: missing")
    tpath = Path(spec["task"])
    if not tpath.is_absolute():
        tpath = path.parent / tpath
    base = tf.load_task(tpath)
    params = spec.get("parameters") or {}
    unknown = set(params) - set(PARAMS) - {"set"}
    if unknown:
        raise tf.TaskError(f"parameters.{sorted(unknown)[0]}: unknown (expected {', '.join(PARAMS)}, set)")
    return spec, base


def conditions(spec):
    """List of condition dicts (parameter name -> value; 'set' keys flattened as 'set:key')."""
    params = dict(spec.get("parameters") or {})
    sets = params.pop("set", {}) or {}
    axes = {k: v for k, v in params.items()}
    axes.update({f"set:{k}": v for k, v in sets.items()})
    mode = spec.get("mode", "grid")
    if mode == "grid":
        keys = list(axes)
        vals = [v if isinstance(v, list) else [v] for v in axes.values()]
        return [dict(zip(keys, combo)) for combo in itertools.product(*vals)]
    if mode == "random":
        rng = np.random.default_rng(int(spec.get("seed", 1)))
        out = []
        for _ in range(int(spec.get("runs", 20))):
            c = {}
            for k, v in axes.items():
                if isinstance(v, dict) and "uniform" in v:
                    a, b = np.asarray(v["uniform"][0], float), np.asarray(v["uniform"][1], float)
                    c[k] = _plain(rng.uniform(a, b))
                elif isinstance(v, dict) and "normal" in v:
                    m, s = np.asarray(v["normal"][0], float), np.asarray(v["normal"][1], float)
                    c[k] = _plain(rng.normal(m, s))
                elif isinstance(v, list):
                    c[k] = v[int(rng.integers(len(v)))]
                else:
                    c[k] = v
            out.append(c)
        return out
    raise tf.TaskError(f"mode: expected grid or random, got {mode!r}")


def _plain(x):
    x = np.asarray(x)
    return float(x) if x.ndim == 0 else [float(v) for v in x]


def run_id(cond):
    return hashlib.sha1(json.dumps(cond, sort_keys=True).encode()).hexdigest()[:10]


def apply_condition(base_raw, cond, iterations=None):
    """The task dict of one run (see the module doc for what each parameter changes)."""
    raw = copy.deepcopy(base_raw)
    render = raw.setdefault("render", {}) or {}
    raw["render"] = render
    for k, v in cond.items():
        if k == "initial_offset":
            init = np.asarray(raw["pose"]["initial"], float) + np.asarray(v, float)
            raw["pose"]["initial"] = [float(x) for x in init]
        elif k == "noise_sigma":
            render["noise_sigma"] = float(v)
        elif k == "focal_error":
            cam = raw.get("camera") or {}
            render["camera"] = {"px": float(cam.get("px", 800)) * (1 + float(v)),
                                "py": float(cam.get("py", 800)) * (1 + float(v))}
        elif k == "radius_error":
            rs = []
            for p in raw["scene"]:
                if "radius" in p:
                    rs.append({"radius": float(p["radius"])})
                    p["radius"] = float(p["radius"]) * (1 + float(v))
                else:
                    rs.append({})
            render["scene"] = rs
        elif k == "dt":
            raw.setdefault("control", {})["dt"] = float(v)
        elif k == "gain":
            raw.setdefault("control", {})["lambda"] = float(v)
        elif k.startswith("set:"):
            tf.set_key(raw, k[4:], v)
    if iterations:
        raw.setdefault("control", {})["iterations"] = int(iterations)
    return raw


def _one_run(exe, task_path, run_dir, timeout):
    t0 = time.time()
    proc = run_primservo(exe, "simulate", task_path, run_dir, timeout=timeout)
    res = {"exit_code": proc.returncode, "duration_s": round(time.time() - t0, 3)}
    summ = {}
    sp = run_dir / "summary.json"
    if sp.exists():
        try:
            summ = json.loads(sp.read_text())
        except json.JSONDecodeError:
            summ = {}
    for k in ("converged", "convergence_iteration", "final_err_norm", "tracking_lost", "lost_at"):
        res[k] = summ.get(k)
    if proc.returncode == 0 and summ:
        res["status"] = "ok"
        res["reason"] = summ.get("reason") or ""
    else:
        res["status"] = "failed"
        last = (proc.stderr or "").strip().splitlines()
        res["reason"] = (summ.get("reason") or (last[-1] if last else "")
                         or f"exit {proc.returncode}" + ("" if summ else ", no summary.json"))[:200]
    return res


def _progress(done, total, failed, stream=None):
    stream = stream or sys.stderr
    w = 30
    k = int(w * done / max(total, 1))
    stream.write(f"\rsweep [{'#' * k}{'.' * (w - k)}] {done}/{total} ({failed} failed)")
    if done == total:
        stream.write("\n")
    stream.flush()


def sweep(spec_path, exe, out_dir=None, jobs=None, timeout=600, progress=True):
    """Run the sweep; returns (results CSV path, list of rows)."""
    spec, base = load_sweep(spec_path)
    out = Path(out_dir or spec.get("out") or Path("out") / f"sweep-{base.name}")
    (out / "runs").mkdir(parents=True, exist_ok=True)
    conds = conditions(spec)
    todo, rows = [], {}
    for c in conds:
        rid = run_id(c)
        rdir = out / "runs" / rid
        rj = rdir / "result.json"
        if rj.exists():
            rows[rid] = json.loads(rj.read_text())
            continue
        rdir.mkdir(parents=True, exist_ok=True)
        tpath = tf.write_task(apply_condition(base.raw, c, spec.get("iterations")), rdir / "task.yaml")
        todo.append((rid, c, rdir, tpath))
    jobs = jobs or os.cpu_count() or 1
    done, failed = len(rows), 0
    if progress:
        _progress(done, len(conds), failed)
    with ThreadPoolExecutor(max_workers=jobs) as ex:
        futs = {ex.submit(_one_run, exe, tp, rd / "run", timeout): (rid, c, rd) for rid, c, rd, tp in todo}
        for f in as_completed(futs):
            rid, c, rd = futs[f]
            try:
                res = f.result()
            except Exception as exc:  # a harness-side failure is recorded too, never dropped
                res = {"status": "failed", "exit_code": None, "reason": f"{type(exc).__name__}: {exc}"[:200]}
            res.update({"run": rid, "condition": c})
            (rd / "result.json").write_text(json.dumps(res, indent=1))
            rows[rid] = res
            done += 1
            failed += res["status"] != "ok"
            if progress:
                _progress(done, len(conds), failed)
    ordered = [rows[run_id(c)] for c in conds]
    csv_path = write_results(ordered, out / "results.csv")
    try:
        plot_summary(ordered, out / "summary.png")
    except Exception as exc:  # plots are a convenience; the CSV is the result
        print(f"sweep: summary plot failed: {exc}", file=sys.stderr)
    return csv_path, ordered


def _cond_columns(rows):
    keys = []
    for r in rows:
        for k in r.get("condition", {}):
            if k not in keys:
                keys.append(k)
    return keys


def write_results(rows, path):
    keys = _cond_columns(rows)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(RESULT_COLUMNS[:1] + keys + RESULT_COLUMNS[1:])
        for r in rows:
            c = r.get("condition", {})
            w.writerow([r.get("run")] + [json.dumps(c.get(k)) if isinstance(c.get(k), list) else c.get(k) for k in keys]
                       + ["" if r.get(k) is None else r.get(k) for k in RESULT_COLUMNS[1:]])
    return Path(path)


def plot_summary(rows, path):
    """Per varied parameter: convergence rate, iterations to converge, final error."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [k for k in _cond_columns(rows) if len({json.dumps(r["condition"].get(k)) for r in rows}) > 1] or ["all"]
    fig, axes = plt.subplots(len(keys), 3, figsize=(13, 3.2 * len(keys)), squeeze=False)
    for i, k in enumerate(keys):
        labels = sorted({json.dumps(r["condition"].get(k)) if k != "all" else "all" for r in rows})
        groups = {lab: [r for r in rows if (json.dumps(r["condition"].get(k)) if k != "all" else "all") == lab]
                  for lab in labels}
        rate = [np.mean([bool(r.get("converged")) and r.get("status") == "ok" for r in g]) for g in groups.values()]
        its = [[r["convergence_iteration"] for r in g if r.get("convergence_iteration") is not None] for g in groups.values()]
        fin = [[r["final_err_norm"] for r in g if r.get("final_err_norm") is not None] for g in groups.values()]
        x = np.arange(len(labels))
        axes[i, 0].bar(x, rate)
        axes[i, 0].set_ylim(0, 1.05)
        axes[i, 0].set_ylabel("convergence rate")
        axes[i, 1].boxplot([v if v else [np.nan] for v in its], positions=x)
        axes[i, 1].set_ylabel("iterations to converge")
        axes[i, 2].boxplot([v if v else [np.nan] for v in fin], positions=x)
        axes[i, 2].set_yscale("log")
        axes[i, 2].set_ylabel("final ‖s − s_d‖")
        for ax in axes[i]:
            ax.set_xticks(x)
            ax.set_xticklabels(labels, rotation=20, fontsize=7)
            ax.set_xlabel(k)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return fig
