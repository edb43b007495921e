"""compare-trackers --resize: real sequences at another image size (resized.py). The scaled
camera keeps every point's normalised coordinates (so the reference holds), the frames are
resized once, and what cannot be scaled is refused."""
import cv2
import numpy as np
import pytest
import yaml

from primservo_harness import resized as R
from primservo_harness.runner import HarnessError

TASK = {"name": "t", "camera": {"px": 600, "py": 610, "u0": 182.5, "v0": 128, "width": 365, "height": 256},
        "scene": [{"type": "line", "init": [[155, 52], [296, 227]]}]}


@pytest.mark.parametrize("scale", [0.5, 2.0, 1.5])
def test_a_scaled_camera_sees_every_point_where_the_original_did(scale):
    raw = R.scaled_task(TASK, scale)
    cam, new = TASK["camera"], raw["camera"]
    assert (new["width"], new["height"]) == (round(365 * scale), round(256 * scale))
    # A pixel's normalised coordinates, before and after: the same (the pixel centre convention).
    for u, v in [(0, 0), (155, 52), (364, 255), (17.3, 201.9)]:
        x, y = (u - cam["u0"]) / cam["px"], (v - cam["v0"]) / cam["py"]
        u2, v2 = R.scaled_pixel(u, scale), R.scaled_pixel(v, scale)
        assert (u2 - new["u0"]) / new["px"] == pytest.approx(x, abs=1e-12)
        assert (v2 - new["v0"]) / new["py"] == pytest.approx(y, abs=1e-12)
    assert raw["scene"][0]["init"][0] == [pytest.approx(R.scaled_pixel(155, scale)), pytest.approx(R.scaled_pixel(52, scale))]
    assert TASK["camera"]["px"] == 600  # the task given is left as it was


def test_what_cannot_be_scaled_is_refused():
    with pytest.raises(HarnessError, match="inline camera"):
        R.scaled_task({**TASK, "camera": {"xml": "cam.xml", "name": "Camera"}}, 0.5)
    with pytest.raises(HarnessError, match="init points"):
        R.scaled_task({**TASK, "scene": [{"type": "line", "init": {"auto": True}}]}, 0.5)
    with pytest.raises(HarnessError, match="positive"):
        R.resize_sequence("task.yaml", "image.%04d.pgm", 0, "out")


def test_a_sequence_is_resized_once_and_its_edge_stays_where_the_scale_puts_it(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    for f in (1, 2, 3):
        image = np.full((40, 60), 30, np.uint8)
        image[:, 20 + f:] = 220  # a vertical step between pixel columns 19 + f and 20 + f
        cv2.imwrite(str(src / f"image.{f:04d}.pgm"), image)
    task = tmp_path / "task.yaml"
    task.write_text(yaml.safe_dump({**TASK, "camera": {**TASK["camera"], "width": 60, "height": 40}}))
    out = tmp_path / "half"
    task2, pattern = R.resize_sequence(task, src / "image.%04d.pgm", 0.5, out)
    assert sorted(p.name for p in out.glob("image.*.pgm")) == ["image.0001.pgm", "image.0002.pgm", "image.0003.pgm"]
    half = cv2.imread(pattern % 2, cv2.IMREAD_GRAYSCALE)
    assert half.shape == (20, 30)
    # Frame 2's step lies at u = 21.5 (between the centres of columns 21 and 22); at half size
    # the row's mid-grey crossing is where scaled_pixel puts it, to a quarter pixel.
    row = half[10].astype(float)
    k = int(np.flatnonzero(row > 125)[0])
    crossing = k - 1 + (125 - row[k - 1]) / (row[k] - row[k - 1])
    assert crossing == pytest.approx(R.scaled_pixel(21.5, 0.5), abs=0.25)
    assert yaml.safe_load(task2.read_text())["camera"]["width"] == 30
    # Asked again, nothing is rewritten; asked at another scale, it is.
    stamp = (out / "image.0001.pgm").stat().st_mtime_ns
    R.resize_sequence(task, src / "image.%04d.pgm", 0.5, out)
    assert (out / "image.0001.pgm").stat().st_mtime_ns == stamp
    R.resize_sequence(task, src / "image.%04d.pgm", 0.25, out)
    assert cv2.imread(str(out / "image.0001.pgm"), cv2.IMREAD_GRAYSCALE).shape == (10, 15)
