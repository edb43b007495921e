"""A study's `runner: python` (primservo.simulate in process, no process per run) gives the
outcome of `runner: executable` (one `primservo simulate` process per run)."""
import yaml

from helpers import SPECS
from primservo_harness.study_runners import run_one

KEYS = ("exit_code", "converged", "convergence_iteration", "final_err_norm", "tracking_lost", "failure_class")


def test_the_python_runner_gives_the_executables_outcome(tmp_path, primservo_exe):
    task = yaml.safe_load((SPECS / "paper_sphere.yaml").read_text())
    task["control"]["iterations"] = 40
    task["render"] = {"noise_sigma": 2.0, "seed": 5}
    outcomes = {}
    for runner, exe in (("executable", str(primservo_exe)), ("python", None)):
        job = {"index": 1, "task": task, "run_dir": str(tmp_path / runner), "runner": runner, "mode": "rendered",
               "timeout": 120, "exe": exe}
        outcomes[runner] = run_one(job)
    a, b = outcomes["executable"], outcomes["python"]
    assert {k: a[k] for k in KEYS} == {k: b[k] for k in KEYS}
    assert a["exit_code"] == 0 and a["final_err_norm"] is not None
