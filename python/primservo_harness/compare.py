"""``compare-trackers``: primservo's trackers with their default settings against bare ViSP
moving edges set as ViSP's tutorials set them (``tools/bare_me_track``: range 25, threshold
15000, sample step 10, no prediction, no re-detection), from the same init points, on the
same sequences: the harness's hand-held ones (generated under OUT/seq) and the real ones of
Debian's visp-images-data (when installed), against their ground truth.

Per sequence and tracker: frames tracked (of the frames in the sequence), line error
(|Δρ| in px, |Δθ| in degrees; the worst line of a cylinder) and ellipse centre error (px),
median and max over the tracked frames, and the tracked frames further from the ground
truth than ``check.WRONG_OBJECT_PX`` (on another object).
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import check as C
from . import logs as L
from . import taskfile as tf
from .oracle.features import align_line
from .realref import line_features
from .runner import HarnessError, find_primservo, run_primservo

REPO = Path(__file__).resolve().parents[2]
SPECS = Path(__file__).resolve().parent / "specs"
VISP_IMAGES = Path("/usr/share/visp-images-data/ViSP-images")
REAL = [("real-line", "real_line", "line"), ("real-ellipse", "real_ellipse", "ellipse-1"),
        ("real-circle", "real_circle", "mire-2"), ("real-square-edge", "real_square_edge", "mire-2"),
        ("real-dot", "real_dot", "mire-2"), ("real-cube-dot", "real_cube_dot", "cube")]
HANDHELD = ["line", "cylinder", "sphere"]


@dataclass
class Sequence:
    name: str
    task: Path
    images: str
    ground_truth: Path
    frames: int


@dataclass
class Row:
    sequence: str
    tracker: str
    tracked: int
    frames: int
    line_px: tuple = (np.nan, np.nan)     # (median, max)
    line_deg: tuple = (np.nan, np.nan)
    centre_px: tuple = (np.nan, np.nan)
    wrong: int = 0


def find_bare(explicit=None):
    """--bare PATH, else $BARE_ME_TRACK, else the checkout's build/tools/bare_me_track."""
    for cand in (explicit, os.environ.get("BARE_ME_TRACK"), REPO / "build" / "tools" / "bare_me_track"):
        if cand and Path(cand).is_file() and os.access(cand, os.X_OK):
            return Path(cand)
        if cand and cand is explicit:
            raise HarnessError(f"--bare={cand}: not an executable file")
    raise HarnessError("bare_me_track not found: build it (make build) or give --bare PATH")


def generation_stamp(spec):
    """What a generated sequence depends on: its spec and the harness's own code (renderer,
    geometry). A sequence whose stamp differs is made again, so the table is never measured on
    frames an older harness rendered."""
    digest = hashlib.sha256(Path(spec).read_bytes())
    for source in sorted(Path(__file__).parent.rglob("*.py")):
        digest.update(source.read_bytes())
    return digest.hexdigest()


def sequences(out_dir, generate_missing=True):
    """The hand-held sequences (generated into out_dir/seq, again when their spec or the
    harness changed) and the real ones present."""
    from .generate import generate
    seqs = []
    for n in HANDHELD:
        folder = Path(out_dir) / "seq" / n
        spec = SPECS / f"handheld_{n}.yaml"
        stamp_file = folder / "generation.sha256"
        stamp = generation_stamp(spec)
        current = (folder / "ground_truth.csv").exists() and stamp_file.exists() and stamp_file.read_text() == stamp
        if not current:
            if not generate_missing:
                continue
            shutil.rmtree(folder, ignore_errors=True)
            generate(spec, folder)
            stamp_file.write_text(stamp)
        seqs.append(Sequence(f"handheld-{n}", folder / "task.yaml", str(folder / "image.%04d.png"),
                             folder / "ground_truth.csv", len(list(folder.glob("image.*.png")))))
    for name, task, sub in REAL:
        if (VISP_IMAGES / sub).is_dir():
            seqs.append(Sequence(name, REPO / "data" / "tasks" / f"{task}.yaml", str(VISP_IMAGES / sub / "image.%04d.pgm"),
                                 REPO / "data" / "reference" / f"{task}.csv", len(list((VISP_IMAGES / sub).glob("image.*.pgm")))))
    return seqs


def _stats(values):
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return (float(np.median(v)), float(v.max())) if v.size else (np.nan, np.nan)


def _row_from_errors(seq, tracker, tracked_mask, frames, drho_px, dth_deg, dc_px):
    far = (np.nan_to_num(drho_px) > C.WRONG_OBJECT_PX) | (np.nan_to_num(dth_deg) > C.WRONG_OBJECT_DEG) | \
          (np.nan_to_num(dc_px) > C.WRONG_OBJECT_PX)
    t = np.asarray(tracked_mask, bool)
    return Row(seq.name, tracker, int(t.sum()), frames, _stats(drho_px[t]), _stats(dth_deg[t]), _stats(dc_px[t]),
               int((far & t).sum()))


def primservo_row(seq, exe, run_dir):
    """Run `primservo run` with the task's (default) tracker settings and measure it."""
    task = tf.load_task(seq.task)
    run_primservo(exe, "run", seq.task, run_dir, seq.images, extra=["-q"])
    try:
        log = L.read_run(run_dir)
    except L.LogError:
        return Row(seq.name, "primservo (defaults)", 0, seq.frames)
    C.with_ground_truth(log, seq.ground_truth, task.feature_names())
    names, px = task.feature_names(), task.camera.px
    drho, dth = C.line_errors_per_row(log, names)
    dc = C.centre_errors_per_row(log, names)
    return _row_from_errors(seq, "primservo (defaults)", C.tracked_rows(log), seq.frames,
                            drho * px, np.degrees(dth), dc * px)


def _bare_run(bare, kind, images, points):
    init = ",".join(f"{c:.3f}" for p in points for c in p)
    res = subprocess.run([str(bare), kind, "--images", images, "--init", init], capture_output=True, text=True)
    if res.returncode != 0:
        raise HarnessError(f"bare_me_track exited {res.returncode}: {res.stderr.strip()[-200:]}")
    lines = res.stdout.strip().splitlines()
    head = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    return {h: data[:, i] for i, h in enumerate(head)}


def bare_row(seq, bare):
    """Run bare ViSP from the task's init points (a cylinder: one vpMeLine per limb)."""
    task = tf.load_task(seq.task)
    cam, prim = task.camera, task.raw["scene"][0]
    gt = L.read_log_csv(seq.ground_truth)
    gframe = {int(f): j for j, f in enumerate(gt["frame"])}
    init = np.asarray(prim["init"], float)
    kind = prim["type"]
    if kind in ("line", "cylinder"):
        limbs = [("rho", "theta", init[:2])] if kind == "line" else [("rho1", "theta1", init[:2]), ("rho2", "theta2", init[2:4])]
        tracked, drho, dth = None, None, None
        for rk, tk, pts in limbs:
            out = _bare_run(bare, "line", seq.images, pts)
            j = np.array([gframe.get(int(f), -1) for f in out["frame"]])
            er, et = np.full(len(j), np.nan), np.full(len(j), np.nan)
            for i, jj in enumerate(j):
                if out["tracked"][i] and jj >= 0:
                    p = np.array([out["u1"][i], out["v1"][i]])
                    d = np.array([out["u2"][i], out["v2"][i]]) - p
                    rho, th = line_features(p, d, cam, gt[tk][jj])
                    r_gt, t_gt = align_line(gt[rk][jj], gt[tk][jj], rho, th)
                    er[i], et[i] = abs(rho - r_gt) * cam.px, abs(np.degrees(th - t_gt))
            tracked = out["tracked"] > 0 if tracked is None else tracked & (out["tracked"] > 0)
            drho = er if drho is None else np.fmax(drho, er)
            dth = et if dth is None else np.fmax(dth, et)
        return _row_from_errors(seq, "bare ViSP (tutorial)", tracked, seq.frames, drho, dth, np.full(len(drho), np.nan))
    out = _bare_run(bare, "ellipse", seq.images, init)
    xk, yk = ("xc", "yc") if "xc" in gt else ("x", "y")
    dc = np.full(len(out["frame"]), np.nan)
    for i, f in enumerate(out["frame"]):
        jj = gframe.get(int(f), -1)
        if out["tracked"][i] and jj >= 0:
            u, v = cam.to_pixels(gt[xk][jj], gt[yk][jj])
            dc[i] = np.hypot(out["u"][i] - u, out["v"][i] - v)
    nan = np.full(len(dc), np.nan)
    return _row_from_errors(seq, "bare ViSP (tutorial)", out["tracked"] > 0, seq.frames, nan, nan, dc)


def compare(out_dir, primservo=None, bare=None):
    """Rows of the comparison on every available sequence."""
    exe, bare = find_primservo(primservo), find_bare(bare)
    rows = []
    for seq in sequences(out_dir):
        rows.append(primservo_row(seq, exe, Path(out_dir) / "runs" / seq.name))
        rows.append(bare_row(seq, bare))
    return rows


def _pair(stat, digits=2):
    med, mx = stat
    return "–" if not np.isfinite(mx) else f"{med:.{digits}f} / {mx:.{digits}f}"


def format_markdown(rows):
    """The table, as it goes in the README (errors: median / max over the tracked frames)."""
    out = ["| sequence | tracker | frames tracked | line Δρ (px) | line Δθ (°) | ellipse centre (px) | on another object |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        out.append(f"| {r.sequence} | {r.tracker} | {r.tracked}/{r.frames} | {_pair(r.line_px)} | {_pair(r.line_deg)} | "
                   f"{_pair(r.centre_px)} | {r.wrong} |")
    return "\n".join(out)
