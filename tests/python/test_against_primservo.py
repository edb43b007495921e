"""The oracle against the C++ application: `primservo linkage --json` on every shipped task
(rank, linkage name, kernel spans the same subspace). Needs PRIMSERVO."""
import subprocess
import sys

import numpy as np
import pytest

from conftest import TASKS
from primservo_harness import taskfile as tf
from primservo_harness.oracle import linkage as K
from primservo_harness.oracle import scene as S
from primservo_harness.runner import linkage_json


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
