"""The study's runners: the executable, and the in-process API (``import primservo``) as
ARCHITECTURE.md defines it — here a stand-in module, so the plumbing is tested without it."""
import json
import sys
import types
from pathlib import Path

import yaml

from primservo_harness.study_runners import run_one

from helpers import SPECS


def fake_primservo_module(calls):
    mod = types.ModuleType("primservo")

    class ConfigError(ValueError):
        pass

    class Task:
        @classmethod
        def load(cls, path):
            raw = yaml.safe_load(open(path))
            if "scene" not in raw:
                raise ConfigError(f"{path}: scene: missing")
            t = cls()
            t.raw = raw
            return t

    class Result:
        def __init__(self, summary):
            self.summary, self.exit_status, self.log = summary, 3 if summary["tracking_lost"] else 0, {}

    def simulate(task, iterations=None, out=None, geometric=False):
        calls.append({"out": out, "geometric": geometric, "seed": task.raw["render"]["seed"]})
        lost = task.raw["render"].get("noise_sigma", 0) > 50
        summary = {"converged": not lost, "convergence_iteration": None if lost else 12, "final_err_norm": 1e-4,
                   "tracking_lost": lost, "lost_at": 3 if lost else None, "reason": "lost" if lost else "",
                   "pose_error": {"translation_mm": 0.4, "rotation_deg": 0.01}}
        from pathlib import Path
        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / "summary.json").write_text(json.dumps(summary))
        (Path(out) / "log.csv").write_text("iter,t,tracked,err_norm,s_0,gt_0\n0,0,1,0.1,0.1,0.2\n")
        return Result(summary)

    mod.ConfigError, mod.Task, mod.Result, mod.simulate = ConfigError, Task, Result, simulate
    return mod


def job(tmp_path, task, **kw):
    d = {"index": 7, "task": task, "run_dir": str(tmp_path / "runs" / "00007"), "runner": "python",
         "mode": "rendered", "timeout": 60, "exe": None}
    d.update(kw)
    return d


def test_python_runner_uses_the_in_process_api(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setitem(sys.modules, "primservo", fake_primservo_module(calls))
    task = yaml.safe_load((SPECS / "paper_sphere.yaml").read_text())
    task["render"] = {"seed": 99, "noise_sigma": 1}
    res = run_one(job(tmp_path, task, mode="geometric"))
    assert calls == [{"out": str(tmp_path / "runs" / "00007" / "run"), "geometric": True, "seed": 99}]
    assert res["converged"] and res["convergence_iteration"] == 12 and res["failure_class"] == ""
    assert res["pose_error_mm"] == 0.4 and res["exit_code"] == 0 and res["run"] == 7
    assert res["cpu_s"] >= 0 and res["render_s"] == 0.0          # the stand-in's summary has no timing_us
    del task["render"]["noise_sigma"]
    res = run_one({k: v for k, v in job(tmp_path, task).items() if k != "runner"})   # in process by default
    assert len(calls) == 2 and res["converged"]
    task["render"]["noise_sigma"] = 1
    task["render"]["noise_sigma"] = 60                                    # lost at 3, tracker far from the truth
    res = run_one(job(tmp_path, task))
    assert res["tracking_lost"] and res["exit_code"] == 3 and res["failure_class"] == "tracker lost"
    res = run_one(job(tmp_path, {"name": "bad", "render": {"seed": 1}}))  # a bad task: exit 2, initialisation
    assert res["exit_code"] == 2 and res["failure_class"] == "initialisation" and "scene" in res["reason"]


def test_executable_runner_records_a_crash(tmp_path):
    bad = tmp_path / "primservo"
    bad.write_text("#!/bin/sh\necho 'boom: segfault' >&2\nexit 139\n")
    bad.chmod(0o755)
    task = yaml.safe_load((SPECS / "paper_sphere.yaml").read_text())
    res = run_one(job(tmp_path, task, runner="executable", exe=str(bad)))
    assert res["exit_code"] == 139 and res["failure_class"] == "error" and "boom" in res["reason"]
    assert not res["converged"]


def test_a_finished_run_writes_its_result_and_an_interrupted_one_does_not(tmp_path, monkeypatch):
    """The worker keeps what it finished: a Ctrl-C that reaches the client before the news of a
    finished run does not lose it (the study's tables and a resume read result.json)."""
    calls = []
    monkeypatch.setitem(sys.modules, "primservo", fake_primservo_module(calls))
    task = yaml.safe_load((SPECS / "paper_sphere.yaml").read_text())
    task["render"] = {"seed": 5, "noise_sigma": 1}
    res = run_one(job(tmp_path, task, values={"start.lateral": 0.03}, redraws=2))
    kept = json.loads((tmp_path / "runs" / "00007" / "result.json").read_text())
    assert kept == {**res, "values": {"start.lateral": 0.03}, "redraws": 2}
    assert not list((tmp_path / "runs" / "00007").glob("*.part"))    # written whole, then renamed

    interrupted = fake_primservo_module(calls)
    plain = interrupted.simulate

    def cut_short(task, iterations=None, out=None, geometric=False):
        result = plain(task, iterations, out, geometric)
        summary = dict(result.summary, interrupted=True)
        (Path(out) / "summary.json").write_text(json.dumps(summary))
        return result

    interrupted.simulate = cut_short
    monkeypatch.setitem(sys.modules, "primservo", interrupted)
    other = tmp_path / "other"
    res = run_one(job(other, task))
    assert res["interrupted"] and not (other / "runs" / "00007" / "result.json").exists()
