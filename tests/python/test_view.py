"""view: the contact sheet of a run's saved frames (frame number, ‖s − s_d‖, tracked/LOST from
log.csv), and a study folder's report."""
import subprocess
import sys

import cv2
import numpy as np
import pytest

from helpers import edit_log, oracle_run
from primservo_harness import logs as L
from primservo_harness import view as V


def _save_frames(run, numbers):
    (run / "frames").mkdir(exist_ok=True)
    for k in numbers:
        img = np.full((48, 64, 3), 40 + k % 200, np.uint8)
        cv2.imwrite(str(run / "frames" / f"frame.{k:04d}.png"), img)


def test_contact_sheet_every_nth_frame_with_its_log_values(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=60)
    edit_log(run, lambda r: dict(r, tracked="0" if r["iter"] == "50" else r["tracked"]))
    _save_frames(run, range(0, 60, 5))                  # --save-frames 5: 12 frames
    path, fig, captions = V.contact_sheet(run, every=2)
    assert path == run / "plots" / "contact_sheet.png" and path.stat().st_size < 200_000
    assert [f for f, _ in captions] == [0, 10, 20, 30, 40, 50]
    log = L.read_run(run)
    frame, text = captions[2]
    assert text == f"frame 20, it. 20\n‖s − s_d‖ = {log.err_norm[20]:.2e}, tracked"
    assert captions[-1][1].endswith("LOST")
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles == [t for _, t in captions]
    red = [ax for ax in fig.axes if ax.get_title().endswith("LOST")]
    assert len(red) == 1 and red[0].title.get_color() == "red"


def test_default_every_keeps_at_most_16_tiles():
    assert V.pick_every(12) == 1 and V.pick_every(16) == 1 and V.pick_every(17) == 2 and V.pick_every(63) == 4
    with pytest.raises(L.LogError, match="--every"):
        V.pick_every(10, every=0)


def test_frames_of_a_run_are_matched_by_file_number(tmp_path):
    """run mode: frame numbers from the log's frame column (a sequence numbered from 100)."""
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=20)
    edit_log(run, lambda r: dict(r, frame=str(100 + int(r["iter"]))))
    _save_frames(run, [104])
    _, _, captions = V.contact_sheet(run)
    assert captions == [(104, f"frame 104, it. 4\n‖s − s_d‖ = {L.read_run(run).err_norm[4]:.2e}, tracked")]


def test_no_saved_frames_is_a_one_line_error(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=10)
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "view", str(run)], capture_output=True, text=True)
    assert res.returncode == 2
    assert res.stderr.strip().endswith("no saved frames (run primservo with --save-frames N)")
    assert len(res.stderr.strip().splitlines()) == 1


def test_view_cli_writes_the_sheet_and_a_study_report(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=30)
    _save_frames(run, range(0, 30, 10))
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "view", str(run), "--out", str(tmp_path / "s.png")],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == str(tmp_path / "s.png") and (tmp_path / "s.png").exists()
    assert "view: 3/3 frames" in res.stderr
    # a study folder: the report page
    study = tmp_path / "study"
    study.mkdir()
    (study / "results.csv").write_text("index,converged,convergence_iteration,final_err_norm,failure_class,"
                                       "pose_error_mm,pose_error_deg,wall_s\n0,True,40,1e-4,,1.0,0.1,2\n"
                                       "1,False,,0.2,diverged,,,3\n")
    (study / "summary.json").write_text('{"runs": 2, "converged": 1, "rate": 0.5, "rate_ci95": [0.1, 0.9],'
                                        ' "failures": {"diverged": 1}}')
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "view", str(study)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == str(study / "report.html") and (study / "failures.png").exists()
