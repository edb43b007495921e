"""Panels over iterations: s − s_d (one y axis per unit, see :mod:`plot_units`), ‖s − s_d‖, the
camera velocity T_c, and the shading of the secondary-task segments. Each function draws on the
``ax`` it is given and returns what it drew; the x axis ends where the data end.
"""
from __future__ import annotations

import numpy as np

from . import plot_units as U

SEGMENT_COLOURS = {True: "tab:orange", False: "tab:purple"}  # positive, negative velocity


def segment_label(axis, velocity, a, b):
    """``secondary: v_x +5.0 cm/s, it. 200–380`` (m/s → cm/s, rad/s → deg/s)."""
    rot = axis.startswith("w")
    value, unit = (np.degrees(velocity), "deg/s") if rot else (100.0 * velocity, "cm/s")
    return f"secondary: {axis[0]}_{axis[1:]} {value:+.1f} {unit}, it. {a}–{b}"


def shade_phases(ax, segs, last=None):
    """Shade the secondary segments [(axis, velocity, from, to)], clipped to the data (``last``:
    the last iteration); each patch is labelled with its axis, velocity and iterations."""
    patches = []
    for axis, vel, a, b in segs:
        hi = b if last is None else min(b, last)
        if last is not None and a > last:
            continue
        patches.append(ax.axvspan(a, hi, color=SEGMENT_COLOURS[vel > 0], alpha=0.12, lw=0,
                                  label=segment_label(axis, vel, a, b)))
    return patches


def fit_x(ax, iters):
    if len(iters):
        ax.set_xlim(iters[0], max(iters[-1], iters[0] + 1))


def _draw_kind(ax, iters, e, names, kind, px, depth, styles, run_label):
    scale, label = U.kind_scale(kind, px, depth)
    drawn = []
    for i, n in enumerate(names):
        if U.feature_kind(n) != kind:
            continue
        colour, ls = styles(i)
        tag = f"{n} ({U.unit_of(kind)})" + (f", {run_label}" if run_label else "")
        drawn += ax.plot(iters, e[:, i] * scale, lw=1.1, color=colour, ls=ls, label=tag)
    ax.set_ylabel(label)
    return drawn


def plot_feature_errors(ax, log, px=800.0, depth=1.0, run_label=None, linestyle="-", twin=None):
    """s − s_d: the first unit on ``ax``, a second one on a twin axis at the right (returned as
    ``twin``; pass it back to overlay another run). More than two units: all normalised on
    ``ax``. Returns (lines, twin or None)."""
    names = log.feature_names()
    e = U.feature_errors(log.s, log.sd, names)
    kinds = U.kinds_of(names)
    cycle = [f"C{k}" for k in range(10)]

    def styles(i):
        return cycle[i % 10], linestyle

    lines = []
    if len(kinds) > 2:
        for i, n in enumerate(names):
            lines += ax.plot(log.iters, e[:, i], lw=1.1, color=styles(i)[0], ls=linestyle,
                             label=n + (f", {run_label}" if run_label else ""))
        ax.set_ylabel("s − s_d, normalised (ρ, x, y / focal length; θ rad; moments)")
    else:
        lines += _draw_kind(ax, log.iters, e, names, kinds[0], px, depth, styles, run_label)
        if len(kinds) == 2:
            twin = twin if twin is not None else ax.twinx()
            lines += _draw_kind(twin, log.iters, e, names, kinds[1], px, depth, styles, run_label)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("iteration")
    ax.set_title("s − s_d" + (f"  (right axis: {U.unit_of(kinds[1])})" if len(kinds) == 2 else ""))
    fit_x(ax, log.iters)
    return lines, twin


def plot_error_norm(ax, log, log_scale=False, label=None, linestyle="-", colour="k"):
    line, = ax.plot(log.iters, log.err_norm, color=colour, ls=linestyle, lw=1.2, label=label)
    if log_scale:
        ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel("‖s − s_d‖ (normalised features)")
    ax.set_title("‖s − s_d‖" + (" (log)" if log_scale else ""))
    fit_x(ax, log.iters)
    return [line]


def plot_velocity(ax, log, rotation=False, run_label=None, linestyle="-"):
    """T_c translation (cm/s) or rotation (deg/s), camera frame."""
    v = log.v
    if rotation:
        cols, k, unit, labels = slice(3, 6), 180.0 / np.pi, "deg/s", ("ω_x", "ω_y", "ω_z")
    else:
        cols, k, unit, labels = slice(0, 3), 100.0, "cm/s", ("V_x", "V_y", "V_z")
    lines = [ax.plot(log.iters, v[:, cols][:, j] * k, lw=1.1, ls=linestyle, color=f"C{j}",
                     label=labels[j] + (f", {run_label}" if run_label else ""))[0] for j in range(3)]
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("iteration")
    ax.set_ylabel(f"T_c {'rotation' if rotation else 'translation'} ({unit})")
    ax.set_title("camera rotation" if rotation else "camera translation")
    fit_x(ax, log.iters)
    return lines


def legend_with_twin(ax, twin, **kw):
    """One legend for an axis and its twin."""
    handles, labels = ax.get_legend_handles_labels()
    if twin is not None:
        h2, l2 = twin.get_legend_handles_labels()
        handles, labels = handles + h2, labels + l2
    return ax.legend(handles, labels, **kw)


def align_zero(ax, twin, max_stretch=2.0):
    """Put y = 0 at the same height on an axis and its twin (after everything is drawn): the
    axis with less room below zero gets its lower limit extended — unless that would stretch its
    range more than ``max_stretch`` times (its curves would flatten); then the twin gets a dotted
    zero line of its own. Returns whether the zeros were aligned."""
    if twin is None:
        return False
    lims = [list(a.get_ylim()) for a in (ax, twin)]
    frac = [min(max(-lo / (hi - lo), 0.0), 1.0) for lo, hi in lims]
    f = max(frac)
    moves = []
    if 0.0 < f < 1.0:
        for a, (lo, hi), g in zip((ax, twin), lims, frac):
            if g < f and hi > 0:
                moves.append((a, -f / (1 - f) * hi, hi, lo))
    if any((hi - new_lo) > max_stretch * (hi - lo) for _, new_lo, hi, lo in moves) or not 0.0 < f < 1.0:
        twin.axhline(0, color="k", lw=0.5, ls=":")
        return False
    for a, new_lo, hi, _ in moves:
        a.set_ylim(new_lo, hi)
    return True
