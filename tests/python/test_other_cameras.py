"""The real sequences as other cameras record them (compare-trackers --degrade, README "Other
cameras"): with the default settings every primitive but mbt/cube's faint sheet edge (a step of
ten grey levels, which defocus takes below what can be found) is tracked on every frame, within
the bounds the README's table gives, and none on another object, but for the defocused sheet's
one frame: its points, tried again at frame 3, start 15.8 px beside it, within a start's reach
(a start cannot tell the faint edge clicked from a visible one 13 px away). Two of the table's
six degradations: sensor noise of sigma 8 and defocus of sigma 2 px."""
import pytest

from primservo_harness import compare as C
from primservo_harness.degraded import parse_degradation

# The worst tracked frame's error (px: line Δρ or ellipse centre) each may reach: the README's
# table at cb3f8bb, with a margin. Defocus puts ellipse-1, half out of view, 5.8 px off.
WORST_PX = {"noise:8": {"real-ellipse": 1.5, "real-castel-platform": 1.6, "real-sheet-edge": 1.5, "default": 1.0},
            "blur:2": {"real-ellipse": 7.0, "real-cylinder": 2.5, "default": 1.0}}
# Frames the sheet's edge keeps (all of them under noise; defocused, its points start nothing
# but the one frame beside it), and the rows on another object it may have.
SHEET_TRACKED_AT_LEAST = {"noise:8": 171, "blur:2": 0}
SHEET_WRONG_AT_MOST = {"noise:8": 0, "blur:2": 1}


@pytest.mark.issue8_tracker
@pytest.mark.parametrize("spec", sorted(WORST_PX))
def test_real_sequences_from_another_camera(primservo_exe, tmp_path, spec):
    if not C.VISP_IMAGES.is_dir():
        pytest.skip(f"{C.VISP_IMAGES} is missing: install Debian's visp-images-data (scripts/setup.sh does)")
    degradation = parse_degradation(spec)
    rows = [C.primservo_row(seq, primservo_exe, tmp_path / "runs" / seq.name)
            for seq in C.degraded_real(tmp_path, degradation)]
    assert len(rows) == len(C.REAL), [r.sequence for r in rows]
    table = C.format_markdown(rows)
    for row in rows:
        name = row.sequence.rsplit(" (", 1)[0]
        assert row.wrong <= (SHEET_WRONG_AT_MOST[spec] if name == "real-sheet-edge" else 0), table
        if name == "real-sheet-edge":
            assert row.tracked >= SHEET_TRACKED_AT_LEAST[spec], table
            if spec == "blur:2":
                continue  # its one frame beside the edge: within a start's reach (README)
        else:
            assert row.tracked == row.frames, table
        worst = max(v for v in (row.line_px[1], row.centre_px[1]) if v == v) if row.tracked else 0
        assert worst <= WORST_PX[spec].get(name, WORST_PX[spec]["default"]), table


@pytest.mark.issue8_tracker
def test_real_dot_under_motion_blur_is_not_found_again_on_another_dot(primservo_exe, tmp_path):
    """mire-2's dot under a 9 px motion blur down the image (`--degrade vblur:9`): lost and found
    again many times, and after 7 lost frames taken on another dot 66 px away, the only one the
    blurred frame let the detector find, whose rows were then on another object (115 of 501). A
    lost ellipse with no look has its gate grow with the speed it had (RecordedFrames.cpp,
    lostEllipseSpeedPx): the nearly still dot's gate grows a few pixels a lost frame, not 25."""
    if not C.VISP_IMAGES.is_dir():
        pytest.skip(f"{C.VISP_IMAGES} is missing: install Debian's visp-images-data (scripts/setup.sh does)")
    seq = next(s for s in C.degraded_real(tmp_path, parse_degradation("vblur:9")) if s.name.startswith("real-dot "))
    row = C.primservo_row(seq, primservo_exe, tmp_path / "run")
    assert row.wrong == 0 and row.tracked >= 300, C.format_markdown([row])
