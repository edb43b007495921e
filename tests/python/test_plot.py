"""plot: files written and non-empty, seven panels, units, phases shaded."""
import subprocess
import sys

from matplotlib.patches import Polygon, Rectangle

from helpers import edit_summary, oracle_run
from primservo_harness import plot as P


def _shaded(ax):
    return [p for p in ax.patches if isinstance(p, (Polygon, Rectangle))]


def test_plot_cylinder_run(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    paths, fig, axes = P.plot_run(run, tmp_path / "plots")
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    assert all(p.stat().st_size > 10_000 for p in paths)
    assert len(fig.axes) == 7
    assert axes["errors"].get_ylabel() == "s − s_d  (cm, deg)"
    assert len(axes["errors"].get_lines()) == 4 + 1          # four components + zero line
    assert "cm/s" in axes["translation"].get_ylabel() and "deg/s" in axes["rotation"].get_ylabel()
    assert axes["norm_log"].get_yscale() == "log"
    assert len(_shaded(axes["translation"])) == 2            # two secondary segments
    assert len(axes["image"].get_lines()) == 4               # 2 lines x (tracked, gt)
    assert axes["image"].get_xlabel() == "u (px)"


def test_plot_sphere_run_in_pixels(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run")
    paths, fig, axes = P.plot_run(run)
    assert paths[0].parent == run / "plots" and paths[0].exists()
    assert "px" in axes["errors"].get_ylabel()
    assert len(_shaded(axes["norm"])) == 0
    assert len(fig.axes) == 7


def test_phases_from_velocity_when_no_task_copy(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    edit_summary(run, task=None)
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
    from primservo_harness import logs as L
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    edit_summary(run, secondary=[])
    assert L.segments(L.read_run(run)) == []
    edit_summary(run, secondary=[{"axis": "vx", "velocity": 0.05, "from": 200, "to": 380}])
    assert L.segments(L.read_run(run)) == [("vx", 0.05, 200, 380)]
