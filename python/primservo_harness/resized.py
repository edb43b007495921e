"""Real sequences at another image size: every frame resized by a factor (OpenCV: area averaging
to shrink, bilinear to grow), the task's camera and init points scaled with it. A pixel centre u
goes to ``scale * (u + 0.5) - 0.5`` (and u0 with it), so a point's normalised coordinates, and so
the reference's features, are those of the original frames. What changes is what a tracker
meets on other cameras: edges and ellipses larger or smaller in pixels, motion in pixels scaled
the same way, a line's visible length and a dot's contour shorter or longer than its sample
steps.

``compare-trackers --resize K`` reads the real sequences through this.
"""
from __future__ import annotations

import glob
import re
from pathlib import Path

import yaml

from .runner import HarnessError

STAMP = "resized.yaml"  # what a folder was made from: remade when that changes


def scaled_pixel(u, scale):
    return scale * (u + 0.5) - 0.5


def scaled_task(raw, scale):
    """A task's raw YAML with its inline camera and its init points scaled (a camera from an XML
    file, or an init that is not a list of points, is refused: HarnessError)."""
    raw = yaml.safe_load(yaml.safe_dump(raw))  # a deep copy
    cam = raw.get("camera")
    if not isinstance(cam, dict) or "px" not in cam:
        raise HarnessError(f"{raw.get('name', 'task')}: --resize needs an inline camera (px, py, u0, v0, width, height)")
    cam.update(px=cam["px"] * scale, py=cam["py"] * scale, u0=scaled_pixel(cam["u0"], scale),
               v0=scaled_pixel(cam["v0"], scale), width=int(round(cam["width"] * scale)),
               height=int(round(cam["height"] * scale)))
    for prim in raw.get("scene", []):
        init = prim.get("init")
        if init is None:
            continue
        if not isinstance(init, list):
            raise HarnessError(f"{raw.get('name', 'task')}: --resize needs init points, not {init!r}")
        prim["init"] = [[scaled_pixel(u, scale), scaled_pixel(v, scale)] for u, v in init]
    return raw


def numbered_files(pattern):
    """{file number: path} of the files a printf pattern (image.%04d.pgm) names."""
    m = re.search(r"%0?(\d*)d", pattern)
    if not m:
        raise HarnessError(f"{pattern}: not a numbered pattern")
    width = int(m.group(1) or 1)
    head, tail = pattern[:m.start()], pattern[m.end():]
    found = {}
    for path in glob.glob(glob.escape(head) + "[0-9]" * width + glob.escape(tail)):
        found[int(path[len(head):len(path) - len(tail)])] = Path(path)
    return found


def resize_sequence(task_path, images, scale, folder):
    """Writes folder/task.yaml and folder/<the same file names> resized by `scale`; returns
    (task path, image pattern). Nothing is redone when folder already holds this scale of these
    files."""
    import cv2

    if not scale > 0:
        raise HarnessError(f"--resize must be positive, not {scale}")
    folder = Path(folder)
    files = numbered_files(str(images))
    if not files:
        raise HarnessError(f"{images}: no frames")
    made_from = {"task": str(task_path), "images": str(images), "scale": float(scale), "frames": len(files)}
    pattern = str(folder / Path(str(images)).name)
    stamp = folder / STAMP
    if stamp.is_file() and yaml.safe_load(stamp.read_text()) == made_from:
        return folder / "task.yaml", pattern
    folder.mkdir(parents=True, exist_ok=True)
    raw = scaled_task(yaml.safe_load(Path(task_path).read_text()), scale)
    size = (raw["camera"]["width"], raw["camera"]["height"])
    interpolation = cv2.INTER_AREA if scale < 1 else cv2.INTER_LINEAR
    for number, path in sorted(files.items()):
        image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if image is None:
            raise HarnessError(f"{path}: not an image OpenCV reads")
        cv2.imwrite(pattern % number, cv2.resize(image, size, interpolation=interpolation))
    (folder / "task.yaml").write_text(yaml.safe_dump(raw, sort_keys=False))
    stamp.write_text(yaml.safe_dump(made_from))
    return folder / "task.yaml", pattern
