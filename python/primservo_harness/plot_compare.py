"""``plot RUN_DIR RUN_DIR … --labels …``: several runs of the same features overlaid, one line
style per run (solid, dashed, dotted, dash-dot), one colour per component. Dashboard: ‖s − s_d‖
(log), s − s_d, T_c translation and rotation; paper style: the Fig. 2 / Fig. 3 panels.
Returns (fig, {panel: ax}).
"""
from __future__ import annotations

import contextlib

import matplotlib.pyplot as plt

from . import logs as L
from . import plot_units as U
from .plot_paper import paper_axes, paper_fonts
from .plot_time import align_zero, legend_with_twin, plot_error_norm, plot_feature_errors, plot_velocity, shade_phases

LINESTYLES = ("-", "--", ":", "-.")


def check_comparable(runs, labels):
    if len(labels) != len(runs):
        raise L.LogError(f"--labels: expected {len(runs)} labels (one per run), got {len(labels)}")
    names = runs[0].log.feature_names()
    for run in runs[1:]:
        if run.log.feature_names() != names:
            raise L.LogError(f"{run.log.path}: features {run.log.feature_names()} differ from "
                             f"{runs[0].log.path}'s {names}: only runs of the same features overlay")


def make_compare_figure(runs, labels, style="dashboard"):
    check_comparable(runs, labels)
    with (paper_fonts() if style == "paper" else contextlib.nullcontext()):
        if style == "paper":
            fig, axes = paper_axes()
        else:
            fig = plt.figure(figsize=(14, 8))
            axes = {"norm_log": fig.add_subplot(2, 2, 1), "errors": fig.add_subplot(2, 2, 2),
                    "translation": fig.add_subplot(2, 2, 3), "rotation": fig.add_subplot(2, 2, 4)}
        twin = None
        for k, (run, label) in enumerate(zip(runs, labels)):
            ls = LINESTYLES[k % len(LINESTYLES)]
            log = run.log
            _, twin = plot_feature_errors(axes["errors"], log, run.camera.px, U.desired_depth(run.raw),
                                          run_label=label, linestyle=ls, twin=twin)
            plot_velocity(axes["translation"], log, run_label=label, linestyle=ls)
            plot_velocity(axes["rotation"], log, rotation=True, run_label=label, linestyle=ls)
            if "norm_log" in axes:
                plot_error_norm(axes["norm_log"], log, log_scale=True, label=label, linestyle=ls, colour=f"C{k}")
        last = max(int(r.log.iters[-1]) for r in runs if len(r.log))
        for key, ax in axes.items():
            ax.set_xlim(0, last)
            shade_phases(ax, L.segments(runs[0].log, runs[0].raw), last)
        if twin is not None:
            axes["errors_right"] = twin
        align_zero(axes["errors"], twin)
        legend_with_twin(axes["errors"], twin, fontsize=6 if style != "paper" else None, ncol=2)
        for key in ("translation", "rotation", "norm_log"):
            if key in axes:
                axes[key].legend(fontsize=6 if style != "paper" else None, ncol=2)
        if style != "paper":
            fig.suptitle("compared: " + ", ".join(f"{lab} ({ls})" for lab, ls in
                                                  zip(labels, (LINESTYLES[k % 4] for k in range(len(labels))))))
        fig.tight_layout(pad=0.3 if style == "paper" else 1.08)
    return fig, axes

