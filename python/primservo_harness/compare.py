"""``compare-trackers``: primservo's trackers with their default settings against bare ViSP
moving edges set as ViSP's tutorials set them (``tools/bare_me_track``: range 25, threshold
15000, sample step 10, no prediction, no re-detection), from the same init points, on the
same sequences: the harness's hand-held ones (generated under OUT/seq) and the real ones of
Debian's visp-images-data (when installed), against their ground truth.

With ``variants`` N > 0 it also makes N variants of each hand-held spec (its legs shuffled,
each leg's direction turned by a multiple of 45°, another noise and texture seed: paths the
trackers were not tuned on; ``variant_spec``) and adds one row per primitive and tracker over
all of them. With ``step`` N > 1 both trackers read every Nth frame (N times the image motion
of the recordings).

Per sequence and tracker: frames tracked (of the frames in the sequence), line error
(|Δρ| in px, |Δθ| in degrees; the worst line of a cylinder) and ellipse centre error (px),
median and max over the tracked frames, the tracked frames more than ``OFF_PX`` (1 px) off
the ground truth (line ρ or ellipse centre), and those further from it than
``check.WRONG_OBJECT_PX`` (on another object).
"""
from __future__ import annotations

import copy
import hashlib
import os
import random
import shutil
import subprocess
from dataclasses import dataclass
from typing import Optional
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
OFF_PX = 1.0  # a tracked frame this far off (line ρ, ellipse centre) is counted: twice the line accuracy
VISP_IMAGES = Path("/usr/share/visp-images-data/ViSP-images")
REAL = [("real-line", "real_line", "line"), ("real-ellipse", "real_ellipse", "ellipse-1"),
        ("real-circle", "real_circle", "mire-2"), ("real-square-edge", "real_square_edge", "mire-2"),
        ("real-dot", "real_dot", "mire-2"), ("real-cube-dot", "real_cube_dot", "cube"),
        ("real-cylinder", "real_cylinder", "mbt/cube"),
        ("real-castel-platform", "real_castel_platform", "mbt-depth/castel/castel"),
        ("real-sheet-edge", "real_sheet_edge", "mbt/cube")]
REAL_LAST = {"real-sheet-edge": 170}  # the last file number a real sequence's reference covers, when not all
REAL_PATTERN = {"mbt/cube": "image%04d.pgm", "mbt-depth/castel/castel": "image_%04d.pgm"}  # when not image.%04d.pgm
HANDHELD = ["line", "cylinder", "sphere"]


@dataclass
class Sequence:
    name: str
    task: Path
    images: str
    ground_truth: Path
    frames: int
    step: int = 1  # every step-th file is read; frames counts those read
    last: Optional[int] = None  # the last file number read (None: to the end)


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
    off: int = 0  # tracked frames more than OFF_PX off (wrong ones among them)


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


def variant_spec(name, index):
    """Variant `index` (1, 2, …) of the shipped hand-held spec of `name`: the same scene and
    render, its legs in another order, each turned by a multiple of 45°, the render seed
    5000 + index. The same index gives the same variant."""
    import yaml
    spec = yaml.safe_load((SPECS / f"handheld_{name}.yaml").read_text())
    rng = random.Random(f"{name}-{index}")
    out = copy.deepcopy(spec)
    out["name"] = f"handheld-{name}-variant-{index}"
    legs = out["trajectory"]["segments"][0]["legs"]
    rng.shuffle(legs)
    for leg in legs:
        leg[2] = (leg[2] + 45 * rng.randrange(8)) % 360
    out["render"]["seed"] = 5000 + index
    return out


def _generated(folder, spec_path, generate_missing):
    """The sequence of spec_path in folder, generated again when the spec or the harness changed."""
    from .generate import generate
    stamp_file = folder / "generation.sha256"
    stamp = generation_stamp(spec_path)
    current = (folder / "ground_truth.csv").exists() and stamp_file.exists() and stamp_file.read_text() == stamp
    if not current:
        if not generate_missing:
            return None
        shutil.rmtree(folder, ignore_errors=True)
        generate(spec_path, folder)
        stamp_file.write_text(stamp)
    return folder


def variant_sequences(out_dir, count, first=1):
    """{primitive: [Sequence, …]}: `count` variants of each hand-held spec, numbers `first` …
    `first` + count − 1, under out_dir/variants."""
    import yaml
    found = {}
    for n in HANDHELD:
        for i in range(first, first + count):
            base = Path(out_dir) / "variants" / f"{n}_{i}"
            base.mkdir(parents=True, exist_ok=True)
            spec_path = base / "spec.yaml"
            text = yaml.safe_dump(variant_spec(n, i), sort_keys=False)
            if not spec_path.exists() or spec_path.read_text() != text:
                spec_path.write_text(text)
            folder = _generated(base / "seq", spec_path, True)
            found.setdefault(n, []).append(Sequence(f"{n}-variant-{i}", folder / "task.yaml", str(folder / "image.%04d.png"),
                                                    folder / "ground_truth.csv", len(list(folder.glob("image.*.png")))))
    return found


def _every_nth(step):
    return {2: "every 2nd frame", 3: "every 3rd frame"}.get(step, f"every {step}th frame")


def every(seqs, step):
    """The sequences read every step-th frame (their frame counts those read)."""
    if step == 1:
        return list(seqs)
    return [Sequence(f"{s.name} ({_every_nth(step)})", s.task, s.images, s.ground_truth, len(range(0, s.frames, step)), step,
                     s.last) for s in seqs]


def sequences(out_dir, generate_missing=True):
    """The hand-held sequences (generated into out_dir/seq, again when their spec or the
    harness changed) and the real ones present."""
    seqs = []
    for n in HANDHELD:
        folder = _generated(Path(out_dir) / "seq" / n, SPECS / f"handheld_{n}.yaml", generate_missing)
        if folder is None:
            continue
        seqs.append(Sequence(f"handheld-{n}", folder / "task.yaml", str(folder / "image.%04d.png"),
                             folder / "ground_truth.csv", len(list(folder.glob("image.*.png")))))
    for name, task, sub in REAL:
        if (VISP_IMAGES / sub).is_dir():
            pattern = REAL_PATTERN.get(sub, "image.%04d.pgm")
            frames = len(list((VISP_IMAGES / sub).glob(pattern.replace("%04d", "[0-9]" * 4))))
            last = REAL_LAST.get(name)
            if last is not None:
                frames = min(frames, last + 1)  # these sequences number their files from 0
            seqs.append(Sequence(name, REPO / "data" / "tasks" / f"{task}.yaml", str(VISP_IMAGES / sub / pattern),
                                 REPO / "data" / "reference" / f"{task}.csv", frames, last=last))
    return seqs


def _stats(values):
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return (float(np.median(v)), float(v.max())) if v.size else (np.nan, np.nan)


def _row_from_errors(seq, tracker, tracked_mask, frames, drho_px, dth_deg, dc_px):
    far = (np.nan_to_num(drho_px) > C.WRONG_OBJECT_PX) | (np.nan_to_num(dth_deg) > C.WRONG_OBJECT_DEG) | \
          (np.nan_to_num(dc_px) > C.WRONG_OBJECT_PX)
    off = (np.nan_to_num(drho_px) > OFF_PX) | (np.nan_to_num(dc_px) > OFF_PX)
    t = np.asarray(tracked_mask, bool)
    return Row(seq.name, tracker, int(t.sum()), frames, _stats(drho_px[t]), _stats(dth_deg[t]), _stats(dc_px[t]),
               int((far & t).sum()), int(((off | far) & t).sum()))


@dataclass
class Errors:
    """Per frame of one run: tracked, line |Δρ| (px), |Δθ| (°), centre (px); NaN where none."""
    tracked: np.ndarray
    rho_px: np.ndarray
    theta_deg: np.ndarray
    centre_px: np.ndarray

    @staticmethod
    def concatenate(parts):
        return Errors(*(np.concatenate([getattr(p, f) for p in parts]) for f in ("tracked", "rho_px", "theta_deg", "centre_px")))


def _row(seq, tracker, errors, frames=None):
    return _row_from_errors(seq, tracker, errors.tracked, seq.frames if frames is None else frames,
                            errors.rho_px, errors.theta_deg, errors.centre_px)


def primservo_errors(seq, exe, run_dir):
    """Run `primservo run` with the task's (default) tracker settings and measure it."""
    task = tf.load_task(seq.task)
    run_primservo(exe, "run", seq.task, run_dir, seq.images,
                  extra=["-q", *(["--step", str(seq.step)] if seq.step > 1 else []),
                         *(["--last", str(seq.last)] if seq.last is not None else [])])
    try:
        log = L.read_run(run_dir)
    except L.LogError:
        nan = np.full(0, np.nan)
        return Errors(np.zeros(0, bool), nan, nan, nan)
    C.with_ground_truth(log, seq.ground_truth, task.feature_names())
    names, px = task.feature_names(), task.camera.px
    drho, dth = C.line_errors_per_row(log, names)
    dc = C.centre_errors_per_row(log, names)
    return Errors(np.asarray(C.tracked_rows(log), bool), drho * px, np.degrees(dth), dc * px)


def primservo_row(seq, exe, run_dir):
    return _row(seq, "primservo (defaults)", primservo_errors(seq, exe, run_dir))


def _bare_run(bare, kind, images, points, step=1, last=None):
    init = ",".join(f"{c:.3f}" for p in points for c in p)
    res = subprocess.run([str(bare), kind, "--images", images, "--init", init, "--step", str(step),
                          *(["--last", str(last)] if last is not None else [])],
                         capture_output=True, text=True)
    if res.returncode != 0:
        raise HarnessError(f"bare_me_track exited {res.returncode}: {res.stderr.strip()[-200:]}")
    lines = res.stdout.strip().splitlines()
    head = lines[0].split(",")
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    return {h: data[:, i] for i, h in enumerate(head)}


def bare_row(seq, bare):
    return _row(seq, "bare ViSP (tutorial)", bare_errors(seq, bare))


def bare_errors(seq, bare):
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
            out = _bare_run(bare, "line", seq.images, pts, seq.step, seq.last)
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
        return Errors(np.asarray(tracked, bool), drho, dth, np.full(len(drho), np.nan))
    out = _bare_run(bare, "ellipse", seq.images, init, seq.step, seq.last)
    xk, yk = ("xc", "yc") if "xc" in gt else ("x", "y")
    dc = np.full(len(out["frame"]), np.nan)
    for i, f in enumerate(out["frame"]):
        jj = gframe.get(int(f), -1)
        if out["tracked"][i] and jj >= 0:
            u, v = cam.to_pixels(gt[xk][jj], gt[yk][jj])
            dc[i] = np.hypot(out["u"][i] - u, out["v"][i] - v)
    nan = np.full(len(dc), np.nan)
    return Errors(out["tracked"] > 0, nan, nan, dc)


def _in_view(seq):
    """Frames read of a generated sequence with at least half of the primitive's contour in the image."""
    gt = L.read_log_csv(seq.ground_truth)
    return int(np.sum(np.asarray(gt["visible"])[::seq.step] >= 0.5)) if "visible" in gt else seq.frames


def _padded(errors, frames):
    """A run's errors over every frame of its sequence (a run that stopped early: untracked after)."""
    n = len(errors.tracked)
    if n >= frames:
        return Errors(errors.tracked[:frames], errors.rho_px[:frames], errors.theta_deg[:frames], errors.centre_px[:frames])
    pad = frames - n
    return Errors(np.concatenate([errors.tracked, np.zeros(pad, bool)]),
                  *(np.concatenate([getattr(errors, f), np.full(pad, np.nan)]) for f in ("rho_px", "theta_deg", "centre_px")))


def resized_real(out_dir, scale):
    """The real sequences present, every frame resized by `scale` into out_dir/size<scale>/
    (resized.py: the camera and the init points scaled, the reference unchanged)."""
    from .resized import resize_sequence
    seqs = []
    for s in sequences(out_dir, generate_missing=False):
        if not s.name.startswith("real-"):
            continue
        task, images = resize_sequence(s.task, s.images, scale, Path(out_dir) / f"size{scale:g}" / s.name)
        seqs.append(Sequence(f"{s.name} (at {scale:g}× size)", task, images, s.ground_truth, s.frames, s.step, s.last))
    return seqs


def degraded_real(out_dir, degradation):
    """The real sequences present, every frame degraded (degraded.py) into
    out_dir/<degradation>/, the task and the reference unchanged."""
    from .degraded import degrade_sequence
    seqs = []
    for s in sequences(out_dir, generate_missing=False):
        if not s.name.startswith("real-"):
            continue
        images = degrade_sequence(s.images, degradation, Path(out_dir) / degradation.suffix / s.name)
        seqs.append(Sequence(f"{s.name} ({degradation.label})", s.task, images, s.ground_truth, s.frames, s.step, s.last))
    return seqs


def output_suffix(step=1, scale=1.0, degradation=None):
    """What a run folder's and a table's name carry for a step, a size and a degradation:
    '', '_step3', '_size0.5', '_noise8'."""
    return ((f"_size{scale:g}" if scale != 1 else "") + (f"_{degradation.suffix}" if degradation else "") +
            (f"_step{step}" if step != 1 else ""))


def compare(out_dir, primservo=None, bare=None, variants=0, first_variant=1, step=1, scale=1.0, degradation=None):
    """Rows of the comparison on every available sequence, then (variants > 0) one row per
    primitive and tracker over its hand-held variants (numbers first_variant … on: others
    than those a change was tuned on); every step-th frame read. With `scale` other than 1,
    only the real sequences, every frame resized by it (resized_real), and no variants; with a
    `degradation` (degraded.Degradation), only the real sequences as that camera records them."""
    exe, bare = find_primservo(primservo), find_bare(bare)
    if scale != 1 and variants > 0:
        raise HarnessError("--resize applies to the real sequences only: not with --variants")
    if degradation is not None and (variants > 0 or scale != 1):
        raise HarnessError("--degrade applies to the real sequences at their own size only: not with --variants "
                           "or --resize")
    rows = []
    runs = Path(out_dir) / f"runs{output_suffix(step, scale, degradation)}"
    if degradation is not None:
        chosen = degraded_real(out_dir, degradation)
    else:
        chosen = sequences(out_dir) if scale == 1 else resized_real(out_dir, scale)
    for seq in every(chosen, step):
        rows.append(primservo_row(seq, exe, runs / seq.name))
        rows.append(bare_row(seq, bare))
    if variants > 0:
        for name, seqs in variant_sequences(out_dir, variants, first_variant).items():
            seqs = every(seqs, step)
            frames = sum(s.frames for s in seqs)
            label = Sequence(f"handheld-{name} ({len(seqs)} variants, {sum(_in_view(s) for s in seqs)} frames half in view"
                             f"{'' if step == 1 else ', ' + _every_nth(step)})",
                             seqs[0].task, "", seqs[0].ground_truth, frames)
            ours = [_padded(primservo_errors(s, exe, runs / "variants" / s.name), s.frames) for s in seqs]
            theirs = [_padded(bare_errors(s, bare), s.frames) for s in seqs]
            rows.append(_row(label, "primservo (defaults)", Errors.concatenate(ours)))
            rows.append(_row(label, "bare ViSP (tutorial)", Errors.concatenate(theirs)))
    return rows


def format_cameras_markdown(tables):
    """One table over several degradations ({Degradation: rows of compare()}): a row per real
    sequence and tracker, a column per degradation, each cell the frames tracked, the worst
    tracked frame's error (line Δρ or ellipse centre, px) and how many were on another object,
    when any."""
    names = list(tables)
    out = ["| sequence | tracker | " + " | ".join(d.label for d in names) + " |",
           "| --- | --- | " + " | ".join("---" for _ in names) + " |"]
    first = tables[names[0]]
    for i, r in enumerate(first):
        sequence = r.sequence.rsplit(" (", 1)[0]  # without the degradation's label
        cells = []
        for d in names:
            row = tables[d][i]
            worst = np.nanmax([row.line_px[1], row.centre_px[1]]) if row.tracked else np.nan
            cells.append(f"{row.tracked}/{row.frames}" + (f", ≤ {worst:.2f} px" if np.isfinite(worst) else "") +
                         (f", {row.wrong} on another object" if row.wrong else ""))
        out.append(f"| {sequence} | {r.tracker} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def _pair(stat, digits=2):
    med, mx = stat
    return "–" if not np.isfinite(mx) else f"{med:.{digits}f} / {mx:.{digits}f}"


def format_markdown(rows):
    """The table, as it goes in the README (errors: median / max over the tracked frames)."""
    out = ["| sequence | tracker | frames tracked | line Δρ (px) | line Δθ (°) | ellipse centre (px) | tracked > 1 px off "
           "| on another object |",
           "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        out.append(f"| {r.sequence} | {r.tracker} | {r.tracked}/{r.frames} | {_pair(r.line_px)} | {_pair(r.line_deg)} | "
                   f"{_pair(r.centre_px)} | {r.off} | {r.wrong} |")
    return "\n".join(out)
