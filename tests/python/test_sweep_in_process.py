"""sweep in process (the primservo module, no process per run) gives the executable's results."""
import csv
import json

import yaml

from helpers import SPECS
from primservo_harness import runner
from primservo_harness import sweep as W

KEYS = ("status", "exit_code", "converged", "convergence_iteration", "final_err_norm", "tracking_lost", "lost_at")


def test_in_process_sweep_equals_the_executables(tmp_path, primservo_exe):
    spec = tmp_path / "sweep.yaml"
    spec.write_text(yaml.safe_dump({
        "task": str(SPECS / "paper_sphere.yaml"), "mode": "grid", "iterations": 40,
        "parameters": {"noise_sigma": [0, 2], "gain": [0.5, 1.0], "focal_error": [0.03]}}))
    _, by_process = W.sweep(spec, primservo_exe, tmp_path / "exe", jobs=2, progress=False)
    _, in_process = W.sweep(spec, runner.IN_PROCESS, tmp_path / "py", jobs=2, progress=False)
    assert len(in_process) == 4
    for a, b in zip(by_process, in_process):
        assert a["run"] == b["run"]
        assert {k: a[k] for k in KEYS} == {k: b[k] for k in KEYS}
    run_dir = next((tmp_path / "py" / "runs").iterdir()) / "run"
    assert json.loads((run_dir / "summary.json").read_text())["iterations"] == 40
    assert len(list(csv.reader(open(run_dir / "log.csv")))) == 41


def test_in_process_bad_task_is_exit_2_with_the_message(tmp_path):
    task = tmp_path / "bad.yaml"
    task.write_text("name: bad\nscene: []\n")
    proc = runner.run_primservo(runner.IN_PROCESS, "simulate", task, tmp_path / "out")
    assert proc.returncode == 2 and proc.stderr.startswith(f"primservo: error: {task}: ")
