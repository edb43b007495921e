"""``plot RUN_DIR [RUN_DIR …] [--labels …] [--style dashboard|paper] [--format png|pdf|both]``:
the figures of a run, or several runs overlaid. Agg backend.

- one run, ``dashboard`` (default): :mod:`plot_dashboard` → ``<name>.png`` / ``.pdf``;
- one run, ``paper``: the Fig. 2 / Fig. 3 layout (:mod:`plot_paper`) → ``<name>-paper.*``;
- several runs: :mod:`plot_compare` → ``compare.*`` (``compare-paper.*``).

The camera is the run's own (its ``task.yaml``, see :mod:`plot_inputs`). Units (see
:mod:`plot_units`): ρ × Z_d in cm, θ in degrees, image positions in px, moments in px²; T_c in
cm/s and deg/s. Files go to ``--out``, default ``RUN_DIR/plots`` (the first run's).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from .logs import LogError  # noqa: E402
from .plot_compare import make_compare_figure  # noqa: E402
from .plot_dashboard import make_dashboard  # noqa: E402
from .plot_inputs import load_run  # noqa: E402
from .plot_paper import make_paper_figure  # noqa: E402
from .progress import Steps  # noqa: E402

STYLES = ("dashboard", "paper")
FORMATS = {"png": ("png",), "pdf": ("pdf",), "both": ("png", "pdf")}


def _formats(fmt):
    if isinstance(fmt, str):
        if fmt not in FORMATS:
            raise LogError(f"--format: expected one of {', '.join(FORMATS)}, got '{fmt}'")
        return FORMATS[fmt]
    return tuple(fmt)


def _save(fig, out, stem, formats, steps):
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in formats:
        path = out / f"{stem}.{ext}"
        fig.savefig(path, dpi=300 if stem.endswith("paper") else 110)
        paths.append(path)
        steps.step(f"wrote {path}")
    plt.close(fig)
    return paths


def plot_run(run_dir, out_dir=None, task=None, style="dashboard", fmt="both", quiet=True):
    """Figure of one run folder; returns (paths, fig, axes). ``task``: a task file (or Task) that
    overrides the run's task.yaml."""
    if style not in STYLES:
        raise LogError(f"--style: expected one of {', '.join(STYLES)}, got '{style}'")
    formats = _formats(fmt)
    steps = Steps("plot", 2 + len(formats), quiet)
    run = load_run(run_dir, task)
    steps.step(f"read {run_dir} ({len(run.log)} rows; camera from {run.task_source})")
    fig, axes = (make_paper_figure if style == "paper" else make_dashboard)(run)
    steps.step(f"drew the {style} figure")
    out = Path(out_dir) if out_dir else Path(run_dir) / "plots"
    stem = run.name + ("-paper" if style == "paper" else "")
    return _save(fig, out, stem, formats, steps), fig, axes


def plot_runs(run_dirs, labels=None, out_dir=None, task=None, style="dashboard", fmt="both", quiet=True):
    """Several runs overlaid (labels default to the folders' names); returns (paths, fig, axes)."""
    if len(run_dirs) == 1:
        return plot_run(run_dirs[0], out_dir, task, style, fmt, quiet)
    formats = _formats(fmt)
    steps = Steps("plot", len(run_dirs) + 1 + len(formats), quiet)
    runs = []
    for d in run_dirs:
        runs.append(load_run(d, task))
        steps.step(f"read {d} ({len(runs[-1].log)} rows; camera from {runs[-1].task_source})")
    labels = list(labels) if labels else [Path(d).name for d in run_dirs]
    fig, axes = make_compare_figure(runs, labels, style)
    steps.step(f"drew the comparison of {len(runs)} runs")
    out = Path(out_dir) if out_dir else Path(run_dirs[0]) / "plots"
    return _save(fig, out, "compare" + ("-paper" if style == "paper" else ""), formats, steps), fig, axes
