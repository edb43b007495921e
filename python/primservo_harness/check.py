"""``check TASK.yaml [--expect NAME]``: run primservo, then compare its log with the ground
truth and with stated expectations; a table of expectation / measured / pass.

Built-in expectation sets (the paper's two experiments):

``paper-cylinder`` (§4.1, Fig. 2)
  ‖s − s_d‖ < 1e-3 before iteration 200; in every secondary segment, skipping
  ``SETTLE`` = 10 iterations after each switch, the commanded speed on the segment's
  axis is within 2 % of its velocity and ‖s − s_d‖ < 2e-3; tracked against ground-truth
  lines: |Δρ| · px < 0.5 px and |Δθ| < 0.2° (max over tracked iterations).
``paper-sphere`` (§4.2, Fig. 3)
  final ‖s − s_d‖ < 1e-3; final distance from the camera to the sphere centre
  0.50 ± 0.002 m (cam_tx..cam_tz: the camera in the object frame); sphere centred
  (final |(x_c, y_c)| · px < 0.5 px); tracking: centre within 0.5 px, μ within 2 %.

Every check also states that primservo exited 0, wrote rows, and did not lose tracking.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import logs as L
from .oracle.features import align_line
from .oracle.task import axis_index

SETTLE = 10


@dataclass
class Result:
    name: str
    expected: str
    measured: str
    passed: bool


def _fmt(x, unit=""):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "n/a"
    return f"{x:.4g}{unit}"


def generic_checks(log, returncode=0, stderr=""):
    out = [Result("primservo exit status", "0", str(returncode) + (f" ({stderr.strip().splitlines()[-1][:60]})"
                  if returncode and stderr.strip() else ""), returncode == 0),
           Result("log rows", "> 0", str(len(log)), len(log) > 0)]
    lost = bool(log.summary.get("tracking_lost", False))
    if log.has("tracked") and len(log):
        lost = lost or not bool(log.col("tracked")[-1])
    out.append(Result("tracking kept", "not lost", "lost at " + str(log.summary.get("lost_at")) if lost else "kept",
                      not lost))
    return out


def _line_errors(log, names):
    """(max |Δρ|, max |Δθ|) over tracked rows, gt lines aligned to the tracked branch."""
    s, gt = log.s, log.gt
    rows = np.ones(len(log), bool) if not log.has("tracked") else log.col("tracked") > 0.5
    drho, dth = [], []
    for i, n in enumerate(names):
        base = n.split(":")[-1]
        if base.startswith("rho") and i + 1 < len(names):
            for k in np.nonzero(rows)[0]:
                r, t = align_line(gt[k, i], gt[k, i + 1], s[k, i], s[k, i + 1])
                drho.append(abs(s[k, i] - r))
                dth.append(abs(s[k, i + 1] - t))
    return (max(drho) if drho else np.nan), (max(dth) if dth else np.nan)


def first_below(err, iters, bound):
    idx = np.nonzero(err < bound)[0]
    return int(iters[idx[0]]) if idx.size else None


def paper_cylinder(log, task):
    px = task.camera.px
    err, it = log.err_norm, log.iters
    out = []
    conv = first_below(err, it, 1e-3)
    out.append(Result("‖s−s_d‖ < 1e-3 before it. 200", "< 200", str(conv) if conv is not None else "never",
                      conv is not None and conv < 200))
    segs = L.segments(log, task.raw)
    if not segs:
        out.append(Result("secondary segments", "present", "none found", False))
    v = log.v
    for axis, vel, a, b in segs:
        sel = (it >= a + SETTLE) & (it < b)
        if not sel.any():
            out.append(Result(f"{axis} = {vel:+g} (it {a}-{b})", "rows", "no rows", False))
            continue
        j = axis_index(axis)
        dev = float(np.max(np.abs(v[sel, j] - vel)) / abs(vel))
        out.append(Result(f"{axis} = {vel:+g} m/s (it {a + SETTLE}-{b})", "within 2 %", _fmt(100 * dev, " %"),
                          dev <= 0.02))
        emax = float(np.max(err[sel]))
        out.append(Result(f"‖s−s_d‖ during it {a + SETTLE}-{b}", "< 2e-3", _fmt(emax), emax < 2e-3))
    out += tracking_lines(log, task.feature_names(), px)
    return out


def tracking_lines(log, names, px):
    if log.gt is None:
        return [Result("tracked vs ground truth", "gt_* columns", "absent", False)]
    drho, dth = _line_errors(log, names)
    return [Result("tracking: max |Δρ|", "< 0.5 px", _fmt(drho * px, " px"), bool(drho * px < 0.5)),
            Result("tracking: max |Δθ|", "< 0.2°", _fmt(np.degrees(dth), "°"), bool(np.degrees(dth) < 0.2))]


def paper_sphere(log, task):
    px = task.camera.px
    err = log.err_norm
    out = [Result("final ‖s−s_d‖", "< 1e-3", _fmt(float(err[-1])), bool(err[-1] < 1e-3))]
    sph = next((p for p in task.scene if p["type"] == "sphere"), None)
    cam = log.cam
    if sph is None:
        out.append(Result("sphere in the scene", "yes", "no", False))
    elif cam is None:
        out.append(Result("final camera–centre distance", "cam_t* columns", "absent", False))
    else:
        d = float(np.linalg.norm(cam[-1, :3] - sph["center"]))
        out.append(Result("final camera–centre distance", "0.50 ± 0.002 m", _fmt(d, " m"), abs(d - 0.5) <= 0.002))
    names = [n.split(":")[-1] for n in task.feature_names()]
    if "xc" not in names:
        return out + [Result("sphere features", "xc, yc, mu", "absent", False)]
    i = names.index("xc")
    ref = log.gt if log.gt is not None else log.s
    off = float(np.hypot(ref[-1, i], ref[-1, i + 1]) * px)
    out.append(Result("sphere centred (final)", "< 0.5 px", _fmt(off, " px"), off < 0.5))
    if log.gt is None:
        return out + [Result("tracked vs ground truth", "gt_* columns", "absent", False)]
    rows = np.ones(len(log), bool) if not log.has("tracked") else log.col("tracked") > 0.5
    s, gt = log.s[rows], log.gt[rows]
    dc = float(np.max(np.hypot(s[:, i] - gt[:, i], s[:, i + 1] - gt[:, i + 1])) * px)
    dmu = float(np.max(np.abs(s[:, i + 2] - gt[:, i + 2]) / np.abs(gt[:, i + 2])))
    out.append(Result("tracking: centre", "< 0.5 px", _fmt(dc, " px"), dc < 0.5))
    out.append(Result("tracking: μ", "within 2 %", _fmt(100 * dmu, " %"), dmu < 0.02))
    return out


def tracking(log, task):
    """Tracked features against the ground truth, whatever the primitives: lines
    within 0.5 px in ρ and 0.2° in θ, ellipse centres within 0.5 px, μ within 2 %."""
    if log.gt is None:
        return [Result("tracked vs ground truth", "gt_* columns", "absent", False)]
    px = task.camera.px
    names = task.feature_names()
    out = []
    if any(n.split(":")[-1].startswith("rho") for n in names):
        out += tracking_lines(log, names, px)
    rows = np.ones(len(log), bool) if not log.has("tracked") else log.col("tracked") > 0.5
    s, gt = log.s[rows], log.gt[rows]
    for i, n in enumerate(names):
        prefix, base = (n.rsplit(":", 1) + [""])[:2] if ":" in n else ("", n)
        label = f"{prefix}:" if prefix else ""
        if base == "xc" and i + 2 < len(names):
            dc = float(np.max(np.hypot(s[:, i] - gt[:, i], s[:, i + 1] - gt[:, i + 1])) * px)
            dmu = float(np.max(np.abs(s[:, i + 2] - gt[:, i + 2]) / np.abs(gt[:, i + 2])))
            out.append(Result(f"tracking: {label}centre", "< 0.5 px", _fmt(dc, " px"), dc < 0.5))
            out.append(Result(f"tracking: {label}μ", "within 2 %", _fmt(100 * dmu, " %"), dmu < 0.02))
    return out


EXPECTATIONS = {"paper-cylinder": paper_cylinder, "paper-sphere": paper_sphere, "tracking": tracking}


def evaluate(log, task, expect=None, returncode=0, stderr=""):
    """All results for a run's log: generic checks, then the named expectation
    set, or the tracking accuracy when the log has ground truth and no set is named."""
    res = generic_checks(log, returncode, stderr)
    if expect and expect not in EXPECTATIONS:
        raise ValueError(f"--expect: unknown set '{expect}' (expected one of {', '.join(EXPECTATIONS)})")
    if not len(log):
        return res
    if expect:
        res += EXPECTATIONS[expect](log, task)
    elif log.gt is not None:
        res += tracking(log, task)
    return res


def with_ground_truth(log, gt_csv, names):
    """Attach ground truth (a generated sequence's ground_truth.csv, one row per frame) to a
    `run` log as gt_* and cam_* columns, frame = iteration."""
    cols = L.read_log_csv(gt_csv)
    it = log.iters
    for i, n in enumerate(names):
        if n not in cols:
            raise L.LogError(f"{gt_csv}: no column '{n}'")
        log.columns[f"gt_{i}"] = cols[n][np.clip(it, 0, len(cols[n]) - 1)]
    for c in L.CAM:
        if c in cols:
            log.columns[c] = cols[c][np.clip(it, 0, len(cols[c]) - 1)]
    return log


def format_table(results):
    w0 = max(len("expectation"), *(len(r.name) for r in results))
    w1 = max(len("expected"), *(len(r.expected) for r in results))
    w2 = max(len("measured"), *(len(r.measured) for r in results))
    lines = [f"{'expectation':<{w0}}  {'expected':<{w1}}  {'measured':<{w2}}  pass",
             f"{'-' * w0}  {'-' * w1}  {'-' * w2}  ----"]
    lines += [f"{r.name:<{w0}}  {r.expected:<{w1}}  {r.measured:<{w2}}  {'PASS' if r.passed else 'FAIL'}"
              for r in results]
    n_fail = sum(not r.passed for r in results)
    lines.append(f"{len(results) - n_fail}/{len(results)} passed")
    return "\n".join(lines)


def check(task_path, expect=None, out_dir=None, primservo=None, mode="simulate", images=None,
          ground_truth=None, existing=False):
    """Run (unless ``existing``) and evaluate; returns (results, run_dir)."""
    from . import taskfile as tf
    from .runner import find_primservo, run_primservo

    task = tf.load_task(task_path)
    run_dir = Path(out_dir) if out_dir else Path("out") / "check" / task.name
    rc, err = 0, ""
    if not existing:
        exe = find_primservo(primservo)
        proc = run_primservo(exe, mode, task_path, run_dir, images)
        rc, err = proc.returncode, proc.stderr
    try:
        log = L.read_run(run_dir)
    except L.LogError as exc:
        return [Result("primservo exit status", "0", str(rc), rc == 0),
                Result("log.csv readable", "yes", str(exc), False)], run_dir
    if ground_truth:
        with_ground_truth(log, ground_truth, task.feature_names())
    return evaluate(log, task, expect, rc, err), run_dir
