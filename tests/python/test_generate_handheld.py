"""Hand-held sequences: camera legs move the image as asked, motion blur puts the blurred
edge at the mid-exposure truth, boards carry the tracked line and its distractor, the
masks and the visible fraction say which pixels are the object and how much of it shows."""
import copy
import csv

import cv2
import numpy as np
import pytest
import yaml

from conftest import REPO
from primservo_harness import generate as G
from primservo_harness import render as Rd
from primservo_harness import taskfile as tf
from primservo_harness.oracle import scene as S
from primservo_harness.oracle import se3
from primservo_harness.trajectory import build_trajectory, exposure_poses, mid_exposure_pose

SPECS = REPO / "python" / "primservo_harness" / "specs"
CAM = tf.Camera(px=480, py=480, u0=192, v0=144, width=384, height=288)
LINE = {"type": "line", "point": [0, 0, 0], "direction": [0.15, 1, 0]}
EDGE_BOARD = {"type": "board", "edge": {"point": [0, 0, 0], "direction": [0.15, 1, 0]}, "across": [-1, 0, 0],
              "size": [0.5, 0.5], "grey": 200, "edge_of": 0}


def anchor_pixels(poses, p=(0.0, 0.0, 0.0)):
    """Pixel track of an object point along a list of cMo."""
    pts = np.array([se3.transform_point(M, np.asarray(p, float)) for M in poses])
    return np.column_stack(CAM.to_pixels(pts[:, 0] / pts[:, 2], pts[:, 1] / pts[:, 2]))


def crossings(img, rho, theta, rows, half, bright_left=True):
    """Sub-pixel u where each row's grey level crosses ``half`` near the line (ρ, θ)."""
    y = (rows - CAM.v0) / CAM.py
    u_line = CAM.u0 + CAM.px * (rho - y * np.sin(theta)) / np.cos(theta)
    f = img.astype(float)
    out = []
    for v, ue in zip(rows, u_line):
        j = int(ue) - 20
        seg = f[v, j:j + 40]
        hit = (seg[:-1] >= half) & (seg[1:] < half) if bright_left else (seg[:-1] < half) & (seg[1:] >= half)
        i = np.nonzero(hit)[0][0]
        out.append(j + i + (seg[i] - half) / (seg[i] - seg[i + 1]))
    return np.array(out), u_line


def step_width(img, rows, u_edge, low=74, high=186):
    """Mean number of pixels per row between 10 % and 90 % of a 60 → 200 step, within 20 px of u_edge."""
    f = img.astype(float)
    return np.mean([((f[v, int(u) - 20:int(u) + 20] > low) & (f[v, int(u) - 20:int(u) + 20] < high)).sum()
                    for v, u in zip(rows, u_edge)])


def test_handheld_legs_move_the_image_at_the_asked_speed_and_direction():
    legs = [[3, 5, 0], [2, 25, 90], [4, 12, 225], [2, 18, -30]]
    poses = build_trajectory({"segments": [{"type": "handheld", "focal": 480, "legs": legs}]},
                             se3.pose_to_matrix([0, 0, 1, 0, 0, 0]))
    assert len(poses) == 1 + sum(leg[0] for leg in legs)
    steps = np.diff(anchor_pixels(poses), axis=0)
    want = np.concatenate([[[s * np.cos(np.radians(d)), s * np.sin(np.radians(d))]] * n for n, s, d in legs])
    # exact at the image centre; the point drifts off-centre, where motion grows as 1 + x²
    np.testing.assert_allclose(steps, want, atol=0.03 * 25)
    # a rotation about the camera centre: the camera does not move in the object frame
    centres = np.array([se3.inverse(M)[:3, 3] for M in poses])
    np.testing.assert_allclose(centres - centres[0], 0, atol=1e-12)


def test_motion_blur_puts_the_edge_at_mid_exposure_and_spreads_it():
    scene = [tf._normalise_primitive(LINE, 0)]
    st = Rd.RenderSettings.from_dict({"props": [EDGE_BOARD], "ambient": 1.0, "exposure": 0.5, "exposure_samples": 9})
    legs = [[3, 20, 0], [3, 10, 150]]   # a turn between frames 3 and 4
    poses = build_trajectory({"segments": [{"type": "handheld", "focal": 480, "legs": legs}]},
                             se3.pose_to_matrix([0, 0, 1, 0, 0, 0]))
    rows = np.arange(60, 230)
    for k, speed in ((2, 20), (3, 20), (4, 10)):
        img, _ = Rd.render_exposed(scene, exposure_poses(poses, k, 0.5, 9), CAM, st, k)
        rho, th = S.scene_features(scene, mid_exposure_pose(poses, k, 0.5))
        u, u_true = crossings(img, rho, th, rows, half=130)
        assert abs(np.mean(u - u_true)) < 0.05 and np.max(np.abs(u - u_true)) < 0.3  # 8-bit steps
        # the 10 %-90 % width of the blurred step: the image motion over the exposure
        width = step_width(img, rows, u_true)
        assert 0.75 * 0.5 * speed < width < 1.15 * 0.5 * speed + 1
    sharp, _ = Rd.render_exposed(scene, exposure_poses(poses, 0, 0.5, 9), CAM, st, 0)
    rho, th = S.scene_features(scene, poses[0])
    assert step_width(sharp, rows, crossings(sharp, rho, th, rows, half=130)[1]) < 1.5


def test_harness_only_render_keys_stay_out_of_the_written_task(tmp_path):
    spec = yaml.safe_load((SPECS / "handheld_line.yaml").read_text())
    spec["trajectory"]["segments"][0]["legs"] = [[2, 10, 0]]
    spec["render"]["exposure_samples"] = 2
    p = tmp_path / "spec.yaml"
    p.write_text(yaml.safe_dump(spec))
    res = G.generate(p, tmp_path / "out", workers=1)
    raw = yaml.safe_load(res["task"].read_text())
    assert set(raw["render"]) == {"noise_sigma", "blur_sigma", "seed"}
    # the line's init points lie on its edge in frame 0, inside the image
    init = np.array(raw["scene"][0]["init"])
    rho, th = S.scene_features(tf.load_task(res["task"]).scene, se3.pose_to_matrix([0, 0, 1, 0, 0, 0]))
    x, y = CAM.to_normalised(init[:, 0], init[:, 1])
    # init points are written to 1e-4 px (generate.INIT_DECIMALS): within 1e-7 of the line, normalised
    np.testing.assert_allclose(x * np.cos(th) + y * np.sin(th), rho, atol=1e-7)


def test_bad_board_is_a_task_error():
    with pytest.raises(tf.TaskError, match=r"render\.props\[0\]\.size"):
        Rd.RenderSettings.from_dict({"props": [{"type": "board", "center": [0, 0, 0], "normal": [0, 0, 1],
                                                "axis": [1, 0, 0], "size": [1]}]})
    with pytest.raises(tf.TaskError, match=r"render\.props\[0\]\.edge_of"):
        Rd.RenderSettings.from_dict({"props": [{"type": "board", "center": [0, 0, 0], "normal": [0, 0, 1],
                                                "axis": [1, 0, 0], "size": [1, 1], "edge_of": 0}]})


# --- the shipped hand-held specs ------------------------------------------------------

def read_gt(folder):
    rows = list(csv.DictReader(open(folder / "ground_truth.csv")))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def spec_trajectory(name):
    spec, raw = G.load_spec(SPECS / f"handheld_{name}.yaml")
    traj = copy.deepcopy(spec["trajectory"])
    traj["segments"][0]["focal"] = raw["camera"]["px"]
    return spec, raw, build_trajectory(traj, tf.task_from_dict(raw).initial)


@pytest.mark.parametrize("name", ["line", "cylinder", "sphere"])
def test_shipped_specs_move_5_to_25_px_a_frame_and_turn(name):
    spec, raw, poses = spec_trajectory(name)
    prim = raw["scene"][0]
    steps = np.diff(anchor_pixels(poses, prim.get("point", prim.get("center"))), axis=0)
    speed = np.linalg.norm(steps, axis=1)
    assert speed.min() > 5 * 0.97 and speed.max() < 25 * 1.1
    assert speed.max() > 22 and speed.min() < 9
    heading = np.degrees(np.arctan2(steps[:, 1], steps[:, 0]))
    turns = np.abs((np.diff(heading) + 180) % 360 - 180)
    assert (turns > 90).sum() >= 4
    r = raw["render"]
    assert r["noise_sigma"] == 3 and r["exposure"] > 0 and r["exposure_samples"] >= 5
    assert any(p.get("texture") for p in r["props"])


@pytest.mark.parametrize("name", ["line", "cylinder", "sphere"])
def test_shipped_sequences_leave_the_view_partly_and_come_back(handheld_sequences, name):
    gt = read_gt(handheld_sequences[name])
    vis = gt["visible"]
    assert vis[0] == 1.0 and vis[-1] > 0.9
    low = int(np.argmin(vis))
    assert 0.5 < vis[low] < 0.8 and vis[low:].max() == 1.0


@pytest.mark.parametrize("name", ["line", "cylinder", "sphere"])
def test_ground_truth_is_the_oracle_at_the_logged_pose_and_masks_show_the_object(handheld_sequences, name):
    folder = handheld_sequences[name]
    task = tf.load_task(folder / "task.yaml")
    gt = read_gt(folder)
    names = task.feature_names()
    ref = None
    for k in range(len(gt["frame"])):
        cMo = se3.pose_to_matrix([gt[f"cMo_{c}"][k] for c in ("tx", "ty", "tz", "rx", "ry", "rz")])
        s = np.array([gt[n][k] for n in names])
        ref = S.scene_features(task.scene, cMo, reference=s if ref is None else ref)
        np.testing.assert_allclose(s, ref, atol=1e-9)
    # the mask of a sharp frame (frame 0) against the geometry
    mask = cv2.imread(str(folder / "mask.0000.png"), cv2.IMREAD_GRAYSCALE)
    vv, uu = np.mgrid[0:CAM.height, 0:CAM.width]
    x, y = CAM.to_normalised(uu, vv)
    s0 = np.array([gt[n][0] for n in names])
    if name == "sphere":
        m = mask == 1
        xc, yc = CAM.to_pixels(s0[0], s0[1])
        assert abs(uu[m].mean() - xc) < 0.3 and abs(vv[m].mean() - yc) < 0.3
    else:
        # every object pixel is on the object's side of its line(s), away from the edge by the half pixel
        rho, th = s0[0], s0[1]
        signed = (x * np.cos(th) + y * np.sin(th) - rho) * CAM.px
        side = np.sign(np.median(signed[mask == 1]))
        assert np.all(side * signed[mask == 1] > -0.75)
        near = (np.abs(signed) < 30) & (vv > 100) & (vv < 190)   # rows where the edge is in view
        assert np.all(mask[near & (side * signed > 0.75)] == 1)


def test_distractor_is_a_strong_parallel_edge_40_to_80_px_away(handheld_sequences):
    folder = handheld_sequences["line"]
    gt = read_gt(folder)
    rho, th, drho, dth = gt["rho"], gt["theta"], gt["distractor:rho"], gt["distractor:theta"]
    np.testing.assert_allclose(dth, th, atol=np.radians(1.5))  # parallel in space: nearly so in the image
    gap = np.abs(drho - rho) * CAM.px
    assert gap.min() > 40 and gap.max() < 80
    # in the sharp frame 0: a step of the same strength as the tracked edge at that distance
    img = cv2.imread(str(folder / "image.0000.png"), cv2.IMREAD_GRAYSCALE).astype(float)
    rows = np.arange(80, 200)
    u_t, u_line = crossings(cv2.GaussianBlur(img, (0, 0), 1.0), rho[0], th[0], rows, half=150)
    u_d, u_dist = crossings(cv2.GaussianBlur(img, (0, 0), 1.0), drho[0], dth[0], rows, half=150, bright_left=False)
    assert np.median(np.abs(u_t - u_line)) < 0.5 and np.median(np.abs(u_d - u_dist)) < 0.5
    step = [img[v, int(u) + 3:int(u) + 6].mean() - img[v, int(u) - 6:int(u) - 3].mean() for v, u in zip(rows, u_dist)]
    edge = [img[v, int(u) - 6:int(u) - 3].mean() - img[v, int(u) + 3:int(u) + 6].mean() for v, u in zip(rows, u_line)]
    assert np.median(step) > 0.8 * np.median(edge) > 60
