"""Study specs: seeded draws, the start-pose / visibility / calibration helpers, grids, and spec errors."""
import numpy as np
import pytest
import yaml

from primservo_harness import taskfile as tf
from primservo_harness.oracle import se3
from primservo_harness.study_spec import SpecError, load_spec, start_pose
from primservo_harness.study_visibility import fully_in_view

from helpers import SPECS

REPO_TASKS = SPECS.parents[2] / "data" / "tasks"


def write_spec(tmp_path, **d):
    d.setdefault("task", str(REPO_TASKS / "sphere.yaml"))
    p = tmp_path / "spec.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def test_draws_are_seeded_per_run_and_runs_keeps_a_prefix(tmp_path):
    spec = load_spec(write_spec(tmp_path, runs=20, seed=5, parameters={"render.noise_sigma": {"uniform": [0, 4]},
                                                                        "control.lambda": {"choice": [0.5, 1.0]}}))
    all_draws = spec.draws()
    first = load_spec(write_spec(tmp_path, runs=20, seed=5, parameters=spec.raw["parameters"])).draws(5)
    assert [d.values for d in first] == [d.values for d in all_draws[:5]]
    seeds = [d.values["render.seed"] for d in all_draws]
    assert len(set(seeds)) == 20                                   # one render-noise seed per run
    assert all(d.task["render"]["seed"] == d.values["render.seed"] for d in all_draws)
    assert all(0 <= d.values["render.noise_sigma"] <= 4 for d in all_draws)
    assert {d.task["control"]["lambda"] for d in all_draws} == {0.5, 1.0}
    other = load_spec(write_spec(tmp_path, runs=20, seed=6, parameters=spec.raw["parameters"])).draws(5)
    assert [d.values for d in other] != [d.values for d in first]


def test_distributions_stay_in_their_support(tmp_path):
    spec = load_spec(write_spec(tmp_path, runs=300, parameters={
        "a.x": {"loguniform": [0.5, 2.0]}, "a.y": {"normal": [10, 0.1]}, "a.z": 3}))
    x = np.array([d.values["a.x"] for d in spec.draws()])
    y = np.array([d.values["a.y"] for d in spec.draws()])
    assert x.min() >= 0.5 and x.max() <= 2.0 and abs(np.median(np.log(x))) < 0.15   # log-uniform about 1
    assert abs(y.mean() - 10) < 0.02 and 0.07 < y.std() < 0.13
    assert all(d.task["a"]["z"] == 3 for d in spec.draws(3))


def test_start_pose_depth_factor_lateral_and_rotation_about_the_camera_centre():
    cdMo = tf.pose_from_file([0, 0, 1, 0, 0, 0])
    anchor = np.zeros(3)
    cMo = start_pose(cdMo, anchor, depth_factor=1.3)
    assert np.allclose(se3.transform_point(cMo, anchor), [0, 0, 1.3])
    cMo = start_pose(cdMo, anchor, lateral=0.1, direction_deg=90)
    assert np.allclose(se3.inverse(cMo) @ [0, 0, 0, 1], [0, 0.1, -1, 1])  # centre moved along the desired y
    # a pan turns the camera about its own centre: the centre stays, the object goes sideways in the image
    cMo = start_pose(cdMo, anchor, pan=10)
    centre = (se3.inverse(cMo) @ [0, 0, 0, 1])[:3]
    assert np.allclose(centre, [0, 0, -1])
    p = se3.transform_point(cMo, anchor)
    assert np.isclose(np.degrees(np.arctan2(-p[0], p[2])), 10)


def test_visibility_redraws_until_in_view_and_counts(tmp_path):
    spec = load_spec(write_spec(tmp_path, runs=30, seed=1, start={"lateral": {"uniform": [0, 0.35]}},
                                visibility={"margin_px": 10, "max_redraws": 500}))
    draws = spec.draws()
    assert sum(d.redraws for d in draws) > 0
    for d in draws:
        task = tf.task_from_dict(d.task)
        assert fully_in_view(task.render_scene, task.initial, task.render_camera, 10)
    # without the condition the same draws leave the image sometimes
    free = load_spec(write_spec(tmp_path, runs=30, seed=1, start={"lateral": {"uniform": [0, 0.35]}})).draws()
    out = [not fully_in_view(tf.task_from_dict(d.task).scene, tf.task_from_dict(d.task).initial,
                             tf.task_from_dict(d.task).camera, 10) for d in free]
    assert any(out)


def test_sphere_out_of_view_is_detected():
    cam = tf.Camera()
    sphere = [{"type": "sphere", "center": np.zeros(3), "radius": 0.018}]
    assert fully_in_view(sphere, tf.pose_from_file([0, 0, 0.5, 0, 0, 0]), cam)
    assert not fully_in_view(sphere, tf.pose_from_file([0.19, 0, 0.5, 0, 0, 0]), cam)   # x = 0.38 → u ≈ 624 + radius
    assert not fully_in_view(sphere, tf.pose_from_file([0, 0, -0.5, 0, 0, 0]), cam)    # behind


def test_calibration_errors_are_written_for_the_renderer_and_the_model(tmp_path):
    spec = load_spec(write_spec(tmp_path, task=str(REPO_TASKS / "cylinder.yaml"), runs=1, calibration={
        "focal": 0.05, "principal_point": 4, "radius": 0.1, "depth": 1.25}))
    t = spec.draw(0).task
    assert t["render"]["camera"] == {"px": 840.0, "py": 840.0, "u0": 324.0, "v0": 244.0}
    assert np.isclose(t["scene"][0]["radius"], 0.044) and t["render"]["scene"][0]["radius"] == 0.04
    assert np.isclose(t["desired_depth"], 1.25)   # × the distance to the axis at the desired pose (1 m)


def test_grid_cells_times_runs(tmp_path):
    spec = load_spec(write_spec(tmp_path, runs=2, grid={"render.noise_sigma": [0, 2, 5], "calibration.focal": [0, 0.1]}))
    draws = spec.draws()
    assert spec.total == 12 and len(draws) == 12
    cells = {(d.task["render"]["noise_sigma"], round(d.task["render"].get("camera", {}).get("px", 800.0), 6)) for d in draws}
    assert cells == {(n, px) for n in (0, 2, 5) for px in (800.0, 880.0)}


def test_shipped_study_specs_load():
    for name in ("study_cylinder", "study_cylinder_schedule", "study_sphere", "sweep_cylinder"):
        spec = load_spec(SPECS / f"{name}.yaml")
        assert spec.draws(2)
    vision = load_spec(SPECS / "study_cylinder.yaml").draw(0).task
    assert vision.get("secondary") == []                     # vision phase only, as its comment says
    assert load_spec(SPECS / "sweep_cylinder.yaml").draw(0).task.get("secondary") == []
    assert load_spec(SPECS / "study_cylinder_schedule.yaml").draw(0).task["secondary"]
    assert all(load_spec(SPECS / f"{n}.yaml").runs == 1000 for n in ("study_cylinder", "study_cylinder_schedule",
                                                                      "study_sphere"))


@pytest.mark.parametrize("extra, key", [
    ({"bogus": 1}, "bogus"),
    ({"parameters": {"render.noise_sigma": {"gauss": [0, 1]}}}, "parameters.render.noise_sigma"),
    ({"parameters": {"x": {"uniform": [2, 1]}}}, "parameters.x"),
    ({"calibration": {"depth": {"loguniform": [0, 2]}}}, "calibration.depth"),
    ({"calibration": {"skew": 0.1}}, "calibration.skew"),
    ({"start": {"yaw": 1}}, "start.yaw"),
    ({"runner": "ssh"}, "runner"),
    ({"mode": "fast"}, "mode"),
    ({"runs": 0}, "runs"),
    ({"iterations": "many"}, "iterations"),
    ({"visibility": {"margin": 3}}, "visibility"),
])
def test_spec_errors_name_the_key(tmp_path, extra, key):
    with pytest.raises(SpecError) as e:
        load_spec(write_spec(tmp_path, **extra))
    assert f": {key}: " in str(e.value) and "spec.yaml" in str(e.value)


def test_missing_spec_and_task(tmp_path):
    with pytest.raises(SpecError, match="no such study spec"):
        load_spec(tmp_path / "none.yaml")
    with pytest.raises(tf.TaskError, match="no such task file"):
        load_spec(write_spec(tmp_path, task=str(tmp_path / "missing.yaml")))
