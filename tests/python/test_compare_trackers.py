"""compare-trackers: the bare-ViSP baseline tool and the table, on a short harness-generated
sequence whose ground truth is exact."""
import subprocess

import numpy as np
import pytest
import yaml

from primservo_harness import compare as M
from primservo_harness.generate import generate

SPEC = """
name: slow-line
camera: {px: 480, py: 480, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: line, point: [0, 0, 0], direction: [0.15, 1, 0]}
pose: {desired: [0, 0, 1, 0, 0, 0], initial: [0, 0, 1, 0, 0, 0]}
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: handheld, legs: [[4, 4, 0], [4, 4, 180]]}
render:
  noise_sigma: 2.0
  seed: 3
  props:
    - {type: board, edge: {point: [0, 0, 0], direction: [0.15, 1, 0]}, across: [-1, 0, 0],
       size: [0.5, 0.5], grey: 200, edge_of: 0}
"""


@pytest.fixture(scope="module")
def slow_line(tmp_path_factory):
    d = tmp_path_factory.mktemp("slow")
    (d / "spec.yaml").write_text(SPEC)
    out = generate(d / "spec.yaml", d / "seq", workers=1)["out"]
    return M.Sequence("slow-line", out / "task.yaml", str(out / "image.%04d.png"), out / "ground_truth.csv", 9)


def test_bare_tool_tracks_a_slow_line_to_its_ground_truth(bare_exe, slow_line):
    row = M.bare_row(slow_line, bare_exe)
    assert row.tracked == 9 and row.frames == 9 and row.wrong == 0
    assert row.line_px[1] < 1.0 and row.line_deg[1] < 0.3     # ViSP's whole-pixel sites: not sub-pixel
    assert np.isnan(row.centre_px[1])


def test_bare_tool_rejects_bad_input(bare_exe, slow_line):
    for args in (["line", "--images", slow_line.images, "--init", "1,2,3"],
                 ["ellipse", "--images", slow_line.images, "--init", "1,2,3,4"],
                 ["line", "--images", "/nonexistent/image.%04d.png", "--init", "1,2,3,4"],
                 ["line", "--images", slow_line.images, "--init", "1,2,3,4", "--step", "0"]):
        res = subprocess.run([str(bare_exe), *args], capture_output=True, text=True)
        assert res.returncode == 2 and res.stderr.startswith("bare_me_track: error: --")
        assert len(res.stderr.strip().splitlines()) == 1


def test_primservo_row_on_the_same_sequence(primservo_exe, slow_line, tmp_path):
    row = M.primservo_row(slow_line, primservo_exe, tmp_path / "run")
    assert row.tracked == 9 and row.line_px[1] < 0.5 and row.line_deg[1] < 0.2


def test_every_third_frame_both_trackers_read_frames_0_3_6(primservo_exe, bare_exe, slow_line, tmp_path):
    """--step: both trackers read the same frames, measured against those frames' truth."""
    (seq,) = M.every([slow_line], 3)
    assert (seq.frames, seq.step, seq.name) == (3, 3, "slow-line (every 3rd frame)")
    init = yaml.safe_load(seq.task.read_text())["scene"][0]["init"]
    assert list(M._bare_run(bare_exe, "line", seq.images, init, 3)["frame"]) == [0, 3, 6]
    ours, theirs = M.primservo_row(seq, primservo_exe, tmp_path / "run"), M.bare_row(seq, bare_exe)
    assert (ours.tracked, ours.frames, theirs.frames) == (3, 3, 3)
    assert ours.line_px[1] < 0.5 and theirs.line_px[1] < 1.0  # each row against its own frame's truth
    import json
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["frames"]["step"] == 3


def test_rows_count_tracked_frames_frames_off_and_frames_on_another_object():
    seq = M.Sequence("s", None, "", None, 6)
    drho = np.array([0.1, 0.3, 20.0, np.nan, 0.2, 1.5])
    dth = np.array([0, 0, 0, 0, 6.0, 0])  # frame 4: 0.2 px but 6° off (another object, and so off)
    row = M._row_from_errors(seq, "t", [1, 1, 1, 0, 1, 1], 6, drho, dth, np.full(6, np.nan))
    assert (row.tracked, row.off, row.wrong) == (5, 3, 2)
    assert row.line_px == (pytest.approx(0.3), 20.0)
    table = M.format_markdown([row])
    assert table.splitlines()[2] == "| s | t | 5/6 | 0.30 / 20.00 | 0.00 / 6.00 | – | 3 | 2 |"
    assert all(line.count("|") == 9 for line in table.splitlines())
    # An ellipse's centre over 1 px counts as off too; an untracked frame does not.
    centre = M._row_from_errors(seq, "t", [1, 0, 1, 1, 1, 1], 6, np.full(6, np.nan), np.full(6, np.nan),
                                np.array([1.2, 3.0, 0.5, 0.1, 9.0, 0.2]))
    assert (centre.off, centre.wrong) == (2, 1)


def test_sequences_are_generated_again_when_their_spec_or_the_harness_changed(tmp_path, monkeypatch):
    """A table measured on frames an older harness rendered is a stale figure: the sequences are
    made again when the stamp (spec and harness code) differs, and reused when it does not."""
    specs = tmp_path / "specs"
    specs.mkdir()
    (specs / "handheld_line.yaml").write_text(SPEC)
    monkeypatch.setattr(M, "SPECS", specs)
    monkeypatch.setattr(M, "HANDHELD", ("line",))
    monkeypatch.setattr(M, "VISP_IMAGES", tmp_path / "absent")
    out = tmp_path / "out"
    first = M.sequences(out)
    assert [s.name for s in first] == ["handheld-line"] and first[0].frames == 9
    folder = out / "seq" / "line"
    (folder / "marker").write_text("kept")
    M.sequences(out)
    assert (folder / "marker").exists()                       # same spec, same harness: reused
    (folder / "generation.sha256").write_text("an older harness")
    M.sequences(out)
    assert not (folder / "marker").exists()                   # stamp differs: made again
    (folder / "marker").write_text("kept")
    (specs / "handheld_line.yaml").write_text(SPEC.replace("seed: 3", "seed: 4"))
    again = M.sequences(out)
    assert not (folder / "marker").exists() and again[0].frames == 9


def test_variants_keep_the_scene_and_change_the_path_and_seed_the_same_way_every_time():
    shipped = yaml.safe_load((M.SPECS / "handheld_cylinder.yaml").read_text())
    one, again, two = M.variant_spec("cylinder", 1), M.variant_spec("cylinder", 1), M.variant_spec("cylinder", 2)
    assert one == again and one != two
    assert one["scene"] == shipped["scene"] and one["render"]["props"] == shipped["render"]["props"]
    legs, shipped_legs = one["trajectory"]["segments"][0]["legs"], shipped["trajectory"]["segments"][0]["legs"]
    assert sorted((n, speed) for n, speed, _ in legs) == sorted((n, speed) for n, speed, _ in shipped_legs)
    assert legs != shipped_legs
    assert one["render"]["seed"] == 5001 and two["render"]["seed"] == 5002


def test_variant_rows_count_every_frame_of_runs_that_stopped_early(tmp_path, monkeypatch):
    specs = tmp_path / "specs"
    specs.mkdir()
    (specs / "handheld_line.yaml").write_text(SPEC)
    monkeypatch.setattr(M, "SPECS", specs)
    monkeypatch.setattr(M, "HANDHELD", ("line",))
    found = M.variant_sequences(tmp_path / "out", 2)
    assert [s.name for s in found["line"]] == ["line-variant-1", "line-variant-2"]
    later = M.variant_sequences(tmp_path / "out", 1, first=9)  # variants a change was not tuned on
    assert [s.name for s in later["line"]] == ["line-variant-9"]
    assert yaml.safe_load((tmp_path / "out" / "variants" / "line_9" / "spec.yaml").read_text())["render"]["seed"] == 5009
    assert all(s.frames == 9 and s.ground_truth.exists() for s in found["line"])
    short = M.Errors(np.array([True, True]), np.array([0.1, 0.2]), np.zeros(2), np.full(2, np.nan))
    padded = M._padded(short, 5)
    assert list(padded.tracked) == [True, True, False, False, False] and np.isnan(padded.rho_px[4])


@pytest.mark.parametrize("args, message", [(["--step", "0"], "--step must be 1 or more"),
                                           (["--variants", "-1"], "--variants must be 0 or more"),
                                           (["--variants-from", "0"], "--variants-from must be 1 or more"),
                                           (["--resize", "0"], "--resize must be positive"),
                                           (["--resize", "0.5", "--variants", "2"], "not with --variants"),
                                           (["--degrade", "noise"], "expected KIND:VALUE"),
                                           (["--degrade", "sepia:3"], "expected KIND:VALUE"),
                                           (["--degrade", "noise:loud"], "is not a number"),
                                           (["--degrade", "jpeg:0"], "must lie in [1, 100]"),
                                           (["--degrade", "noise:8", "--variants", "2"], "not with --variants"),
                                           (["--degrade", "noise:8", "--resize", "0.5"], "or --resize")])
def test_compare_trackers_refuses_bad_counts_before_running_anything(tmp_path, args, message):
    from primservo_harness.cli import main
    with pytest.raises(SystemExit) as stop:
        main(["compare-trackers", "--out", str(tmp_path / "out"), *args])
    assert message in str(stop.value)
    assert not (tmp_path / "out").exists()


def test_make_footage_script_refuses_a_missing_executable(tmp_path):
    """scripts/footage.sh (make footage) names what is missing and exits 2 before any run."""
    import os
    from conftest import REPO
    script = REPO / "scripts" / "footage.sh"
    res = subprocess.run(["bash", str(script), str(tmp_path / "no_primservo")], capture_output=True, text=True,
                         timeout=60, env={**os.environ, "OUT": str(tmp_path / "out")})
    assert res.returncode == 2, res.stderr
    assert "no_primservo is missing or not executable" in res.stderr
    assert not (tmp_path / "out").exists()
