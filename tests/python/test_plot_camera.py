"""plot reads the run's own camera (its task.yaml, inline or ViSP XML): a 384×288, px = 600 run is
drawn on a 384×288 image and its features are scaled by 600, not 800."""
import numpy as np
import pytest
import yaml

from primservo_harness import plot as P
from primservo_harness import simlog
from primservo_harness import taskfile as tf

SPHERE = {
    "name": "small-camera-sphere",
    "camera": {"px": 600, "py": 600, "u0": 190, "v0": 140, "width": 384, "height": 288},
    "scene": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.018}],
    "pose": {"desired": [0, 0, 0.5, 0, 0, 0], "initial": [0.03, -0.02, 0.7, 5, -5, 10]},
    "control": {"lambda": 1.0, "dt": 0.04, "iterations": 60},
}

XML = """<?xml version="1.0"?>
<root>
  <camera>
    <name>Other</name>
    <image_width>384</image_width><image_height>288</image_height>
    <model><type>perspectiveProjWithoutDistortion</type><px>900</px><py>900</py><u0>1</u0><v0>1</v0></model>
  </camera>
  <camera>
    <name>Small</name>
    <image_width>384</image_width><image_height>288</image_height>
    <model><type>perspectiveProjWithoutDistortion</type><px>600</px><py>600</py><u0>190</u0><v0>140</v0></model>
  </camera>
</root>
"""


def _run(tmp_path, raw):
    task_file = tmp_path / "task" / "task.yaml"
    task_file.parent.mkdir(parents=True, exist_ok=True)
    task_file.write_text(yaml.safe_dump(raw))
    run = tmp_path / "run"
    simlog.simulate(tf.load_task(task_file), run)
    return tf.load_task(task_file), run


def _check_small_camera(task, run, axes):
    img = axes["image"]
    assert img.get_xlim() == (0.0, 384.0)
    assert img.get_ylim() == (288.0, 0.0)
    # the sphere centre's tracked path, in pixels of this camera: u = u0 + px·xc
    from primservo_harness import logs as L
    log = L.read_run(run)
    path = next(ln for ln in img.get_lines() if ln.get_label() == "sphere centre tracked")
    u, v = path.get_data()
    np.testing.assert_allclose(u, 190 + 600 * log.s[:, 0])
    np.testing.assert_allclose(v, 140 + 600 * log.s[:, 1])
    # s − s_d of xc in px (× 600) and of μ in px² (× 600²)
    xc = next(ln for ln in axes["errors"].get_lines() if ln.get_label().startswith("xc"))
    np.testing.assert_allclose(xc.get_ydata(), 600 * (log.s[:, 0] - log.sd[:, 0]))
    mu = next(ln for ln in axes["errors_right"].get_lines() if ln.get_label().startswith("mu"))
    np.testing.assert_allclose(mu.get_ydata(), 600 ** 2 * (log.s[:, 2] - log.sd[:, 2]))


def test_plot_uses_the_inline_camera_of_the_runs_task_yaml(tmp_path):
    task, run = _run(tmp_path, SPHERE)
    assert (run / "task.yaml").exists()
    _, fig, axes = P.plot_run(run, tmp_path / "plots", fmt="png")
    _check_small_camera(task, run, axes)
    assert "384×288" in axes["image"].get_title() and "p_x = 600" in axes["image"].get_title()


def test_plot_uses_a_camera_xml_next_to_the_original_task(tmp_path):
    (tmp_path / "task").mkdir()
    (tmp_path / "task" / "cam.xml").write_text(XML)
    raw = dict(SPHERE, camera={"xml": "cam.xml", "name": "Small", "width": 384, "height": 288})
    task, run = _run(tmp_path, raw)
    assert task.camera.px == 600 and task.camera.u0 == 190
    _, fig, axes = P.plot_run(run, tmp_path / "plots", fmt="png")
    _check_small_camera(task, run, axes)


def test_camera_xml_errors_name_the_key_and_file(tmp_path):
    (tmp_path / "cam.xml").write_text(XML)
    with pytest.raises(tf.TaskError, match=r"camera.name: camera 'Missing' of size 384x288 not found in .*cam.xml"):
        tf.camera_from_dict({"xml": "cam.xml", "name": "Missing", "width": 384, "height": 288}, base_dir=tmp_path)
    with pytest.raises(tf.TaskError, match=r"camera 'Small' of size 640x480 not found"):
        tf.camera_from_dict({"xml": "cam.xml", "name": "Small"}, base_dir=tmp_path)
    with pytest.raises(tf.TaskError, match=r"camera.xml: no such file: .*nope.xml"):
        tf.camera_from_dict({"xml": "nope.xml"}, base_dir=tmp_path)
    (tmp_path / "bad.xml").write_text("<root><camera>")
    with pytest.raises(tf.TaskError, match=r"camera.xml: .*bad.xml: not valid XML"):
        tf.camera_from_dict({"xml": "bad.xml"}, base_dir=tmp_path)
