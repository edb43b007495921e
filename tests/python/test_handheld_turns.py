"""`primservo run` with its DEFAULT settings where a hand-held camera starts fast, turns back
and loses the object (issue 8, points 1 and 4). Two harness specs
(python/primservo_harness/specs/):

- handheld_cylinder_turn_back.yaml: the image jumps 21-25 px in frame 1 from a sharp, still
  frame 0 (motion blur of 7 px appears at once, and an edge's strength falls to under half of
  what ViSP's moving edges expect of it); a limb leaves the view at frame 7 and the camera
  turns back, so that from frame 8 the constant-velocity prediction runs away from the
  cylinder while the cylinder is back where it was last seen.
- handheld_line_leaves.yaml: the tracked edge leaves the view for good beside a parallel bar
  of the same contrast, which stays in view: re-detection must not take the bar for it.
- handheld_line_bar_in_its_place.yaml: the camera turns back at the border and the
  prediction leaves the view while the edge is in it; the bar's far edge (the same contrast)
  later passes where the edge was. The edge is kept (searched where it was, and it looks like
  itself across its width); it used to be lost there and the bar taken for it."""
import json
import math

import pytest

from conftest import REPO
from primservo_harness import logs as L

SPECS = REPO / "python" / "primservo_harness" / "specs"


@pytest.fixture(scope="module")
def sequences(tmp_path_factory):
    from primservo_harness.generate import generate
    base = tmp_path_factory.mktemp("turns")
    return {n: generate(SPECS / f"handheld_{n}.yaml", base / n, workers=2)["out"]
            for n in ("cylinder_turn_back", "line_leaves", "line_bar_in_its_place")}


def run(exe, seq, out):
    import subprocess
    proc = subprocess.run([str(exe), "run", str(seq / "task.yaml"), "--images", str(seq / "image.%04d.png"),
                           "--out", str(out)], capture_output=True, text=True, timeout=120)
    log = L.read_run(out)
    truth = L.read_log_csv(seq / "ground_truth.csv")
    summary = json.loads((out / "summary.json").read_text())
    return proc, log, truth, summary


def line_errors(log, truth, i, k, px=480):
    """Line k's |Δρ| (px) and |Δθ| (degrees) at log row i."""
    names = ("rho", "theta") if "rho" in truth else (f"rho{k + 1}", f"theta{k + 1}")
    d_rho = abs(log.col(f"s_{2 * k}")[i] - truth[names[0]][i]) * px
    d_theta = abs(math.remainder(log.col(f"s_{2 * k + 1}")[i] - truth[names[1]][i], math.pi))
    return d_rho, math.degrees(d_theta)


def test_a_fast_start_from_rest_is_followed_and_a_turn_back_is_found_where_it_was_last_seen(
        primservo_exe, sequences, tmp_path):
    proc, log, truth, summary = run(primservo_exe, sequences["cylinder_turn_back"], tmp_path / "run")
    assert proc.returncode == 0, proc.stderr
    tracked = log.col("tracked")
    # Frames 1-6 move 21-25 px each, the first one out of a sharp frame: all tracked.
    assert all(tracked[i] == 1 for i in range(7)), proc.stderr
    # Frame 7: a limb is out of the image, the one loss of the run.
    assert [e["frame"] for e in summary["losses"]] == [7], summary["losses"]
    # Back in view from frame 8 (its right limb 8 px from the border): re-detected by frame 9,
    # on the cylinder, and tracked to the end.
    assert [e["frame"] for e in summary["reinitialised_frames"]][:1] in ([8], [9]), summary["reinitialised_frames"]
    for i in range(9, len(log)):
        assert tracked[i] == 1, f"frame {i} untracked"
        for k in (0, 1):
            d_rho, d_theta = line_errors(log, truth, i, k)
            assert d_rho < 2.0 and d_theta < 1.0, (i, k, d_rho, d_theta)


def test_an_edge_that_leaves_beside_a_parallel_bar_is_not_re_detected_on_the_bar(primservo_exe, sequences, tmp_path):
    proc, log, truth, summary = run(primservo_exe, sequences["line_leaves"], tmp_path / "run")
    tracked = log.col("tracked")
    visible = truth["visible"]
    # While the edge is (mostly) in view it is tracked; no tracked row is on anything else.
    on_edge = [i for i in range(len(log)) if tracked[i] == 1]
    assert len(on_edge) >= 30, proc.stderr
    for i in on_edge:
        d_rho, d_theta = line_errors(log, truth, i, 0)
        assert d_rho < 1.0 and d_theta < 0.5, (i, d_rho, d_theta, proc.stderr)
    # Gone for good from frame 33: nothing is tracked there (the bar, 35 px from where the
    # edge was last seen, inside the last-seen gate, which grows 25 px a lost frame, is refused
    # by its appearance across it), and the run says the loss was not recovered.
    gone = [i for i in range(len(log)) if visible[i] == 0]
    assert gone and all(tracked[i] == 0 for i in gone)
    assert "not recovered" in proc.stderr and proc.returncode == 3, proc.returncode


def test_an_edge_kept_through_a_turn_back_at_the_border_and_never_the_bar_that_passes_there(primservo_exe, sequences,
                                                                                         tmp_path):
    proc, log, truth, summary = run(primservo_exe, sequences["line_bar_in_its_place"], tmp_path / "run")
    tracked = [i for i in range(len(log)) if log.col("tracked")[i] == 1]
    assert len(tracked) >= 20, proc.stderr
    # Every tracked row is on the board's edge: none on the bar (before the appearance check
    # the edge was lost at frame 24, the bar's edge taken at frame 31 and tracked to the end,
    # 58 px off).
    for i in tracked:
        d_rho, d_theta = line_errors(log, truth, i, 0)
        assert d_rho < 1.0 and d_theta < 0.5, (i, d_rho, d_theta, proc.stderr)
    assert all(d.get("near") != "last_seen" for d in summary["detected"]), summary["detected"]


@pytest.fixture(scope="module")
def line_variant_1(tmp_path_factory):
    """compare-trackers' first hand-held line variant (`compare.variant_spec("line", 1)`)."""
    import yaml
    from primservo_harness import compare as M
    from primservo_harness.generate import generate
    base = tmp_path_factory.mktemp("line_variant_1")
    (base / "spec.yaml").write_text(yaml.safe_dump(M.variant_spec("line", 1), sort_keys=False))
    return generate(base / "spec.yaml", base / "seq", workers=2)["out"]


def test_a_line_that_turns_back_beyond_its_gate_is_kept_when_it_looks_like_itself(primservo_exe, line_variant_1,
                                                                                     tmp_path):
    """compare-trackers' first hand-held line variant: at frame 7 the camera turns back and the
    line comes out 41.5 px from its constant-velocity prediction, past the 38 px gate. It was
    lost there and never re-detected (the motion-blurred edge gives the detector no segment);
    the tracker now keeps a measurement out of the gate that fits the line's edge template."""
    seq = line_variant_1
    proc, log, truth, summary = run(primservo_exe, seq, tmp_path / "run")
    assert proc.returncode == 0, proc.stderr
    # The one loss is at frame 29, where an eighth of the line is in view (re-detected at 30).
    assert [e["frame"] for e in summary["losses"]] == [29], summary["losses"]
    assert truth["visible"][29] < 0.2
    tracked = log.col("tracked")
    for i in range(len(log)):
        if i == 29:
            continue
        assert tracked[i] == 1, i
        d_rho, d_theta = line_errors(log, truth, i, 0)
        # Within the bounds while most of the line is in view; half of it at frame 28.
        bound = (0.5, 0.2) if truth["visible"][i] > 0.7 else (1.0, 1.0)
        assert d_rho < bound[0] and d_theta < bound[1], (i, d_rho, d_theta)


def run_every_third_frame(exe, seq, out):
    """`primservo run --step 3` on a harness sequence: its log with the ground truth, |Δρ| (px) per
    row and the losses' reasons by frame."""
    import subprocess
    from primservo_harness import check as C, taskfile as tf
    proc = subprocess.run([str(exe), "run", str(seq / "task.yaml"), "--images", str(seq / "image.%04d.png"),
                           "--step", "3", "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert proc.returncode in (0, 3), proc.stderr
    log = L.read_run(out)
    names = tf.load_task(out / "task.yaml").feature_names()
    C.with_ground_truth(log, seq / "ground_truth.csv", names)
    drho = C.line_errors_per_row(log, names)[0] * tf.load_task(out / "task.yaml").camera.px
    return log, drho, {loss["frame"]: loss["reason"] for loss in log.summary["losses"]}


LOOK_LOSS = "does not look like what was tracked"


def test_after_a_re_detection_a_jump_that_does_not_look_like_the_line_is_a_loss(primservo_exe, line_variant_1,
                                                                                 tmp_path):
    """The same variant read every third frame (`--step 3`: the image moves up to 75 px a frame,
    three times the issue's hand-held camera). The line is lost at frame 6 and re-detected at
    frame 9 among the faint edges; the motion model then starts again with no rate, and the
    first frame's gate lets any hand-held motion in: at frame 12 its sites took the bright bar
    beside it, 74 px off, logged tracked. A line that moves farther than the gate's floor in the
    first frame after its (re)start must now look like what was tracked (ServoSession::track):
    frame 12 is a loss, and no frame is tracked on another object."""
    import numpy as np
    log, drho, reasons = run_every_third_frame(primservo_exe, line_variant_1, tmp_path / "run")
    tracked = log.col("tracked") == 1
    assert not np.any(drho[tracked] > 8), (np.flatnonzero(tracked & (drho > 8)), drho[tracked])
    assert "in the first frame after its start and " + LOOK_LOSS in reasons.get(12, ""), reasons


def test_a_line_farther_than_the_gate_floor_from_its_prediction_must_look_like_itself(primservo_exe,
                                                                                       handheld_sequences, tmp_path):
    """The shipped hand-held line every third frame: at frame 6 the image moves about 70 px, the
    prediction (75 px a frame) still lets the bright bar beside the line in, and the line was
    logged on it 74 px off (3 of 13 rows tracked). A single line farther than `max_jump_px` from
    its prediction must now look like what was tracked: those frames are losses, no row is on
    another object, and more rows are tracked (7 of 13)."""
    import numpy as np
    log, drho, reasons = run_every_third_frame(primservo_exe, handheld_sequences["line"], tmp_path / "run")
    tracked = log.col("tracked") == 1
    assert not np.any(drho[tracked] > 8), (np.flatnonzero(tracked & (drho > 8)), drho[tracked])
    assert any("from its prediction and " + LOOK_LOSS in r for r in reasons.values()), reasons
    assert tracked.sum() >= 6, (tracked.sum(), reasons)


def test_a_fast_line_is_judged_by_its_look_even_near_its_prediction(primservo_exe, tmp_path):
    """compare-trackers' eighth hand-held line variant every third frame: the line moves 60-75 px
    a frame, and at frame 33 the prediction had followed that motion onto the bright bar beside
    the line, whose edge lay 9 px from it, under the 10 px beyond which a jump is judged: logged
    tracked 73 px off for two frames. Where the expected motion is over 1.5 max_jump_px a frame
    every measurement of a single line is judged by its look (ServoSession::judgeJumpByLook):
    frame 33 is a loss, frame 36 the line again, no row on another object."""
    import numpy as np
    import yaml
    from primservo_harness import compare as M
    from primservo_harness.generate import generate
    (tmp_path / "spec.yaml").write_text(yaml.safe_dump(M.variant_spec("line", 8), sort_keys=False))
    seq = generate(tmp_path / "spec.yaml", tmp_path / "seq", workers=2)["out"]
    log, drho, reasons = run_every_third_frame(primservo_exe, seq, tmp_path / "run")
    tracked = log.col("tracked") == 1
    assert not np.any(drho[tracked] > 8), (np.flatnonzero(tracked & (drho > 8)), drho[tracked])
    assert LOOK_LOSS in reasons.get(33, ""), reasons
    assert tracked[-1] and drho[-1] < 1, (tracked[-1], drho[-1])
