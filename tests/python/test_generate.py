"""generate: images agree with their exact ground truth; the sequence and task are complete."""
import csv

import cv2
import numpy as np
import pytest
import yaml

from primservo_harness import generate as G
from primservo_harness import render as Rd
from primservo_harness import taskfile as tf
from primservo_harness.oracle import features as F
from primservo_harness.oracle import scene as S
from primservo_harness.oracle import se3

FLAT = Rd.RenderSettings(ambient=1.0, albedo=200.0, background=60.0)  # coverage = (I − B)/(O − B)
CAM = tf.Camera()


def coverage(img):
    return np.clip((img.astype(float) - 60.0) / 140.0, 0.0, 1.0)


def cyl_task(pose):
    return tf.task_from_dict({"scene": [{"type": "cylinder", "axis": [0, 1, 0], "point": [0, 0, 0],
                                         "radius": 0.04, "length": 2.0}], "pose": {"initial": pose}})


def edge_per_row(cov, rows, left=True):
    """Sub-pixel x of the silhouette edge in each row: x = u_b + 0.5 − Σ c over a window from
    outside (c = 0) to inside (c = 1) — exact for a straight edge and flat shading."""
    xs = []
    for v in rows:
        c = cov[v]
        inside = np.nonzero(c > 0.999)[0]
        if left:
            ub = inside[0] + 1
            ua = ub - 6
            xs.append(ub + 0.5 - c[ua:ub + 1].sum())
        else:
            ua = inside[-1] - 1
            ub = ua + 6
            xs.append(ua - 0.5 + c[ua:ub + 1].sum())
    return np.array(xs)


@pytest.mark.parametrize("pose", [[0, 0, 1, 0, 0, 0], [0.031, -0.02, 0.9, 4, 6, 11.3], [-0.05, 0.01, 1.2, -5, 12, -7]])
def test_cylinder_edges_match_exact_limbs(pose):
    task = cyl_task(pose)
    img = Rd.render(task.scene, task.initial, CAM, FLAT)
    s = S.scene_features(task.scene, task.initial)
    cov = coverage(img)
    rows = np.arange(60, 420)
    y = (rows - CAM.v0) / CAM.py
    # exact limb u per row from x cos θ + y sin θ = ρ
    exact = []
    for rho, theta in ((s[0], s[1]), (s[2], s[3])):
        x = (rho - y * np.sin(theta)) / np.cos(theta)
        exact.append(CAM.u0 + CAM.px * x)
    exact.sort(key=lambda u: u.mean())
    for u_exact, left in zip(exact, (True, False)):
        measured = edge_per_row(cov, rows, left)
        # fit a line u = a v + b to the measured edge points and compare with the exact one
        a, b = np.polyfit(rows, measured, 1)
        assert np.abs(a * rows + b - u_exact).max() < 0.1
        assert np.abs(measured - u_exact).mean() < 0.1


@pytest.mark.parametrize("centre", [[0, 0, 0.5], [0.06, -0.04, 0.45], [-0.1, 0.05, 0.7]])
def test_sphere_silhouette_matches_exact_ellipse(centre):
    r = 0.03
    scene = [{"type": "sphere", "center": np.array(centre, float), "radius": r}]
    img = Rd.render(scene, np.eye(4), CAM, FLAT)
    cov = coverage(img)
    vv, uu = np.mgrid[0:CAM.height, 0:CAM.width]
    m = cov.sum()
    uc, vc = (cov * uu).sum() / m, (cov * vv).sum() / m
    (xc, yc), mu = F.sphere_moments(np.array(centre, float), r)
    assert abs(uc - (CAM.u0 + CAM.px * xc)) < 0.1 and abs(vc - (CAM.v0 + CAM.py * yc)) < 0.1
    # area and centred moments: ellipse area π sqrt(det Σ) px², moments Σ/4 (paper μ = 4 n)
    Sig = np.array([[mu[0], mu[1]], [mu[1], mu[2]]]) * CAM.px**2
    assert m == pytest.approx(np.pi * np.sqrt(np.linalg.det(Sig)), rel=2e-3)
    n20 = (cov * (uu - uc) ** 2).sum() / m
    n02 = (cov * (vv - vc) ** 2).sum() / m
    n11 = (cov * (uu - uc) * (vv - vc)).sum() / m
    # a pixel's own extent adds 1/12 px² to a moment of a sampled region
    np.testing.assert_allclose([n20, n11, n02], Sig.ravel()[[0, 1, 3]] / 4 + [1 / 12, 0, 1 / 12],
                               rtol=0, atol=1e-3 * Sig.max())


def test_square_edges_match_exact_lines():
    scene = [{"type": "square", "center": np.zeros(3), "normal": np.array([0, 0, 1.0]), "side": 0.2}]
    cMo = se3.pose_to_matrix([0.01, 0.02, 0.8, np.radians(3), np.radians(-4), np.radians(7)])
    img = Rd.render(scene, cMo, CAM, FLAT)
    cov = coverage(img)
    s = S.scene_features(scene, cMo)
    # the covered area equals the area of the projected quadrilateral (shoelace)
    c = se3.transform_point(cMo, F.square_corners(np.zeros(3), [0, 0, 1], 0.2))
    u, v = CAM.to_pixels(c[:, 0] / c[:, 2], c[:, 1] / c[:, 2])
    area = 0.5 * abs(np.dot(u, np.roll(v, -1)) - np.dot(v, np.roll(u, -1)))
    assert cov.sum() == pytest.approx(area, abs=0.1 * 4 * np.sqrt(area))  # < 0.1 px per edge length
    # every corner lies on its two edge lines
    for i in range(4):
        for k in (i, (i - 1) % 4):
            rho, th = s[2 * k], s[2 * k + 1]
            x, y = c[i, 0] / c[i, 2], c[i, 1] / c[i, 2]
            assert abs(x * np.cos(th) + y * np.sin(th) - rho) < 1e-12


def test_render_options_run_and_change_pixels():
    task = cyl_task([0, 0, 1, 0, 0, 0])
    clean = Rd.render(task.scene, task.initial, CAM, Rd.RenderSettings())
    noisy = Rd.render(task.scene, task.initial, CAM, Rd.RenderSettings(
        noise_sigma=3, blur_sigma=1.0, light_gradient=40, occluder={"rect": [10, 10, 60, 60], "grey": 5}))
    assert clean.dtype == np.uint8 and clean.shape == (480, 640)
    assert noisy[30, 30] < 20 and noisy[:, 600].mean() > clean[:, 600].mean() + 20
    again = Rd.render(task.scene, task.initial, CAM, Rd.RenderSettings(noise_sigma=3, seed=4), frame=2)
    assert np.array_equal(again, Rd.render(task.scene, task.initial, CAM, Rd.RenderSettings(noise_sigma=3, seed=4), frame=2))


SPEC = """
name: gen-test
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 0.8}
pose: {desired: [0, 0, 1, 0, 0, 0], initial: [0.05, 0.0, 1.2, 0, 5, 0]}
trajectory:
  segments:
    - {type: approach, frames: 6, to: [0, 0, 1, 0, 0, 0]}
    - {type: orbit, frames: 5, axis: [0, 1, 0], angle: 10}
    - {type: shake, frames: 4}
render: {noise_sigma: 1.0, seed: 3}
"""


def test_generate_writes_sequence_ground_truth_and_task(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    res = G.generate(spec, tmp_path / "out", workers=2)
    assert res["frames"] == 16
    pngs = sorted((tmp_path / "out").glob("image.*.png"))
    assert len(pngs) == 16 and pngs[0].name == "image.0000.png"
    assert cv2.imread(str(pngs[0]), cv2.IMREAD_GRAYSCALE).shape == (480, 640)
    rows = list(csv.DictReader(open(res["ground_truth"])))
    assert len(rows) == 16 and {"frame", "cMo_tz", "cam_tx", "rho1", "theta2"} <= set(rows[0])
    # ground truth = oracle at the logged pose; after the approach s = s_d
    task = tf.load_task(res["task"])
    cMo6 = se3.pose_to_matrix([float(rows[6][f"cMo_{c}"]) for c in ("tx", "ty", "tz", "rx", "ry", "rz")])
    s_d = S.scene_features(task.scene, task.desired)
    s6 = np.array([float(rows[6][k]) for k in task.feature_names()])
    np.testing.assert_allclose(s6, S.scene_features(task.scene, cMo6, reference=s_d), atol=1e-9)
    np.testing.assert_allclose(s6, s_d, atol=1e-9)
    # orbit keeps the cylinder's image: s stays at s_d
    s10 = np.array([float(rows[10][k]) for k in task.feature_names()])
    np.testing.assert_allclose(s10, s_d, atol=1e-9)
    # the task: initial = frame 0, init points on the limbs of frame 0
    raw = yaml.safe_load(res["task"].read_text())
    np.testing.assert_allclose(task.initial[:3, 3], [0.05, 0, 1.2])
    init = np.array(raw["scene"][0]["init"])
    assert init.shape == (4, 2)
    s0 = np.array([float(rows[0][k]) for k in task.feature_names()])
    for i, (rho, th) in enumerate(((s0[0], s0[1]), (s0[0], s0[1]), (s0[2], s0[3]), (s0[2], s0[3]))):
        x, y = task.camera.to_normalised(*init[i])
        assert abs(x * np.cos(th) + y * np.sin(th) - rho) < 1e-6


def test_generate_bad_spec_is_a_task_error(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text("scene: [{type: cylinder}]\n")
    with pytest.raises(tf.TaskError, match=r"scene\[0\]\.axis"):
        G.generate(spec, tmp_path / "out")


def test_cylinder_end_cap_seen_along_the_axis():
    """Looking down the axis only the near end disc shows: a circle of radius r/z_cap."""
    scene = [{"type": "cylinder", "axis": np.array([0, 0, 1.0]), "point": np.zeros(3), "radius": 0.04, "length": 0.2}]
    img = Rd.render(scene, se3.pose_to_matrix([0, 0, 1.0, 0, 0, 0]), CAM, FLAT)
    R = 0.04 / 0.9 * CAM.px
    assert coverage(img).sum() == pytest.approx(np.pi * R * R, abs=0.1 * 2 * np.pi * R)


def test_generate_cli(tmp_path):
    import subprocess
    import sys
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "generate", str(spec), "--out",
                          str(tmp_path / "o"), "--frames", "3", "--workers", "1"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert len(list((tmp_path / "o").glob("image.*.png"))) == 3
    assert yaml.safe_load((tmp_path / "o" / "task.yaml").read_text())["control"]["iterations"] == 3


def test_render_overrides_for_camera_and_scene():
    raw = {"camera": {"px": 800, "py": 800}, "scene": [{"type": "sphere", "center": [0, 0, 0], "radius": 0.02}],
           "render": {"camera": {"px": 840}, "scene": [{"radius": 0.022}]}}
    task = tf.task_from_dict(raw)
    assert task.render_camera.px == 840 and task.render_camera.py == 800 and task.camera.px == 800
    assert task.render_scene[0]["radius"] == 0.022 and task.scene[0]["radius"] == 0.02
