"""Every edge of the castle's tower in ViSP-images/mbt-depth/Castle-simu, tracked against the model.

Castle-simu holds 40 frames (640x480) of a castle model rendered by another renderer than ours,
with the camera pose of each frame (``CameraPose/Camera_NNN.txt``, cMo) and the model
(``Models/chateau_parts/chateau_tower.cao``): a truth that no part of primservo or of this
harness made. An edge's truth in a frame is its two corners projected with the pose (px = py =
700, u0 = 320, v0 = 240: ``Config/chateau.xml``); that renderer's pixel (i, j) covers
[j, j + 1) x [i, i + 1), so a projected point lies at index u - 0.5.

The tower is a box: the model gives its four side faces, and its top and bottom close it (the
renderer draws the roof). An edge is in view where one of its two faces faces the camera and at
least ``min_px`` of it lies inside the image; each stretch of such frames is one run of
``primservo run`` from init points at a quarter and three quarters of the edge in its first frame.
"""
from __future__ import annotations

import itertools
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import check as C
from . import logs as L
from . import taskfile as tf
from .realref import line_features
from .runner import find_primservo, run_primservo

FOLDER = Path("/usr/share/visp-images-data/ViSP-images/mbt-depth/Castle-simu")
FRAMES = range(1, 41)
CAMERA = {"px": 700, "py": 700, "u0": 320, "v0": 240, "width": 640, "height": 480}
CROWDED_PX = 12  # another edge this near, nearly parallel: the two are hard to tell apart
BORDER_PX = 5  # the part of an edge nearer the image border than this is not counted in view


def read_cao_faces(path):
    """(corners N x 3, {face name: [corner indices]}) of a .cao model holding points and
    polygon faces ("4 0 1 2 3 name=tower_front")."""
    rows = [line.split("#", 1)[0].strip() for line in Path(path).read_text().splitlines()]
    rows = [r for r in rows if r and r != "V1"]
    count = int(rows[0])
    corners = np.array([[float(x) for x in rows[1 + i].split()[:3]] for i in range(count)])
    faces = {}
    for r in rows[1 + count:]:
        m = re.match(r"^(\d+)\s+([\d\s]+?)\s*name=(\S+)", r)
        if m and int(m.group(1)) == len(m.group(2).split()):
            faces[m.group(3)] = [int(x) for x in m.group(2).split()]
    return corners, faces


@dataclass
class Tower:
    corners: np.ndarray
    faces: dict  # name -> corner indices, the box closed by "top" and "bottom"

    @property
    def edges(self):
        return sorted({tuple(sorted((f[i], f[(i + 1) % len(f)]))) for f in self.faces.values() for i in range(len(f))})

    def faces_of(self, edge):
        return [n for n, f in self.faces.items() if edge[0] in f and edge[1] in f]

    def faces_camera(self, pose, name):
        """Whether face `name` faces the camera of pose cMo."""
        q = self.corners[self.faces[name]]
        normal = np.cross(q[1] - q[0], q[2] - q[0])
        if normal @ (q.mean(0) - self.corners.mean(0)) < 0:
            normal = -normal
        camera_centre = -pose[:3, :3].T @ pose[:3, 3]
        return float((camera_centre - q.mean(0)) @ normal) > 0


# The model's corners that the frames disagree with, and where the frames put them: corner 5
# (the back left top) is at x = -0.043 in the .cao, but the frames' edges through it lie where
# x = -0.040, as for corner 4 below it (edge 4-5's image edge, found by the gradient along its
# normal, drifts to 3.5 px off the .cao's line towards corner 5, and lies within 0.25 px of the
# corrected one: model_offset_px, tests/python/test_castle_simu.py).
CORNER_FIXES = {5: (0, -0.040)}


def load_tower(folder=FOLDER, fixed=True):
    """The tower; `fixed`: with CORNER_FIXES applied (the frames' geometry)."""
    corners, faces = read_cao_faces(Path(folder) / "Models" / "chateau_parts" / "chateau_tower.cao")
    if fixed:
        for corner, (axis, value) in CORNER_FIXES.items():
            corners[corner, axis] = value
    # The side faces' edges that no other side face shares close the box at its two ends.
    sides = list(faces.values())
    open_edges = [e for e in {tuple(sorted((f[i], f[(i + 1) % 4]))) for f in sides for i in range(4)}
                  if sum(e[0] in f and e[1] in f for f in sides) == 1]
    ends = {}
    for e in open_edges:
        level = "top" if corners[list(e), 1].mean() > corners[:, 1].mean() else "bottom"
        ends.setdefault(level, set()).update(e)
    for level, idx in ends.items():
        idx = sorted(idx)
        centre = corners[idx].mean(0)
        # Around the cap's centre, in its plane (the model's y is up): a polygon's order.
        angle = [np.arctan2(corners[i, 2] - centre[2], corners[i, 0] - centre[0]) for i in idx]
        faces[level] = [i for _, i in sorted(zip(angle, idx))]
    return Tower(corners, faces)


def pose(folder, frame):
    return np.loadtxt(Path(folder) / "CameraPose" / f"Camera_{frame:03d}.txt")


def project(pose_cmo, point):
    c = pose_cmo[:3, :3] @ point + pose_cmo[:3, 3]
    return np.array([CAMERA["px"] * c[0] / c[2] + CAMERA["u0"], CAMERA["py"] * c[1] / c[2] + CAMERA["v0"]]) - 0.5


def in_image(a, b, margin=BORDER_PX):
    """The part of segment a-b inside the image (sampled), or None."""
    t = np.linspace(0, 1, 401)[:, None]
    pts = a + t * (b - a)
    inside = ((pts[:, 0] >= margin) & (pts[:, 0] <= CAMERA["width"] - margin) &
              (pts[:, 1] >= margin) & (pts[:, 1] <= CAMERA["height"] - margin))
    if not inside.any():
        return None
    i = np.flatnonzero(inside)
    return pts[i[0]], pts[i[-1]]


def edge_ends(tower, folder, edge, frame):
    p = pose(folder, frame)
    return project(p, tower.corners[edge[0]]), project(p, tower.corners[edge[1]])


def in_view(tower, folder, edge, frame, min_px):
    p = pose(folder, frame)
    if not any(tower.faces_camera(p, f) for f in tower.faces_of(edge)):
        return False
    part = in_image(*edge_ends(tower, folder, edge, frame))
    return part is not None and np.linalg.norm(part[1] - part[0]) >= min_px


def stretches(tower, folder, edge, min_px):
    """[(first, last)] frames where the edge is in view, each stretch unbroken."""
    seen = [in_view(tower, folder, edge, f, min_px) for f in FRAMES]
    return [(g[0], g[-1]) for g in (list(grp) for k, grp in itertools.groupby(FRAMES, key=lambda f: seen[f - 1])
                                    if k)]


def write_edge_task(tower, folder, edge, first, last, out_dir):
    """(task, truth CSV) for tracking `edge` over frames first..last."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    a, b = in_image(*edge_ends(tower, folder, edge, first))
    init = [np.round(a + t * (b - a), 2).tolist() for t in (0.25, 0.75)]
    name = f"castle-simu-edge-{edge[0]}-{edge[1]}"
    raw = {"name": name, "camera": dict(CAMERA), "scene": [{"type": "line", "init": init}],
           "desired_features": [0, 0], "desired_depth": 0.5, "control": {"lambda": 0.5, "dt": 0.04}}
    task = out_dir / "task.yaml"
    tf.write_task(raw, task)
    cam = tf.load_task(task).camera
    rows, theta_ref = [], None
    for f in range(first, last + 1):
        a, b = edge_ends(tower, folder, edge, f)
        rho, theta = line_features(a, b - a, cam, theta_ref)
        theta_ref = theta
        rows.append(f"{f},{rho:.10g},{theta:.10g}")
    truth = out_dir / "truth.csv"
    truth.write_text("frame,rho,theta\n" + "\n".join(rows) + "\n")
    return task, truth


def _to_segment(p, a, b):
    t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
    return float(np.linalg.norm(p - (a + t * (b - a))))


def nearest_other_edge_px(tower, folder, edge, frame, within_deg=20, min_px=20):
    """How far (pixels, the median over the edge's length) the nearest other tower edge in view
    and within `within_deg` of parallel lies from `edge` in `frame`: a face turning edge-on brings
    two of its edges together, and there the edge cannot be told from the other (inf: none)."""
    a, b = edge_ends(tower, folder, edge, frame)
    direction = (b - a) / np.linalg.norm(b - a)
    points = [a + t * (b - a) for t in np.linspace(0.1, 0.9, 9)]
    nearest = np.inf
    for other in tower.edges:
        if other == edge or not in_view(tower, folder, other, frame, min_px):
            continue
        c, d = edge_ends(tower, folder, other, frame)
        if abs(direction @ (d - c)) / np.linalg.norm(d - c) < np.cos(np.radians(within_deg)):
            continue
        nearest = min(nearest, float(np.median([_to_segment(p, c, d) for p in points])))
    return nearest


def _bilinear(image, x, y):
    x0, y0 = int(np.floor(x)), int(np.floor(y))
    fx, fy = x - x0, y - y0
    return (image[y0, x0] * (1 - fx) * (1 - fy) + image[y0, x0 + 1] * fx * (1 - fy) +
            image[y0 + 1, x0] * (1 - fx) * fy + image[y0 + 1, x0 + 1] * fx * fy)


def model_offset_px(tower, folder, edge, frame, samples=9, reach_px=6.0):
    """Where the frame's edge lies across the model's edge: at `samples` points along the part
    in view, the offset (pixels, along the normal, 0.25 px steps) of the strongest grey-level
    gradient within `reach_px` (NaN where the gradient is under 5 grey levels a pixel). Reads
    the frame only: a check of the model against the frames that no tracker takes part in."""
    import cv2
    image = cv2.imread(str(Path(folder) / "Images" / f"Image_{frame:04d}.pgm"), cv2.IMREAD_GRAYSCALE).astype(float)
    a, b = in_image(*edge_ends(tower, folder, edge, frame), margin=reach_px + 2)
    d = (b - a) / np.linalg.norm(b - a)
    normal = np.array([-d[1], d[0]])
    steps = np.arange(-reach_px, reach_px + 1e-9, 0.25)
    offsets = []
    for t in np.linspace(0.1, 0.9, samples):
        p = a + t * (b - a)
        profile = np.array([_bilinear(image, *(p + k * normal)) for k in steps])
        gradient = np.abs(np.gradient(profile, 0.25))
        offsets.append(steps[np.argmax(gradient)] if gradient.max() >= 5 else np.nan)
    return np.array(offsets)


@dataclass
class EdgeRun:
    edge: tuple
    faces: list
    first: int
    last: int
    tracked: np.ndarray   # per frame
    rho_px: np.ndarray    # |Δρ| per frame (pixels)
    theta_deg: np.ndarray  # |Δθ| per frame
    nearest_px: np.ndarray  # nearest_other_edge_px per frame

    @property
    def frames(self):
        return self.last - self.first + 1

    def off_frames(self, px=1.0):
        """Frames logged tracked more than `px` off in ρ."""
        return [self.first + i for i in np.flatnonzero(self.tracked & (self.rho_px > px))]

    def crowded_frames(self, px=CROWDED_PX):
        """Frames where another tower edge lies within `px` of this one."""
        return [self.first + i for i in np.flatnonzero(self.nearest_px < px)]


def track_edge(tower, folder, edge, first, last, out_dir, exe):
    task, truth = write_edge_task(tower, folder, edge, first, last, out_dir)
    run_dir = Path(out_dir) / "run"
    run_primservo(exe, "run", task, run_dir, str(Path(folder) / "Images" / "Image_%04d.pgm"),
                  extra=["-q", "--first", str(first), "--last", str(last)])
    n = last - first + 1
    nearest = np.array([nearest_other_edge_px(tower, folder, edge, f) for f in range(first, last + 1)])
    try:
        log = L.read_run(run_dir)
    except L.LogError:
        nan = np.full(n, np.nan)
        return EdgeRun(edge, tower.faces_of(edge), first, last, np.zeros(n, bool), nan, nan, nearest)
    names = tf.load_task(task).feature_names()
    C.with_ground_truth(log, truth, names)
    drho, dth = C.line_errors_per_row(log, names)
    tracked = np.zeros(n, bool)
    rows = np.asarray(C.tracked_rows(log), bool)
    tracked[:len(rows)] = rows
    pad = lambda v: np.concatenate([np.asarray(v, float), np.full(n - len(v), np.nan)])
    return EdgeRun(edge, tower.faces_of(edge), first, last, tracked, pad(drho * CAMERA["px"]), pad(np.degrees(dth)),
                   nearest)


def track_every_edge(out_dir, exe=None, folder=FOLDER, min_px=60):
    exe = find_primservo(exe)
    tower = load_tower(folder)
    runs = []
    for edge in tower.edges:
        for first, last in stretches(tower, folder, edge, min_px):
            runs.append(track_edge(tower, folder, edge, first, last,
                                   Path(out_dir) / f"edge_{edge[0]}_{edge[1]}_from_{first}", exe))
    return runs


def _frames_text(frames):
    return f"{len(frames)} ({frames[0]}–{frames[-1]})" if frames else "0"


def format_markdown(runs):
    lines = ["| edge (corners) | between faces | frames | tracked | Δρ median / max (px) | Δθ max (°) | tracked > 1 px off "
             f"| another edge within {CROWDED_PX} px |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        t = r.tracked
        rho = f"{np.median(r.rho_px[t]):.2f} / {np.max(r.rho_px[t]):.2f}" if t.any() else "–"
        dth = f"{np.max(r.theta_deg[t]):.2f}" if t.any() else "–"
        lines.append(f"| {r.edge[0]}–{r.edge[1]} | {' / '.join(r.faces)} | {r.first}–{r.last} | {int(t.sum())}/{r.frames} | "
                     f"{rho} | {dth} | {_frames_text(r.off_frames())} | {_frames_text(r.crowded_frames())} |")
    return "\n".join(lines)
