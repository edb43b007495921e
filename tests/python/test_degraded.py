"""compare-trackers --degrade: the real sequences as other cameras record them (degraded.py).
Each degradation does what it says to the grey levels and nothing to the geometry (an edge
stays where it was, so the references hold), the noise and flicker are the same when made
again, and a folder is written once."""
import cv2
import numpy as np
import pytest

from primservo_harness import degraded as D
from primservo_harness.runner import HarnessError


def step_image(width=80, height=60, at=40, low=60, high=180):
    image = np.full((height, width), low, np.uint8)
    image[:, at:] = high
    return image


def crossing(row, level):
    """Where a rising row first crosses `level`, linear between pixels."""
    k = int(np.flatnonzero(row >= level)[0])
    return k - 1 + (level - row[k - 1]) / (row[k] - row[k - 1])


def test_parse_reads_kind_and_value():
    assert D.parse_degradation("noise:8") == D.Degradation("noise", 8.0)
    d = D.parse_degradation("contrast:0.4")
    assert (d.label, d.suffix) == ("contrast 0.4", "contrast0.4")
    with pytest.raises(HarnessError, match="whole number"):
        D.parse_degradation("jpeg:30.5")
    with pytest.raises(HarnessError, match="whole number"):
        D.parse_degradation("hblur:7.5")
    with pytest.raises(HarnessError, match=r"\[0, 0.99\]"):
        D.parse_degradation("flicker:1.5")


def test_noise_has_the_sigma_asked_and_is_the_same_when_made_again():
    flat = np.full((200, 200), 128, np.uint8)
    d = D.Degradation("noise", 8)
    a, b, other = D.degrade_image(flat, d, 3), D.degrade_image(flat, d, 3), D.degrade_image(flat, d, 4)
    assert np.array_equal(a, b) and not np.array_equal(a, other)
    assert np.std(a.astype(float)) == pytest.approx(8, rel=0.05)
    assert np.mean(a.astype(float)) == pytest.approx(128, abs=0.2)


def test_contrast_and_gamma_map_grey_levels_as_written():
    image = step_image()
    dull = D.degrade_image(image, D.Degradation("contrast", 0.4), 0).astype(float)
    assert dull[0, 0] == round(127.5 + 0.4 * (60 - 127.5)) and dull[0, -1] == round(127.5 + 0.4 * (180 - 127.5))
    lifted = D.degrade_image(image, D.Degradation("gamma", 0.45), 0).astype(float)
    assert lifted[0, 0] == round(255 * (60 / 255) ** 0.45)


@pytest.mark.parametrize("degradation", [D.Degradation("blur", 2.0), D.Degradation("contrast", 0.4),
                                         D.Degradation("jpeg", 30), D.Degradation("gamma", 2.2)])
def test_an_edge_stays_where_it_was(degradation):
    """The step between columns 39 and 40 (u = 39.5): its mid-level crossing moves by under a
    quarter pixel (gamma bends the levels, not where the step is: its own mid-level is used)."""
    out = D.degrade_image(step_image(), degradation, 0).astype(float)
    row = out[30]
    level = 0.5 * (row[5] + row[-5])
    assert crossing(row, level) == pytest.approx(39.5, abs=0.25)
    if degradation.kind == "blur":  # defocus spreads the step over pixels
        assert 60 < row[38] < 120 and 120 < row[41] < 180


def test_flicker_scales_a_whole_frame_within_its_spread():
    flat = np.full((20, 20), 100, np.uint8)
    d = D.Degradation("flicker", 0.3)
    gains = [D.degrade_image(flat, d, f)[0, 0] / 100 for f in range(40)]
    assert all(0.69 <= g <= 1.31 for g in gains) and np.std(gains) > 0.1
    frame = D.degrade_image(flat, d, 7)
    assert np.all(frame == frame[0, 0])


def test_a_sequence_is_degraded_once(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    for f in (0, 1):
        cv2.imwrite(str(src / f"image{f:04d}.pgm"), step_image())
    out = tmp_path / "noisy"
    pattern = D.degrade_sequence(src / "image%04d.pgm", D.Degradation("noise", 5), out)
    assert sorted(p.name for p in out.glob("image*.pgm")) == ["image0000.pgm", "image0001.pgm"]
    first = cv2.imread(pattern % 0, cv2.IMREAD_GRAYSCALE)
    assert first.shape == (60, 80) and not np.array_equal(first, step_image())
    stamp = (out / "image0000.pgm").stat().st_mtime_ns
    D.degrade_sequence(src / "image%04d.pgm", D.Degradation("noise", 5), out)
    assert (out / "image0000.pgm").stat().st_mtime_ns == stamp
    D.degrade_sequence(src / "image%04d.pgm", D.Degradation("contrast", 0.5), out)
    assert cv2.imread(pattern % 0, cv2.IMREAD_GRAYSCALE)[0, 0] == round(127.5 + 0.5 * (60 - 127.5))
    with pytest.raises(HarnessError, match="no frames"):
        D.degrade_sequence(tmp_path / "none%04d.pgm", D.Degradation("noise", 5), out)


def test_the_cameras_table_gives_frames_tracked_the_worst_error_and_wrong_rows():
    from primservo_harness import compare as C
    noise, dull = D.Degradation("noise", 8), D.Degradation("contrast", 0.4)
    line = C.Row("real-line (noise 8)", "primservo (defaults)", 30, 33, (0.1, 0.52), (0.1, 0.3), (np.nan, np.nan), 2, 2)
    dot = C.Row("real-dot (noise 8)", "primservo (defaults)", 501, 501, (np.nan, np.nan), (np.nan, np.nan), (0.1, 0.7))
    lost = C.Row("real-line (contrast 0.4)", "primservo (defaults)", 0, 33)
    dot_dull = C.Row("real-dot (contrast 0.4)", "primservo (defaults)", 500, 501, (np.nan, np.nan), (np.nan, np.nan),
                     (0.1, 1.25))
    table = C.format_cameras_markdown({noise: [line, dot], dull: [lost, dot_dull]}).splitlines()
    assert table[0] == "| sequence | tracker | noise 8 | contrast 0.4 |"
    assert table[2] == "| real-line | primservo (defaults) | 30/33, ≤ 0.52 px, 2 on another object | 0/33 |"
    assert table[3] == "| real-dot | primservo (defaults) | 501/501, ≤ 0.70 px | 500/501, ≤ 1.25 px |"


@pytest.mark.parametrize("kind", ["hblur", "vblur"])
def test_motion_blur_spreads_an_edge_across_its_direction_only(kind):
    """A box of 7 px along the rows spreads a vertical step over 7 columns and leaves a
    horizontal one sharp; down the columns, the other way round. The step stays where it was."""
    vertical = step_image()             # the step between columns 39 and 40
    horizontal = step_image().T.copy()  # the step between rows 39 and 40
    d = D.Degradation(kind, 7)
    across, along = (vertical, horizontal) if kind == "hblur" else (horizontal, vertical)
    spread = D.degrade_image(across, d, 0).astype(float)
    kept = D.degrade_image(along, d, 0).astype(float)
    profile = spread[30] if kind == "hblur" else spread[:, 30]
    assert crossing(profile, 120) == pytest.approx(39.5, abs=0.25)
    assert profile[37] == pytest.approx(60 + 120 * 1 / 7, abs=1) and profile[42] == pytest.approx(60 + 120 * 6 / 7, abs=1)
    assert np.array_equal(kept, along)
