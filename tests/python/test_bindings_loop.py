"""primservo.simulate and primservo.run in process: the executable's loops, the same
files, read back as numpy; losses in the result, bad input as ConfigError."""
import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml

import primservo
from primservo_harness import generate as G

from conftest import REPO

CYLINDER = REPO / "data" / "tasks" / "cylinder.yaml"
IGNORED_SUMMARY_KEYS = {"timing_us"}  # wall-clock figures


def assert_same_log(a, b, atol=1e-9):
    assert list(a) == list(b)
    for name in a:
        np.testing.assert_allclose(a[name], b[name], rtol=0, atol=atol, equal_nan=True, err_msg=name)


def same_summary(a, b):
    return {k: v for k, v in a.items() if k not in IGNORED_SUMMARY_KEYS} == \
           {k: v for k, v in b.items() if k not in IGNORED_SUMMARY_KEYS}


def test_simulate_of_the_cylinder_task_gives_the_executables_log(primservo_exe, tmp_path):
    exe_out = tmp_path / "exe"
    res = subprocess.run([str(primservo_exe), "simulate", str(CYLINDER), "--out", str(exe_out), "--quiet"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    result = primservo.simulate(primservo.Task.load(CYLINDER), out=tmp_path / "py")
    assert result.exit_status == 0 and result.out == tmp_path / "py"
    assert len(result.log["iter"]) == 630
    assert_same_log(result.log, primservo.read_log(exe_out / "log.csv"))
    exe_summary = json.loads((exe_out / "summary.json").read_text())
    assert same_summary(result.summary, exe_summary)
    assert result.converged and not result.tracking_lost
    assert {"log.csv", "summary.json", "task.yaml"} <= {p.name for p in result.out.iterdir()}
    assert result.columns("s_").shape == (630, 4)


def test_simulate_of_a_dict_without_out_keeps_nothing_on_disk():
    d = yaml.safe_load((REPO / "data" / "tasks" / "sphere.yaml").read_text())
    result = primservo.simulate(d, iterations=25)
    assert result.out is None and result.summary["iterations"] == 25
    np.testing.assert_array_equal(result.log["iter"], np.arange(25))
    assert result.feature_names == ["xc", "yc", "mu"]
    # err_norm is ‖s − s_d‖ of the logged columns
    err = np.linalg.norm(result.columns("s_") - result.columns("sd_"), axis=1)
    np.testing.assert_allclose(result.log["err_norm"], err, rtol=1e-5)


LEAVING = {"name": "leaving", "camera": {"px": 800, "py": 800, "u0": 320, "v0": 240},
           "scene": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.05}],
           "pose": {"desired": [0.5, 0, 0.6, 0, 0, 0], "initial": [0, 0, 0.6, 0, 0, 0]},
           "control": {"lambda": 1.0, "iterations": 300}}


def test_tracking_loss_is_in_the_result_not_raised():
    result = primservo.simulate(LEAVING)
    assert result.exit_status == 3 and result.tracking_lost and not result.converged
    lost_at = result.summary["lost_at"]
    assert 0 < lost_at < 300 and len(result.log["iter"]) == lost_at + 1
    assert result.log["tracked"][-1] == 0 and np.all(result.log["tracked"][:-1] == 1)
    assert all(result.log[v][-1] == 0.0 for v in ("v_x", "v_y", "v_z", "w_x", "w_y", "w_z"))


@pytest.mark.parametrize("edit,key", [
    (lambda d: d["pose"].pop("initial"), "pose.initial"),
    (lambda d: d.update(secondary=[{"axis": "vz", "velocity": 0.05, "from": 0, "to": 10}]), "secondary[0]"),
])
def test_bad_input_of_simulate_is_a_config_error_naming_the_dict(edit, key):
    d = yaml.safe_load(CYLINDER.read_text())
    edit(d)
    with pytest.raises(primservo.ConfigError, match=key.replace("[", r"\[").replace("]", r"\]")) as info:
        primservo.simulate(d, iterations=5)
    assert str(info.value).startswith("<dict>: ")


def test_bad_arguments_of_simulate_and_run():
    with pytest.raises(primservo.ConfigError, match="iterations: expected a whole number >= 1"):
        primservo.simulate(CYLINDER, iterations=0)
    with pytest.raises(primservo.ConfigError, match="step"):
        primservo.run(CYLINDER, "nowhere/image.%04d.png", step=0)


SPEC = """
name: cylinder-seq
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 2.0}
pose: {desired: [0, 0, 1, 0, 0, 0], initial: [0.06, 0.02, 1.2, 3, 6, 5]}
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: approach, frames: 20, to: [0, 0, 1, 0, 0, 0]}
    - {type: orbit, frames: 20, axis: [0, 1, 0], center: [0, 0, 0], angle: 8}
render: {noise_sigma: 2.0, seed: 3}
"""


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    folder = tmp_path_factory.mktemp("seq")
    spec = folder / "spec.yaml"
    spec.write_text(SPEC)
    return G.generate(spec, folder / "seq", workers=1)


def test_run_on_a_harness_sequence_recovers_its_ground_truth(sequence):
    result = primservo.run(sequence["task"], sequence["pattern"])
    assert result.exit_status == 0 and not result.tracking_lost
    rows = list(csv.DictReader(open(sequence["ground_truth"])))
    assert len(result.log["iter"]) == len(rows) == sequence["frames"]
    truth = np.array([[float(r[n]) for n in ("rho1", "theta1", "rho2", "theta2")] for r in rows])
    s = result.columns("s_")
    px = 800.0
    np.testing.assert_allclose(s[:, [0, 2]], truth[:, [0, 2]], atol=0.5 / px)       # half a pixel
    np.testing.assert_allclose(s[:, [1, 3]], truth[:, [1, 3]], atol=np.radians(0.2))  # 0.2°


def test_run_gives_the_executables_log(sequence, primservo_exe, tmp_path):
    exe_out = tmp_path / "exe"
    res = subprocess.run([str(primservo_exe), "run", str(sequence["task"]), "--images", str(sequence["pattern"]),
                          "--out", str(exe_out), "--quiet"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    result = primservo.run(primservo.Task.load(sequence["task"]), sequence["pattern"], out=tmp_path / "py",
                           first=0, last=29)
    exe = primservo.read_log(exe_out / "log.csv")
    assert len(result.log["iter"]) == 30
    assert_same_log(result.log, {k: v[:30] for k, v in exe.items()})


def test_run_on_missing_images_is_a_config_error(sequence, tmp_path):
    with pytest.raises(primservo.ConfigError, match="image"):
        primservo.run(sequence["task"], tmp_path / "none.%04d.png")


def test_an_out_holding_a_run_needs_force(tmp_path):
    primservo.simulate(CYLINDER, iterations=3, out=tmp_path / "run")
    with pytest.raises(primservo.ConfigError, match="holds another run"):
        primservo.simulate(CYLINDER, iterations=4, out=tmp_path / "run")
    result = primservo.simulate(CYLINDER, iterations=4, out=tmp_path / "run", force=True)
    assert len(primservo.read_log(tmp_path / "run" / "log.csv")["iter"]) == len(result.log["iter"]) == 4


def test_ctrl_c_ends_the_loop_raises_keyboard_interrupt_and_leaves_python_its_handler(tmp_path):
    import os
    import signal
    import threading
    import time
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt, match="interrupted by SIGINT"):
            primservo.simulate(CYLINDER, out=tmp_path / "run")  # 630 iterations: seconds
    finally:
        timer.cancel()
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["interrupted"] is True
    log = primservo.read_log(tmp_path / "run" / "log.csv")
    assert 0 < len(log["iter"]) < 630 and all(log[v][-1] == 0.0 for v in ("v_x", "v_y", "v_z", "w_x", "w_y", "w_z"))
    # the stop was forgotten once reported, and Python's own Ctrl-C is back
    assert len(primservo.simulate(CYLINDER, iterations=5).log["iter"]) == 5
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1)  # the handler runs at once; never reached


def test_geometric_simulate_gives_the_executables_log(primservo_exe, tmp_path):
    exe_out = tmp_path / "exe"
    res = subprocess.run([str(primservo_exe), "simulate", str(CYLINDER), "--geometric", "--iterations", "120",
                          "--out", str(exe_out), "--quiet"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    result = primservo.simulate(CYLINDER, iterations=120, geometric=True)
    assert_same_log(result.log, primservo.read_log(exe_out / "log.csv"))
    # no tracker: the features are the geometry's
    np.testing.assert_allclose(result.columns("s_"), result.columns("gt_"), atol=1e-12)


def test_run_reads_a_video_to_its_end(tmp_path):
    """In process as from the command line: ViSP-images/video/cube.mpeg, whose container announces
    1 of its 79 frames, is read to its end and its dot tracked on every frame."""
    video = Path("/usr/share/visp-images-data/ViSP-images/video/cube.mpeg")
    if not video.is_file():
        pytest.skip(f"{video} is missing: install Debian's visp-images-data (scripts/setup.sh does)")
    result = primservo.run(REPO / "data" / "tasks" / "real_cube_dot.yaml", video, out=tmp_path / "video")
    assert result.exit_status == 0 and not result.tracking_lost
    assert result.summary["frames"]["read"] == 79 == len(result.log["iter"])
    assert result.summary["frames"]["last"] == 78
    assert np.all(result.log["tracked"] == 1)
