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

Every check also states that primservo exited 0, wrote rows, and kept tracking: no loss
and no re-initialisation in summary.json (``losses``, ``reinitialised_frames``) and no
untracked row. Accuracy against the ground truth is measured over the tracked rows only
and says over how many; a tracked row further than ``WRONG_OBJECT_PX`` (or
``WRONG_OBJECT_DEG`` for a line's angle) from the ground truth is counted as tracked on the
wrong object.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import logs as L
from .oracle.features import align_line
from .oracle.task import axis_index

SETTLE = 10
WRONG_OBJECT_PX = 8.0    # a tracked primitive this far from the ground truth follows another object
WRONG_OBJECT_DEG = 5.0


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


def _events(summary, key):
    """Number of entries of a summary list (ints or {frame, iteration} records alike)."""
    value = summary.get(key) if isinstance(summary, dict) else None
    return len(value) if isinstance(value, list) else 0


def tracked_rows(log):
    return np.ones(len(log), bool) if not log.has("tracked") else log.col("tracked") > 0.5


def generic_checks(log, returncode=0, stderr=""):
    out = [Result("primservo exit status", "0", str(returncode) + (f" ({stderr.strip().splitlines()[-1][:60]})"
                  if returncode and stderr.strip() else ""), returncode == 0),
           Result("log rows", "> 0", str(len(log)), len(log) > 0)]
    summary = log.summary if isinstance(log.summary, dict) else {}
    lost = bool(summary.get("tracking_lost", False))
    n_loss, n_reinit = _events(summary, "losses"), _events(summary, "reinitialised_frames")
    n_untracked = int((~tracked_rows(log)).sum()) if len(log) else 0
    parts = []
    if lost:
        parts.append(f"lost at {summary.get('lost_at')}")
    if n_loss:
        parts.append(f"{n_loss} loss{'es' if n_loss > 1 else ''}")
    if n_reinit:
        parts.append(f"{n_reinit} re-initialisation{'s' if n_reinit > 1 else ''}")
    if n_untracked:
        parts.append(f"{n_untracked} untracked row{'s' if n_untracked > 1 else ''}")
    out.append(Result("tracking kept", "no loss, no re-init.", ", ".join(parts) if parts else "kept", not parts))
    return out


def line_errors_per_row(log, names):
    """(|Δρ|, |Δθ|) per row (max over the lines of the scene), gt lines aligned to the
    tracked branch; nan where there is no line."""
    s, gt = log.s, log.gt
    drho, dth = np.full(len(log), np.nan), np.full(len(log), np.nan)
    for i, n in enumerate(names):
        base = n.split(":")[-1]
        if base.startswith("rho") and i + 1 < len(names):
            for k in range(len(log)):
                r, t = align_line(gt[k, i], gt[k, i + 1], s[k, i], s[k, i + 1])
                drho[k] = np.fmax(drho[k], abs(s[k, i] - r))
                dth[k] = np.fmax(dth[k], abs(s[k, i + 1] - t))
    return drho, dth


def _line_errors(log, names):
    """(max |Δρ|, max |Δθ|) over tracked rows."""
    drho, dth = line_errors_per_row(log, names)
    rows = tracked_rows(log) & np.isfinite(drho)
    return (float(drho[rows].max()) if rows.any() else np.nan), (float(dth[rows].max()) if rows.any() else np.nan)


def centre_errors_per_row(log, names):
    """Image-centre error per row (normalised units, max over the scene's spheres and
    ellipses: xc, yc or x, y followed by n20); nan where there is none."""
    s, gt = log.s, log.gt
    err = np.full(len(log), np.nan)
    bases = [n.split(":")[-1] for n in names]
    for i, base in enumerate(bases):
        if (base == "xc" and i + 2 < len(names)) or (base == "x" and i + 2 < len(names) and bases[i + 2] == "n20"):
            err = np.fmax(err, np.hypot(s[:, i] - gt[:, i], s[:, i + 1] - gt[:, i + 1]))
    return err


def over(log):
    """' over N/M tracked rows' for a measured value."""
    return f" ({int(tracked_rows(log).sum())}/{len(log)} rows)"


def wrong_object(log, names, px):
    """Rows marked tracked whose primitive is far from the ground truth (another object)."""
    drho, dth = line_errors_per_row(log, names)
    dc = centre_errors_per_row(log, names)
    far = (np.nan_to_num(drho) * px > WRONG_OBJECT_PX) | (np.degrees(np.nan_to_num(dth)) > WRONG_OBJECT_DEG) | \
          (np.nan_to_num(dc) * px > WRONG_OBJECT_PX)
    bad = np.nonzero(far & tracked_rows(log))[0]
    frames = frame_numbers(log)
    listed = ", ".join(str(int(frames[k])) for k in bad[:8]) + (", ..." if len(bad) > 8 else "")
    return Result("tracked on the wrong object", f"0 rows (> {WRONG_OBJECT_PX:g} px)",
                  f"{len(bad)} rows" + (f" (frames {listed})" if len(bad) else ""), len(bad) == 0)


def first_below(err, iters, bound):
    idx = np.nonzero(err < bound)[0]
    return int(iters[idx[0]]) if idx.size else None


def paper_cylinder(log, task):
    px = task.camera.px
    err, it = log.err_norm, log.iters
    out = []
    conv = first_below(err, it, 1e-3)
    out.append(Result("‖s−s_d‖ < 1e-3 by iteration 200", "< 200", str(conv) if conv is not None else "never",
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


def tracking_lines(log, names, px, tol_px=0.5, tol_deg=0.2):
    if log.gt is None:
        return [Result("tracked vs ground truth", "gt_* columns", "absent", False)]
    drho, dth = _line_errors(log, names)
    return [Result("tracking: max |Δρ|", f"< {tol_px:g} px", _fmt(drho * px, " px") + over(log), bool(drho * px < tol_px)),
            Result("tracking: max |Δθ|", f"< {tol_deg:g}°", _fmt(np.degrees(dth), "°") + over(log),
                   bool(np.degrees(dth) < tol_deg))]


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


def tracking(log, task, tol=None):
    """Tracked features against the ground truth, whatever the primitives, over the tracked
    rows: lines within 0.5 px in ρ and 0.2° in θ, sphere centres within 0.5 px and μ within
    2 %, ellipse centres within 1 px (``tol`` overrides: keys line_px, line_deg, sphere_px,
    ellipse_px, mu_rel);
    and no tracked row on the wrong object."""
    if log.gt is None:
        return [Result("tracked vs ground truth", "gt_* columns", "absent", False)]
    tol = {"line_px": 0.5, "line_deg": 0.2, "sphere_px": 0.5, "ellipse_px": 1.0, "mu_rel": 0.02, **(tol or {})}
    px = task.camera.px
    names = task.feature_names()
    out = []
    rows = tracked_rows(log)
    if not rows.any():
        return [Result("tracked rows", "> 0", "0", False)]
    if any(n.split(":")[-1].startswith("rho") for n in names):
        out += tracking_lines(log, names, px, tol["line_px"], tol["line_deg"])
    s, gt = log.s[rows], log.gt[rows]
    bases = [n.split(":")[-1] for n in names]
    for i, n in enumerate(names):
        label = n.rsplit(":", 1)[0] + ":" if ":" in n else ""
        is_sphere = bases[i] == "xc" and i + 2 < len(names)
        is_ellipse = bases[i] == "x" and i + 2 < len(names) and bases[i + 2] == "n20"
        if not (is_sphere or is_ellipse):
            continue
        bound = tol["sphere_px"] if is_sphere else tol["ellipse_px"]
        dc = float(np.nanmax(np.hypot(s[:, i] - gt[:, i], s[:, i + 1] - gt[:, i + 1])) * px)
        out.append(Result(f"tracking: {label}centre", f"< {bound:g} px", _fmt(dc, " px") + over(log), dc < bound))
        if is_sphere:
            dmu = float(np.nanmax(np.abs(s[:, i + 2] - gt[:, i + 2]) / np.abs(gt[:, i + 2])))
            out.append(Result(f"tracking: {label}μ", f"within {100 * tol['mu_rel']:g} %", _fmt(100 * dmu, " %") + over(log),
                              dmu < tol["mu_rel"]))
    out.append(wrong_object(log, names, px))
    return out


EXPECTATIONS = {"paper-cylinder": paper_cylinder, "paper-sphere": paper_sphere, "tracking": tracking}


def evaluate(log, task, expect=None, returncode=0, stderr="", tol=None):
    """All results for a run's log: generic checks, then the named expectation
    set, or the tracking accuracy when the log has ground truth and no set is named
    (``tol``: the tracking tolerances, see :func:`tracking`)."""
    res = generic_checks(log, returncode, stderr)
    if expect and expect not in EXPECTATIONS:
        raise ValueError(f"--expect: unknown set '{expect}' (expected one of {', '.join(EXPECTATIONS)})")
    if not len(log):
        return res
    if expect == "tracking" or (not expect and log.gt is not None):
        res += tracking(log, task, tol)
    elif expect:
        res += EXPECTATIONS[expect](log, task)
    return res


def frame_numbers(log):
    """The file number (or video index) of every log row: the log's ``frame`` column when it
    has one, else summary.json's ``frames.first`` + ``frames.step`` × iteration, else the
    iteration."""
    if log.has("frame"):
        return log.col("frame").astype(int)
    frames = log.summary.get("frames") if isinstance(log.summary, dict) else None
    if isinstance(frames, dict) and "first" in frames:
        return int(frames["first"]) + int(frames.get("step", 1)) * log.iters
    return log.iters


def with_ground_truth(log, gt_csv, names):
    """Attach ground truth (a ``ground_truth.csv`` with a ``frame`` column and the features
    under their task names, one row per frame) to a `run` log as gt_* and cam_* columns. A
    row is matched by the log's ``frame`` column (the file's number) when it has one, else
    by its iteration; a row whose frame has no ground truth gets nan."""
    cols = L.read_log_csv(gt_csv)
    key = frame_numbers(log)
    frames = cols["frame"].astype(int) if "frame" in cols else np.arange(len(next(iter(cols.values()))))
    where = {int(f): j for j, f in enumerate(frames)}
    idx = np.array([where.get(int(k), -1) for k in key])

    def pick(values):
        return np.where(idx >= 0, values[np.clip(idx, 0, len(values) - 1)], np.nan)

    for i, n in enumerate(names):
        if n not in cols:
            raise L.LogError(f"{gt_csv}: no column '{n}'")
        log.columns[f"gt_{i}"] = pick(cols[n])
    for c in L.CAM:
        if c in cols:
            log.columns[c] = pick(cols[c])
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


def expected_rows(task, mode, images):
    """Rows primservo will log, for the progress line: the images matching a numbered pattern
    (run), else ``control.iterations`` (default 300)."""
    if mode == "run" and images and "%" in str(images):
        import glob
        import re
        n = len(glob.glob(re.sub(r"%0?\d*d", "*", str(images))))
        if n:
            return n
    return int(task.control.get("iterations", 300))


def check(task_path, expect=None, out_dir=None, primservo=None, mode="simulate", images=None,
          ground_truth=None, existing=False, tol=None, extra=(), quiet=True):
    """Run (unless ``existing``) and evaluate; returns (results, run_dir). ``extra``: more
    arguments of primservo (``--first``, ``--step``...). Unless ``quiet``, a progress line on
    stderr every tenth of the rows primservo logs."""
    from . import taskfile as tf
    from .progress import watch_rows
    from .runner import locate_primservo, run_primservo, say_which_primservo

    task = tf.load_task(task_path)
    run_dir = Path(out_dir) if out_dir else Path("out") / "check" / task.name
    rc, err = 0, ""
    if not existing:
        exe, origin = locate_primservo(primservo)
        say_which_primservo("check", exe, origin)
        proc = watch_rows(lambda: run_primservo(exe, mode, task_path, run_dir, images, extra=extra),
                          run_dir / "log.csv", expected_rows(task, mode, images), f"check: {mode}", quiet)
        rc, err = proc.returncode, proc.stderr
    try:
        log = L.read_run(run_dir)
    except L.LogError as exc:
        return [Result("primservo exit status", "0", str(rc), rc == 0),
                Result("log.csv readable", "yes", str(exc), False)], run_dir
    if ground_truth:
        with_ground_truth(log, ground_truth, task.feature_names())
    return evaluate(log, task, expect, rc, err, tol), run_dir
