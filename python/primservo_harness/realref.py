"""Ground truth of real sequences, made with OpenCV alone (no ViSP, no primservo code).

``primservo-harness reference TASK.yaml --images PATTERN --out REF.csv`` writes one row per
frame of the sequence. Both primitives are segmented the same way: an Otsu threshold of the
lightly smoothed frame, then the bright connected component the task's init points touch
in the first frame and, in later frames, the one that overlaps most the previous frame's
(so a second bright object appearing elsewhere is never taken). Its contour points within
``BORDER`` px of the image border are dropped (they are the border, not the object); the
others are refined to sub-pixel along the contour normal (the crossing of the mean of the
grey levels on the two sides, :func:`refine_along_normals`). Then:

- a line (``type: line``): a Huber-robust fit (``cv2.fitLine``) of the refined points of the
  longest straight run of the contour, written as the task's features ``rho, theta``
  (normalised, x cos θ + y sin θ = ρ, θ on the branch of the init) and in pixels
  (``rho_px, theta_deg``), with ``visible_px`` the fitted segment's length in the image;
- with ``dark`` (``reference --dark``), a line that is the side of a dark object on a light
  one (a dark square on a box, ViSP-images/mire-2): the dark component along the previous
  frame's line, thresholded by Otsu's level of the pixels within ``LOCAL_PX`` of it (the
  frame's global level moves with what else it shows), and the straight run of its contour
  within ``NEAR_PX`` of that line (not the square's next side);
- an ellipse (``type: ellipse``): ``cv2.fitEllipse`` of the refined points, written as the
  task's features ``x, y, n20, n11, n02`` (ViSP's vpFeatureEllipse: centre and centred
  second moments over the area, normalised) and in pixels (``u, v, a, b, angle_deg``), with
  ``visible`` the fraction of the fitted ellipse inside the image;
- with ``edge`` (``reference --edge``), a line that is an edge between two surfaces, with no
  object to segment (a platform's front edge under a lit top, mbt-depth/castel): followed
  as a cylinder's limb is (below), its brighter side read off the first frame beside the
  init points;
- a cylinder (``type: cylinder``, two init points on each limb): each limb followed on its
  own, without segmentation (a dark sleeve or a textured box against a limb changes what
  lies beside it along its length): Canny's edge pixels near the previous frame's limb
  whose gradient has the limb's polarity, their longest straight run, refined and fitted as
  a line's (:func:`follow_limb`); written as ``rho1, theta1, rho2, theta2`` in the order of
  the init points, in pixels too, with each limb's fitted length ``visible1_px``,
  ``visible2_px``. ``dark``: the tube is darker than what lies around it.
"""
from __future__ import annotations

import csv
from pathlib import Path

import cv2
import numpy as np

BORDER = 3          # px: contour points this close to the border are the border's
PROFILE_HALF = 7    # px sampled on each side of a contour point along its normal
NEAR_PX = 15        # px: a dark object's line is looked for this near the previous frame's (it moves up to 10 px a frame)
NEAR_BEYOND_PX = 30 # px: and this far beyond its ends
LOCAL_PX = 20       # px: and its threshold is Otsu's of the pixels this near that line
MAX_TURN_DEG = 5    # degrees: a cylinder's limb turns less than this from frame to frame
MAX_GRADIENT_TURN_DEG = 30  # degrees: a limb's edge pixel has its gradient this near the limb's normal
CANNY_LOW, CANNY_HIGH = 20, 60  # a limb's edges (grey levels per pixel of the smoothed frame)
MIN_STEP = 20  # grey levels between a profile's two sides for a sub-pixel edge point
FAINT_CANNY, FAINT_MIN_STEP = (8, 24), 6  # ``faint``: an edge of about ten grey levels (a white sheet on a white table)
EDGE_SIDE_PX = 5     # px: an edge's two sides are compared this far off it in the first frame
EDGE_SIDE_FAR_PX = 1e4  # px: and its bright side is marked by a point this far off it
MIN_ELLIPSE_POINTS = 12  # contour points an ellipse is fitted to, at least (a dot 6 px across has 16)


class ReferenceFitError(ValueError):
    """A frame where the reference cannot be made (no object, too few points)."""


def segment(img, seed_mask=None, previous=None, dark=False, local=None):
    """Bright (``dark``: dark) component of the Otsu-thresholded frame: the one that
    ``seed_mask`` (bool image, e.g. around the init points) touches most, else the one
    overlapping ``previous`` most. ``local`` (bool image): Otsu's level from those pixels
    only (the two sides of an edge, whatever else the frame shows)."""
    smooth = cv2.GaussianBlur(img, (0, 0), 1.0)
    mode = cv2.THRESH_BINARY_INV if dark else cv2.THRESH_BINARY
    if local is not None:
        level, _ = cv2.threshold(smooth[local].reshape(-1, 1), 0, 255, mode + cv2.THRESH_OTSU)
        _, bw = cv2.threshold(smooth, level, 255, mode)
    else:
        _, bw = cv2.threshold(smooth, 0, 255, mode + cv2.THRESH_OTSU)
    n, labels = cv2.connectedComponents(bw)
    ref = seed_mask if seed_mask is not None else previous
    if ref is None:
        raise ReferenceFitError("no seed for the segmentation")
    counts = np.bincount(labels[ref], minlength=n)
    counts[0] = 0
    best = int(np.argmax(counts))
    if counts[best] == 0:
        raise ReferenceFitError("no bright component at the seed")
    return labels == best


def contour_points(mask):
    """(N, 2) float contour points of the mask's outer boundary away from the image border."""
    cs, _ = cv2.findContours(mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    pts = max(cs, key=len)[:, 0, :].astype(float)
    h, w = mask.shape
    keep = (pts[:, 0] >= BORDER) & (pts[:, 0] <= w - 1 - BORDER) & (pts[:, 1] >= BORDER) & (pts[:, 1] <= h - 1 - BORDER)
    return pts[keep]


def refine_along_normals(img, pts, normals, min_step=MIN_STEP):
    """Sub-pixel edge points: along each unit normal (pointing from the bright side to the
    dark side), the place where the bilinear grey profile crosses the mean of its two ends'
    levels (the median of the first and last three samples). Points whose profile has no
    single crossing, or whose two ends differ by less than ``min_step``, are dropped."""
    f = img.astype(np.float32)
    t = np.arange(-PROFILE_HALF, PROFILE_HALF + 1, dtype=np.float32)
    su = (pts[:, 0:1] + t[None] * normals[:, 0:1]).astype(np.float32)
    sv = (pts[:, 1:2] + t[None] * normals[:, 1:2]).astype(np.float32)
    prof = cv2.remap(f, su, sv, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    hi, lo = np.median(prof[:, :3], axis=1), np.median(prof[:, -3:], axis=1)
    mid = 0.5 * (hi + lo)
    out = []
    for i in range(len(pts)):
        if hi[i] - lo[i] < min_step:
            continue
        below = prof[i] < mid[i]
        j = np.nonzero(below[1:] & ~below[:-1])[0]
        if len(j) != 1:
            continue
        j = j[0]
        a, b = prof[i, j], prof[i, j + 1]
        s = t[j] + (a - mid[i]) / (a - b)
        out.append(pts[i] + s * normals[i])
    return np.array(out).reshape(-1, 2)


def _line_normal_towards_dark(mask, p, n):
    """Flip the normal n so that it points out of the bright mask at point p."""
    q = np.round(p + 3 * n).astype(int)
    h, w = mask.shape
    q = np.clip(q, [0, 0], [w - 1, h - 1])
    return -n if mask[q[1], q[0]] else n


def straight_run(pts, tol=1.5, direction=None):
    """The points of the longest straight part of a contour: RANSAC-like search over pairs
    of points, the line with the most points within ``tol`` px; with ``direction`` (a unit
    vector) only lines within ``MAX_TURN_DEG`` of it (a limb, not an edge crossing it)."""
    rng = np.random.default_rng(0)
    best = None
    for _ in range(300):
        i, j = rng.choice(len(pts), 2, replace=False)
        d = pts[j] - pts[i]
        if np.hypot(*d) < 20:
            continue
        if direction is not None and abs(d @ direction) < np.cos(np.radians(MAX_TURN_DEG)) * np.hypot(*d):
            continue
        n = np.array([-d[1], d[0]]) / np.hypot(*d)
        inl = np.abs((pts - pts[i]) @ n) < tol
        if best is None or inl.sum() > best.sum():
            best = inl
    if best is None or best.sum() < 10:
        raise ReferenceFitError("no straight edge on the contour")
    return pts[best]


def fit_line(img, mask, near=None, dark=False):
    """(point, unit direction, (lo, hi)) in pixels of the straight edge of the mask (its
    extent along the direction from the point: lo … hi): its
    longest, or with ``near`` = (point, direction) the one on the contour within ``NEAR_PX``
    of that line (a dark square's side, not the next one). ``dark``: the mask is the dark side."""
    pts = contour_points(mask)
    if near is not None:
        p0, d0, lo, hi = near
        d0 = np.asarray(d0, float) / np.hypot(*d0)
        n0 = np.array([-d0[1], d0[0]])
        along = (pts - p0) @ d0
        pts = pts[(np.abs((pts - p0) @ n0) < NEAR_PX) & (along > lo - NEAR_BEYOND_PX) & (along < hi + NEAR_BEYOND_PX)]
        if len(pts) < 10:
            raise ReferenceFitError("no contour near the previous line")
    pts = straight_run(pts)
    vx, vy, x0, y0 = cv2.fitLine(pts.astype(np.float32), cv2.DIST_L2, 0, 0.01, 0.01).ravel()
    d = np.array([vx, vy], float)
    n = _line_normal_towards_dark(mask, np.array([x0, y0]), np.array([-d[1], d[0]]))
    if dark:
        n = -n  # out of a dark mask is towards the bright side
    refined = refine_along_normals(img, pts, np.repeat(n[None], len(pts), 0))
    if len(refined) < 10:
        raise ReferenceFitError("too few sub-pixel edge points on the line")
    vx, vy, x0, y0 = cv2.fitLine(refined.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01).ravel()
    d = np.array([vx, vy], float)
    along = (refined - [x0, y0]) @ d
    return np.array([x0, y0], float), d, (float(along.min()), float(along.max()))


def fit_ellipse(img, mask):
    """((u, v), (a, b) semi-axes, angle of a in degrees, image coordinates) of the mask's contour."""
    pts = contour_points(mask)
    if len(pts) < MIN_ELLIPSE_POINTS:
        raise ReferenceFitError("too few contour points off the border for an ellipse")
    (cu, cv_), _, _ = cv2.fitEllipse(pts.astype(np.float32))
    normals = pts - [cu, cv_]
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    refined = refine_along_normals(img, pts, normals)
    if len(refined) < MIN_ELLIPSE_POINTS:
        raise ReferenceFitError("too few sub-pixel points for an ellipse")
    (cu, cv_), (w, h), ang = cv2.fitEllipse(refined.astype(np.float32))
    return (cu, cv_), (w / 2, h / 2), ang


def ellipse_features(centre, axes, angle_deg, cam):
    """ViSP's (x, y, n20, n11, n02) of an image ellipse: centre and μ_ij / area, normalised
    (for semi-axes a, b at angle φ: μ20/area = (a² cos²φ + b² sin²φ)/4, μ11/area =
    (a² − b²) sinφ cosφ / 4, μ02/area = (a² sin²φ + b² cos²φ)/4)."""
    (u, v), (a, b), phi = centre, axes, np.radians(angle_deg)
    c, s = np.cos(phi), np.sin(phi)
    m20 = (a * a * c * c + b * b * s * s) / 4
    m11 = (a * a - b * b) * s * c / 4
    m02 = (a * a * s * s + b * b * c * c) / 4
    return np.array([(u - cam.u0) / cam.px, (v - cam.v0) / cam.py,
                     m20 / cam.px ** 2, m11 / (cam.px * cam.py), m02 / cam.py ** 2])


def line_features(point, direction, cam, theta_ref=None):
    """(ρ, θ) normalised of the pixel line through ``point`` along ``direction``, on the
    branch nearest θ_ref."""
    p = np.array([(point[0] - cam.u0) / cam.px, (point[1] - cam.v0) / cam.py])
    d = np.array([direction[0] / cam.px, direction[1] / cam.py])
    n = np.array([d[1], -d[0]]) / np.hypot(*d)
    theta = np.arctan2(n[1], n[0])
    rho = float(p @ n)
    if theta_ref is not None and abs((theta - theta_ref + np.pi) % (2 * np.pi) - np.pi) > np.pi / 2:
        rho, theta = -rho, theta + np.pi
    if theta_ref is not None:
        theta = theta_ref + ((theta - theta_ref + np.pi) % (2 * np.pi) - np.pi)
    return rho, float(theta)


def _visible_ellipse(centre, axes, angle_deg, w, h):
    a = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    phi = np.radians(angle_deg)
    u = centre[0] + axes[0] * np.cos(a) * np.cos(phi) - axes[1] * np.sin(a) * np.sin(phi)
    v = centre[1] + axes[0] * np.cos(a) * np.sin(phi) + axes[1] * np.sin(a) * np.cos(phi)
    return float(((u >= 0) & (u <= w - 1) & (v >= 0) & (v <= h - 1)).mean())


def seed_mask(shape, init, kind):
    """Pixels that pick the object in the first frame: for an ellipse, the inside of the
    polygon of its init points; for a line, the bright side next to its init segment is
    chosen by :func:`segment` from a thin band around the segment."""
    m = np.zeros(shape, np.uint8)
    pts = np.round(np.asarray(init, float)).astype(np.int32)
    if kind == "ellipse":
        cv2.fillPoly(m, [cv2.convexHull(pts)], 1)
    else:
        cv2.line(m, tuple(pts[0]), tuple(pts[1]), 1, thickness=9)
    return m.astype(bool)


def _band(shape, ends, half_width):
    """Pixels within ``half_width`` of the segment ``ends``."""
    m = np.zeros(shape, np.uint8)
    a, b = (tuple(int(round(c)) for c in e) for e in ends)
    cv2.line(m, a, b, 1, thickness=2 * half_width + 1)
    return m.astype(bool)


def limb_edge_points(img, near, inward, dark, canny=(CANNY_LOW, CANNY_HIGH)):
    """Edge pixels of a cylinder's limb near the previous frame's line ``near`` = (point,
    unit direction, (lo, hi)): Canny's edges within ``NEAR_PX`` of it whose gradient is
    within ``MAX_GRADIENT_TURN_DEG`` of its normal, pointing out of a dark object (``dark``)
    or into a bright one (``inward``: the unit normal towards the cylinder's inside)."""
    smooth = cv2.GaussianBlur(img, (0, 0), 1.0)
    edges = cv2.Canny(smooth, canny[0], canny[1], L2gradient=True)
    gu = cv2.Sobel(smooth.astype(np.float32), cv2.CV_32F, 1, 0, ksize=3)
    gv = cv2.Sobel(smooth.astype(np.float32), cv2.CV_32F, 0, 1, ksize=3)
    p0, d0, (lo, hi) = near
    vs, us = np.nonzero(edges)
    pts = np.stack([us, vs], 1).astype(float)
    along, across = (pts - p0) @ d0, (pts - p0) @ inward
    keep = (np.abs(across) < NEAR_PX) & (along > lo - NEAR_BEYOND_PX) & (along < hi + NEAR_BEYOND_PX)
    g = np.stack([gu[vs, us], gv[vs, us]], 1)
    towards = (g @ inward) * (-1.0 if dark else 1.0)  # the gradient points from dark to bright
    keep &= towards > np.cos(np.radians(MAX_GRADIENT_TURN_DEG)) * np.linalg.norm(g, axis=1)
    return pts[keep]


def follow_limb(frames, init, inside, cam, dark, canny=(CANNY_LOW, CANNY_HIGH), min_step=MIN_STEP):
    """[(ρ, θ, visible px, a point on it)] of a cylinder's limb over ``frames``, from its ``init`` segment
    in the first frame (``inside``: a pixel inside the cylinder's image): Canny's edge pixels
    along the previous frame's line with the limb's polarity (:func:`limb_edge_points`),
    their longest straight run turning less than ``MAX_TURN_DEG``, refined to sub-pixel
    along the normal (:func:`refine_along_normals`) and fitted (Huber). No segmentation:
    what lies on either side of a limb (a dark sleeve, a textured cube, the other limb's
    shading) changes along it."""
    a, b = np.asarray(init, float)
    d = (b - a) / np.hypot(*(b - a))
    near = (a, d, (0.0, float(np.hypot(*(b - a)))))
    theta_ref = line_features(a, b - a, cam)[1]
    out = []
    for number, img in frames:
        p0, d0, _ = near
        inward = np.array([-d0[1], d0[0]])
        if (np.asarray(inside, float) - p0) @ inward < 0:
            inward = -inward
        pts = limb_edge_points(img, near, inward, dark, canny)
        try:
            if len(pts) < 10:
                raise ReferenceFitError("no edge of the limb's polarity near the previous line")
            pts = straight_run(pts, direction=d0)
            normal = inward if dark else -inward  # refine_along_normals: from the bright side to the dark one
            refined = refine_along_normals(img, pts, np.repeat(normal[None], len(pts), 0), min_step)
            if len(refined) < 10:
                raise ReferenceFitError("too few sub-pixel edge points on the limb")
        except ReferenceFitError as e:
            raise ReferenceFitError(f"frame {number}: {e}") from None
        vx, vy, x0, y0 = cv2.fitLine(refined.astype(np.float32), cv2.DIST_HUBER, 0, 0.01, 0.01).ravel()
        d = np.array([vx, vy], float)
        if d @ d0 < 0:
            d = -d
        along = (refined - [x0, y0]) @ d
        near = (np.array([x0, y0], float), d, (float(along.min()), float(along.max())))
        rho, theta = line_features(near[0], d, cam, theta_ref)
        theta_ref = theta
        out.append((rho, theta, float(along.max() - along.min()), near[0]))
    return out


def _cylinder_rows(prim, frames, cam, dark):
    init = prim.get("init")
    if not (isinstance(init, list) and len(init) == 4):
        raise ReferenceFitError("a cylinder's reference needs its four init points (two on each limb)")
    inside = np.mean(np.asarray(init, float), axis=0)  # between the two limbs
    limbs = [follow_limb(frames, init[2 * i:2 * i + 2], inside, cam, dark) for i in (0, 1)]
    rows = []
    for (number, _), l1, l2 in zip(frames, *limbs):
        row = {"frame": number}
        for i, (rho, theta, visible, _) in ((1, l1), (2, l2)):
            row.update({f"rho{i}": rho, f"theta{i}": theta})
        for i, (rho, theta, visible, _) in ((1, l1), (2, l2)):
            row.update({f"rho{i}_px": rho * cam.px, f"theta{i}_deg": np.degrees(theta), f"visible{i}_px": visible})
        rows.append(row)
    return rows


def bright_side(img, init, offset=EDGE_SIDE_PX):
    """A point far on the brighter side of the segment ``init`` in ``img`` (the side whose
    pixels ``offset`` px off the segment's middle half are brighter on average): far, so that
    it stays on that side as the edge moves from frame to frame."""
    a, b = np.asarray(init, float)
    d = (b - a) / np.hypot(*(b - a))
    n = np.array([-d[1], d[0]])
    h, w = img.shape
    means = []
    for sign in (1, -1):
        pts = [a + t * (b - a) + sign * offset * n for t in np.linspace(0.25, 0.75, 21)]
        grey = [img[int(round(p[1])), int(round(p[0]))] for p in pts if 0 <= p[0] < w and 0 <= p[1] < h]
        means.append(np.mean(grey) if grey else -1.0)
    sign = 1 if means[0] >= means[1] else -1
    return (a + b) / 2 + sign * EDGE_SIDE_FAR_PX * n


def _edge_line_rows(prim, frames, cam, faint=False):
    """A line that is an edge between two surfaces, followed as a limb (:func:`follow_limb`)
    with its brighter side towards the limb's inside; ``faint``: Canny's thresholds
    ``FAINT_CANNY`` and profiles of ``FAINT_MIN_STEP`` grey levels."""
    init = prim["init"]
    inside = bright_side(frames[0][1], init)
    rows = []
    canny, step = (FAINT_CANNY, FAINT_MIN_STEP) if faint else ((CANNY_LOW, CANNY_HIGH), MIN_STEP)
    for (number, _), (rho, theta, visible, p) in zip(frames, follow_limb(frames, init, inside, cam, False, canny, step)):
        rows.append({"frame": number, "rho": rho, "theta": theta, "rho_px": rho * cam.px,
                     "theta_deg": np.degrees(theta), "visible_px": visible, "u": p[0], "v": p[1]})
    return rows


def _write_rows(rows, out_csv):
    out_csv = Path(out_csv)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    with open(out_csv, "w", newline="") as fh:
        wr = csv.DictWriter(fh, fieldnames=list(rows[0]))
        wr.writeheader()
        for r in rows:
            wr.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in r.items()})


def make_reference(task, frames, out_csv, dark=False, edge=False, faint=False):
    """Write the reference CSV of a sequence (``frames``: [(number, grey image)]) for the
    task's only primitive (a line, an ellipse or a cylinder with init points); returns the
    rows. ``dark``: the object is the dark side of the edge (a line: a dark square's side,
    followed from frame to frame near where it was; a cylinder: a dark tube on a light
    background). A cylinder's limbs are each followed as such a side (:func:`follow_limb`),
    in the order of the init points (two per limb). ``edge``: a line that is an edge between
    two surfaces (:func:`_edge_line_rows`); ``faint`` (with ``edge``): a step of about ten grey
    levels, its edge pixels found with lower thresholds."""
    prim = task.raw["scene"][0]
    kind = prim["type"]
    cam = task.camera
    if edge:
        if kind != "line" or not isinstance(prim.get("init"), list) or dark:
            raise ReferenceFitError("--edge is for a line with init points (and not with --dark)")
        rows = _edge_line_rows(prim, frames, cam, faint)
        _write_rows(rows, out_csv)
        return rows
    if faint:
        raise ReferenceFitError("--faint is for an edge (with --edge)")
    if kind == "cylinder":
        rows = _cylinder_rows(prim, frames, cam, dark)
        _write_rows(rows, out_csv)
        return rows
    if dark and kind != "line":
        raise ReferenceFitError("--dark is for a line or a cylinder (the side of a dark object)")
    if kind not in ("line", "ellipse") or not isinstance(prim.get("init"), list):
        raise ReferenceFitError("the task's scene[0] must be a line, an ellipse or a cylinder with init points")
    rows, previous, theta_ref, near = [], None, None, None
    if dark:
        a, b = np.asarray(prim["init"], float)
        near = (a, b - a, 0.0, float(np.hypot(*(b - a))))
    for k, (number, img) in enumerate(frames):
        h, w = img.shape
        if dark and k > 0:
            # The dark object's component is the one along the previous frame's line: another
            # dark region joined to it (a dark poster above a dark square) may overlap more of
            # the previous mask than the square itself does.
            p0, d0, lo, hi = near
            ends = [p0 + lo * d0, p0 + hi * d0]
            band = _band(img.shape, ends, LOCAL_PX)
            mask = segment(img, band, None, dark, local=band)
        else:
            mask = segment(img, seed_mask(img.shape, prim["init"], kind) if k == 0 else None, previous, dark)
        previous = mask
        if kind == "line":
            p, d, (lo, hi) = fit_line(img, mask, near, dark)
            length = hi - lo
            if dark:
                near = (p, d, lo, hi)
            if theta_ref is None:
                a, b = np.asarray(prim["init"], float)
                theta_ref = line_features(a, b - a, cam)[1]
            rho, theta = line_features(p, d, cam, theta_ref)
            theta_ref = theta
            rows.append({"frame": number, "rho": rho, "theta": theta,
                         "rho_px": rho * cam.px, "theta_deg": np.degrees(theta), "visible_px": length,
                         "u": p[0], "v": p[1]})
        else:
            c, ax, ang = fit_ellipse(img, mask)
            s = ellipse_features(c, ax, ang, cam)
            rows.append({"frame": number, **dict(zip(("x", "y", "n20", "n11", "n02"), s)),
                         "u": c[0], "v": c[1], "a": ax[0], "b": ax[1], "angle_deg": ang,
                         "visible": _visible_ellipse(c, ax, ang, w, h)})
    _write_rows(rows, out_csv)
    return rows


def read_frames(pattern, first=None, last=None):
    """[(number, grey image)] of a numbered image pattern (``image.%04d.pgm``)."""
    out, k = [], (first if first is not None else 0)
    misses = 0
    while last is None or k <= last:
        p = Path(pattern % k)
        if p.exists():
            out.append((k, cv2.imread(str(p), cv2.IMREAD_GRAYSCALE)))
            misses = 0
        elif out or misses > 2:
            break
        else:
            misses += 1
        k += 1
    if not out:
        raise ReferenceFitError(f"{pattern}: no image found")
    return out
