"""``primservo-harness report DIR``: one HTML page (PNG figures beside it) from a study's
results.csv and summary.json — the rate with its 95 % Wilson interval, the failure classes with an
example of each, the distributions of convergence iterations and final pose errors, and a
2-parameter failure map. Each plot function takes an ``ax`` and returns what it drew."""
from __future__ import annotations

import csv
import html
import json
from pathlib import Path

import numpy as np
from matplotlib.ticker import NullFormatter

FIGURES = ("failures.png", "convergence_iterations.png", "pose_errors.png", "failure_map.png")


def read_results(out):
    with open(Path(out) / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def _num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return np.nan


def _converged(r):
    return r.get("converged") in ("True", "true", "1")


def plot_failures(ax, rows):
    """Bar per failure class (count); returns {class: count}."""
    counts = {}
    for r in rows:
        if not _converged(r):
            c = r.get("failure_class") or "error"
            counts[c] = counts.get(c, 0) + 1
    names = sorted(counts, key=counts.get, reverse=True)
    ax.bar(range(len(names)), [counts[c] for c in names], color="tab:red")
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=15)
    ax.set_ylabel("runs")
    ax.set_title(f"failures: {sum(counts.values())} of {len(rows)} runs" if counts else "no failure")
    return counts


def plot_convergence_iterations(ax, rows):
    """Histogram of convergence_iteration over the converged runs; returns the values."""
    its = np.array([_num(r.get("convergence_iteration")) for r in rows if _converged(r)])
    its = its[np.isfinite(its)]
    if its.size:
        ax.hist(its, bins=min(30, max(5, its.size // 5)), color="tab:blue")
        ax.axvline(np.median(its), color="k", ls="--", label=f"median {np.median(its):.0f}")
        ax.legend()
    ax.set_xlabel("convergence iteration (converged runs)")
    ax.set_ylabel("runs")
    return its


def plot_pose_errors(ax_t, ax_r, rows):
    """Histograms of the final pose error modulo the free motions (mm, deg); returns both arrays."""
    t = np.array([_num(r.get("pose_error_mm")) for r in rows])
    rot = np.array([_num(r.get("pose_error_deg")) for r in rows])
    for ax, v, label in ((ax_t, t, "final pose error, translation (mm)"), (ax_r, rot, "rotation (deg)")):
        v = v[np.isfinite(v)]
        if v.size:
            lo, hi = max(v.min(), 1e-3), max(v.max(), 2e-3)
            ax.hist(np.clip(v, lo, None), bins=np.geomspace(lo, hi * 1.01, 30), color="tab:green")
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
    return t, rot


def default_map_axes(rows, summary):
    """The failure map's axes: the spec's report.map, else the two sampled columns that vary most."""
    cols = [c for c in (rows[0] if rows else {}) if c not in ("run", "redraws", "render.seed")]
    wanted = summary.get("report_map")
    if wanted and all(w in cols for w in wanted):
        return list(wanted)[:2]
    numeric = []
    for c in cols:
        if c in ("converged", "convergence_iteration", "final_err_norm", "pose_error_mm", "pose_error_deg",
                 "tracking_lost", "lost_at", "failure_class", "exit_code", "reason", "wall_s"):
            continue
        v = np.array([_num(r.get(c)) for r in rows])
        if np.all(np.isfinite(v)) and np.ptp(v) > 0:
            numeric.append((np.std(v) / (abs(np.mean(v)) + np.std(v)), c))
    numeric.sort(reverse=True)
    return [c for _, c in numeric[:2]]


def plot_failure_map(ax, rows, x_key, y_key, bins=8):
    """Heat map of the failure rate over two sampled values; returns (rate grid, count grid)."""
    x = np.array([_num(r.get(x_key)) for r in rows])
    y = np.array([_num(r.get(y_key)) for r in rows])
    fail = np.array([not _converged(r) for r in rows], float)
    xe = np.linspace(np.nanmin(x), np.nanmax(x) + 1e-12, bins + 1)
    ye = np.linspace(np.nanmin(y), np.nanmax(y) + 1e-12, bins + 1)
    count, _, _ = np.histogram2d(x, y, bins=[xe, ye])
    failed, _, _ = np.histogram2d(x, y, bins=[xe, ye], weights=fail)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(count > 0, failed / count, np.nan)
    im = ax.imshow(rate.T, origin="lower", aspect="auto", extent=[xe[0], xe[-1], ye[0], ye[-1]],
                   cmap="Reds", vmin=0, vmax=max(0.05, float(np.nanmax(rate)) if np.any(count) else 1))
    ax.figure.colorbar(im, ax=ax, label="failure rate")
    for i in range(bins):
        for j in range(bins):
            if count[i, j]:
                ax.text((xe[i] + xe[i + 1]) / 2, (ye[j] + ye[j + 1]) / 2, f"{int(failed[i, j])}/{int(count[i, j])}",
                        ha="center", va="center", fontsize=6)
    ax.set_xlabel(x_key)
    ax.set_ylabel(y_key)
    ax.set_title("failures per cell (failed/runs)")
    return rate, count


def _examples(rows):
    """One example run per failure class (the first)."""
    ex = {}
    for r in rows:
        c = r.get("failure_class")
        if not _converged(r) and c and c not in ex:
            ex[c] = r
    return ex


def write_report(out):
    """Writes DIR/report.html and its figures; returns the page's path."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    rows = read_results(out)
    summary = json.loads((out / "summary.json").read_text())
    drawn = {}
    fig, ax = plt.subplots(figsize=(6, 3.5))
    drawn["failures"] = plot_failures(ax, rows)
    fig.tight_layout(); fig.savefig(out / "failures.png", dpi=90); plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    plot_convergence_iterations(ax, rows)
    fig.tight_layout(); fig.savefig(out / "convergence_iterations.png", dpi=90); plt.close(fig)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
    plot_pose_errors(a1, a2, rows)
    fig.tight_layout(); fig.savefig(out / "pose_errors.png", dpi=90); plt.close(fig)
    axes = default_map_axes(rows, summary)
    figures = list(FIGURES[:3])
    if len(axes) == 2 and rows:
        fig, ax = plt.subplots(figsize=(7, 5))
        plot_failure_map(ax, rows, axes[0], axes[1])
        fig.tight_layout(); fig.savefig(out / "failure_map.png", dpi=90); plt.close(fig)
        figures.append("failure_map.png")
    page = out / "report.html"
    page.write_text(_html(summary, rows, figures, axes))
    return page


def _html(summary, rows, figures, axes):
    e = html.escape
    lo, hi = summary.get("rate_ci95", [0, 1])
    rate = summary.get("rate")
    ex = _examples(rows)
    value_cols = [c for c in (rows[0] if rows else {}) if "." in c]
    lines = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        f"<title>study {e(str(summary.get('task')))}</title>",
        "<style>body{font-family:sans-serif;max-width:1000px;margin:auto}td,th{padding:2px 8px;"
        "border-bottom:1px solid #ddd;font-size:90%}</style></head><body>",
        f"<h1>Study of {e(str(summary.get('task')))}</h1>",
        f"<p>spec <code>{e(str(summary.get('spec')))}</code>; runner {e(str(summary.get('runner')))}, "
        f"mode {e(str(summary.get('mode')))}</p>",
        f"<h2>Convergence rate: {summary.get('converged')}/{summary.get('runs')} = "
        f"{'n/a' if rate is None else f'{100 * rate:.1f} %'} (95 % Wilson interval {100 * lo:.1f}–{100 * hi:.1f} %)</h2>",
        f"<p>{summary.get('runs')} of {summary.get('requested')} requested runs done"
        f"{'' if summary.get('complete') else ' (incomplete: run the sweep again to resume)'}; "
        f"{summary.get('redraws', 0)} draws redrawn for visibility; wall time {summary.get('elapsed_s_total')} s "
        f"on {e(json.dumps(summary.get('machine')))}.</p>",
        "<h2>Failure classes</h2><table><tr><th>class</th><th>runs</th><th>example run</th><th>reason</th>"
        + "".join(f"<th>{e(c)}</th>" for c in value_cols) + "</tr>",
    ]
    for c, m in sorted((summary.get("failures") or {}).items(), key=lambda kv: -kv[1]):
        r = ex.get(c, {})
        run = r.get("run", "")
        link = f"<a href='runs/{int(run):05d}/run/summary.json'>{run}</a>" if run != "" else ""
        lines.append(f"<tr><td>{e(c)}</td><td>{m}</td><td>{link}</td><td>{e(r.get('reason', ''))}</td>"
                     + "".join(f"<td>{e(str(r.get(v, '')))}</td>" for v in value_cols) + "</tr>")
    lines.append("</table>")
    captions = {"failures.png": "Failures by class.",
                "convergence_iterations.png": "Convergence iterations of the converged runs.",
                "pose_errors.png": "Final pose error to the desired pose, modulo the free motions.",
                "failure_map.png": f"Failure rate over {' × '.join(axes)}."}
    for f in figures:
        lines.append(f"<figure><img src='{f}' alt='{f}'><figcaption>{captions[f]}</figcaption></figure>")
    lines.append("</body></html>")
    return "\n".join(lines)
