"""``view DIR [--every N] [--out FILE]``: a look at a run or a study.

- A run folder: a contact sheet, ``DIR/plots/contact_sheet.png`` — every Nth saved frame
  (``frames/frame.%04d.png``, written by ``simulate``/``run --save-frames``), each titled with its
  frame number, iteration, ‖s − s_d‖ and tracked / LOST from log.csv. N defaults to what keeps
  the sheet at 16 tiles or fewer.
- A study folder (``results.csv`` from ``sweep``): its report page (:mod:`study_report`).
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import cv2  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import logs as L  # noqa: E402
from .check import frame_numbers  # noqa: E402
from .progress import Counter  # noqa: E402

MAX_TILES = 16
FRAME_FILE = re.compile(r"frame\.(\d+)\.png$")


def saved_frames(run_dir):
    """[(frame number, path)] of the run's saved frames, by number."""
    found = []
    for p in (Path(run_dir) / "frames").glob("frame.*.png"):
        m = FRAME_FILE.search(p.name)
        if m:
            found.append((int(m.group(1)), p))
    return sorted(found)


def pick_every(n_frames, every=None, max_tiles=MAX_TILES):
    """Every Nth saved frame: N as given, else the smallest N that keeps ≤ max_tiles tiles."""
    if every is not None:
        if every < 1:
            raise L.LogError(f"--every: expected a whole number ≥ 1, got {every}")
        return every
    return max(1, math.ceil(n_frames / max_tiles))


def tile_caption(log, frame):
    """(text, lost) for a frame number: its log row's iteration, ‖s − s_d‖ and tracked flag."""
    frames = frame_numbers(log)
    rows = np.nonzero(frames == frame)[0]
    if not len(rows):
        return f"frame {frame} (not in log.csv)", False
    r = int(rows[-1])
    tracked = bool(log.col("tracked")[r]) if log.has("tracked") else True
    err = float(log.err_norm[r])
    return f"frame {frame}, it. {int(log.iters[r])}\n‖s − s_d‖ = {err:.2e}, {'tracked' if tracked else 'LOST'}", not tracked


def contact_sheet(run_dir, out=None, every=None, columns=4, quiet=True):
    """Write the contact sheet of a run folder; returns (path, fig, [(frame, caption)])."""
    log = L.read_run(run_dir)
    frames = saved_frames(run_dir)
    if not frames:
        raise L.LogError(f"{Path(run_dir) / 'frames'}: no saved frames (run primservo with --save-frames N)")
    chosen = frames[::pick_every(len(frames), every)]
    cols = min(columns, len(chosen))
    rows = math.ceil(len(chosen) / cols)
    first = cv2.imread(str(chosen[0][1]))
    aspect = first.shape[0] / first.shape[1] if first is not None else 0.75
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, (3.0 * aspect + 0.5) * rows + 0.3), squeeze=False,
                             layout="constrained")
    progress = Counter("view", len(chosen), "frames", quiet)
    captions = []
    for ax, (frame, path) in zip(axes.flat, chosen):
        img = cv2.imread(str(path))
        if img is None:
            raise L.LogError(f"{path}: not a readable image")
        ax.imshow(cv2.cvtColor(img, cv2.COLOR_BGR2RGB))
        text, lost = tile_caption(log, frame)
        ax.set_title(text, fontsize=7, color="red" if lost else "black")
        captions.append((frame, text))
        progress.add()
    for ax in axes.flat:
        ax.axis("off")
    name = log.summary.get("name") or Path(run_dir).name
    fig.suptitle(f"{name}: every {pick_every(len(frames), every)} of {len(frames)} saved frames", fontsize=9)
    path = Path(out) if out else Path(run_dir) / "plots" / "contact_sheet.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path, fig, captions


def is_study(folder):
    return (Path(folder) / "results.csv").exists()


def view(folder, out=None, every=None, quiet=True):
    """Contact sheet of a run folder or report page of a study folder; returns the path written."""
    if is_study(folder):
        from .study_report import write_report
        return Path(write_report(folder))
    return contact_sheet(folder, out, every, quiet=quiet)[0]
