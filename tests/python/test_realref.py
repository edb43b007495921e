"""The ground-truth maker of real sequences (OpenCV only) against the harness's exact
geometry: frames rendered by the harness, with noise, an object cut by the image border
and a second bright object coming in."""
import numpy as np
import pytest

from primservo_harness import realref as R
from primservo_harness import render as Rd
from primservo_harness import taskfile as tf
from primservo_harness.oracle import features as F
from primservo_harness.oracle import scene as S
from primservo_harness.oracle import se3

CAM = tf.Camera(px=600, py=600, u0=182.5, v0=128, width=365, height=256)
EDGE = {"point": [0.0, 0, 0], "direction": [0.6, 1, 0]}


def board(point, width, grey=210):
    return {"type": "board", "edge": {"point": point, "direction": EDGE["direction"]}, "across": [-1, 0, 0],
            "size": [1.0, width], "grey": grey}


def render(props, scene=(), pose=(0, 0, 1, 0, 0, 0), noise=2.0, frame=0):
    st = Rd.RenderSettings.from_dict({"props": props, "ambient": 1.0, "background": 40, "noise_sigma": noise,
                                      "blur_sigma": 0.7, "seed": 4})
    return Rd.render(list(scene), se3.pose_to_matrix(pose), CAM, st, frame)


def line_task(init):
    return tf.task_from_dict({"camera": CAM.as_dict(), "scene": [{"type": "line", "init": init}]})


def init_on_line(rho, theta, vs):
    return [[float(CAM.u0 + CAM.px * (rho - (v - CAM.v0) / CAM.py * np.sin(theta)) / np.cos(theta)), float(v)] for v in vs]


def test_line_reference_matches_the_exact_edge_and_ignores_a_bar_coming_in(tmp_path):
    line = tf._normalise_primitive({"type": "line", **EDGE}, 0)
    poses = [(0, 0, 1, 0, 0, 0), (0.02, 0, 1, 0, 0, 0), (0.05, 0.01, 1.05, 0, 0, 0)]
    frames = []
    for k, pose in enumerate(poses):
        props = [board(EDGE["point"], 0.6)]
        if k == 2:   # a brighter, longer bar appears 70 px to the right
            props.append(board([0.2, 0, 0], 0.04, grey=240))
        frames.append((k + 1, render(props, pose=pose, frame=k)))
    rho0, th0 = S.scene_features([line], se3.pose_to_matrix(poses[0]))
    task = line_task(init_on_line(rho0, th0, (60, 200)))
    rows = R.make_reference(task, frames, tmp_path / "ref.csv")
    assert [r["frame"] for r in rows] == [1, 2, 3]
    for r, pose in zip(rows, poses):
        rho, th = F.align_line(*S.scene_features([line], se3.pose_to_matrix(pose)), r["rho"], r["theta"])
        assert abs(r["rho"] - rho) * CAM.px < 0.1
        assert abs(np.degrees(r["theta"] - th)) < 0.05
    assert (tmp_path / "ref.csv").read_text().startswith("frame,rho,theta,")


@pytest.mark.parametrize("centre", [[0.05, 0.0, 0.5], [0.13, 0.03, 0.5]])  # whole, then cut by the right border
def test_ellipse_reference_matches_the_sphere_image_even_cut_by_the_border(tmp_path, centre):
    sphere = tf._normalise_primitive({"type": "sphere", "center": centre, "radius": 0.06}, 0)
    img = render([], scene=[sphere], pose=(0, 0, 0, 0, 0, 0))
    exact = F.sphere_ellipse_nij(np.array(centre), 0.06)   # x, y, n20, n11, n02 (μ/area)
    u, v = CAM.to_pixels(exact[0], exact[1])
    R_px = np.sqrt(exact[2] * 4) * CAM.px
    init = [[float(u + 0.9 * R_px * np.cos(a)), float(v + 0.9 * R_px * np.sin(a))] for a in np.radians([100, 150, 200, 250, 300])]
    task = tf.task_from_dict({"camera": CAM.as_dict(), "scene": [{"type": "ellipse", "init": init}]})
    row = R.make_reference(task, [(1, img)], tmp_path / "ref.csv")[0]
    assert np.hypot(row["x"] - exact[0], row["y"] - exact[1]) * CAM.px < 0.3
    for key, want in zip(("n20", "n11", "n02"), exact[2:]):
        assert abs(row[key] - want) < 0.02 * exact[2]
    if centre[0] > 0.1:
        assert row["visible"] < 0.95   # really cut
        assert row["visible"] > 0.5


def test_ellipse_features_of_a_rotated_ellipse():
    """μ_ij/area of an ellipse of semi-axes a, b at angle φ, against the sampled moments."""
    cam = tf.Camera(px=1, py=1, u0=0, v0=0)
    a, b, phi = 5.0, 2.0, np.radians(30)
    s = R.ellipse_features((0, 0), (a, b), np.degrees(phi), cam)
    rng = np.random.default_rng(1)
    r, t = np.sqrt(rng.random(200000)), rng.random(200000) * 2 * np.pi
    x0, y0 = a * r * np.cos(t), b * r * np.sin(t)
    x, y = x0 * np.cos(phi) - y0 * np.sin(phi), x0 * np.sin(phi) + y0 * np.cos(phi)
    np.testing.assert_allclose(s[2:], [np.mean(x * x), np.mean(x * y), np.mean(y * y)], atol=0.03)


def test_no_bright_object_at_the_init_is_an_error(tmp_path):
    img = render([board(EDGE["point"], 0.6)])
    with pytest.raises(R.ReferenceFitError, match="no bright component"):
        R.make_reference(line_task([[350, 240], [355, 250]]), [(1, img)], tmp_path / "ref.csv")


def test_dark_line_reference_follows_a_dark_squares_side_on_a_light_box(tmp_path):
    """``reference --dark``: the line is the side of a dark board (grey 30) lying on a light
    one (200), on the dark background; followed across three frames as it moves."""
    line = tf._normalise_primitive({"type": "line", "point": [0, 0, -0.01], "direction": EDGE["direction"]}, 0)
    light = {"type": "board", "edge": {"point": [-0.3, 0, 0], "direction": EDGE["direction"]}, "across": [1, 0, 0],
             "size": [1.0, 0.8], "grey": 200}
    dark = {"type": "board", "edge": {"point": [0, 0, -0.01], "direction": EDGE["direction"]}, "across": [1, 0, 0],
            "size": [1.0, 0.2], "grey": 30}
    poses = [(0, 0, 1, 0, 0, 0), (0.02, 0, 1, 0, 0, 0), (0.04, 0.01, 1.05, 0, 0, 0)]
    frames = [(k + 1, render([light, dark], pose=pose, frame=k)) for k, pose in enumerate(poses)]
    rho0, th0 = S.scene_features([line], se3.pose_to_matrix(poses[0]))
    task = line_task(init_on_line(rho0, th0, (60, 200)))
    rows = R.make_reference(task, frames, tmp_path / "ref.csv", dark=True)
    for r, pose in zip(rows, poses):
        rho, th = F.align_line(*S.scene_features([line], se3.pose_to_matrix(pose)), r["rho"], r["theta"])
        assert abs(r["rho"] - rho) * CAM.px < 0.1
        assert abs(np.degrees(r["theta"] - th)) < 0.05
    with pytest.raises(R.ReferenceFitError):
        R.make_reference(tf.task_from_dict({"camera": CAM.as_dict(), "scene": [
            {"type": "ellipse", "init": [[10, 10], [20, 10], [20, 20], [10, 20], [15, 25]]}]}), frames,
            tmp_path / "e.csv", dark=True)


def limb_points(rho, theta, vs):
    """Two pixels on the limb (ρ, θ) at the rows vs."""
    return init_on_line(rho, theta, vs)


@pytest.mark.parametrize("dark", [False, True])
def test_cylinder_reference_follows_both_limbs(tmp_path, dark):
    """Each limb of a rendered cylinder (bright on a dark background, or dark on a light
    one) within 0.15 px and 0.1° of the exact limbs, while the camera moves, with a second
    object of the same grey beside it."""
    cyl = tf._normalise_primitive({"type": "cylinder", "axis": [0.1, 1, 0], "point": [0, 0, 0], "radius": 0.04,
                                   "length": 2.0, **({"albedo": 60} if dark else {})}, 0)
    poses = [(0, 0, 0.8, 0, 0, 0), (0.01, 0, 0.82, 0, 0, 0.03), (0.025, 0.01, 0.85, 0, 0, 0.06)]  # θu in rad
    bar = board([0.12, 0, 0], 0.03, grey=60 if dark else 210)
    frames = []
    for k, pose in enumerate(poses):
        st = Rd.RenderSettings.from_dict({"props": [bar], "ambient": 1.0, "background": 200 if dark else 40,
                                          "noise_sigma": 2.0, "blur_sigma": 0.7, "seed": 4})
        frames.append((k, Rd.render([cyl], se3.pose_to_matrix(pose), CAM, st, k)))
    exact = [S.scene_features([cyl], se3.pose_to_matrix(p)) for p in poses]
    init = limb_points(exact[0][0], exact[0][1], (60, 200)) + limb_points(exact[0][2], exact[0][3], (60, 200))
    task = tf.task_from_dict({"camera": CAM.as_dict(), "scene": [{"type": "cylinder", "axis": [0, 1, 0], "point": [0, 0, 0],
                                                                   "radius": 0.04, "init": init}]})
    rows = R.make_reference(task, frames, tmp_path / "ref.csv", dark=dark)
    assert [r["frame"] for r in rows] == [0, 1, 2]
    for r, s in zip(rows, exact):
        for i in (1, 2):
            rho, th = F.align_line(s[2 * i - 2], s[2 * i - 1], r[f"rho{i}"], r[f"theta{i}"])
            assert abs(r[f"rho{i}"] - rho) * CAM.px < 0.15, (i, r)
            assert abs(np.degrees(r[f"theta{i}"] - th)) < 0.1, (i, r)
    assert (tmp_path / "ref.csv").read_text().startswith("frame,rho1,theta1,rho2,theta2,")


def test_cylinder_reference_needs_four_init_points(tmp_path):
    task = tf.task_from_dict({"camera": CAM.as_dict(), "scene": [{"type": "cylinder", "axis": [0, 1, 0], "point": [0, 0, 0],
                                                                   "radius": 0.04, "init": [[10, 10], [10, 100]]}]})
    with pytest.raises(R.ReferenceFitError, match="four init points"):
        R.make_reference(task, [(0, np.zeros((256, 365), np.uint8))], tmp_path / "ref.csv")


def test_edge_reference_matches_the_exact_edge_between_two_surfaces(tmp_path):
    """`reference --edge`: the edge followed as a limb is (no segmentation), its brighter side
    read off the first frame; against the exact edge over three poses, a brighter bar coming in
    70 px to the right in the last."""
    line = tf._normalise_primitive({"type": "line", **EDGE}, 0)
    poses = [(0, 0, 1, 0, 0, 0), (0.01, 0, 1, 0, 0, 0), (0.02, 0.005, 1.02, 0, 0, 0)]
    frames = []
    for k, pose in enumerate(poses):
        props = [board(EDGE["point"], 0.6, grey=150)]
        if k == 2:
            props.append(board([0.2, 0, 0], 0.04, grey=240))
        frames.append((k, render(props, pose=pose, frame=k)))
    rho0, th0 = S.scene_features([line], se3.pose_to_matrix(poses[0]))
    rows = R.make_reference(line_task(init_on_line(rho0, th0, (60, 200))), frames, tmp_path / "ref.csv", edge=True)
    assert [r["frame"] for r in rows] == [0, 1, 2]
    for r, pose in zip(rows, poses):
        rho, th = F.align_line(*S.scene_features([line], se3.pose_to_matrix(pose)), r["rho"], r["theta"])
        assert abs(r["rho"] - rho) * CAM.px < 0.15
        assert abs(np.degrees(r["theta"] - th)) < 0.1


def test_edge_reference_is_for_a_line_and_not_with_dark(tmp_path):
    img = np.zeros((256, 365), np.uint8)
    ellipse = tf.task_from_dict({"camera": CAM.as_dict(), "scene": [
        {"type": "ellipse", "init": [[100, 100], [120, 90], [140, 100], [120, 110], [105, 108]]}]})
    with pytest.raises(R.ReferenceFitError, match="--edge is for a line"):
        R.make_reference(ellipse, [(0, img)], tmp_path / "ref.csv", edge=True)
    with pytest.raises(R.ReferenceFitError, match="not with --dark"):
        R.make_reference(line_task([[100, 60], [110, 200]]), [(0, img)], tmp_path / "ref.csv", edge=True, dark=True)
