"""primservo.Task (the executable's parser and messages), ConfigError, and the linkage
(eq. 8, 17, 23) against `primservo linkage --json` and the oracle."""
import copy
import json
import subprocess

import numpy as np
import pytest
import yaml

import primservo
from primservo_harness.oracle import linkage as OL

from conftest import REPO, TASKS

CYLINDER = REPO / "data" / "tasks" / "cylinder.yaml"


def cylinder_dict():
    return yaml.safe_load(CYLINDER.read_text())


def test_load_reads_the_task():
    task = primservo.Task.load(CYLINDER)
    assert task.name == "cylinder-fig2"
    assert task.feature_names == ["rho1", "theta1", "rho2", "theta2"]
    assert task.primitives == ["cylinder"] and task.iterations == 630 and task.dt == 0.04


def test_from_dict_equals_load_and_takes_numpy():
    d = cylinder_dict()
    d["pose"]["desired"] = np.array(d["pose"]["desired"], dtype=float)
    d["control"]["lambda"] = np.float64(1.0)
    a, b = primservo.Task.from_dict(d), primservo.Task.load(CYLINDER)
    assert a.source == "<dict>" and a.name == b.name and a.iterations == b.iterations
    la, lb = primservo.linkage_of_task(a), primservo.linkage_of_task(b)
    np.testing.assert_array_equal(la.desired_features, lb.desired_features)


BAD = [
    (lambda d: d["scene"][0].update(radius=-0.04), "scene[0].radius", "must be positive"),
    (lambda d: d["control"].update(lamda=1.0), "control.lamda", "unknown key"),
    (lambda d: d["pose"].update(desired=[0, 0, 1]), "pose.desired", "expected 6 numbers"),
    (lambda d: d["scene"][0].update(type="cone"), "scene[0].type", "cone"),
    (lambda d: d.pop("camera"), "camera", "missing key"),
    (lambda d: d["secondary"][0].update(axis="vq"), "secondary[0].axis", "vq"),
]


@pytest.mark.parametrize("edit,key,fragment", BAD)
def test_from_dict_raises_config_error_naming_the_key(edit, key, fragment):
    d = cylinder_dict()
    edit(d)
    with pytest.raises(primservo.ConfigError, match=fragment) as info:
        primservo.Task.from_dict(d)
    assert isinstance(info.value, ValueError)
    assert key in str(info.value) and str(info.value).startswith("<dict>: ")
    if info.value.key:
        assert info.value.key == key


@pytest.mark.parametrize("edit,key,fragment", BAD)
def test_load_gives_the_executables_message(edit, key, fragment, tmp_path, primservo_exe):
    d = cylinder_dict()
    edit(d)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(d))
    with pytest.raises(primservo.ConfigError) as info:
        primservo.Task.load(path)
    res = subprocess.run([str(primservo_exe), "linkage", str(path)], capture_output=True, text=True)
    assert res.returncode == 2
    assert res.stderr.strip() == f"primservo: error: {info.value}"


def test_missing_file_and_non_mapping_are_config_errors(tmp_path):
    with pytest.raises(primservo.ConfigError, match="nothing.yaml"):
        primservo.Task.load(tmp_path / "nothing.yaml")
    with pytest.raises(primservo.ConfigError, match="expected a mapping"):
        primservo.Task.from_dict([1, 2, 3])


@pytest.mark.parametrize("task_path", TASKS, ids=lambda p: p.stem)
def test_linkage_of_task_is_what_the_executable_prints(task_path, primservo_exe):
    res = subprocess.run([str(primservo_exe), "linkage", str(task_path), "--json"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    cli = json.loads(res.stdout)
    got = primservo.linkage_of_task(primservo.Task.load(task_path))
    assert (got.rank, got.name, got.free_motions, got.feature_names) == \
        (cli["rank"], cli["linkage"], cli["free_motions"], cli["feature_names"])
    np.testing.assert_allclose(got.kernel, np.array(cli["kernel"]).reshape(-1, 6).T, atol=1e-12)
    np.testing.assert_allclose(got.desired_features, cli["desired_features_rad"], atol=1e-12)  # SI in both
    assert got.kernel.shape == (6, 6 - got.rank)
    np.testing.assert_allclose(got.L @ got.kernel, 0, atol=1e-9)  # eq. (8): L T = 0 on Ker L


@pytest.mark.parametrize("kind,args,name", [
    ("cylinder", ([0, 0, 0], [0, 1, 0], 0.04), "cylindrical"),
    ("sphere", ([0, 0, 0], 0.018), "ball-and-socket"),
    ("line", ([0, 0, 0], [1, 0, 0]), None),
    ("point", ([0.02, -0.01, 0],), None),
])
def test_linkage_of_L_agrees_with_the_oracle(kind, args, name):
    cdMo = np.eye(4)
    cdMo[2, 3] = 0.8
    _, L = getattr(primservo, f"{kind}_features")(cdMo, *args)
    got, ref = primservo.linkage(L), OL.analyse(L)
    assert got.rank == ref["rank"] == np.linalg.matrix_rank(L)
    assert got.name == ref["linkage"]
    if name:
        assert got.name == name
    assert OL.same_subspace(got.kernel, np.array(ref["kernel"]).reshape(-1, 6).T)
    assert len(got.free_motions) == 6 - got.rank


def test_linkage_rejects_a_matrix_without_six_columns():
    with pytest.raises(ValueError, match="L: expected a kx6 matrix"):
        primservo.linkage(np.zeros((2, 5)))
