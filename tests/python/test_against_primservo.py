"""The oracle against the C++ application: `primservo linkage --json` on every shipped task
(rank, linkage name, kernel spans the same subspace). Needs PRIMSERVO."""
import subprocess
import sys

import numpy as np
import pytest

from conftest import TASKS as ALL_TASKS
from primservo_harness import taskfile as tf
from primservo_harness.oracle import linkage as K
from primservo_harness.oracle import scene as S
from primservo_harness.runner import linkage_json


# the oracle needs 3D geometry: tasks known only in the image (real sequences) are left out
TASKS = [p for p in ALL_TASKS if "desired" in (tf.load_task(p).raw.get("pose") or {})]


def oracle_linkage(path):
    task = tf.load_task(path)
    s_d = S.scene_features(task.scene, task.desired)
    L = S.scene_interaction(task.scene, task.desired, s_d)
    return K.analyse(L)


@pytest.mark.parametrize("task_path", TASKS, ids=[p.stem for p in TASKS])
def test_linkage_matches_cpp(primservo_exe, task_path):
    ours = oracle_linkage(task_path)
    theirs = linkage_json(primservo_exe, task_path)
    assert theirs["rank"] == ours["rank"]
    assert theirs["linkage"] == ours["linkage"]
    Kc = np.array(theirs["kernel"], dtype=float).reshape(-1, 6).T
    Ko = np.array(ours["kernel"], dtype=float).reshape(-1, 6).T
    assert K.same_subspace(Kc, Ko, tol=1e-6)


@pytest.mark.parametrize("task_path", TASKS, ids=[p.stem for p in TASKS])
def test_shipped_tasks_load_and_linkage_cli(task_path):
    """Smoke: every shipped task loads in the harness and its oracle linkage prints as JSON."""
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "linkage", str(task_path), "--json"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert '"rank"' in res.stdout


SEQUENCE_SPEC = """
name: {name}
camera: {{px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}}
scene:
  - {primitive}
pose:
  desired: {desired}
  initial: {initial}
control: {{lambda: 0.5, dt: 0.04}}
trajectory:
  segments:
    - {{type: approach, frames: 30, to: {desired}}}
    - {{type: orbit, frames: 30, axis: [0, 1, 0], center: [0, 0, 0], angle: 10}}
render: {{noise_sigma: 5.0, blur_sigma: 0.8, light_gradient: 30, seed: 3}}
"""


@pytest.mark.parametrize("name,primitive,desired,initial", [
    ("cylinder-seq", "{type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 2.0}",
     "[0, 0, 1, 0, 0, 0]", "[0.06, 0.02, 1.2, 3, 6, 5]"),
    ("sphere-seq", "{type: sphere, center: [0, 0, 0], radius: 0.03}",
     "[0, 0, 0.5, 0, 0, 0]", "[0.03, -0.02, 0.6, 3, -4, 5]"),
    ("square-seq", "{type: square, center: [0, 0, 0], normal: [0, 0, 1], side: 0.2}",
     "[0, 0, 0.8, 0, 0, 20]", "[0.03, -0.02, 0.9, 4, -3, 28]"),
])
def test_run_recovers_the_ground_truth_of_generated_sequences(primservo_exe, tmp_path, name, primitive, desired, initial):
    """Two implementations that share nothing: the harness renders a sequence with its own
    geometry, `primservo run` tracks it, and the tracked features match the harness's truth."""
    spec = tmp_path / "spec.yaml"
    spec.write_text(SEQUENCE_SPEC.format(name=name, primitive=primitive, desired=desired, initial=initial))
    seq = tmp_path / "seq"
    gen = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "generate", str(spec), "--out", str(seq)],
                         capture_output=True, text=True)
    assert gen.returncode == 0, gen.stderr
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "check", str(seq / "task.yaml"), "--mode", "run",
                          "--images", str(seq / "image.%04d.png"), "--ground-truth", str(seq / "ground_truth.csv"),
                          "--primservo", str(primservo_exe), "--out", str(tmp_path / "run")],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "tracking:" in res.stdout and "FAIL" not in res.stdout


@pytest.mark.parametrize("task_path", TASKS, ids=[p.stem for p in TASKS])
def test_free_motions_are_phrased_alike(primservo_exe, task_path):
    """One phrasing of a free motion: the oracle's words are the executable's, on every
    shipped task (the kernel bases are both aligned to the camera axes where they can be)."""
    ours = oracle_linkage(task_path)
    theirs = linkage_json(primservo_exe, task_path)
    assert theirs["free_motions"] == ours["free_motions"]
