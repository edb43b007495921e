"""plot (dashboard): files written, one y axis per unit, shading explained, lines drawn as lines,
3D path with equal axes and no 3D panel in run mode, x axis ending with the data."""
import subprocess
import sys

import numpy as np
from matplotlib.patches import Polygon, Rectangle

from helpers import edit_log, edit_summary, oracle_run
from primservo_harness import logs as L
from primservo_harness import plot as P
from primservo_harness.logs import CAM


def _shaded(ax):
    return [p for p in ax.patches if isinstance(p, (Polygon, Rectangle))]


def test_plot_cylinder_run(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    paths, fig, axes = P.plot_run(run, tmp_path / "plots")
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert all(p.stat().st_size > 10_000 for p in paths)
    # one axis per unit: ρ × Z_d in cm on the left, θ in degrees on the right
    assert axes["errors"].get_ylabel() == "ρ × Z_d, Z_d = 1.00 m (cm)"
    assert axes["errors_right"].get_ylabel() == "θ (deg)"
    assert [ln.get_label() for ln in axes["errors"].get_lines() if not ln.get_label().startswith("_")] == \
        ["rho1 (cm)", "rho2 (cm)"]
    log = L.read_run(run)
    th1 = next(ln for ln in axes["errors_right"].get_lines() if ln.get_label() == "theta1 (deg)")
    e = log.s[:, 1] - log.sd[:, 1]
    e = (e + np.pi) % (2 * np.pi) - np.pi
    np.testing.assert_allclose(th1.get_ydata(), np.degrees(e), atol=1e-9)
    assert "cm/s" in axes["translation"].get_ylabel() and "deg/s" in axes["rotation"].get_ylabel()
    assert axes["norm_log"].get_yscale() == "log"
    # the two shaded segments say which is which, in the translation panel's legend
    assert [p.get_label() for p in _shaded(axes["translation"])] == [
        "secondary: v_x +5.0 cm/s, it. 200–380", "secondary: v_x -5.0 cm/s, it. 420–630"]
    legend = [t.get_text() for t in axes["translation"].get_legend().get_texts()]
    assert "secondary: v_x +5.0 cm/s, it. 200–380" in legend
    assert axes["image"].get_xlabel() == "u (px)"
    assert axes["translation"].get_xlim() == (0.0, 629.0)


def test_lines_are_drawn_as_lines_at_a_few_iterations(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    _, fig, axes = P.plot_run(run, tmp_path / "plots", fmt="png")
    log = L.read_run(run)
    from primservo_harness.plot_image import snapshot_rows
    rows = snapshot_rows(log.err_norm)
    settled = int(np.nonzero(log.err_norm < 0.02 * log.err_norm[0])[0][0])
    assert rows[0] == 0 and rows[-1] == 629 and rows[-2] == settled and len(rows) == 5
    label = "line 1 at it. " + ", ".join(str(r) for r in rows)
    drawn = [ln for ln in axes["image"].get_lines() if ln.get_label() == label]
    assert len(drawn) == 1
    # the first drawn segment of limb 1 lies on x cos θ1 + y sin θ1 = ρ1 at iteration 0, ends on the border
    u, v = drawn[0].get_data()
    x, y = (np.asarray(u) - 320) / 800, (np.asarray(v) - 240) / 800
    rho, th = log.s[0, 0], log.s[0, 1]
    np.testing.assert_allclose(x * np.cos(th) + y * np.sin(th), rho, atol=1e-12)
    assert any(np.isclose(c, b) for c in (*u, *v) for b in (0, 640, 480))
    assert sum(ln.get_label() in ("line 1 desired", "line 2 desired") for ln in axes["image"].get_lines()) == 2


def test_trajectory_has_equal_axes_the_cylinder_and_start_end_in_the_legend(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    _, fig, axes = P.plot_run(run, tmp_path / "plots", fmt="png")
    ax = axes["trajectory"]
    spans = [np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())]
    np.testing.assert_allclose(spans, spans[0])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"camera path", "start (it. 0)", "end (it. 629)", "desired", "cylinder"} <= set(labels)
    assert len(ax.collections) >= 3  # surface + start + end (+ desired)


def test_run_mode_has_no_3d_panel(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=40)

    def drop_cam(row):
        return {k: v for k, v in row.items() if k not in CAM}
    edit_log(run, drop_cam)
    edit_summary(run, mode="run")
    _, fig, axes = P.plot_run(run, tmp_path / "plots", fmt="png")
    assert "trajectory" not in axes
    assert not any(a.name == "3d" for a in fig.axes)


def test_sphere_run_in_pixels_with_centre_labelled(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run")
    paths, fig, axes = P.plot_run(run)
    assert paths[0].parent == run / "plots" and paths[0].exists()
    assert axes["errors"].get_ylabel() == "image position (px)"
    assert axes["errors_right"].get_ylabel() == "moment × p_x² (px²)"
    assert len(_shaded(axes["norm"])) == 0
    labels = {ln.get_label() for ln in axes["image"].get_lines()}
    assert {"sphere centre tracked", "sphere centre ground truth"} <= labels
    assert not any("point" in lab for lab in labels)


def test_ellipse_centre_is_not_called_a_point():
    from primservo_harness.plot_image import feature_groups
    assert feature_groups(["x", "y", "n20", "n11", "n02"]) == [("ellipse", "ellipse centre", 0)]
    assert feature_groups(["0:x", "0:y", "1:rho", "1:theta"]) == [("point", "0:point", 0), ("line", "1:line", 2)]


def test_shading_is_clipped_to_the_data(tmp_path):
    """A run that stopped at iteration 249 of a 630-iteration task: the x axis ends at 249."""
    task, run = oracle_run("paper_cylinder", tmp_path / "run", iterations=250)
    _, fig, axes = P.plot_run(run, tmp_path / "plots", fmt="png")
    for k in ("errors", "norm", "translation", "rotation"):
        assert axes[k].get_xlim() == (0.0, 249.0)
    (only,) = _shaded(axes["translation"])
    right = only.get_x() + only.get_width() if isinstance(only, Rectangle) else np.max(np.asarray(only.get_xy())[:, 0])
    assert right == 249


def test_phases_from_velocity_when_no_task_copy(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    edit_summary(run, task=None)
    (run / "task.yaml").unlink()
    _, fig, axes = P.plot_run(run, task=str(task.path))
    assert len(_shaded(axes["norm"])) == 2


def test_plot_cli(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=40)
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "plot", str(run), "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, env={"MPLBACKEND": "Agg", "PATH": ""})
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "o" / "paper-sphere.pdf").stat().st_size > 0
    res = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "plot", str(tmp_path / "none")],
                         capture_output=True, text=True)
    assert res.returncode == 2 and "not a directory" in res.stderr


def test_segments_come_from_primservo_summary_even_when_empty(tmp_path):
    """primservo's summary.json lists the secondary segments; an empty list means none,
    so a run whose velocity happens to be steady is not shaded as a secondary task."""
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    edit_summary(run, secondary=[])
    assert L.segments(L.read_run(run)) == []
    edit_summary(run, secondary=[{"axis": "vx", "velocity": 0.05, "from": 200, "to": 380}])
    assert L.segments(L.read_run(run)) == [("vx", 0.05, 200, 380)]


def test_twin_axes_share_their_zero_unless_it_flattens_a_curve():
    import matplotlib.pyplot as plt
    from primservo_harness.plot_time import align_zero
    fig, ax = plt.subplots()
    twin = ax.twinx()
    ax.set_ylim(-1, 9)          # zero at 10 % of the height
    twin.set_ylim(-3, 7)        # zero at 30 %
    assert align_zero(ax, twin)
    lo, hi = ax.get_ylim()
    assert abs(-lo / (hi - lo) - 0.3) < 1e-12
    assert twin.get_ylim() == (-3, 7)
    ax.set_ylim(0, 10)          # would need the range × 10: left alone, the twin gets its own zero line
    twin.set_ylim(-9, 1)
    assert not align_zero(ax, twin) and ax.get_ylim() == (0, 10)
    assert any(ln.get_ydata()[0] == 0 and ln.get_linestyle() == ":" for ln in twin.get_lines())
    plt.close(fig)


def test_more_than_two_units_are_plotted_normalised_and_say_so():
    import matplotlib.pyplot as plt
    from primservo_harness.plot_time import plot_feature_errors
    names = ["0:xc", "0:yc", "0:mu", "1:rho1", "1:theta1", "1:rho2", "1:theta2"]
    n = len(names)
    s = np.tile(np.linspace(0.1, 0.7, n), (3, 1))
    cols = {"iter": np.arange(3.0), **{f"s_{i}": s[:, i] for i in range(n)}, **{f"sd_{i}": np.zeros(3) for i in range(n)}}
    log = L.Log(cols, {"feature_names": names})
    fig, ax = plt.subplots()
    lines, twin = plot_feature_errors(ax, log, px=600, depth=2.0)
    assert twin is None and ax.get_ylabel().startswith("s − s_d, normalised")
    xc = next(ln for ln in lines if ln.get_label() == "0:xc")
    np.testing.assert_allclose(xc.get_ydata(), s[:, 0])   # unscaled
    plt.close(fig)
