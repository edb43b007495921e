"""``--style paper``: the layout of the paper's Fig. 2 and Fig. 3 for one column — three panels
3.5 in wide, stacked: s − s_d (one y axis per unit), T_c translation, T_c rotation; 8 pt fonts.
Used for one run and for several overlaid (:mod:`plot_compare`). Returns (fig, {panel: ax}).
"""
from __future__ import annotations

import contextlib

import matplotlib.pyplot as plt

from . import logs as L
from . import plot_units as U
from .plot_time import align_zero, legend_with_twin, plot_feature_errors, plot_velocity, shade_phases

WIDTH_IN = 3.5
PANEL_HEIGHT_IN = 2.1
FONT_PT = 8

PAPER_RC = {"font.size": FONT_PT, "axes.titlesize": FONT_PT, "axes.labelsize": FONT_PT,
            "xtick.labelsize": FONT_PT - 1, "ytick.labelsize": FONT_PT - 1, "legend.fontsize": FONT_PT - 2,
            "lines.linewidth": 0.9, "axes.linewidth": 0.6}


@contextlib.contextmanager
def paper_fonts():
    with plt.rc_context(PAPER_RC):
        yield


def paper_axes():
    fig, (a, b, c) = plt.subplots(3, 1, figsize=(WIDTH_IN, 3 * PANEL_HEIGHT_IN), sharex=True)
    return fig, {"errors": a, "translation": b, "rotation": c}


def make_paper_figure(run):
    log = run.log
    with paper_fonts():
        fig, axes = paper_axes()
        _, twin = plot_feature_errors(axes["errors"], log, run.camera.px, U.desired_depth(run.raw))
        if twin is not None:
            axes["errors_right"] = twin
        plot_velocity(axes["translation"], log)
        plot_velocity(axes["rotation"], log, rotation=True)
        segs = L.segments(log, run.raw)
        last = int(log.iters[-1]) if len(log) else None
        for k in ("errors", "translation", "rotation"):
            shade_phases(axes[k], segs, last)
            if k != "rotation":
                axes[k].set_xlabel("")
        align_zero(axes["errors"], twin)
        legend_with_twin(axes["errors"], twin, loc="best", ncol=2)
        axes["translation"].legend(loc="best", ncol=2)
        axes["rotation"].legend(loc="best", ncol=3)
        fig.tight_layout(pad=0.3)
    return fig, axes
