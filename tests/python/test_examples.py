"""The scripts of python/examples run and say what they should."""
import subprocess
import sys

from conftest import REPO

EXAMPLES = REPO / "python" / "examples"


def run_example(name, cwd, *args):
    res = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True,
                         cwd=cwd)
    assert res.returncode == 0, res.stderr
    return res.stdout


def test_fig2_example_converges_and_draws_the_panels(tmp_path):
    out = run_example("fig2_cylinder.py", tmp_path, tmp_path / "fig2")
    assert "cylinder-fig2: converged=True" in out
    assert (tmp_path / "fig2" / "plots" / "cylinder-fig2.png").stat().st_size > 10_000
    assert (tmp_path / "fig2" / "log.csv").exists()


def test_linkage_example_names_the_papers_linkages(tmp_path):
    out = run_example("linkage_of_custom_tasks.py", tmp_path)
    assert "a cylinder: cylindrical (rank 4 of 4 features)" in out
    assert "a sphere: ball-and-socket (rank 3 of 3 features)" in out
    assert "a cylinder and a sphere on its axis: revolute" in out


def test_tracking_example_follows_its_sequence(tmp_path):
    out = run_example("track_a_sequence.py", tmp_path)
    assert "80 frames, tracking lost: False" in out
    errors = [float(line.rsplit(" ", 1)[1]) for line in out.splitlines() if "largest tracking error" in line]
    assert len(errors) == 4 and max(errors) < 1e-3  # under a pixel (1/800) and 0.06°
