"""check: the expectation logic on fabricated runs (passing, deliberately failing), and the
real application on the paper's tasks when PRIMSERVO is given."""
import subprocess
import sys

import numpy as np
import pytest

from helpers import SPECS, edit_log, edit_summary, oracle_run
from primservo_harness import check as C
from primservo_harness import logs as L
from primservo_harness import taskfile as tf


def by_name(results):
    return {r.name: r for r in results}


def test_paper_cylinder_passes_on_oracle_run(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    res = C.evaluate(L.read_run(run), task, "paper-cylinder")
    assert all(r.passed for r in res), C.format_table(res)
    assert len(res) == 3 + 1 + 2 * 2 + 2


def test_paper_cylinder_fails_where_the_run_is_wrong(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")

    def spoil(r):
        it = int(r["iter"])
        if 250 <= it < 260:
            r["v_x"] = str(float(r["v_x"]) * 1.1)       # 10 % too fast during the first segment
        if it == 100:
            r["s_0"] = str(float(r["s_0"]) + 1.0 / 800)  # 1 px of tracking error on ρ1
        return r

    edit_log(run, spoil)
    res = by_name(C.evaluate(L.read_run(run), task, "paper-cylinder"))
    assert not res["vx = +0.05 m/s (it 210-380)"].passed
    assert res["vx = -0.05 m/s (it 430-630)"].passed
    assert not res["tracking: max |Δρ|"].passed
    assert res["tracking: max |Δθ|"].passed
    table = C.format_table(list(res.values()))
    assert "FAIL" in table and "PASS" in table


def test_paper_cylinder_slow_convergence_fails(tmp_path):
    raw = tf.load_task(SPECS / "paper_cylinder.yaml").raw
    raw["control"]["lambda"] = 0.5
    task = tf.task_from_dict(raw)
    from primservo_harness import simlog
    simlog.simulate(task, tmp_path / "run")
    res = by_name(C.evaluate(L.read_run(tmp_path / "run"), task, "paper-cylinder"))
    assert not res["‖s−s_d‖ < 1e-3 by iteration 200"].passed


def test_segments_read_from_summary_or_velocity(tmp_path):
    task, run = oracle_run("paper_cylinder", tmp_path / "run")
    log = L.read_run(run)
    assert L.segments_from_summary(log.summary) == [("vx", 0.05, 200, 380), ("vx", -0.05, 420, 630)]
    found = L.segments_from_velocity(log)
    assert [(a, f, t) for a, _, f, t in found] == [("vx", 200, 380), ("vx", 420, 630)]
    np.testing.assert_allclose([v for _, v, _, _ in found], [0.05, -0.05], rtol=1e-3)
    # without the task copy in summary.json nor a task file, check still finds them
    edit_summary(run, task=None)
    log = L.read_run(run)
    assert [s[2:] for s in L.segments(log, None)] == [(200, 380), (420, 630)]


def test_paper_sphere_pass_and_fail(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run")
    res = C.evaluate(L.read_run(run), task, "paper-sphere")
    assert all(r.passed for r in res), C.format_table(res)

    def spoil(r):
        r["s_2"] = str(float(r["gt_2"]) * 1.05)   # μ 5 % off
        r["cam_tz"] = str(float(r["cam_tz"]) - 0.01)
        return r

    edit_log(run, spoil)
    res = by_name(C.evaluate(L.read_run(run), task, "paper-sphere"))
    assert not res["tracking: μ"].passed
    assert not res["final camera–centre distance"].passed
    assert res["tracking: centre"].passed


def test_lost_tracking_and_exit_status_fail(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run", iterations=50)
    edit_summary(run, tracking_lost=True, lost_at=49)
    res = by_name(C.evaluate(L.read_run(run), task, None, returncode=3, stderr="tracking lost at 49\n"))
    assert not res["tracking kept"].passed and not res["primservo exit status"].passed


def test_cli_check_existing_exit_codes(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run")
    cmd = [sys.executable, "-m", "primservo_harness.cli", "check", str(SPECS / "paper_sphere.yaml"),
           "--expect", "paper-sphere", "--out", str(run), "--existing"]
    ok = subprocess.run(cmd, capture_output=True, text=True)
    assert ok.returncode == 0 and "8/8 passed" in ok.stdout
    bad = subprocess.run(cmd[:5] + ["--expect", "paper-cylinder", "--out", str(run), "--existing"],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "FAIL" in bad.stdout
    missing = subprocess.run([sys.executable, "-m", "primservo_harness.cli", "check", str(tmp_path / "nope.yaml")],
                             capture_output=True, text=True)
    assert missing.returncode == 2 and len(missing.stderr.strip().splitlines()) == 1


def test_check_runs_an_executable(tmp_path, fake_primservo):
    res, run_dir = C.check(SPECS / "paper_sphere.yaml", "paper-sphere", tmp_path / "run", primservo=fake_primservo)
    assert all(r.passed for r in res), C.format_table(res)


@pytest.mark.parametrize("task, expect", [("cylinder", "paper-cylinder"), ("sphere", "paper-sphere")])
def test_real_primservo_reproduces_the_paper(primservo_exe, repo, tmp_path, task, expect):
    path = repo / "data" / "tasks" / f"{task}.yaml"
    if not path.exists():
        pytest.fail(f"{path} is missing")
    res, _ = C.check(path, expect, tmp_path / task, primservo=primservo_exe)
    assert all(r.passed for r in res), C.format_table(res)


def test_tracking_is_checked_by_default_when_there_is_ground_truth(tmp_path):
    task, run = oracle_run("paper_sphere", tmp_path / "run")
    res = by_name(C.evaluate(L.read_run(run), task))  # no --expect: tracking accuracy
    assert res["tracking: centre"].passed and res["tracking: μ"].passed

    def spoil(r):
        if int(r["iter"]) == 40:
            r["s_2"] = str(float(r["gt_2"]) * 1.03)  # μ 3 % off in one frame
        return r

    edit_log(run, spoil)
    res = by_name(C.evaluate(L.read_run(run), task, "tracking"))
    assert not res["tracking: μ"].passed
    assert res["tracking: centre"].passed


def test_find_primservo_order(tmp_path, monkeypatch):
    """--primservo, then $PRIMSERVO, then PATH, then the checkout's build/primservo; a bad
    explicit path is an error naming it."""
    from primservo_harness import runner as R
    exe = tmp_path / "primservo"
    exe.write_text("#!/bin/sh\n")
    exe.chmod(0o755)
    monkeypatch.setenv("PATH", "/nonexistent")
    monkeypatch.delenv("PRIMSERVO", raising=False)
    assert R.find_primservo(str(exe)) == exe
    with pytest.raises(R.HarnessError, match="--primservo"):
        R.find_primservo(str(tmp_path / "missing"))
    monkeypatch.setenv("PRIMSERVO", str(exe))
    assert R.find_primservo() == exe
    monkeypatch.delenv("PRIMSERVO")
    monkeypatch.setattr(R, "REPO_BUILD", tmp_path / "nothing")
    with pytest.raises(R.HarnessError, match="not found"):
        R.find_primservo()
    monkeypatch.setattr(R, "REPO_BUILD", exe)
    assert R.find_primservo() == exe
