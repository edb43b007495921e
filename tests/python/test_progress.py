"""Progress lines on stderr for generate, check, plot (and view); none with --quiet; stdout keeps
only the results. Also the --help texts of positional arguments and generate's rounded task."""
import io
import re
import subprocess
import sys

import yaml

from helpers import SPECS, oracle_run
from primservo_harness import progress as Pg
from primservo_harness.cli import build_parser

GEN_SPEC = """
name: gen-progress
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: sphere, center: [0, 0, 0], radius: 0.02}
pose: {desired: [0, 0, 0.5, 0, 0, 0], initial: [0.01, 0.0, 0.6, 0, 3, 0]}
trajectory:
  segments:
    - {type: approach, frames: 12, to: [0, 0, 0.5, 0, 0, 0]}
"""


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "primservo_harness.cli", *map(str, args)], capture_output=True, text=True)


def test_counter_prints_each_tenth_with_an_eta():
    out = io.StringIO()
    c = Pg.Counter("job", 20, "frames", stream=out)
    for _ in range(20):
        c.add()
    lines = out.getvalue().splitlines()
    assert len(lines) == 11                      # the first item (an early ETA), then each tenth
    assert lines[0].startswith("job: 1/20 frames (5 %), ETA ")
    assert lines[1].startswith("job: 2/20 frames (10 %), ETA ")
    assert re.fullmatch(r"job: 20/20 frames \(100 %\), \d+\.\d s", lines[-1])
    quiet = io.StringIO()
    c = Pg.Counter("job", 5, quiet=True, stream=quiet)
    c.update(5)
    assert quiet.getvalue() == ""


def test_generate_progress_and_quiet(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(GEN_SPEC)
    res = _cli("generate", spec, "--out", tmp_path / "a", "--workers", "1")
    assert res.returncode == 0, res.stderr
    assert "generate: rendered: 10/13 frames" in res.stderr and "generate: rendered: 13/13 frames (100 %)" in res.stderr
    assert f"generate [2/2] wrote {tmp_path / 'a' / 'task.yaml'}" in res.stderr
    assert "frames ->" in res.stdout and "rendered:" not in res.stdout
    res = _cli("generate", spec, "--out", tmp_path / "b", "--workers", "1", "--quiet")
    assert res.returncode == 0 and res.stderr == ""


def test_generated_task_has_rounded_numbers(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text(GEN_SPEC)
    assert _cli("generate", spec, "--out", tmp_path / "a", "--workers", "1", "--quiet").returncode == 0
    text = (tmp_path / "a" / "task.yaml").read_text()
    raw = yaml.safe_load(text)
    numbers = re.findall(r"-?\d+\.\d+", text)
    assert numbers and max(len(n.split(".")[1]) for n in numbers) <= 6
    assert not re.search(r"\d\.\d*0000000\d", text)
    assert raw["pose"]["initial"][:3] == [0.01, 0.0, 0.6]
    assert len(raw["scene"][0]["init"]) == 8


def test_plot_progress_and_quiet(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=30)
    res = _cli("plot", run, "--format", "png")
    assert res.returncode == 0, res.stderr
    lines = res.stderr.splitlines()
    assert lines[0].startswith(f"plot [1/3] read {run} (30 rows; camera from {run / 'task.yaml'})")
    assert lines[1].startswith("plot [2/3] drew the dashboard figure") and lines[2].startswith("plot [3/3] wrote ")
    assert res.stdout.split() == [str(run / "plots" / "paper-sphere.png")]
    res = _cli("plot", run, "--format", "png", "--quiet")
    assert res.returncode == 0 and res.stderr == ""


def test_check_progress_and_quiet(tmp_path, fake_primservo):
    raw = yaml.safe_load((SPECS / "paper_sphere.yaml").read_text())
    raw["control"]["iterations"] = 40
    task = tmp_path / "task.yaml"
    task.write_text(yaml.safe_dump(raw))
    res = _cli("check", task, "--primservo", fake_primservo, "--out", tmp_path / "run")
    assert "check: simulate: 40/40 rows (100 %)" in res.stderr, res.stderr
    assert "check: simulate" not in res.stdout
    res = _cli("check", task, "--primservo", fake_primservo, "--out", tmp_path / "run", "--quiet")
    assert "check: simulate" not in res.stderr


def test_every_positional_argument_has_a_help_text():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "cmd")
    for name, p in sub.choices.items():
        for action in p._actions:
            if not action.option_strings:
                assert action.help, f"{name} {action.dest}: no help text"
    assert "seconds" in sub.choices["sweep"].description
