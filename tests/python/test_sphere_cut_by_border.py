"""`primservo run` with its DEFAULT settings on a hand-held sphere that the image border cuts
to under half of its contour (python/primservo_harness/specs/handheld_sphere_cut.yaml:
frames 7-10 show 47-49 % of it, its centre out of the image). A general ellipse fit of that
arc is free to stretch along the cut (at frame 7 it put the centre 17 px out and doubled n20,
and the gate refused it: lost for good); the sphere's image is now fitted as the cone
tangent to the sphere, three parameters (app/track/SphereImageFit.cpp). Every frame must be
tracked, the centre within 2 px on the cut frames and 1 px on the others."""
import json
import subprocess

import numpy as np
import pytest

from conftest import REPO
from primservo_harness import logs as L

SPEC = REPO / "python" / "primservo_harness" / "specs" / "handheld_sphere_cut.yaml"


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    from primservo_harness.generate import generate
    return generate(SPEC, tmp_path_factory.mktemp("sphere_cut") / "seq", workers=2)["out"]


def test_a_sphere_cut_to_under_half_by_the_border_is_tracked_on_every_frame(primservo_exe, sequence, tmp_path):
    out = tmp_path / "run"
    proc = subprocess.run([str(primservo_exe), "run", str(sequence / "task.yaml"), "--images",
                           str(sequence / "image.%04d.png"), "--out", str(out)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["losses"] == [] and summary["reinitialised_frames"] == [], proc.stderr
    log = L.read_run(out)
    truth = L.read_log_csv(sequence / "ground_truth.csv")
    visible = np.asarray(truth["visible"])
    assert visible.min() < 0.5                          # the sequence does cut it under half
    assert np.all(log.col("tracked") == 1)
    err = 480 * np.hypot(log.col("s_0") - truth["xc"], log.col("s_1") - truth["yc"])
    assert err[visible < 0.5].max() < 2.0, err
    assert np.median(err) < 0.5, err
