"""plot --style paper (Fig. 2 / Fig. 3 layout, one column) and plot RUN RUN --labels (overlay)."""
import subprocess
import sys

import numpy as np
import pytest

from helpers import oracle_run
from primservo_harness import logs as L
from primservo_harness import plot as P


def test_paper_style_is_one_column_of_three_panels_in_8_pt(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    paths, fig, axes = P.plot_run(run, tmp_path / "p", style="paper", fmt="pdf")
    assert [p.name for p in paths] == ["paper-cylinder-paper.pdf"] and paths[0].stat().st_size > 5_000
    w, h = fig.get_size_inches()
    assert w == pytest.approx(3.5) and h == pytest.approx(3 * 2.1)
    assert [k for k in axes if k != "errors_right"] == ["errors", "translation", "rotation"]
    assert axes["errors"].yaxis.label.get_fontsize() == 8
    assert axes["errors"].get_ylabel().endswith("(cm)") and axes["errors_right"].get_ylabel() == "θ (deg)"
    assert axes["translation"].get_ylabel() == "T_c translation (cm/s)"
    assert axes["rotation"].get_ylabel() == "T_c rotation (deg/s)"
    # the translation panel carries V_x in cm/s: +5 cm/s in the first segment (paper Fig. 2)
    vx = next(ln for ln in axes["translation"].get_lines() if ln.get_label() == "V_x")
    assert np.median(vx.get_ydata()[300:370]) == pytest.approx(5.0, abs=0.05)


def test_png_only(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=30)
    paths, _, _ = P.plot_run(run, tmp_path / "p", fmt="png")
    assert [p.suffix for p in paths] == [".png"] and not list((tmp_path / "p").glob("*.pdf"))
    with pytest.raises(L.LogError, match="--format: expected one of png, pdf, both, got 'svg'"):
        P.plot_run(run, tmp_path / "p", fmt="svg")


def _two_gains(tmp_path):
    from primservo_harness import simlog
    from primservo_harness import taskfile as tf
    from helpers import SPECS
    runs = []
    for lam in (0.5, 1.0):
        task = tf.load_task(SPECS / "paper_sphere.yaml")
        task.control["lambda"] = lam
        runs.append(simlog.simulate(task, tmp_path / f"lambda{lam}", iterations=80))
    return runs


def test_compare_overlays_runs_with_their_labels(tmp_path):
    runs = _two_gains(tmp_path)
    paths, fig, axes = P.plot_runs(runs, ["λ = 0.5", "λ = 1"], tmp_path / "cmp")
    assert [p.name for p in paths] == ["compare.png", "compare.pdf"]
    norms = [ln for ln in axes["norm_log"].get_lines() if ln.get_label() in ("λ = 0.5", "λ = 1")]
    assert [ln.get_linestyle() for ln in norms] == ["-", "--"]
    # each curve is its own run's ‖s − s_d‖; the faster gain is lower at iteration 40
    for ln, run in zip(norms, runs):
        np.testing.assert_allclose(ln.get_ydata(), L.read_run(run).err_norm)
    assert norms[1].get_ydata()[40] < norms[0].get_ydata()[40]
    labels = [ln.get_label() for ln in axes["translation"].get_lines()]
    assert {"V_x, λ = 0.5", "V_x, λ = 1"} <= set(labels)
    assert {"xc (px), λ = 0.5", "xc (px), λ = 1"} <= {ln.get_label() for ln in axes["errors"].get_lines()}


def test_compare_refuses_mismatched_labels_and_features(tmp_path):
    runs = _two_gains(tmp_path)
    with pytest.raises(L.LogError, match="--labels: expected 2 labels"):
        P.plot_runs(runs, ["one"], tmp_path / "cmp")
    _, cyl = oracle_run("paper_cylinder", tmp_path / "cyl", iterations=20)
    with pytest.raises(L.LogError, match="only runs of the same features overlay"):
        P.plot_runs([runs[0], cyl], None, tmp_path / "cmp")


def test_compare_cli_paper_style(tmp_path):
    runs = _two_gains(tmp_path)
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "plot", *map(str, runs), "--labels", "slow",
                          "fast", "--style", "paper", "--format", "png", "--out", str(tmp_path / "o")],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == [str(tmp_path / "o" / "compare-paper.png")]
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "plot", *map(str, runs), "--labels", "x"],
                         capture_output=True, text=True)
    assert res.returncode == 2 and "--labels: expected 2 labels" in res.stderr
