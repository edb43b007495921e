"""The full figure of one run (``--style dashboard``): s − s_d (one y axis per unit), ‖s − s_d‖
linear and log, the image plane in the run's camera, T_c translation and rotation, and — when the
log has the camera pose (simulate) — the 3D path. Returns (fig, {panel: ax}).
"""
from __future__ import annotations

import matplotlib.pyplot as plt

from . import logs as L
from . import plot_units as U
from .plot_image import plot_image_paths
from .plot_path3d import plot_trajectory_3d
from .plot_time import align_zero, legend_with_twin, plot_error_norm, plot_feature_errors, plot_velocity, shade_phases


def make_dashboard(run):
    log, cam, raw = run.log, run.camera, run.raw
    depth = U.desired_depth(raw)
    segs = L.segments(log, raw)
    has_path = log.cam is not None
    fig = plt.figure(figsize=(18, 8.5))
    grid = fig.add_gridspec(2, 4)
    axes = {
        "errors": fig.add_subplot(grid[0, 0]),
        "norm": fig.add_subplot(grid[0, 1]),
        "norm_log": fig.add_subplot(grid[0, 2]),
        "image": fig.add_subplot(grid[0, 3]),
    }
    if has_path:
        axes["translation"] = fig.add_subplot(grid[1, 0])
        axes["rotation"] = fig.add_subplot(grid[1, 1])
        axes["trajectory"] = fig.add_subplot(grid[1, 2:], projection="3d")
    else:  # run mode: no camera pose, no 3D panel
        axes["translation"] = fig.add_subplot(grid[1, :2])
        axes["rotation"] = fig.add_subplot(grid[1, 2:])
    _, twin = plot_feature_errors(axes["errors"], log, cam.px, depth)
    if twin is not None:
        axes["errors_right"] = twin
    plot_error_norm(axes["norm"], log)
    plot_error_norm(axes["norm_log"], log, log_scale=True)
    plot_velocity(axes["translation"], log)
    plot_velocity(axes["rotation"], log, rotation=True)
    last = int(log.iters[-1]) if len(log) else None
    for k in ("errors", "norm", "norm_log", "translation", "rotation"):
        shade_phases(axes[k], segs, last)
    align_zero(axes["errors"], twin)
    legend_with_twin(axes["errors"], twin, fontsize=6)
    axes["translation"].legend(fontsize=7)  # the shading's meaning with the velocities
    axes["rotation"].legend(fontsize=7)
    plot_image_paths(axes["image"], log, cam)
    if has_path:
        desired = run.task.desired if run.task is not None else None
        plot_trajectory_3d(axes["trajectory"], log, run.task.scene if run.task else [], desired)
    mode = log.summary.get("mode", "")
    fig.suptitle(f"{run.name}" + (f" ({mode})" if mode else "") + f" — camera from {run.task_source}"
                 + ("; shaded: secondary-task segments (orange +, purple −)" if segs else ""))
    fig.tight_layout()
    return fig, axes
