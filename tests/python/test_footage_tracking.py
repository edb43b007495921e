"""`primservo run` with its DEFAULT tracker settings on fast footage: the harness's hand-held
sequences and the real sequences of Debian's visp-images-data, checked by `check --mode
run` against ground truth the harness makes itself. Every frame must be tracked, with no
loss and no re-initialisation, lines within 0.5 px and 0.2°, ellipse and sphere centres
within 1 px, no row on another object (issue 8). Marked `issue8_tracker` (conftest.py).

$PRIMSERVO_TRACKER='{"range": 35}' merges tracker keys into the tasks, to check the harness
side of these tests with the tracker as it was before issue 8."""
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import HANDHELD, REPO, tracker_override
from primservo_harness import castle_simu as CS
from primservo_harness import check as C
from primservo_harness import logs as L
from primservo_harness import realref
from primservo_harness import taskfile as tf
from primservo_harness.oracle.features import align_line

VISP_IMAGES = Path("/usr/share/visp-images-data/ViSP-images")
REAL = {"line": ("real_line", "line", 33), "ellipse": ("real_ellipse", "ellipse-1", 50),
        "circle": ("real_circle", "mire-2", 501), "square_edge": ("real_square_edge", "mire-2", 501),
        "dot": ("real_dot", "mire-2", 501), "cube_dot": ("real_cube_dot", "cube", 80),
        "cylinder": ("real_cylinder", "mbt/cube", 218)}
FIRST = {"cube_dot": 0, "cylinder": 0}  # the first file number (ViSP-images/cube and mbt/cube count from 0)
PATTERN = {"cylinder": "image%04d.pgm"}  # the file names, when not image.%04d.pgm
DARK = {"square_edge", "cylinder"}  # their reference follows the dark side of the edge (`reference --dark`)
TOL = {"line_px": 0.5, "line_deg": 0.2, "sphere_px": 1.0, "ellipse_px": 1.0, "mu_rel": 0.05}
# Hand-held frames: the issue's accuracy holds on the median frame and, for the line, on
# every frame. A line is placed where its edge's template (learnt on sharp frames) fits,
# shifted and motion-blurred (README, "Fast footage"): the line's worst frame went from
# 0.36 px / 0.24° to 0.10 px / 0.10°, the cylinder's from 1.50 px / 0.86° to 0.60 px / 0.23°
# (its right limb, a 13-grey step onto a shaded inside: the sharp frames' edge rule, which
# centres the template, places it 0.3-0.4 px outside; fast frames add their scatter); before
# the blurred-edge refinement they were 1.98 px / 0.71° and 2.81 px / 1.43°. The sphere 0.99 px,
# the issue's 1 px, since a sphere cut by the border is fitted as a sphere (1.36 px before).
# The square's side in mire-2 is at times 75-90 px long between its corners: its worst frame
# was 0.58 px / 0.71° off the reference (237, a one-frame blip of the tracker's angle) before
# lines were placed by their edge templates, 0.25 px / 0.22° since; the median frame is within
# 0.1 px. The real line's last
# frames show 57-66 px of it (it leaves the view): from automatic detection frame 32 is
# 0.22° off the reference (0.11 px at the ends of what is in view), where the reference's
# own angle jumps by 0.8° between frames 31 and 33.
# The real cylinder (a grey tube, a calibrated camera): its limbs within 0.44-0.57 px and
# 0.17-0.19° of the reference on every frame, within 0.12 px and 0.07° on the median frame;
# a dark sleeve against the left limb from frame 60 made a template learnt against the light
# table explain the change as 6 px of motion blur and put that limb 2.9 px / 0.6° off (frame
# 106) before a match's blur was bounded by the line's motion.
TOL_REAL_WORST = {"square_edge": {"line_px": 0.5, "line_deg": 0.3}, "line": {"line_deg": 0.25},
                  "cylinder": {"line_px": 0.75, "line_deg": 0.25}}
TOL_HANDHELD_WORST = {
    "line": {"line_px": 0.5, "line_deg": 0.2, "mu_rel": 0.08},
    "cylinder": {"line_px": 0.75, "line_deg": 0.3, "mu_rel": 0.08},
    "sphere": {"sphere_px": 1.0, "ellipse_px": 1.0, "mu_rel": 0.08},
}


def task_with_override(path, out):
    """The task itself, or a copy beside ``out`` with $PRIMSERVO_TRACKER's keys merged in."""
    over = tracker_override()
    if not over:
        return Path(path)
    raw = yaml.safe_load(Path(path).read_text())
    raw["tracker"] = {**(raw.get("tracker") or {}), **over}
    Path(out).mkdir(parents=True, exist_ok=True)
    return tf.write_task(raw, Path(out) / Path(path).name)


def assert_every_frame_tracked(results, run_dir, frames):
    table = C.format_table(results)
    assert all(r.passed for r in results), table
    log = L.read_run(run_dir)
    assert len(log) == frames and np.all(log.col("tracked") == 1), table


def images(kind):
    """The file pattern of a real sequence."""
    return VISP_IMAGES / REAL[kind][1] / PATTERN.get(kind, "image.%04d.pgm")


def need_visp_images(sub):
    if not (VISP_IMAGES / sub).is_dir():
        pytest.skip(f"{VISP_IMAGES / sub} is missing: install Debian's visp-images-data "
                    "(scripts/setup.sh does: apt-get install visp-images-data)")


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("name", HANDHELD)
def test_handheld_sequences_are_tracked_with_default_settings(primservo_exe, handheld_sequences, tmp_path, name):
    seq = handheld_sequences[name]
    task = task_with_override(seq / "task.yaml", tmp_path)
    frames = len(list(seq.glob("image.*.png")))
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", seq / "image.%04d.png",
                           seq / "ground_truth.csv", tol={**TOL, **TOL_HANDHELD_WORST[name]})
    assert_every_frame_tracked(res, run_dir, frames)
    assert_median_accuracy(run_dir, seq / "ground_truth.csv")


def assert_median_accuracy(run_dir, ground_truth):
    """The issue's accuracy (lines 0.5 px and 0.2°, centres 1 px) on the median frame; the
    ground truth's rows are those of the log's frames (``--first``, ``--step``)."""
    log = L.read_run(run_dir)
    truth = L.read_log_csv(ground_truth)
    row_of = {int(f): j for j, f in enumerate(truth["frame"])}
    rows = np.array([row_of[int(f)] for f in C.frame_numbers(log)])
    px = tf.load_task(Path(run_dir) / "task.yaml").camera.px
    names = log.feature_names()
    for i, name in enumerate(names):
        base = name.split(":")[-1]
        err = np.asarray(log.col(f"s_{i}")) - np.asarray(truth[name])[rows]
        if base.startswith("rho"):
            # (ρ, θ) and (−ρ, θ + π) are the same line: the truth on the log's branch.
            s_rho, s_theta = log.col(f"s_{i}"), log.col(f"s_{i + 1}")
            t_rho, t_theta = np.asarray(truth[name])[rows], np.asarray(truth[names[i + 1]])[rows]
            aligned = np.array([align_line(r, t, sr, st) for r, t, sr, st in zip(t_rho, t_theta, s_rho, s_theta)])
            assert np.median(np.abs(s_rho - aligned[:, 0])) * px < 0.5, name
            assert np.degrees(np.median(np.abs(s_theta - aligned[:, 1]))) < 0.2, names[i + 1]
        elif base in ("xc", "yc", "x", "y"):
            assert np.median(np.abs(err)) * px < 1.0, name


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("kind", sorted(REAL))
def test_real_sequences_are_tracked_with_default_settings(primservo_exe, tmp_path, kind):
    task_name, sub, frames = REAL[kind]
    need_visp_images(sub)
    task = task_with_override(REPO / "data" / "tasks" / f"{task_name}.yaml", tmp_path)
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images(kind),
                           REPO / "data" / "reference" / f"{task_name}.csv", tol={**TOL, **TOL_REAL_WORST.get(kind, {})})
    assert_every_frame_tracked(res, run_dir, frames)
    assert_median_accuracy(run_dir, REPO / "data" / "reference" / f"{task_name}.csv")


# Every third frame: three times the image motion of the recording (read from the references:
# ellipse-1's centre up to 48 px a frame, the line's ρ 45 px, mire-2's circle 21 px). The mire-2
# dot is below (test_real_dot_lost_after_its_start_is_redetected_in_that_frame).
EVERY_THIRD = ("line", "ellipse", "circle", "square_edge", "cube_dot", "cylinder")


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("kind", EVERY_THIRD)
def test_real_sequences_every_third_frame(primservo_exe, tmp_path, kind):
    """`--step 3` on the real sequences, with the default settings: every frame tracked."""
    task_name, sub, frames = REAL[kind]
    need_visp_images(sub)
    task = task_with_override(REPO / "data" / "tasks" / f"{task_name}.yaml", tmp_path)
    reference = REPO / "data" / "reference" / f"{task_name}.csv"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images(kind), reference,
                           tol={**TOL, **TOL_REAL_WORST.get(kind, {})}, extra=["--step", "3"])
    assert_every_frame_tracked(res, run_dir, len(range(0, frames, 3)))
    assert_median_accuracy(run_dir, reference)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("kind,step", [("dot", 3), ("dot", 4), ("circle", 4)])
def test_real_dot_lost_after_its_start_is_redetected_in_that_frame(primservo_exe, tmp_path, kind, step):
    """mire-2 read every 3rd or 4th frame: the dot moves 24 px between the first two frames
    read, and the first search after a start, knowing nothing of the motion, took in the edges
    of its square on both sides of it (a fit refused by the gate; at --step 4 the circle's
    points did not belong to an ellipse). That frame was lost and re-detected on the next. A
    loss in the first frame after a (re)start is now re-detected in its own frame: every row
    tracked and within the reference's tolerance, the loss on record (tracking kept fails)."""
    task_name, sub, frames = REAL[kind]
    need_visp_images(sub)
    task = task_with_override(REPO / "data" / "tasks" / f"{task_name}.yaml", tmp_path)
    reference = REPO / "data" / "reference" / f"{task_name}.csv"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images(kind), reference,
                           tol={**TOL, **TOL_REAL_WORST.get(kind, {})}, extra=["--step", str(step)])
    log = L.read_run(run_dir)
    first_frames = C.frame_numbers(log)[:2].tolist()
    assert len(log) == len(range(0, frames, step)) and np.all(log.col("tracked") == 1), C.format_table(res)
    losses = log.summary["losses"]
    assert [(x["frame"], x["iteration"], x.get("redetected_in_frame")) for x in losses] == \
        [(first_frames[1], 1, True)], losses
    assert [(x["frame"], x["iteration"]) for x in log.summary["reinitialised_frames"]] == [(first_frames[1], 1)]
    table = C.format_table(res)
    assert all(r.passed for r in res if r.name != "tracking kept"), table
    assert not next(r for r in res if r.name == "tracking kept").passed, table
    assert_median_accuracy(run_dir, reference)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("first", [150, 400])
def test_real_square_edge_from_a_detection_later_in_the_sequence(primservo_exe, tmp_path, first):
    """mire-2's square side detected at a later frame (`--first`, `init: {auto, near}` on the
    side): every frame to the end within the bounds. From 400 a corner site 3 px off turned
    the line 1° at frame 470 (the line fit's outlier pass kept it), from 150 0.33°."""
    task_name, sub, frames = REAL["square_edge"]
    need_visp_images(sub)
    reference = REPO / "data" / "reference" / f"{task_name}.csv"
    ref = L.read_log_csv(reference)
    j = list(ref["frame"].astype(int)).index(first)
    task0 = tf.load_task(REPO / "data" / "tasks" / f"{task_name}.yaml")
    cam = task0.camera
    # the foot of the side's line from the image centre: a pixel on it
    near = [cam.u0 + cam.px * ref["rho"][j] * np.cos(ref["theta"][j]), cam.v0 + cam.py * ref["rho"][j] * np.sin(ref["theta"][j])]
    raw = yaml.safe_load((REPO / "data" / "tasks" / f"{task_name}.yaml").read_text())
    raw["scene"][0]["init"] = {"auto": True, "near": [near]}
    tmp_path.mkdir(parents=True, exist_ok=True)
    task = tf.write_task(raw, tmp_path / f"{task_name}_from_{first}.yaml")
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images("square_edge"), reference,
                           tol={**TOL, **TOL_REAL_WORST["square_edge"]}, extra=["--first", str(first)])
    assert_every_frame_tracked(res, run_dir, frames + 1 - first)
    assert_median_accuracy(run_dir, reference)


# The 12 white dots on the cube's face in frame 0 of ViSP-images/cube (Otsu blobs, rounded).
CUBE_DOTS = [(240, 83), (209, 86), (224, 84), (193, 87), (241, 98), (194, 102), (242, 114), (195, 117),
             (228, 130), (243, 128), (196, 132), (212, 131)]


@pytest.mark.issue8_tracker
def test_every_dot_of_the_real_cube_from_automatic_detection(primservo_exe, tmp_path):
    """Each of the 12 dots (3-4 px in radius, 15 px apart) detected near its pixel in frame 0
    and tracked on all 80 frames, each on its own dot: the cube is rigid, so a dot's offset
    from the reference's dot changes by well under a pixel a frame (a jump to a neighbour
    is 15 px), and no two tracks meet. Before, 8 of them lost frames or were never tracked:
    vpMeEllipse refused to start on a few sites, or its 10 px search took the neighbours."""
    need_visp_images("cube")
    reference = L.read_log_csv(REPO / "data" / "reference" / "real_cube_dot.csv")
    raw = yaml.safe_load((REPO / "data" / "tasks" / "real_cube_dot.yaml").read_text())
    px = tf.load_task(REPO / "data" / "tasks" / "real_cube_dot.yaml").camera
    tracks = []
    for i, (u, v) in enumerate(CUBE_DOTS):
        raw["scene"][0]["init"] = {"auto": True, "near": [[u, v]]}
        task = tf.write_task(raw, tmp_path / f"dot_{i}.yaml")
        res, run_dir = C.check(task, None, tmp_path / f"run_{i}", primservo_exe, "run", images("cube_dot"), None,
                               extra=["--first", "0"])
        assert_every_frame_tracked(res, run_dir, 80)
        log = L.read_run(run_dir)
        uv = np.column_stack([px.u0 + px.px * log.col("s_0"), px.v0 + px.py * log.col("s_1")])
        assert np.hypot(*(uv[0] - (u, v))) < 2, (i, uv[0])
        offset = uv - np.column_stack([reference["u"], reference["v"]])
        assert np.abs(np.diff(offset, axis=0)).max() < 1.5, i
        tracks.append(uv)
    tracks = np.array(tracks)  # dot, frame, (u, v)
    gaps = np.linalg.norm(tracks[:, None] - tracks[None, :], axis=-1) + 1e9 * np.eye(len(CUBE_DOTS))[:, :, None]
    assert gaps.min() > 8


def test_real_disc_with_a_notch_is_detected_where_the_disc_is(primservo_exe, tmp_path):
    """ViSP-images/circle/circle.pgm, one image: a white disc with a square notch cut out of its
    right side. `init: auto` found no ellipse (the one fit through its contour, notch
    included, was 8.6 px RMS off); it now finds the disc, and its measurement is the disc
    (an independent trimmed OpenCV fit of the disc's edge: centre (155.2, 110.6), radius 56.7)."""
    need_visp_images("circle")
    task = {"name": "notched-disc", "camera": {"px": 600, "py": 600, "u0": 173.5, "v0": 126, "width": 347, "height": 252},
            "scene": [{"type": "ellipse", "init": "auto"}], "desired_features": [0, 0, 0.0025, 0, 0.0025],
            "desired_depth": 0.5, "control": {"lambda": 0.5, "dt": 0.04}}
    path = tf.write_task(task, tmp_path / "notched.yaml")
    res, run_dir = C.check(path, None, tmp_path / "run", primservo_exe, "run", VISP_IMAGES / "circle" / "circle.pgm", None)
    assert_every_frame_tracked(res, run_dir, 1)
    log = L.read_run(run_dir)
    u, v = 173.5 + 600 * log.col("s_0")[0], 126 + 600 * log.col("s_1")[0]
    radius = 2 * np.sqrt(0.5 * (log.col("s_2")[0] + log.col("s_4")[0])) * 600
    assert np.hypot(u - 155.2, v - 110.6) < 1.0 and abs(radius - 56.7) < 1.0, (u, v, radius)


def paint_bar(image, reference, row, f, cover, grey=40):
    """A bar (dark: grey 40) over mire-2's disc in frame f, from its right side over `cover` of its width."""
    import cv2
    j = row[f]
    u, v, b = reference["u"][j], reference["v"][j], reference["b"][j]
    left = int(round(u + b * (1.0 - 2 * cover)))
    cv2.rectangle(image, (left, int(v - 0.6 * b)), (left + 60, int(v + 0.6 * b)), grey, -1)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("cover", [0.14, 0.25])
def test_real_disc_under_a_sliding_occluder(primservo_exe, tmp_path, cover):
    """mire-2's disc (frames 1-60) with a dark bar painted sliding in from its right side over its
    last 40 frames, up to 14 % or 25 % of its width: its edge is among the disc's sites. The
    centre stays within 0.5 px of the reference on every frame. With the bar's sites in the fit
    it drifted 1-2 px at 14 %; with the edges off the fit dropped and the fit made again, 4.7 px
    at 20 % and 14 px at 25 % (4 frames lost): the fit through all the edges, pulled by the
    bar, kept the bar's edges within its robust bound. The contour is now also fitted without
    each arc of up to three eighths of it, and the fit most edges lie on taken
    (EllipseTracker.cpp, fitWithoutOneArc)."""
    seq = disc_under_bar(tmp_path, 60, lambda f: cover * (f - 20) / 40)  # covers up to `cover` of the width
    centre_px = disc_centre_errors(primservo_exe, seq, tmp_path, 60)
    assert centre_px[20:].max() < 0.5, np.round(centre_px[20:], 2)  # the frames with the bar


def disc_under_bar(tmp_path, frames, cover_at, grey=40):
    """mire-2's frames 1 … frames with the bar painted from frame 21 on, over cover_at(f) of the disc."""
    import cv2
    need_visp_images("mire-2")
    reference = L.read_log_csv(REPO / "data" / "reference" / "real_circle.csv")
    row = {int(f): j for j, f in enumerate(reference["frame"])}
    seq = tmp_path / "seq"
    seq.mkdir()
    for f in range(1, frames + 1):
        image = cv2.imread(str(images("circle")) % f, cv2.IMREAD_GRAYSCALE)
        if f > 20:
            paint_bar(image, reference, row, f, cover_at(f), grey)
        cv2.imwrite(str(seq / f"image.{f:04d}.pgm"), image)
    return seq


def disc_centre_errors(primservo_exe, seq, tmp_path, frames, every_frame=True):
    """`run` real_circle.yaml on seq's frames: every frame tracked within the check's 1 px (unless
    not `every_frame`: then exit 0 and `frames` rows); the centre's error (px) per frame, NaN
    where untracked."""
    task = REPO / "data" / "tasks" / "real_circle.yaml"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", seq / "image.%04d.pgm",
                           REPO / "data" / "reference" / "real_circle.csv", tol=TOL)
    if every_frame:
        assert_every_frame_tracked(res, run_dir, frames)
    log = L.read_run(run_dir)
    if not every_frame:
        exit_status = next(r for r in res if r.name == "primservo exit status")
        assert exit_status.passed and len(log) == frames, C.format_table(res)
    names = tf.load_task(task).feature_names()
    C.with_ground_truth(log, REPO / "data" / "reference" / "real_circle.csv", names)
    errors = C.centre_errors_per_row(log, names) * tf.load_task(task).camera.px
    return np.where(log.col("tracked") == 1, errors, np.nan)


@pytest.mark.issue8_tracker
def test_real_disc_under_an_occluder_held_over_a_quarter_to_a_third(primservo_exe, tmp_path):
    """The bar slid over a quarter of mire-2's disc by frame 60 and held there, growing to a third
    of its width by frame 100, while the disc turns: the bar's edge is a chord inside the contour,
    and the sites searching the hidden arc find it. Fitted through them, one frame in three went
    7.6-8 px off, logged tracked, and the disc was lost at frame 86 (exit 3); the sites on one
    straight line are dropped now (EllipseTracker.cpp, withoutStraightRun;
    tests/cpp/test_ellipse_occluder_chord.cpp)."""
    seq = disc_under_bar(tmp_path, 100, lambda f: 0.25 * min(f - 20, 40) / 40 + 0.08 * max(f - 60, 0) / 40)
    centre_px = disc_centre_errors(primservo_exe, seq, tmp_path, 100)
    assert centre_px[20:].max() < 1.0, np.round(centre_px[20:], 2)  # the frames with the bar


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("cover", [0.33, 0.45])
def test_real_disc_under_a_bright_occluder(primservo_exe, tmp_path, cover):
    """A bright bar (grey 230, as light as the disc) slid over mire-2's disc by frame 60, up to a
    third or nearly half of its width, and held there: the disc's hidden arc has no edge, and the
    bar's own sides, outside the disc, have the contour's polarity. With only part of the contour
    holding edges, the fit bent to one edge the bar's corner gave in the gap: 5.95 and 5.7 px
    off on its worst frames, 3 and 4 frames over 1 px, logged tracked. Such an edge is now judged by the fit made without it
    (HalfContourFit.cpp; tests/cpp/test_half_contour_fit.cpp). Every frame within 1 px."""
    seq = disc_under_bar(tmp_path, 100, lambda f: cover * min(f - 20, 40) / 40, grey=230)
    centre_px = disc_centre_errors(primservo_exe, seq, tmp_path, 100)
    assert centre_px[20:].max() < 1.0, np.round(centre_px[20:], 2)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("grey,width", [(230, 60), (230, 80), (128, 40), (128, 80)])
def test_real_line_crossed_by_an_occluder_is_not_taken_onto_it(primservo_exe, tmp_path, grey, width):
    """ViSP-images/line with a vertical bar (as light as the bright side, or mid-grey; 40 or 80 px
    wide) painted sliding across the edge over frames 5-30 while the camera pans: the bar's
    sides cross the edge, and one of them has its polarity and contrast. The line's sites
    shrank to the part beside the bar, the gate refused the bar's side, but the tracker
    knew the line's look and took the refusal for a prediction that overshot: the line went
    round onto the bar's side (41°, 200 px off), logged tracked, to the end. Now a look alike
    forgives a refusal only where the line was (ServoSession::track, acceptsAroundLast): one
    frame is lost and the line found again; every tracked frame within 1 px and 1.2°. With the
    light bar 60 px wide the frame before the loss kept a 20 px fragment beside the bar's
    corner, whose sites did not refine: ViSP's own line, 7.5° and 11.8 px off, went unjudged and
    was logged tracked; its angle is now judged on ViSP's sites (LineTracker.cpp, judgeAngle)."""
    import cv2
    need_visp_images("line")
    reference = L.read_log_csv(REPO / "data" / "reference" / "real_line.csv")
    row = {int(f): j for j, f in enumerate(reference["frame"])}
    seq = tmp_path / "seq"
    seq.mkdir()
    for f in range(1, 34):
        image = cv2.imread(str(images("line")) % f, cv2.IMREAD_GRAYSCALE)
        if 5 <= f <= 30:
            x = int(round(reference["u"][row[f]] - 80 + 160 * (f - 5) / 25))  # from 80 px left of the line's middle to 80 px right
            cv2.rectangle(image, (x - width // 2, 0), (x + width // 2, image.shape[0] - 1), grey, -1)
        cv2.imwrite(str(seq / f"image.{f:04d}.pgm"), image)
    task = REPO / "data" / "tasks" / "real_line.yaml"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", seq / "image.%04d.pgm",
                           REPO / "data" / "reference" / "real_line.csv", tol=TOL)
    log = L.read_run(run_dir)
    assert next(r for r in res if r.name == "primservo exit status").passed and len(log) == 33, C.format_table(res)
    C.with_ground_truth(log, REPO / "data" / "reference" / "real_line.csv", tf.load_task(task).feature_names())
    drho, dth = C.line_errors_per_row(log, tf.load_task(task).feature_names())
    tracked = log.col("tracked") == 1
    assert tracked.sum() >= 31, log.summary["losses"]
    assert np.all(drho[tracked] * 600 < 1.0) and np.all(np.degrees(dth[tracked]) < 1.2), \
        (np.round(drho * 600, 2), np.round(np.degrees(dth), 2))


@pytest.mark.issue8_tracker
def test_real_disc_under_a_dark_occluder_over_two_fifths(primservo_exe, tmp_path):
    """The dark bar slid over 40 % of mire-2's disc by frame 60 and held there to frame 100. The fit
    bent to stray edges in the hidden part of the contour (the bar's corners): 2-4 px off on 8
    frames from frame 59, then 17 and 54 px, logged tracked, and the disc lost at frame 89
    (exit 3). Now a stray edge in the hidden part is judged by the fit without it
    (HalfContourFit.cpp): every frame tracked, within 2 px."""
    seq = disc_under_bar(tmp_path, 100, lambda f: 0.40 * min(f - 20, 40) / 40)
    centre_px = disc_centre_errors(primservo_exe, seq, tmp_path, 100, every_frame=False)
    assert np.all(np.isfinite(centre_px)) and centre_px.max() < 2.0, np.round(centre_px[20:], 2)


@pytest.mark.issue8_tracker
def test_real_ellipse_cut_by_the_border_and_an_occluder(primservo_exe, tmp_path):
    """ViSP-images/ellipse-1 (the ellipse cut by the image border, 73 % of it in view) with a dark
    bar painted across the image from frame 10, coming down over 35 % of the ellipse's height by
    frame 30: the bar's lower edge, as dark above as the background, crosses the contour with its
    polarity. The fit of the cut contour took its edges in: the centre went 9.6-35.7 px off on 5
    frames, logged tracked. A cut contour's fit now drops an occluder's straight run and the
    edges it bends to reach, as a whole one's does (EllipseTracker.cpp, robustCutFit): every
    frame within 2 px."""
    import cv2
    need_visp_images("ellipse-1")
    reference = L.read_log_csv(REPO / "data" / "reference" / "real_ellipse.csv")
    row = {int(f): j for j, f in enumerate(reference["frame"])}
    seq = tmp_path / "seq"
    seq.mkdir()
    for f in range(1, 51):
        image = cv2.imread(str(images("ellipse")) % f, cv2.IMREAD_GRAYSCALE)
        if f >= 10:
            j = row[f]
            cover = 0.35 * min(f - 10, 20) / 20
            top = int(round(reference["v"][j] - max(reference["a"][j], reference["b"][j]) * (1 - 2 * cover)))
            cv2.rectangle(image, (0, top), (image.shape[1] - 1, top + 40), 30, -1)
        cv2.imwrite(str(seq / f"image.{f:04d}.pgm"), image)
    task = REPO / "data" / "tasks" / "real_ellipse.yaml"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", seq / "image.%04d.pgm",
                           REPO / "data" / "reference" / "real_ellipse.csv", tol=TOL)
    log = L.read_run(run_dir)
    assert len(log) == 50 and np.all(log.col("tracked") == 1), C.format_table(res)
    names = tf.load_task(task).feature_names()
    C.with_ground_truth(log, REPO / "data" / "reference" / "real_ellipse.csv", names)
    centre_px = C.centre_errors_per_row(log, names) * tf.load_task(task).camera.px
    assert centre_px.max() < 2.0, np.round(centre_px, 2)


def test_real_video_is_read_to_its_end_and_tracked(primservo_exe, tmp_path):
    """ViSP-images/video/cube.mpeg holds frames 0-78 of ViSP-images/cube as an MPEG-1 stream whose
    container announces one frame: `run --images cube.mpeg` read that one and stopped (exit 0,
    one row). Every frame is read now, and the dot is tracked on the compressed frames within
    1 px of the reference made on the image files."""
    need_visp_images("video")
    video = VISP_IMAGES / "video" / "cube.mpeg"
    reference = REPO / "data" / "reference" / "real_cube_dot.csv"
    res, run_dir = C.check(REPO / "data" / "tasks" / "real_cube_dot.yaml", None, tmp_path / "run", primservo_exe, "run",
                           video, reference, tol=TOL)
    assert_every_frame_tracked(res, run_dir, 79)
    frames = L.read_run(run_dir).summary["frames"]
    assert (frames["first"], frames["last"], frames["read"]) == (0, 78, 79)


@pytest.mark.parametrize("kind", sorted(REAL))
def test_shipped_reference_is_what_the_maker_makes(tmp_path, kind):
    """data/reference/*.csv are reproducible from the images by `primservo-harness reference`."""
    task_name, sub, frames = REAL[kind]
    need_visp_images(sub)
    task = tf.load_task(REPO / "data" / "tasks" / f"{task_name}.yaml")
    rows = realref.make_reference(task, realref.read_frames(str(images(kind))), tmp_path / "r.csv",
                                  dark=kind in DARK)
    shipped = L.read_log_csv(REPO / "data" / "reference" / f"{task_name}.csv")
    first = FIRST.get(kind, 1)
    assert len(rows) == frames and list(shipped["frame"].astype(int)) == list(range(first, first + frames))
    for key in task.feature_names():
        np.testing.assert_allclose([r[key] for r in rows], shipped[key], rtol=0, atol=1e-8)


def test_real_reference_sees_the_fast_motion_and_partial_views():
    """What makes these sequences hard, read from the reference: the line moves up to 16 px
    a frame and its visible length falls under 60 px; the ellipse centre moves up to 26 px a
    frame with never more than three quarters of its contour in the image."""
    line = L.read_log_csv(REPO / "data" / "reference" / "real_line.csv")
    assert np.abs(np.diff(line["rho_px"])).max() > 15 and line["visible_px"].min() < 60
    ell = L.read_log_csv(REPO / "data" / "reference" / "real_ellipse.csv")
    assert np.hypot(np.diff(ell["u"]), np.diff(ell["v"])).max() > 25 and ell["visible"].max() < 0.75


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("kind", ["line", "ellipse", "circle", "square_edge", "dot", "cylinder"])
def test_real_sequences_from_init_points_a_few_pixels_off(primservo_exe, tmp_path, kind):
    """A person's clicks are not ours: the task's init points each moved by up to 3 px (seeded),
    every frame tracked within the same bounds."""
    task_name, sub, frames = REAL[kind]
    need_visp_images(sub)
    raw = yaml.safe_load((REPO / "data" / "tasks" / f"{task_name}.yaml").read_text())
    points = np.asarray(raw["scene"][0]["init"], float)
    moved = points + np.random.default_rng(len(kind)).uniform(-3, 3, points.shape)
    raw["scene"][0]["init"] = np.round(moved, 1).tolist()
    task = tf.write_task(raw, tmp_path / f"{task_name}_clicked.yaml")
    reference = REPO / "data" / "reference" / f"{task_name}.csv"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images(kind), reference,
                           tol={**TOL, **TOL_REAL_WORST.get(kind, {})})
    assert_every_frame_tracked(res, run_dir, frames)
    assert_median_accuracy(run_dir, reference)


# Automatic initialisation on the real sequences: nothing, or one pixel near the object.
AUTO = {"line": None, "ellipse": None, "circle": [[160, 190]], "dot": [[93, 260]],
        "cylinder": [[240, 150]]}  # a pixel on the tube (a table's two edges make a longer pair)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("kind", sorted(AUTO))
def test_real_sequences_from_automatic_detection(primservo_exe, tmp_path, kind):
    """`init: {auto: true}` (with `near:` one pixel of the object where the scene holds others
    like it) finds the object of the reference in the first frame and tracks it on every frame."""
    task_name, sub, frames = REAL[kind]
    need_visp_images(sub)
    raw = yaml.safe_load((REPO / "data" / "tasks" / f"{task_name}.yaml").read_text())
    raw["scene"][0]["init"] = {"auto": True, **({"near": AUTO[kind]} if AUTO[kind] else {})}
    tmp_path.mkdir(parents=True, exist_ok=True)
    task = tf.write_task(raw, tmp_path / f"{task_name}_auto.yaml")
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images(kind),
                           REPO / "data" / "reference" / f"{task_name}.csv", tol={**TOL, **TOL_REAL_WORST.get(kind, {})})
    assert_every_frame_tracked(res, run_dir, frames)
    assert_median_accuracy(run_dir, REPO / "data" / "reference" / f"{task_name}.csv")


# ViSP-images/mbt-depth/castel: a model castle seen by a hand-held camera (30 frames, from 0),
# edges of a painted model beside others of much the same contrast. The platform's front
# edge has a reference (`reference --edge`); it is not straight to a pixel (the reference's
# own edge points lie up to 0.8 px off its fit, and the two fits span different extents),
# so its bounds are 1.5 px / 0.3° on every frame and 1 px / 0.2° on the median one. The
# roof's ridge (the bricks' edge 20 px above it) and the picture frame's edge (flowers and
# scissors beside it) have none: they are checked for a jump instead.
CASTEL = "mbt-depth/castel/castel"
CASTEL_FRAMES = 30
CASTEL_PLATFORM_TOL = {"line_px": 1.5, "line_deg": 0.3}
CASTEL_NEAR = [[300, 360]]  # a pixel just below the platform's edge in frame 0
# The castle moves under 7 px a frame at --step 3 (read from the platform's reference);
# the edges beside the roof and the picture frame lie 15-30 px off.
CASTEL_MAX_SHIFT_PX = 10


def castel_images():
    need_visp_images(CASTEL)
    return VISP_IMAGES / CASTEL / "image_%04d.pgm"


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("step", [1, 3])
@pytest.mark.parametrize("init", ["points", "auto"])
def test_real_castel_platform_edge(primservo_exe, tmp_path, init, step):
    """The platform's front edge, from the task's points or from automatic detection near a
    pixel below it, every frame (and every third) tracked against the reference."""
    raw = yaml.safe_load((REPO / "data" / "tasks" / "real_castel_platform.yaml").read_text())
    if init == "auto":
        raw["scene"][0]["init"] = {"auto": True, "near": CASTEL_NEAR}
    tmp_path.mkdir(parents=True, exist_ok=True)
    task = tf.write_task(raw, tmp_path / "real_castel_platform.yaml")
    reference = REPO / "data" / "reference" / "real_castel_platform.csv"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", castel_images(), reference,
                           tol={**TOL, **CASTEL_PLATFORM_TOL}, extra=["--first", "0", "--step", str(step)])
    assert_every_frame_tracked(res, run_dir, len(range(0, CASTEL_FRAMES, step)))
    log = L.read_run(run_dir)
    truth = L.read_log_csv(reference)
    rows = C.frame_numbers(log)
    aligned = np.array([align_line(truth["rho"][f], truth["theta"][f], r, t)
                        for f, r, t in zip(rows, log.col("s_0"), log.col("s_1"))])
    px = tf.load_task(task).camera.px
    assert np.median(np.abs(log.col("s_0") - aligned[:, 0])) * px < 1.0
    assert np.degrees(np.median(np.abs(log.col("s_1") - aligned[:, 1]))) < 0.2


def line_shifts_px(log, cam, points):
    """For each logged frame after the first, the largest distance (px) from its line to
    the previous frame's at the two pixels ``points`` put on the previous line."""
    rho, theta = np.asarray(log.col("s_0")), np.asarray(log.col("s_1"))
    shifts = []
    for k in range(1, len(rho)):
        c0, s0, c1, s1 = np.cos(theta[k - 1]), np.sin(theta[k - 1]), np.cos(theta[k]), np.sin(theta[k])
        worst = 0.0
        for u, v in points:
            x, y = (u - cam.u0) / cam.px, (v - cam.v0) / cam.py
            d = x * c0 + y * s0 - rho[k - 1]
            x, y = x - d * c0, y - d * s0  # onto the previous line
            worst = max(worst, abs(x * c1 + y * s1 - rho[k]) * cam.px)
        shifts.append(worst)
    return np.array(shifts)


CASTEL_STEPS = [("real_castel_roof", 1), ("real_castel_roof", 2), ("real_castel_roof", 3),
                ("real_castel_picture", 1), ("real_castel_picture", 2), ("real_castel_picture", 3)]


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("name,step", CASTEL_STEPS)
def test_real_castel_edges_followed_without_a_jump(primservo_exe, tmp_path, name, step):
    """Edges with another of much the same contrast 15-30 px beside them: every frame tracked,
    none of them a jump there. The search as wide as the motion model's worst case took the
    roof's sites onto the bricks above it at --step 2, and the picture frame's onto the
    flowers' edge 40 px off at --step 3 (both logged tracked); sites split between two edges
    lost frames of both at --step 1. At --step 3 the roof's frame 15 was lost: every search
    (around the prediction and around where it was, 24 and 40 px wide) scattered its sites
    over the roof's edge and the bricks (median residual 9 px); one within the configured
    range around the prediction is now tried too."""
    task = REPO / "data" / "tasks" / f"{name}.yaml"
    run_dir = tmp_path / "run"
    proc = subprocess.run([str(primservo_exe), "run", str(task), "--images", str(castel_images()), "--first", "0",
                           "--step", str(step), "--out", str(run_dir), "-q"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    log = L.read_run(run_dir)
    assert len(log) == len(range(0, CASTEL_FRAMES, step)) and np.all(log.col("tracked") == 1), proc.stderr
    assert not log.summary.get("losses"), log.summary.get("losses")
    loaded = tf.load_task(task)
    shifts = line_shifts_px(log, loaded.camera, loaded.raw["scene"][0]["init"])
    assert shifts.max() < CASTEL_MAX_SHIFT_PX, np.round(shifts, 1)


def ellipse_track(log, cam):
    """Per logged frame: the ellipse's centre (u, v) and semi-axes (a >= b), pixels."""
    out = []
    for x, y, n20, n11, n02 in zip(*(log.col(f"s_{i}") for i in range(5))):
        low, high = np.linalg.eigvalsh([[n20, n11], [n11, n02]])
        out.append((cam.u0 + x * cam.px, cam.v0 + y * cam.py, 2 * np.sqrt(high) * cam.px, 2 * np.sqrt(max(low, 0)) * cam.px))
    return np.array(out)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("step", [1, 2, 3])
def test_real_castel_port_from_automatic_detection(primservo_exe, tmp_path, step):
    """The tower's round port, 13 x 12 px, found by detection near a pixel of it: every frame
    tracked, its centre moving no more than the castle (under 7 px a frame at --step 3), its
    size that of the disc throughout. Tracked with vpMeEllipse (semi-axes from 12 px) it lost
    9 of its 30 frames ("The points do not belong to an ellipse!"); ellipses under 16 px are
    now tracked site by site, as dots are. At --step 2 its first tracked frame was lost: the
    search, as wide as an unknown motion needs (40 px), took the plate's edges, and the gate
    refused that fit; the configured range around the prediction is now searched again then,
    and its fit kept when it holds more of the contour, closer (EllipseTracker.cpp,
    narrowFitHolds)."""
    task = REPO / "data" / "tasks" / "real_castel_port.yaml"
    run_dir = tmp_path / "run"
    proc = subprocess.run([str(primservo_exe), "run", str(task), "--images", str(castel_images()), "--first", "0",
                           "--step", str(step), "--out", str(run_dir), "-q"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    log = L.read_run(run_dir)
    assert len(log) == len(range(0, CASTEL_FRAMES, step)) and np.all(log.col("tracked") == 1), proc.stderr
    assert not log.summary.get("losses"), log.summary.get("losses")
    track = ellipse_track(log, tf.load_task(task).camera)
    assert np.hypot(*np.diff(track[:, :2], axis=0).T).max() < 8, np.round(track, 1)
    assert track[:, 2].min() > 11 and track[:, 2].max() < 17 and track[:, 3].min() > 10 and track[:, 3].max() < 14, \
        np.round(track, 1)


def test_castel_platform_reference_is_what_the_maker_makes(tmp_path):
    """data/reference/real_castel_platform.csv is `primservo-harness reference --edge` of the images."""
    task = tf.load_task(REPO / "data" / "tasks" / "real_castel_platform.yaml")
    rows = realref.make_reference(task, realref.read_frames(str(castel_images())), tmp_path / "r.csv", edge=True)
    shipped = L.read_log_csv(REPO / "data" / "reference" / "real_castel_platform.csv")
    assert list(shipped["frame"].astype(int)) == list(range(CASTEL_FRAMES)) == [r["frame"] for r in rows]
    for key in ("rho", "theta"):
        np.testing.assert_allclose([r[key] for r in rows], shipped[key], rtol=0, atol=1e-8)


def test_edge_reference_follows_the_brighter_side():
    """`reference --edge` reads the edge's brighter side off the first frame: a point far on it."""
    img = np.full((100, 100), 40, np.uint8)
    img[:50] = 200  # bright above the edge at v = 50
    far = realref.bright_side(img, [[10, 50], [90, 50]])
    assert far[1] < -1000 and abs(far[0] - 50) < 1e-6
    far = realref.bright_side(255 - img, [[10, 50], [90, 50]])
    assert far[1] > 1000


def check_variant(primservo_exe, tmp_path, primitive, index):
    """`check --mode run` of compare-trackers' hand-held variant `index` of `primitive`, generated
    here: (results, run folder)."""
    from primservo_harness.compare import variant_spec
    from primservo_harness.generate import generate

    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(variant_spec(primitive, index), sort_keys=False))
    seq = Path(generate(spec, tmp_path / "seq")["out"])
    return C.check(seq / "task.yaml", None, tmp_path / "run", primservo_exe, "run", seq / "image.%04d.png",
                   seq / "ground_truth.csv")


@pytest.mark.issue8_tracker
def test_a_search_again_near_the_prediction_does_not_take_the_background(primservo_exe, tmp_path):
    """Hand-held sphere variant 12 (compare-trackers' variants 9-16, made to judge changes):
    at frame 32, the sphere cut by the border, its motion turned and the gate refused the
    wide search's fit. The search again within the configured range around the prediction
    (what saved the castle's port at --step 2) found 25 sites on the background, 47 px off
    the sphere, and the gate, loose after a re-detection, let it through: a row on another
    object. That fit is kept now only when it holds more of the contour than the wide one,
    half of it at least, its edges within 1 px (EllipseTracker.cpp, narrowFitHolds)."""
    res, _ = check_variant(primservo_exe, tmp_path, "sphere", 12)
    wrong = next(r for r in res if r.name == "tracked on the wrong object")
    assert wrong.passed, wrong.measured


@pytest.mark.issue8_tracker
def test_sites_with_no_edge_under_them_are_not_the_limb(primservo_exe, tmp_path):
    """Hand-held cylinder variant 11 (compare-trackers' variants 9-16): re-detected at frame 30
    with its right limb 14 px from the right border (no template learnt there), the limb leaves
    the image at 16 px a frame. In frame 31 the wide search put 26 of ViSP's sites on the shading
    inside the cylinder, only one of them refined to an edge, and ViSP's own line through them,
    8.7 px off, was logged tracked. A line too few of whose sites refine to an edge stands now
    only where its template says they lie on it (LineTracker.cpp, sitesLookLikeTheLine)."""
    res, run_dir = check_variant(primservo_exe, tmp_path, "cylinder", 11)
    wrong = next(r for r in res if r.name == "tracked on the wrong object")
    assert wrong.passed, wrong.measured
    # The frame before it was re-detected and tracked: the change must not lose that one.
    log = L.read_run(run_dir)
    tracked = dict(zip(np.asarray(log.col("iter"), int), np.asarray(log.col("tracked"), int)))
    assert tracked[30] == 1 and tracked[31] == 0, (tracked.get(30), tracked.get(31))


@pytest.mark.issue8_tracker
def test_a_template_match_that_turns_the_sites_fit_back_is_taken(primservo_exe, tmp_path):
    """Hand-held cylinder variant 14 (compare-trackers' variants 9-16), frame 22: the right limb's
    sites, blurred and scattered, fit a line 2.6 deg off; its template's match lies within 0.3 deg
    of the truth but 4.15 px from that fit at one end of the sites, and a match farther than 4 px
    at an end was refused: the limb was logged 5.3 px off. The match is now bounded by 4 px at
    the middle of the sites and 8 px at their ends (LineTracker.cpp, placeOnTemplate)."""
    _, run_dir = check_variant(primservo_exe, tmp_path, "cylinder", 14)
    log = L.read_run(run_dir)
    names = tf.load_task(run_dir / "task.yaml").feature_names()
    C.with_ground_truth(log, tmp_path / "seq" / "ground_truth.csv", names)
    drho, _ = C.line_errors_per_row(log, names)
    row = {int(i): j for j, i in enumerate(np.asarray(log.col("iter"), int))}[22]
    assert log.col("tracked")[row] == 1 and abs(drho[row]) * tf.load_task(run_dir / "task.yaml").camera.px < 1.0, \
        abs(drho[row]) * tf.load_task(run_dir / "task.yaml").camera.px


@pytest.mark.issue8_tracker
def test_a_start_that_fails_keeps_the_look_learnt_before_it(primservo_exe, tmp_path):
    """Hand-held cylinder variant 5, leaving the view: lost at frame 18 (ViSP's own line on
    scattered sites, its angle not fixed), re-detected at frame 22 with a placed limb whose
    start was then refused (6 sites over 31 px). That start had learnt its frame's look, and at
    frames 25-28 the cylinder, back in view, was refused by it ("no pair of near-parallel edges
    that looks like the cylinder") until the re-detection budget ran out (exit 3 at frame 28). A
    start that fails now keeps the look learnt before it (LineTracker.cpp, init): the cylinder
    is found again at frame 25 and tracked, within 1 px on the median frame, until its last
    frame: there the limb leaving the view has 9 sites over 63 px that do not fix its angle,
    and it is lost (logged 4.9 px and 3.1° off until the line fit judged a stretch past a gap
    as a whole, SubpixelEdges.cpp); the run then ends lost."""
    res, run_dir = check_variant(primservo_exe, tmp_path, "cylinder", 5)
    log = L.read_run(run_dir)
    assert len(log) == 38, C.format_table(res)
    assert {"frame": 25, "iteration": 25} in log.summary["reinitialised_frames"], log.summary["reinitialised_frames"]
    frames = np.asarray(log.col("iter"), int)
    tracked = log.col("tracked") == 1
    assert np.all(tracked[(frames >= 25) & (frames <= 36)]), np.flatnonzero(~tracked)
    assert next(r for r in res if r.name == "tracked on the wrong object").passed, C.format_table(res)
    names = tf.load_task(run_dir / "task.yaml").feature_names()
    C.with_ground_truth(log, tmp_path / "seq" / "ground_truth.csv", names)
    drho, _ = C.line_errors_per_row(log, names)
    assert np.nanmedian(drho[(frames >= 25) & tracked]) * tf.load_task(run_dir / "task.yaml").camera.px < 1.0


@pytest.mark.issue8_tracker
def test_real_dot_at_a_third_of_its_contrast_is_tracked_on_every_frame(primservo_exe, tmp_path):
    """mire-2's dot (its contour about 50 px long), frames 1-60 with their contrast divided by three and
    noise σ = 3 added (a dim scene): fewer of its sites pass ViSP's threshold. The dot's
    contour was expected to hold 60 sites, one per 6° sample, and with 15 it was lost at frame
    3; a contour holds one site per 2 px of its length at most (EllipseTracker.cpp,
    expectedSites). Every frame tracked, the centre within 1 px of the reference."""
    import cv2
    need_visp_images("mire-2")
    seq = tmp_path / "seq"
    seq.mkdir()
    rng = np.random.default_rng(1)
    for f in range(1, 61):
        image = cv2.imread(str(images("dot")) % f, cv2.IMREAD_GRAYSCALE).astype(float)
        dim = np.clip(80 + image / 3 + rng.normal(0, 3, image.shape), 0, 255)
        cv2.imwrite(str(seq / f"image.{f:04d}.pgm"), dim.astype(np.uint8))
    task = REPO / "data" / "tasks" / "real_dot.yaml"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", seq / "image.%04d.pgm",
                           REPO / "data" / "reference" / "real_dot.csv", tol=TOL)
    assert_every_frame_tracked(res, run_dir, 60)


@pytest.mark.issue8_tracker
def test_real_dot_at_one_and_a_half_times_its_size_starts_on_the_dot(primservo_exe, tmp_path):
    """mire-2 at 1.5 times its size (576 x 432: `compare-trackers --resize 1.5`), the dot from its
    init points: semi-axes 15 and 12 px, under the size from which an ellipse is tracked site by
    site, fitted once at its start through its 33 refined edges. The fit without three eighths of
    the contour (an occluder's rule for a drawn ellipse) held three edges more within 1 px and was
    26 px long: the dot was logged 4.7 px off on frame 1 and lost at frame 2 for good. A small
    ellipse's fit is not cut so (EllipseTracker.cpp, robustWholeFit). Frames 1-60 tracked, within
    1 px of the reference."""
    from primservo_harness.resized import resize_sequence
    need_visp_images("mire-2")
    task, larger = resize_sequence(REPO / "data" / "tasks" / "real_dot.yaml", images("dot"), 1.5, tmp_path / "larger")
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", larger,
                           REPO / "data" / "reference" / "real_dot.csv", tol=TOL, extra=["--last", "60"])
    assert_every_frame_tracked(res, run_dir, 60)


@pytest.mark.issue8_tracker
def test_real_square_edge_at_half_size_is_not_turned_onto_the_background(primservo_exe, tmp_path):
    """mire-2 at half size (192 x 144: `compare-trackers --resize 0.5`), the square's left side
    from its init points: the side is 40-45 px long, 8-11 sites. Over frames 237-241 two or
    three edge points past its top corner, on the background's edge 15 px beyond a gap, turned
    it 2-6° (3 px), logged tracked: each hid the others from the line fit's end-site test.
    A stretch past a gap is now judged as a whole (SubpixelEdges.cpp, fitLine;
    tests/cpp/test_subpixel_edges.cpp). Every frame to 242 tracked (the side is lost at 243, its
    sites too few for its angle, and not found again: the detection's Hough vote of 40 px is
    about the side's whole length there); frames 230-242 within 0.5 px and 0.5°. Over frames
    178-200 the side is still up to 2.4° off: its sites run on, without a gap, onto the box's
    edge in line above it, of the other contrast sign (README, Notes for those who carry it on)."""
    from primservo_harness.resized import resize_sequence
    need_visp_images("mire-2")
    task, half = resize_sequence(REPO / "data" / "tasks" / "real_square_edge.yaml", images("square_edge"), 0.5,
                                 tmp_path / "half")
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", half,
                           REPO / "data" / "reference" / "real_square_edge.csv", tol=TOL, extra=["--last", "242"])
    log = L.read_run(run_dir)
    assert next(r for r in res if r.name == "primservo exit status").passed, C.format_table(res)
    assert len(log) == 242 and np.all(log.col("tracked") == 1), log.summary["losses"]
    names = tf.load_task(task).feature_names()
    C.with_ground_truth(log, REPO / "data" / "reference" / "real_square_edge.csv", names)
    drho, dth = C.line_errors_per_row(log, names)
    late = slice(229, 242)  # frames 230-242
    assert np.max(drho[late]) * tf.load_task(task).camera.px < 0.5 and np.degrees(np.max(dth[late])) < 0.5, \
        (np.round(drho[late] * tf.load_task(task).camera.px, 2), np.round(np.degrees(dth[late]), 2))


SHEET_FRAMES = 171  # mbt/cube frames 0-170, those of the reference (data/tasks/real_sheet_edge.yaml)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("init", ["points", "auto"])
def test_real_faint_edge_of_a_sheet_on_a_table(primservo_exe, tmp_path, init):
    """mbt/cube's sheet of paper: white on a white table, its lower edge a step of about ten grey
    levels. From init points, or from `init: {auto: true, near}` (the detector's default
    thresholds found no edge within 25 px of the pixel: "automatic detection failed"; a line
    pointed at is now looked for at lowered thresholds when none is found), every frame is
    tracked, within 0.5 px and 0.2 deg of the reference on the median frame and 1 px and
    0.6 deg on the worst (a paper's edge, not straight to a pixel)."""
    need_visp_images("mbt")
    raw = yaml.safe_load((REPO / "data" / "tasks" / "real_sheet_edge.yaml").read_text())
    if init == "auto":
        raw["scene"][0]["init"] = {"auto": True, "near": [[350, 375]]}
    task = tf.write_task(raw, tmp_path / "sheet.yaml")
    reference = REPO / "data" / "reference" / "real_sheet_edge.csv"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images("cylinder"), reference,
                           tol={**TOL, "line_px": 1.0, "line_deg": 0.6}, extra=["--first", "0", "--last", "170"])
    assert_every_frame_tracked(res, run_dir, SHEET_FRAMES)
    assert_median_accuracy(run_dir, reference)
    if init == "auto":
        detected = L.read_run(run_dir).summary["detected"]
        assert len(detected) == 1 and detected[0].get("faint") is True, detected


def run_sheet_edge_at_half_size(primservo_exe, tmp_path, last):
    """mbt/cube's sheet edge (real_sheet_edge.yaml) at half size, frames 0 to `last`: the resized
    task, check's results and the run's log with its ground truth."""
    from primservo_harness.resized import resize_sequence
    need_visp_images("mbt")
    reference = REPO / "data" / "reference" / "real_sheet_edge.csv"
    task, half = resize_sequence(REPO / "data" / "tasks" / "real_sheet_edge.yaml", images("cylinder"), 0.5,
                                 tmp_path / "half")
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", half, reference, tol=TOL,
                           extra=["--first", "0", "--last", str(last)])
    log = L.read_run(run_dir)
    C.with_ground_truth(log, reference, tf.load_task(task).feature_names())
    return task, res, log


@pytest.mark.issue8_tracker
def test_real_sheet_edge_at_half_size_starts_on_the_sheet(primservo_exe, tmp_path):
    """mbt/cube at half size (320 x 240: `compare-trackers --resize 0.5`), the sheet's faint
    lower edge from its init points: the first search, 10 px each way, reaches the cube's base
    edge beside it, and half the sites went there; the fit between the two was logged 9.9 px
    and 8° off on frame 0, and the line lost at frame 1 and never found. The seed now says where
    the line is, as the prediction does on the frames after (LineTracker.cpp, startFrom): the
    sites split between two edges keep the line near it. Frames 0-110 tracked, the first within
    0.5 px and 1°, every one within 1.5 px (its angle within 3.5°: a faint paper edge at half
    size; lost at frame 111, 7 sites over 30 px)."""
    task, res, log = run_sheet_edge_at_half_size(primservo_exe, tmp_path, 110)
    assert next(r for r in res if r.name == "primservo exit status").passed, C.format_table(res)
    assert len(log) == 111 and np.all(log.col("tracked") == 1), log.summary["losses"]
    drho, dth = C.line_errors_per_row(log, tf.load_task(task).feature_names())
    px = tf.load_task(task).camera.px
    assert drho[0] * px < 0.5 and np.degrees(dth[0]) < 1.0, (drho[0] * px, np.degrees(dth[0]))
    assert np.max(drho) * px < 1.5 and np.degrees(np.max(dth)) < 3.5, (np.max(drho) * px, np.degrees(np.max(dth)))


@pytest.mark.issue8_tracker
def test_real_sheet_edge_at_half_size_is_found_again_among_faint_edges(primservo_exe, tmp_path):
    """The same sheet edge over all 171 frames at half size: at frame 111 it is lost (7 sites
    over 30 px do not fix its angle), and the paper's edge is then too faint for the detector's
    Canny thresholds, so it was never found again (111/171 tracked). After a loss the faint edges
    are searched too when the tracker learnt the line's look, which judges every one of them
    (AutoDetect.cpp, findFaint): it is re-detected at frame 112 and tracked to the end, on the
    sheet."""
    task, res, log = run_sheet_edge_at_half_size(primservo_exe, tmp_path, 170)
    redetected = [d for d in log.summary["detected"] if d["mode"] == "auto"]
    assert redetected and all(d.get("faint") for d in redetected), log.summary["detected"]
    tracked = log.col("tracked") == 1
    assert len(log) == 171 and tracked.sum() >= 168, (tracked.sum(), log.summary["losses"])
    drho, dth = C.line_errors_per_row(log, tf.load_task(task).feature_names())
    px = tf.load_task(task).camera.px
    assert np.max(drho[tracked]) * px < 1.5 and np.degrees(np.max(dth[tracked])) < 3.5, \
        (np.max(drho[tracked]) * px, np.degrees(np.max(dth[tracked])))


def run_sheet_edge_on_frames(primservo_exe, tmp_path, count, transform):
    """real_sheet_edge.yaml from its init points on mbt/cube's frames 0 to count - 1, each passed
    through transform(grey as float, frame number) first: the run's log, each row's Δρ (px) and
    Δθ (°) from the sheet's reference, and whether it was tracked."""
    import cv2
    need_visp_images("mbt")
    frames = tmp_path / "frames"
    frames.mkdir()
    for n in range(count):
        grey = cv2.imread(str(images("cylinder")) % n, cv2.IMREAD_GRAYSCALE).astype(float)
        cv2.imwrite(str(frames / f"image{n:04d}.pgm"), np.clip(np.rint(transform(grey, n)), 0, 255).astype(np.uint8))
    task = REPO / "data" / "tasks" / "real_sheet_edge.yaml"
    run_dir = tmp_path / "run"
    proc = subprocess.run([str(primservo_exe), "run", str(task), "--images", str(frames / "image%04d.pgm"), "--first",
                           "0", "--out", str(run_dir), "-q"], capture_output=True, text=True)
    assert proc.returncode in (0, 3), proc.stderr
    log = L.read_run(run_dir)
    names = tf.load_task(task).feature_names()
    C.with_ground_truth(log, REPO / "data" / "reference" / "real_sheet_edge.csv", names)
    drho, dth = C.line_errors_per_row(log, names)
    return log, drho * MBT_CAMERA["px"], np.degrees(dth), np.asarray(log.col("tracked")) == 1


@pytest.mark.issue8_tracker
def test_real_sheet_edge_at_low_contrast_is_not_taken_on_an_edge_across_it(primservo_exe, tmp_path):
    """The sheet edge's frames 0-24 at 0.4 times their contrast about mid-grey (a duller camera:
    the step falls to ~4 grey levels). Its init points no longer start the tracker, and the next
    frames detect a line near them: that took another faint edge 17 px from their middle, turned
    81 deg from the line they draw, and logged it tracked on frames 1-21. An edge near the points
    may not cross their line by more than 20 deg (RecordedFrames.cpp, clickedLines): every row the
    log calls tracked is on the sheet's edge (here none is)."""
    log, drho_px, dth_deg, tracked = run_sheet_edge_on_frames(primservo_exe, tmp_path, 25,
                                                              lambda grey, n: 128 + 0.4 * (grey - 128))
    assert log.summary["losses"][0]["frame"] == 0, log.summary["losses"]
    assert np.all(drho_px[tracked] < 2) and np.all(dth_deg[tracked] < 1), (np.flatnonzero(tracked), log.summary["detected"])


@pytest.mark.issue8_tracker
def test_real_sheet_edge_under_heavy_noise_is_not_taken_on_the_cube_beside_it(primservo_exe, tmp_path):
    """The sheet edge's frames 0-14 with Gaussian noise of sigma 15 added (seeded): its 10-grey step
    is then too noisy for the line to learn its template at the start, and the loss at frame 1 was
    re-detected in that frame on the cube's base edge 19 px beside it, parallel, many times
    stronger, and tracked there, logged tracked. A line with no template is known by its grey step
    across it (LineTracker.cpp, looksLikeAnyStep): a candidate 2.5 times stronger is refused, and
    no row the log calls tracked is off the sheet's edge by more than the start's 4 px."""
    rng = np.random.default_rng(7)
    log, drho_px, _, tracked = run_sheet_edge_on_frames(primservo_exe, tmp_path, 15,
                                                        lambda grey, n: grey + rng.normal(0, 15, grey.shape))
    assert tracked[0], log.summary["losses"]
    assert np.all(drho_px[tracked] < 4), (np.round(drho_px, 1), log.summary["detected"])


@pytest.mark.issue8_tracker
def test_real_sheet_edge_defocused_does_not_start_on_the_cube_beside_it(primservo_exe, tmp_path):
    """The sheet edge's first frames defocused (Gaussian blur, sigma 2 px): ViSP's first search from
    the init points finds no site on the faint edge, its sites go to the cube's base edge 12 px
    away, and the fit through them ran 38 px from the points at one end; frame 0 was logged tracked
    24 px off the sheet's edge, and the frames after followed the cube. A started line must pass
    within the first search's reach of its seed's middle (`tracker.range` + 3 px, LineTracker.cpp):
    frame 0 is a loss that says so."""
    import cv2
    log, _, _, tracked = run_sheet_edge_on_frames(primservo_exe, tmp_path, 3,
                                                  lambda grey, n: cv2.GaussianBlur(grey, (0, 0), 2.0))
    first = log.summary["losses"][0]
    assert first["frame"] == 0 and "from where it was started" in first["reason"], log.summary["losses"]
    assert not tracked[0]


@pytest.mark.issue8_tracker
def test_real_sheet_edge_blurred_across_is_not_detected_on_the_cube_near_its_points(primservo_exe, tmp_path):
    """The sheet edge's frames 0-2 blurred over 7 px down the image (motion blur across the
    edge): its start from the init points finds nothing (frame 0, a loss), and frame 1 looks for
    the line near the points, among faint edges too: the cube's base edge, parallel to them and
    19-24 px from both, was taken and tracked. A line detected near a line's init points must pass
    within the first search's reach (`tracker.range` + 3 px) of one of them (RecordedFrames.cpp):
    no row is tracked off the sheet's edge."""
    import cv2
    log, drho_px, _, tracked = run_sheet_edge_on_frames(primservo_exe, tmp_path, 3,
                                                        lambda grey, n: cv2.blur(grey, (1, 7)))
    assert np.all(drho_px[tracked] < 2), (np.round(drho_px, 1), log.summary["detected"])


MBT_CAMERA = {"px": 547.7367575, "py": 542.0744058, "u0": 338.7036994, "v0": 234.5083345, "width": 640, "height": 480}


def mbt_line_task(tmp_path, init):
    """A task of one line on mbt/cube from init points in frame 0 (mbt/cube.xml's camera)."""
    return tf.write_task({"name": "mbt-line", "camera": MBT_CAMERA, "scene": [{"type": "line", "init": init}],
                          "desired_features": [0, 0], "desired_depth": 0.5, "control": {"lambda": 0.5, "dt": 0.04}},
                         tmp_path / "line.yaml")


@pytest.mark.issue8_tracker
def test_real_sheet_left_edge_from_init_points(primservo_exe, tmp_path):
    """The sheet's left edge, as a user would point at it (no shipped task, no reference made
    for it before this test): a faint step like its lower edge, the camera moving round the
    table, a hand passing over the sheet late in the sequence. Every one of the 218 frames is
    tracked, against a reference the test makes with `reference --edge --faint` (0.40 px and
    0.34 deg on the worst frame at 67f3302)."""
    need_visp_images("mbt")
    task = mbt_line_task(tmp_path, [[151, 230], [251, 418]])
    frames = realref.read_frames(str(images("cylinder")), 0, 217)
    realref.make_reference(tf.load_task(task), frames, tmp_path / "ref.csv", edge=True, faint=True)
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images("cylinder"), tmp_path / "ref.csv",
                           tol={**TOL, "line_px": 0.75, "line_deg": 0.5}, extra=["--first", "0"])
    assert_every_frame_tracked(res, run_dir, 218)
    assert_median_accuracy(run_dir, tmp_path / "ref.csv")


@pytest.mark.issue8_tracker
def test_real_faint_edge_from_init_points_too_far_off_is_detected_near_them(primservo_exe, tmp_path):
    """The same left edge of the sheet with its second init point 26 px off it (a hurried click):
    ViSP's first search, 24 px wide, finds no site of the faint edge ("initialisation failed (not
    enough point)"), and every frame after tried the same points again until exit 3. Frame 1 now
    detects the line near the points (their centroid, as a `near` pixel), and frames 1-217 are
    tracked against the reference."""
    need_visp_images("mbt")
    task = mbt_line_task(tmp_path, [[150, 232], [280, 418]])
    reference = tmp_path / "ref.csv"
    (tmp_path / "ref").mkdir()
    realref.make_reference(tf.load_task(mbt_line_task(tmp_path / "ref", [[151, 230], [251, 418]])),
                           realref.read_frames(str(images("cylinder")), 0, 217), reference, edge=True, faint=True)
    run_dir = tmp_path / "run"
    proc = subprocess.run([str(primservo_exe), "run", str(task), "--images", str(images("cylinder")), "--first", "0",
                           "--out", str(run_dir), "-q"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    log = L.read_run(run_dir)
    detected = log.summary["detected"]
    assert [d["frame"] for d in detected] == [0, 1] and detected[1]["near"] == "init_points", detected
    assert [l["frame"] for l in log.summary["losses"]] == [0], log.summary["losses"]
    tracked = np.asarray(log.col("tracked"), int)
    assert len(tracked) == 218 and tracked[0] == 0 and np.all(tracked[1:] == 1)
    names = tf.load_task(task).feature_names()
    C.with_ground_truth(log, reference, names)
    drho, dth = C.line_errors_per_row(log, names)
    assert np.nanmax(np.abs(drho[1:])) * MBT_CAMERA["px"] < 0.75 and np.degrees(np.nanmax(np.abs(dth[1:]))) < 0.5


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("inside_px", [18, 30])
def test_real_ellipse_from_init_points_inside_it(primservo_exe, tmp_path, inside_px):
    """ellipse-1's init points each moved `inside_px` towards their centroid: vpMeEllipse's first
    search finds no contour. 18 px in, the ellipse is detected near the points in the next frame
    and tracked to the end within 1 px of the reference; 30 px in, no ellipse lies within the
    gate (25 px) of them, and every frame starts from the points again until exit 3 (no other
    contour is taken)."""
    need_visp_images("ellipse-1")
    raw = yaml.safe_load((REPO / "data" / "tasks" / "real_ellipse.yaml").read_text())
    points = np.array(raw["scene"][0]["init"], float)
    towards = points.mean(axis=0) - points
    points += inside_px * towards / np.linalg.norm(towards, axis=1, keepdims=True)
    raw["scene"][0]["init"] = points.tolist()
    task = tf.write_task(raw, tmp_path / "ellipse.yaml")
    run_dir = tmp_path / "run"
    proc = subprocess.run([str(primservo_exe), "run", str(task), "--images", str(images("ellipse")), "--out", str(run_dir),
                           "-q"], capture_output=True, text=True)
    log = L.read_run(run_dir)
    detected = log.summary["detected"]
    if inside_px == 18:
        assert proc.returncode == 0, proc.stderr
        assert [d.get("near") for d in detected] == [None, "init_points"], detected
        tracked = np.asarray(log.col("tracked"), int)
        first = int(np.argmax(tracked))
        assert first == 1 and np.all(tracked[first:] == 1), tracked
        names = tf.load_task(task).feature_names()
        C.with_ground_truth(log, REPO / "data" / "reference" / "real_ellipse.csv", names)
        centre_px = C.centre_errors_per_row(log, names) * tf.load_task(task).camera.px
        assert np.nanmax(centre_px[first:]) < 1.0, np.round(centre_px, 2)
    else:
        assert proc.returncode == 3, proc.stderr
        assert detected and all(d["mode"] == "points" for d in detected), detected
        assert not np.any(np.asarray(log.col("tracked"), int)), "a contour away from the points was taken"


@pytest.mark.issue8_tracker
def test_real_line_whose_sites_shrink_is_lost_for_that_not_out_of_view(primservo_exe, tmp_path):
    """Init points a little off the cube's bottom edge on mbt/cube, on the sheet's faint lower
    edge beside it: ViSP's sites die one by one and after two frames span 4 px, in the middle of
    the image. The loss said "out of view"; it says what happened now. Since the fifteenth round
    the faint edges are searched after a loss (judged by the look learnt in frames 0-1), and the
    same edge is found again at frame 3 (it ended with exit 3 before): the line it started on."""
    need_visp_images("mbt")
    task = mbt_line_task(tmp_path, [[400, 352], [445, 319]])
    proc = subprocess.run([str(primservo_exe), "run", str(task), "--images", str(images("cylinder")), "--first", "0",
                           "--last", "3", "--out", str(tmp_path / "run"), "-q"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    log = L.read_run(tmp_path / "run")
    losses = log.summary["losses"]
    assert [loss["frame"] for loss in losses] == [2], losses
    assert "sites span only" in losses[0]["reason"] and "out of view" not in losses[0]["reason"], losses
    assert [d["frame"] for d in log.summary["detected"] if d["mode"] == "auto" and d.get("faint")] == [3]
    px = MBT_CAMERA["px"]
    assert abs(log.s[3, 0] - log.s[0, 0]) * px < 0.5 and np.degrees(abs(log.s[3, 1] - log.s[0, 1])) < 0.2, log.s[:4]


def test_sheet_reference_is_what_the_maker_makes(tmp_path):
    """data/reference/real_sheet_edge.csv is `primservo-harness reference --edge --faint` of the images."""
    need_visp_images("mbt")
    task = tf.load_task(REPO / "data" / "tasks" / "real_sheet_edge.yaml")
    frames = realref.read_frames(str(images("cylinder")), 0, SHEET_FRAMES - 1)
    rows = realref.make_reference(task, frames, tmp_path / "r.csv", edge=True, faint=True)
    shipped = L.read_log_csv(REPO / "data" / "reference" / "real_sheet_edge.csv")
    assert list(shipped["frame"].astype(int)) == list(range(SHEET_FRAMES)) == [r["frame"] for r in rows]
    for key in ("rho", "theta"):
        np.testing.assert_allclose([r[key] for r in rows], shipped[key], rtol=0, atol=1e-8)
    with pytest.raises(realref.ReferenceFitError, match="no edge of the limb's polarity|too few sub-pixel"):
        realref.make_reference(task, frames[:1], tmp_path / "r2.csv", edge=True)  # at the usual thresholds
    with pytest.raises(realref.ReferenceFitError, match="--faint is for an edge"):
        realref.make_reference(task, frames[:1], tmp_path / "r3.csv", faint=True)


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("first,near", [(100, [227.7, 150]), (180, [218.3, 150]), (200, [227.6, 150])])
def test_real_cylinder_detected_late_in_the_sequence(primservo_exe, tmp_path, first, near):
    """mbt/cube's tube found by `init: {auto: true, near}` (a pixel between its limbs) when the run
    starts late: every frame from there tracked, on the tube. From frame 175 on its right limb,
    light grey against the white sheet, is no edge at the default thresholds ("automatic
    detection failed: no pair of near-parallel edges within 25 px"); the faint edges are looked
    at then, their pairs kept to limbs of much the same length (from frame 210 the limb paired
    with 41 px of the cube's edge behind the tube). The median frame within the issue's 0.5 px
    and 0.2 deg; the worst, from these starts, 0.79-0.85 px and up to 0.39 deg (0.57 px and
    0.19 deg from frame 0, with the templates learnt there)."""
    need_visp_images("mbt")
    raw = yaml.safe_load((REPO / "data" / "tasks" / "real_cylinder.yaml").read_text())
    raw["scene"][0]["init"] = {"auto": True, "near": [near]}
    task = tf.write_task(raw, tmp_path / "late.yaml")
    reference = REPO / "data" / "reference" / "real_cylinder.csv"
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run", images("cylinder"), reference,
                           tol={**TOL, "line_px": 1.0, "line_deg": 0.5}, extra=["--first", str(first)])
    assert_every_frame_tracked(res, run_dir, 218 - first)
    assert_median_accuracy(run_dir, reference)


@pytest.mark.issue8_tracker
def test_real_cylinder_detected_late_is_not_paired_with_the_cube(primservo_exe, tmp_path):
    """From frame 210 of mbt/cube the tube's right limb is no edge even at the faint thresholds,
    and 41 px of the cube's edge behind it paired with its left limb (6 rows on another
    object). Faint pairs must be seen over much the same length: whatever is tracked from there
    is the tube."""
    need_visp_images("mbt")
    raw = yaml.safe_load((REPO / "data" / "tasks" / "real_cylinder.yaml").read_text())
    raw["scene"][0]["init"] = {"auto": True, "near": [[230.9, 150]]}
    task = tf.write_task(raw, tmp_path / "late.yaml")
    res, _ = C.check(task, None, tmp_path / "run", primservo_exe, "run", images("cylinder"),
                     REPO / "data" / "reference" / "real_cylinder.csv", extra=["--first", "210"])
    wrong = next(r for r in res if r.name == "tracked on the wrong object")
    assert wrong.passed, C.format_table(res)


# ViSP-images/mbt-depth/Castle-simu: 40 frames (640x480) of the castle model rendered by
# another renderer than ours, with the camera pose of each frame and the model: the truth of a
# tower edge is its two corners projected with the pose (primservo_harness.castle_simu; that
# renderer's pixel (i, j) covers [j, j + 1) x [i, i + 1): without the half-pixel shift, both
# edges below are 0.45 px off on every frame). Corners 1-2: the front face's bottom edge; 2-3:
# its right edge.
CASTLE_SIMU = CS.FOLDER
TOWER_EDGES = {"front_bottom": (1, 2), "front_right": (2, 3)}


def castle_simu_edge(tmp_path, edge):
    """(task, truth CSV) of a tower edge of Castle-simu over its 40 frames: init points at a
    quarter and three quarters of its projection in frame 1."""
    return CS.write_edge_task(CS.load_tower(), CASTLE_SIMU, TOWER_EDGES[edge], 1, 40, tmp_path / edge)


def castle_simu_errors(primservo_exe, tmp_path, edge, extra=()):
    task, truth = castle_simu_edge(tmp_path, edge)
    res, run_dir = C.check(task, None, tmp_path / "run", primservo_exe, "run",
                           CASTLE_SIMU / "Images" / "Image_%04d.pgm", truth, tol={**TOL, "line_px": 1.0, "line_deg": 0.4},
                           extra=list(extra))
    log = L.read_run(run_dir)
    names = tf.load_task(task).feature_names()
    C.with_ground_truth(log, truth, names)
    drho, dth = C.line_errors_per_row(log, names)
    return res, log, drho * 700, np.degrees(dth)


@pytest.mark.issue8_tracker
def test_castle_simu_tower_bottom_edge_against_the_model_and_poses(primservo_exe, tmp_path):
    """Another renderer's frames, a truth from the model and the poses: the tower's front bottom
    edge tracked on all 40 frames, within 0.3 px and 0.1 deg on the median frame and 1 px and
    0.3 deg on the worst (measured 0.12 px / 0.04 deg and 0.97 px / 0.25 deg)."""
    if not CASTLE_SIMU.is_dir():
        pytest.skip(f"{CASTLE_SIMU} is missing: install Debian's visp-images-data")
    res, log, drho, dth = castle_simu_errors(primservo_exe, tmp_path, "front_bottom")
    assert_every_frame_tracked(res, log.path, 40)
    assert np.median(drho) < 0.3 and np.median(dth) < 0.1, (np.round(drho, 2), np.round(dth, 2))


@pytest.mark.issue8_tracker
def test_castle_simu_tower_right_edge_while_it_is_the_silhouette(primservo_exe, tmp_path):
    """The tower's front right edge, frames 1-27, where it is the tower's silhouette against the
    dark ground: within 0.3 px and 0.4 deg on every frame."""
    if not CASTLE_SIMU.is_dir():
        pytest.skip(f"{CASTLE_SIMU} is missing: install Debian's visp-images-data")
    res, log, drho, dth = castle_simu_errors(primservo_exe, tmp_path, "front_right", ["--last", "27"])
    assert_every_frame_tracked(res, log.path, 27)
    assert drho.max() < 0.3 and dth.max() < 0.4, (np.round(drho, 2), np.round(dth, 2))


@pytest.mark.issue8_tracker
def test_castle_simu_tower_right_edge_past_a_block_that_continues_it(primservo_exe, tmp_path):
    """All 40 frames of the tower's front right edge. From frame 27 ViSP's sites run on past the
    tower's bottom corner onto the edge of a block below it, nearly in line with it and then
    turning away (same contrast): the fit lay between the two, 2-8 px off and logged tracked,
    then the line was lost (frame 32) and re-detected 14-17 px off. The sites most of the edge
    points lie on win, the block's sites beyond them dropped: every frame tracked, within 1 px
    and 0.4 deg of the model's edge on each (measured: 0.24 px and 0.37 deg at worst, the angle
    at frame 21, while the edge is the silhouette; frames 28-40: 0.09 px and 0.07 deg)."""
    if not CASTLE_SIMU.is_dir():
        pytest.skip(f"{CASTLE_SIMU} is missing: install Debian's visp-images-data")
    res, log, drho, dth = castle_simu_errors(primservo_exe, tmp_path, "front_right")
    assert_every_frame_tracked(res, log.path, 40)
    assert drho.max() < 1.0 and dth.max() < 0.4, (np.round(drho, 2), np.round(dth, 2))
