"""castle_simu: the tower of ViSP-images/mbt-depth/Castle-simu as a box, its edges' truth from the
recorded poses, and `primservo-harness castle-edges`, which tracks every edge in view."""
import re
import subprocess
import sys

import numpy as np
import pytest

from primservo_harness import castle_simu as CS
from primservo_harness.taskfile import load_task

pytestmark = pytest.mark.skipif(not (CS.FOLDER / "CameraPose").is_dir(),
                                reason=f"{CS.FOLDER} is missing: install Debian's visp-images-data")


def test_the_tower_is_a_box_closed_by_its_top_and_bottom():
    tower = CS.load_tower()
    assert tower.corners.shape == (8, 3)
    assert sorted(tower.faces) == ["bottom", "top", "tower_back", "tower_front", "tower_left", "tower_right"]
    assert len(tower.edges) == 12
    assert all(len(tower.faces_of(e)) == 2 for e in tower.edges)
    # The top is the four corners at the tower's greater height (the model's y is up).
    assert all(tower.corners[i, 1] == pytest.approx(0.17876) for i in tower.faces["top"])


def test_faces_towards_the_camera_in_the_first_frame():
    """Frame 1 shows the front face (its window), the roof and a sliver of the left face; the
    right face, the back and the bottom are hidden."""
    tower, pose = CS.load_tower(), CS.pose(CS.FOLDER, 1)
    facing = {name for name in tower.faces if tower.faces_camera(pose, name)}
    assert facing == {"tower_front", "top", "tower_left"}


def test_truth_of_an_edge_is_the_line_through_its_projected_corners(tmp_path):
    tower = CS.load_tower()
    task, truth = CS.write_edge_task(tower, CS.FOLDER, (1, 2), 1, 40, tmp_path)
    cam = load_task(task).camera
    rows = np.loadtxt(truth, delimiter=",", skiprows=1)
    assert rows[:, 0].tolist() == list(range(1, 41))
    for frame, rho, theta in rows[[0, 19, 39]]:
        for p in CS.edge_ends(tower, CS.FOLDER, (1, 2), int(frame)):
            x, y = (p[0] - cam.u0) / cam.px, (p[1] - cam.v0) / cam.py
            assert abs(x * np.cos(theta) + y * np.sin(theta) - rho) * cam.px < 1e-6


def test_an_edge_of_a_face_seen_edge_on_has_another_edge_beside_it():
    """Frame 1 sees the left face almost edge-on: its two vertical edges (corners 0-1 and 4-5)
    lie about 5 px apart; by frame 25 the face has turned to the camera and they are 100 px apart."""
    tower = CS.load_tower()
    assert CS.nearest_other_edge_px(tower, CS.FOLDER, (0, 1), 1) < 6
    assert CS.nearest_other_edge_px(tower, CS.FOLDER, (0, 1), 25) > 100
    assert CS.nearest_other_edge_px(tower, CS.FOLDER, (1, 2), 1) > 100


def test_castle_edges_command_tracks_every_edge_in_view(primservo_exe, tmp_path):
    out = tmp_path / "edges"
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "castle-edges", "--out", str(out),
                          "--primservo", str(primservo_exe)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    table = (out / "castle_edges.md").read_text()
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[1:-1]]
            for line in table.splitlines()[2:]}
    # The edges whose two faces are not both hidden at some time, over the stretches in view.
    assert set(rows) == {"0–1", "0–3", "0–5", "1–2", "1–4", "2–3", "3–7", "4–5", "5–7"}
    # The front face's bottom and right edges (the footage tests): every frame, none over 1 px off.
    for edge in ("1–2", "2–3"):
        assert rows[edge][3] == "40/40" and rows[edge][6] == "0", table
    # 4-5 starts on the left face seen edge-on and is off until frame 16, is lost at frame 17 and
    # found again among the faint edges after a loss (AutoDetect.cpp, findFaint), then followed
    # to the end within 1 px; until the fifteenth round it was not found again (16/40 tracked).
    tracked = int(rows["4–5"][3].split("/")[0])
    off = re.fullmatch(r"(\d+) \((\d+)–(\d+)\)", rows["4–5"][6])
    assert tracked >= 35 and off and int(off.group(3)) <= 16, table
    assert res.stdout.startswith("| edge (corners)")


def test_castle_edges_command_refuses_a_folder_without_poses(tmp_path):
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "castle-edges", "--out", str(tmp_path / "o"),
                          "--folder", str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert res.returncode != 0
    assert "holds no CameraPose/" in res.stderr


def test_the_frames_put_corner_5_where_corner_4_is_below_it():
    """The .cao's corner 5 (x = -0.043) is off the frames: along edge 4-5, from corner 4 up to
    corner 5, the image's edge drifts away from the .cao's line (3-4 px at its upper end on
    frames 20-30) and lies on the corrected one (x = -0.040) within 0.75 px at every point
    (the gradient's peak, in 0.25 px steps, on a rendered ramp), as on the edges through the
    other corners."""
    fixed, raw = CS.load_tower(), CS.load_tower(fixed=False)
    assert raw.corners[5, 0] == pytest.approx(-0.043) and fixed.corners[5, 0] == pytest.approx(-0.040)
    for frame in (20, 25, 30):
        on_fixed = CS.model_offset_px(fixed, CS.FOLDER, (4, 5), frame)
        assert np.abs(on_fixed).max() <= 0.75 and abs(np.median(on_fixed)) <= 0.25, on_fixed
        on_raw = CS.model_offset_px(raw, CS.FOLDER, (4, 5), frame)
        assert on_raw[-1] >= 3 and np.abs(on_raw[0]) <= 0.5 and np.all(np.diff(on_raw) >= -0.5), on_raw
    for edge in ((1, 2), (2, 3), (0, 1)):
        assert np.abs(CS.model_offset_px(fixed, CS.FOLDER, edge, 25)).max() <= 0.5


def test_roof_edge_turning_through_the_horizontal_keeps_its_sites(primservo_exe, tmp_path):
    """Edge 0-5 (the left face's top against the roof) from frame 25: nearly horizontal, it turns
    through the angle where ViSP's mask table wraps. Its sites, turned to the prediction across
    that wrap with their mask sign as it was, all failed ViSP's contrast test at frame 28 ("not
    enough point") although the line was on the edge to 0.1 px; now frames 25-33 are tracked
    within 0.5 px and 0.3 deg (measured 0.39 px, 0.26 deg)."""
    tower = CS.load_tower()
    run = CS.track_edge(tower, CS.FOLDER, (0, 5), 25, 33, tmp_path, primservo_exe)
    assert run.tracked.all(), run.tracked
    assert run.rho_px.max() < 0.5 and run.theta_deg.max() < 0.3, (np.round(run.rho_px, 2), np.round(run.theta_deg, 2))
