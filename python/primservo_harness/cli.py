"""``primservo-harness``: the command line of the harness (parsing only; logic lives in the modules).

Subcommands: generate, check, reference, compare-trackers, castle-edges, plot, view, sweep, report, linkage. The long
ones (generate, check, plot, view, sweep) print progress lines on stderr; ``--quiet`` turns them off. Known errors (bad files, bad config,
no executable) print one line and exit 2; failed checks exit 1.
"""
from __future__ import annotations

import argparse
import json
import sys

from .logs import LogError
from .realref import ReferenceFitError
from .runner import HarnessError
from .taskfile import TaskError


def _generate(a):
    from .generate import generate
    res = generate(a.spec, a.out, workers=a.workers, frames=a.frames, quiet=a.quiet)
    print(f"{res['frames']} frames -> {res['pattern']}\nground truth: {res['ground_truth']}\ntask: {res['task']}")
    return 0


def _check(a):
    from .check import check, format_table
    results, run_dir = check(a.task, a.expect, a.out, a.primservo, a.mode, a.images, a.ground_truth, a.existing,
                             quiet=a.quiet)
    print(f"run: {run_dir}")
    print(format_table(results))
    return 0 if all(r.passed for r in results) else 1


def _reference(a):
    from .realref import make_reference, read_frames
    from .taskfile import load_task
    rows = make_reference(load_task(a.task), read_frames(a.images, a.first, a.last), a.out, dark=a.dark, edge=a.edge,
                          faint=a.faint)
    print(f"{a.out}: {len(rows)} frames ({rows[0]['frame']}-{rows[-1]['frame']})")
    return 0


def _compare(a):
    from pathlib import Path
    from .compare import compare, format_markdown, output_suffix
    if a.variants < 0:
        raise SystemExit("compare-trackers: --variants must be 0 or more")
    if a.variants_from < 1:
        raise SystemExit("compare-trackers: --variants-from must be 1 or more")
    if a.step < 1:
        raise SystemExit("compare-trackers: --step must be 1 or more")
    if not a.resize > 0:
        raise SystemExit("compare-trackers: --resize must be positive")
    if a.resize != 1 and a.variants > 0:
        raise SystemExit("compare-trackers: --resize applies to the real sequences only: not with --variants")
    degradations = []
    if a.degrade:
        from .degraded import parse_degradation
        from .runner import HarnessError
        try:
            degradations = [parse_degradation(d) for d in a.degrade]
        except HarnessError as e:
            raise SystemExit(f"compare-trackers: {e}") from None
        if a.variants > 0 or a.resize != 1:
            raise SystemExit("compare-trackers: --degrade applies to the real sequences at their own size only: "
                             "not with --variants or --resize")
        if len(set(degradations)) != len(degradations):
            raise SystemExit("compare-trackers: the same --degrade twice")
    Path(a.out).mkdir(parents=True, exist_ok=True)
    if len(degradations) > 1:
        from .compare import format_cameras_markdown
        tables = {}
        for d in degradations:
            tables[d] = compare(a.out, a.primservo, a.bare, 0, a.variants_from, a.step, 1.0, d)
            (Path(a.out) / f"compare{output_suffix(a.step, 1.0, d)}.md").write_text(format_markdown(tables[d]) + "\n")
        table = format_cameras_markdown(tables)
        (Path(a.out) / f"compare_cameras{output_suffix(a.step)}.md").write_text(table + "\n")
        print(table)
        print("frames tracked (on another object); each degradation's errors: OUT/compare_KINDVALUE.md")
        return 0
    degradation = degradations[0] if degradations else None
    table = format_markdown(compare(a.out, a.primservo, a.bare, a.variants, a.variants_from, a.step, a.resize,
                                    degradation))
    (Path(a.out) / f"compare{output_suffix(a.step, a.resize, degradation)}.md").write_text(table + "\n")
    print(table)
    print("errors: median / max over the tracked frames")
    return 0


def _castle_edges(a):
    from pathlib import Path
    from . import castle_simu as cs
    if a.min_px < 2:
        raise SystemExit("castle-edges: --min-px must be 2 or more")
    folder = Path(a.folder) if a.folder else cs.FOLDER
    if not (folder / "CameraPose").is_dir():
        raise SystemExit(f"castle-edges: {folder} holds no CameraPose/: install Debian's visp-images-data")
    table = cs.format_markdown(cs.track_every_edge(a.out, a.primservo, folder, a.min_px))
    Path(a.out).mkdir(parents=True, exist_ok=True)
    (Path(a.out) / "castle_edges.md").write_text(table + "\n")
    print(table)
    print("errors against the model's edge projected with each frame's pose, over the tracked frames")
    return 0


def _plot(a):
    from .plot import plot_runs
    paths, _, _ = plot_runs(a.run_dir, a.labels, a.out, a.task, a.style, a.format, quiet=a.quiet)
    for p in paths:
        print(p)
    return 0


def _view(a):
    from .view import view
    print(view(a.dir, a.out, a.every, quiet=a.quiet))
    return 0


def _sweep(a):
    from .sweep import sweep
    summary, interrupted = sweep(a.spec, a.out, workers=a.workers, scheduler=a.scheduler, runs=a.runs,
                                 exe=a.primservo, quiet=a.quiet)
    lo, hi = summary["rate_ci95"]
    rate = summary["rate"]
    print(f"{summary['converged']}/{summary['runs']} converged"
          + ("" if rate is None else f" ({100 * rate:.1f} %, 95 % CI {100 * lo:.1f}-{100 * hi:.1f} %)")
          + (f"; failures {summary['failures']}" if summary["failures"] else ""))
    return 130 if interrupted else 0


def _report(a):
    from .study_report import write_report
    print(write_report(a.dir))
    return 0


def _linkage(a):
    from .oracle import linkage
    from .oracle import scene as S
    from .taskfile import load_task
    task = load_task(a.task)
    if task.desired is None:
        raise TaskError("pose.desired: missing (the linkage is computed at s_d)")
    s_d = S.scene_features(task.scene, task.desired)
    out = linkage.analyse(S.scene_interaction(task.scene, task.desired, s_d))
    if a.json:
        print(json.dumps(out))
    else:
        print(f"rank {out['rank']}, linkage {out['linkage']}")
        for m in out["free_motions"]:
            print(f"  free: {m}")
    return 0


def build_parser():
    ap = argparse.ArgumentParser(prog="primservo-harness", description="Check, plot and stress primservo from the outside.")
    sub = ap.add_subparsers(dest="cmd", required=True)

    g = sub.add_parser("generate", help="render a synthetic sequence with ground truth and a task file")
    g.add_argument("spec", help="sequence spec (YAML: task, trajectory, render; see generate.py)")
    g.add_argument("--out", required=True, help="folder for image.%%04d.png, ground_truth.csv, task.yaml")
    g.add_argument("--workers", type=int, default=None, help="processes (default: cores)")
    g.add_argument("--frames", type=int, default=None, help="keep only the first N frames")
    g.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    g.set_defaults(func=_generate)

    c = sub.add_parser("check", help="run primservo and check its log against expectations")
    c.add_argument("task", help="task file (YAML) to run and check")
    c.add_argument("--expect", choices=["paper-cylinder", "paper-sphere", "tracking"], default=None,
                   help="expectation set (default: the tracking accuracy when there is ground truth)")
    c.add_argument("--out", default=None, help="run folder (default out/check/<name>)")
    c.add_argument("--primservo", default=None, help="executable (default $PRIMSERVO, then PATH)")
    c.add_argument("--mode", choices=["simulate", "run"], default="simulate")
    c.add_argument("--images", default=None, help="image pattern for --mode run")
    c.add_argument("--ground-truth", default=None, help="ground_truth.csv of a generated sequence (run mode)")
    c.add_argument("--existing", action="store_true", help="check the logs already in --out, do not run")
    c.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    c.set_defaults(func=_check)

    r = sub.add_parser("reference", help="ground truth of a real sequence by an independent OpenCV fit")
    r.add_argument("task", help="task with one line, ellipse or cylinder and its init points in the first frame")
    r.add_argument("--images", required=True, help="numbered pattern, e.g. 'dir/image.%%04d.pgm'")
    r.add_argument("--out", required=True, help="CSV to write")
    r.add_argument("--first", type=int, default=None)
    r.add_argument("--last", type=int, default=None)
    r.add_argument("--dark", action="store_true",
                   help="the line is the side of a dark object on a light one, or the cylinder is darker than "
                        "what lies around it (default: a bright object)")
    r.add_argument("--edge", action="store_true",
                   help="the line is an edge between two surfaces, with no object to segment: followed as a "
                        "cylinder's limb is (Canny edges of its polarity near the previous frame's line)")
    r.add_argument("--faint", action="store_true",
                   help="with --edge: a faint edge (a step of about ten grey levels), its edge pixels found with "
                        "Canny's thresholds lowered")
    r.set_defaults(func=_reference)

    m = sub.add_parser("compare-trackers", help="primservo run (defaults) against bare ViSP moving edges on fast footage")
    m.add_argument("--out", default="out/compare", help="sequences, runs and compare.md (default out/compare)")
    m.add_argument("--primservo", default=None)
    m.add_argument("--bare", default=None, help="bare_me_track (default $BARE_ME_TRACK, then build/tools/bare_me_track)")
    m.add_argument("--variants", type=int, default=0,
                   help="also N variants of each hand-held spec (legs shuffled and turned, other seeds), one row each "
                        "per primitive over all of them (default 0)")
    m.add_argument("--variants-from", type=int, default=1,
                   help="the first variant's number (default 1): judge a change on variants it was not tuned on")
    m.add_argument("--step", type=int, default=1,
                   help="both trackers read every Nth frame: N times the recordings' image motion (default 1; "
                        "compare.md then goes to OUT/compare_stepN.md)")
    m.add_argument("--resize", type=float, default=1.0,
                   help="the real sequences only, every frame resized by this factor (0.5: half size), the camera "
                        "and init points with it: other image sizes than the recordings' (default 1; the table "
                        "goes to OUT/compare_sizeK.md)")
    m.add_argument("--degrade", action="append", default=[], metavar="KIND:VALUE",
                   help="the real sequences only, as another camera records them: noise:SIGMA (grey levels), "
                        "contrast:FACTOR (about mid-grey), gamma:G, jpeg:QUALITY, blur:SIGMA (defocus, px), "
                        "hblur:L / vblur:L (motion blur, a box of L px along the rows / columns), "
                        "flicker:F (each frame's gain in 1 +- F); the geometry and the references unchanged "
                        "(the table goes to OUT/compare_KINDVALUE.md; given more than once, each, and a table "
                        "of frames tracked over all of them, OUT/compare_cameras.md)")
    m.set_defaults(func=_compare)

    e = sub.add_parser("castle-edges", help="primservo run (defaults) on every edge of Castle-simu's tower, "
                                            "against the model and the recorded poses")
    e.add_argument("--out", default="out/castle_edges", help="runs and castle_edges.md (default out/castle_edges)")
    e.add_argument("--primservo", default=None)
    e.add_argument("--folder", default=None, help="the Castle-simu folder (default: visp-images-data's, "
                                                  "/usr/share/visp-images-data/ViSP-images/mbt-depth/Castle-simu)")
    e.add_argument("--min-px", type=float, default=60,
                   help="an edge is tracked over the frames where at least this much of it is in view (default 60)")
    e.set_defaults(func=_castle_edges)

    p = sub.add_parser("plot", help="the paper's panels from a run folder, or several runs overlaid")
    p.add_argument("run_dir", nargs="+", help="run folder(s) of primservo simulate/run (log.csv, summary.json, task.yaml)")
    p.add_argument("--labels", nargs="+", default=None, help="one legend label per run (default: the folders' names)")
    p.add_argument("--style", choices=["dashboard", "paper"], default="dashboard",
                   help="dashboard: every panel; paper: Fig. 2/3 layout, one column (3.5 in, 8 pt)")
    p.add_argument("--format", choices=["png", "pdf", "both"], default="both", help="file format(s) (default both)")
    p.add_argument("--out", default=None, help="folder for the figures (default: the first RUN_DIR/plots)")
    p.add_argument("--task", default=None, help="task file instead of the run's task.yaml (camera, scene, segments)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=_plot)

    v = sub.add_parser("view", help="contact sheet of a run's saved frames, or the report of a study folder")
    v.add_argument("dir", help="run folder (with frames/ from --save-frames) or study folder (results.csv)")
    v.add_argument("--every", type=int, default=None, help="every Nth saved frame (default: at most 16 tiles)")
    v.add_argument("--out", default=None, help="PNG to write (default DIR/plots/contact_sheet.png)")
    v.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    v.set_defaults(func=_view)

    s = sub.add_parser("sweep", help="a Monte-Carlo study of a task on Dask (spec: see study_spec.py)",
                       description="A Monte-Carlo study of a task on Dask. The time limit of each run is the "
                                   "spec's `timeout:`, in seconds (default 600).")
    s.add_argument("spec", help="study spec (YAML; see study_spec.py and the README's Studies)")
    s.add_argument("--out", default=None, help="study folder (default: the spec's out, else out/study-<task>)")
    s.add_argument("--workers", type=int, default=None, help="LocalCluster worker processes (default: cores)")
    s.add_argument("--scheduler", default=None, help="address of a running Dask scheduler (tcp://host:8786)")
    s.add_argument("--runs", type=int, default=None, help="only the first N draws of the spec's sequence")
    s.add_argument("--primservo", default=None, help="executable (default $PRIMSERVO, then PATH)")
    s.add_argument("--quiet", action="store_true", help="no progress bar (runs done, ETA) on stderr")
    s.set_defaults(func=_sweep)

    r = sub.add_parser("report", help="the HTML report page of a study folder")
    r.add_argument("dir", help="study folder (results.csv, summary.json)")
    r.set_defaults(func=_report)

    k = sub.add_parser("linkage", help="the oracle's rank, kernel and linkage at s_d of a task")
    k.add_argument("task", help="task file (YAML) with pose.desired")
    k.add_argument("--json", action="store_true", help="one JSON object instead of the table")
    k.set_defaults(func=_linkage)
    return ap


def main(argv=None):
    a = build_parser().parse_args(argv)
    try:
        return a.func(a)
    except (TaskError, LogError, HarnessError, FileNotFoundError, ReferenceFitError) as exc:
        print(f"primservo-harness {a.cmd}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
