"""check --mode run: losses and re-initialisations fail "tracking kept", the accuracy is over
the tracked rows and says how many, rows tracked on another object are flagged."""
import csv

import numpy as np
import pytest

from helpers import edit_log, edit_summary, oracle_run
from primservo_harness import check as C
from primservo_harness import logs as L


def by_name(results):
    return {r.name: r for r in results}


def test_a_recovered_loss_fails_tracking_kept(tmp_path):
    """A loss followed by a re-initialisation, even when the run ends tracked, is no pass."""
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=40)
    res = by_name(C.evaluate(L.read_run(run), task))
    assert res["tracking kept"].passed and res["tracking kept"].measured == "kept"
    edit_summary(run, tracking_lost=False, losses=[{"iteration": 12, "frame": 13, "reason": "too few sites"}],
                 reinitialised_frames=[13])
    res = by_name(C.evaluate(L.read_run(run), task))
    assert not res["tracking kept"].passed
    assert res["tracking kept"].measured == "1 loss, 1 re-initialisation"


def test_events_as_records_and_untracked_rows_are_counted(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=40)
    edit_summary(run, losses=[{"iteration": 5, "frame": 5}, {"iteration": 20, "frame": 20}],
                 reinitialised_frames=[{"iteration": 6, "frame": 6}, {"iteration": 21, "frame": 21}])
    edit_log(run, lambda r: {**r, "tracked": "0" if int(r["iter"]) in (5, 20) else r["tracked"]})
    res = by_name(C.evaluate(L.read_run(run), task))
    assert res["tracking kept"].measured == "2 losses, 2 re-initialisations, 2 untracked rows"


def test_accuracy_is_over_tracked_rows_and_says_how_many(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=40)

    def spoil(r):
        if int(r["iter"]) in (10, 11, 12):   # lost rows keep whatever s was: 5 px off
            r["tracked"] = "0"
            r["s_0"] = str(float(r["gt_0"]) + 5.0 / 800)
        return r

    edit_log(run, spoil)
    res = by_name(C.evaluate(L.read_run(run), task))
    assert res["tracking: centre"].passed
    assert res["tracking: centre"].measured.endswith("(37/40 rows)")
    assert res["tracked on the wrong object"].passed


def test_rows_tracked_on_another_object_are_flagged(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=40)

    def elsewhere(r):
        if 30 <= int(r["iter"]) < 33:         # "tracked", but 40 px away from the sphere
            r["s_0"] = str(float(r["gt_0"]) + 40.0 / 800)
        if int(r["iter"]) == 20:              # 3 px: inaccurate, not another object
            r["s_1"] = str(float(r["gt_1"]) + 3.0 / 800)
        return r

    edit_log(run, elsewhere)
    res = by_name(C.evaluate(L.read_run(run), task))
    wrong = res["tracked on the wrong object"]
    assert not wrong.passed and wrong.measured == "3 rows (frames 30, 31, 32)"
    edit_summary(run, frames={"first": 5, "last": 44, "step": 1})   # files 5..44: frame = 5 + iteration
    assert by_name(C.evaluate(L.read_run(run), task))["tracked on the wrong object"].measured == \
        "3 rows (frames 35, 36, 37)"
    assert not res["tracking: centre"].passed


def test_line_rows_on_another_edge_are_flagged(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run", iterations=30)
    edit_log(run, lambda r: {**r, "s_0": str(float(r["gt_0"]) + 60.0 / 800)} if int(r["iter"]) == 7 else r)
    res = by_name(C.evaluate(L.read_run(run), task, "tracking"))
    assert res["tracked on the wrong object"].measured == "1 rows (frames 7)"
    assert not res["tracking: max |Δρ|"].passed and res["tracking: max |Δθ|"].passed


def test_ground_truth_is_matched_by_frame_number(tmp_path):
    """A run started at file 3 with step 2 (frame column 3, 5, 7) reads those ground-truth rows."""
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=3)
    log = L.read_run(run)
    log.columns["frame"] = np.array([3.0, 5.0, 7.0])
    gt = tmp_path / "gt.csv"
    with open(gt, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["frame", "xc", "yc", "mu"])
        for f in range(10):
            w.writerow([f, f * 0.001, 0, 0.01])
    C.with_ground_truth(log, gt, task.feature_names())
    np.testing.assert_allclose(log.columns["gt_0"], [0.003, 0.005, 0.007])
    log.columns["frame"] = np.array([8.0, 9.0, 12.0])   # no ground truth for file 12: nan
    C.with_ground_truth(log, gt, task.feature_names())
    assert np.isnan(log.columns["gt_0"][2]) and log.columns["gt_0"][1] == pytest.approx(0.009)
