"""Units named in the harness's outputs (issue 13, point 4) and the executable the harness
ran named on stderr (point 5)."""
import csv
import json
import subprocess
import sys

import numpy as np
import yaml

from conftest import REPO
from test_generate import SPEC
from primservo_harness import taskfile as tf


def test_generate_names_the_unit_of_every_ground_truth_column(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "generate", str(spec), "--out",
                          str(tmp_path / "o"), "--frames", "2", "--workers", "1"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    with open(tmp_path / "o" / "ground_truth.csv") as fh:
        header = next(csv.reader(fh))
    units = json.loads((tmp_path / "o" / "ground_truth_units.json").read_text())
    assert list(units) == header
    assert units["theta1"] == "rad" and units["rho1"] == "normalised"
    assert units["cMo_rx"] == "rad (theta u)" and units["cam_tz"] == "m"


def test_feature_units_are_the_executables():
    assert [tf.feature_unit(n) for n in ("rho1", "theta2", "0:theta", "mu", "1:n11", "xc")] == \
        ["normalised", "rad", "rad", "normalised^2", "normalised^2", "normalised"]


def test_summary_desired_features_pasted_into_a_task_file_give_the_same_sd(primservo_exe, tmp_path):
    """The form a person pastes is in degrees; the executable reads it back to the same s_d (SI)."""
    task = REPO / "data/tasks/cylinder.yaml"
    res = subprocess.run([str(primservo_exe), "simulate", str(task), "--out", str(tmp_path / "run"), "--geometric",
                          "--iterations", "2", "-q"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["feature_units"] == ["normalised", "rad", "normalised", "rad"]
    assert abs(summary["for_task_file"]["desired_features"][3] - 180.0) < 1e-7  # degrees, as a task file takes θ
    raw = yaml.safe_load(task.read_text())
    del raw["pose"]["desired"]
    raw.update(summary["for_task_file"], desired_depth=1.0)
    pasted = tmp_path / "pasted.yaml"
    pasted.write_text(yaml.safe_dump(raw))
    res = subprocess.run([str(primservo_exe), "linkage", str(pasted), "--json"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    np.testing.assert_allclose(json.loads(res.stdout)["desired_features_rad"], summary["desired_features_rad"],
                               atol=1e-9)


def test_check_says_which_executable_it_ran(fake_primservo, tmp_path):
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "check", str(REPO / "data/tasks/sphere.yaml"),
                          "--primservo", str(fake_primservo), "--out", str(tmp_path / "run")],
                         capture_output=True, text=True)
    lines = [ln for ln in res.stderr.splitlines() if ln.startswith("check: running ")]
    assert lines == [f"check: running {fake_primservo.resolve()} (from --primservo)"], res.stderr
