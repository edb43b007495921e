"""``plot RUN_DIR [--out DIR]``: the paper's panels from a log, plus the camera's 3D path and the
features' image-plane paths (tracked against ground truth). Agg backend; PNG and PDF.

Each ``plot_*`` function draws on the ``ax`` it is given and returns what it drew.
Units: cylinder/line features as in Fig. 2 — ρ (normalised) × desired depth → cm, θ in
degrees; sphere/point features as in Fig. 3 — pixels (μ in px²); T_c in cm/s and deg/s.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import logs as L  # noqa: E402
from .oracle.features import align_line  # noqa: E402


def _base(name):
    return name.split(":")[-1]


def feature_units(names, px, depth):
    """(scale, label) per feature: ρ → cm at the desired depth, θ → deg, image coords → px."""
    out = []
    for n in names:
        b = _base(n)
        if b.startswith("rho"):
            out.append((100.0 * depth, "cm"))
        elif b.startswith("theta"):
            out.append((180.0 / np.pi, "deg"))
        elif b in ("x", "y", "xc", "yc"):
            out.append((px, "px"))
        elif b == "mu" or b.startswith("n"):
            out.append((px * px, "px²"))
        else:
            out.append((1.0, ""))
    return out


def _line_error(s, sd, names):
    e = s - sd
    for i, n in enumerate(names):
        if _base(n).startswith("rho") and i + 1 < len(names):
            for k in range(len(s)):
                r, t = align_line(s[k, i], s[k, i + 1], sd[k, i], sd[k, i + 1])
                e[k, i], e[k, i + 1] = r - sd[k, i], t - sd[k, i + 1]
    return e


def shade_phases(ax, segs):
    """Shade secondary-task segments [(axis, velocity, from, to)]; returns the patches."""
    return [ax.axvspan(a, b, color="tab:orange" if vel > 0 else "tab:purple", alpha=0.12, lw=0)
            for _, vel, a, b in segs]


def plot_feature_errors(ax, log, px=800.0, depth=1.0):
    names = log.feature_names()
    e = _line_error(log.s, log.sd, names)
    lines = []
    units = feature_units(names, px, depth)
    for i, (n, (k, u)) in enumerate(zip(names, units)):
        lines += ax.plot(log.iters, e[:, i] * k, lw=1.2, label=f"{n} ({u})")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("iteration")
    ax.set_ylabel("s − s_d  (" + ", ".join(sorted({u for _, u in units if u})) + ")")
    ax.set_title("s − s_d")
    ax.legend(fontsize=7)
    return lines


def plot_error_norm(ax, log, log_scale=False):
    line, = ax.plot(log.iters, log.err_norm, color="k", lw=1.2)
    if log_scale:
        ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel("‖s − s_d‖ (normalised units)")
    ax.set_title("‖s − s_d‖" + (" (log)" if log_scale else ""))
    return [line]


def plot_velocity(ax, log, rotation=False):
    v = log.v
    if rotation:
        cols, k, unit, labels = slice(3, 6), 180.0 / np.pi, "deg/s", ("ω_x", "ω_y", "ω_z")
    else:
        cols, k, unit, labels = slice(0, 3), 100.0, "cm/s", ("V_x", "V_y", "V_z")
    lines = [ax.plot(log.iters, v[:, cols][:, j] * k, lw=1.2, label=labels[j])[0] for j in range(3)]
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("iteration")
    ax.set_ylabel(f"T_c ({unit})")
    ax.set_title("camera rotation" if rotation else "camera translation")
    ax.legend(fontsize=7)
    return lines


def plot_trajectory_3d(ax, log, scene=()):
    """Camera positions in the object frame (m); the primitives' centres/axes for reference."""
    cam = log.cam
    drawn = []
    if cam is None:
        ax.set_title("camera path (no cam_* columns)")
        return drawn
    drawn += ax.plot(cam[:, 0], cam[:, 1], cam[:, 2], lw=1.2, label="camera")
    drawn.append(ax.scatter(*cam[0, :3], color="g", label="start"))
    drawn.append(ax.scatter(*cam[-1, :3], color="r", label="end"))
    for p in scene:
        if p["type"] == "cylinder":
            a, c, h = p["axis"], p["point"], float(p.get("length", 0.8)) / 2
            seg = np.array([c - h * a, c + h * a])
            drawn += ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color="gray", lw=4, alpha=0.6)
        elif p["type"] in ("sphere", "square", "point"):
            c = p.get("center", p.get("position"))
            drawn.append(ax.scatter(*c, color="gray", s=60))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("camera path (object frame)")
    return drawn


def image_points(s, names, px, u0, v0):
    """Per-feature-group image points in px: (x_c, y_c) for spheres/points, the foot
    (ρ cos θ, ρ sin θ) of each line. Returns {label: (N, 2)}."""
    out = {}
    for i, n in enumerate(names):
        b = _base(n)
        pre = n[: -len(b)]
        if b.startswith("rho") and i + 1 < len(names):
            x, y = s[:, i] * np.cos(s[:, i + 1]), s[:, i] * np.sin(s[:, i + 1])
            out[f"{pre}line {b[3:] or ''}".strip()] = np.column_stack([u0 + px * x, v0 + px * y])
        elif b in ("x", "xc") and i + 1 < len(names):
            out[f"{pre}{'centre' if b == 'xc' else 'point'}"] = np.column_stack([u0 + px * s[:, i], v0 + px * s[:, i + 1]])
    return out


def plot_image_paths(ax, log, px=800.0, u0=320.0, v0=240.0, width=640, height=480):
    names = log.feature_names()
    drawn = []
    tracked = image_points(log.s, names, px, u0, v0)
    gt = image_points(log.gt, names, px, u0, v0) if log.gt is not None else {}
    for k, pts in tracked.items():
        line, = ax.plot(pts[:, 0], pts[:, 1], lw=1.2, label=f"{k} tracked")
        drawn.append(line)
        if k in gt:
            drawn += ax.plot(gt[k][:, 0], gt[k][:, 1], "--", color=line.get_color(), lw=1, label=f"{k} gt")
    ax.set_xlim(0, width)
    ax.set_ylim(height, 0)
    ax.set_aspect("equal")
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.set_title("image-plane paths")
    ax.legend(fontsize=7)
    return drawn


def make_figure(log, task=None):
    """The figure of a run: 7 panels. Returns (fig, {panel: ax})."""
    cam = task.camera if task is not None else None
    px = cam.px if cam else 800.0
    raw = (log.summary.get("task") if isinstance(log.summary.get("task"), dict) else None) or (task.raw if task else {})
    depth = 1.0
    desired = (raw.get("pose") or {}).get("desired")
    if desired:
        depth = float(np.linalg.norm(np.asarray(desired, float)[:3]))
    segs = L.segments(log, raw)
    fig = plt.figure(figsize=(18, 8.5))
    axes = {
        "errors": fig.add_subplot(2, 4, 1),
        "norm": fig.add_subplot(2, 4, 2),
        "norm_log": fig.add_subplot(2, 4, 3),
        "image": fig.add_subplot(2, 4, 4),
        "translation": fig.add_subplot(2, 4, 5),
        "rotation": fig.add_subplot(2, 4, 6),
        "trajectory": fig.add_subplot(2, 4, 7, projection="3d"),
    }
    plot_feature_errors(axes["errors"], log, px, depth)
    plot_error_norm(axes["norm"], log)
    plot_error_norm(axes["norm_log"], log, log_scale=True)
    plot_velocity(axes["translation"], log)
    plot_velocity(axes["rotation"], log, rotation=True)
    for k in ("errors", "norm", "norm_log", "translation", "rotation"):
        shade_phases(axes[k], segs)
    if cam:
        plot_image_paths(axes["image"], log, cam.px, cam.u0, cam.v0, cam.width, cam.height)
    else:
        plot_image_paths(axes["image"], log)
    scene = task.scene if task is not None else []
    if not scene and raw.get("scene"):
        from .taskfile import task_from_dict
        scene = task_from_dict(raw).scene
    plot_trajectory_3d(axes["trajectory"], log, scene)
    fig.suptitle(f"{log.summary.get('name', Path(log.path).name if log.path else 'run')}"
                 + ("  (shaded: secondary task)" if segs else ""))
    fig.tight_layout()
    return fig, axes


def plot_run(run_dir, out_dir=None, task=None):
    """Write RUN_DIR/plots (or out_dir)/<name>.png and .pdf; returns the two paths and the figure."""
    from .taskfile import load_task, task_from_dict
    log = L.read_run(run_dir)
    if task is not None and not hasattr(task, "scene"):
        task = load_task(task)
    if task is None and isinstance(log.summary.get("task"), dict):
        try:
            task = task_from_dict(log.summary["task"])
        except ValueError:
            task = None
    fig, axes = make_figure(log, task)
    out = Path(out_dir) if out_dir else Path(run_dir) / "plots"
    out.mkdir(parents=True, exist_ok=True)
    name = str(log.summary.get("name") or Path(run_dir).name)
    paths = [out / f"{name}.png", out / f"{name}.pdf"]
    fig.savefig(paths[0], dpi=110)
    fig.savefig(paths[1])
    plt.close(fig)
    return paths, fig, axes
