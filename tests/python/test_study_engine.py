"""The study engine on Dask with the real primservo: a LocalCluster of 2 workers, a separately
started `dask scheduler` + `dask worker`, resume, Ctrl-C, and the tables it writes."""
import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from primservo_harness.study_engine import run_study
from primservo_harness.study_spec import SpecError

REPO = Path(__file__).resolve().parents[2]
HARNESS = [sys.executable, "-m", "primservo_harness.cli"]


def small_spec(tmp_path, runs=4, iterations=30, name="spec.yaml", **extra):
    d = {"task": str(REPO / "data" / "tasks" / "sphere.yaml"), "runs": runs, "seed": 7, "iterations": iterations,
         "start": {"lateral": {"uniform": [0, 0.02]}, "depth_factor": {"uniform": [0.95, 1.05]}},
         "parameters": {"render.noise_sigma": {"uniform": [0, 2]}}}
    d.update(extra)
    p = tmp_path / name
    p.write_text(yaml.safe_dump(d))
    return p


def rows(out):
    return list(csv.DictReader(open(out / "results.csv")))


def test_local_cluster_of_two_workers_writes_the_tables_and_resumes(tmp_path, primservo_exe):
    out = tmp_path / "study"
    summary, interrupted = run_study(small_spec(tmp_path), out, workers=2, exe=primservo_exe, quiet=True)
    assert not interrupted and summary["runs"] == 4 and summary["requested"] == 4 and summary["complete"]
    table = rows(out)
    assert [int(r["run"]) for r in table] == [0, 1, 2, 3]
    for col in ("render.seed", "start.lateral", "start.depth_factor", "render.noise_sigma", "converged",
                "convergence_iteration", "final_err_norm", "tracking_lost", "failure_class", "wall_s"):
        assert col in table[0], col
    # every run really ran with its own task: the start pose and noise seed in its task.yaml
    for r in table:
        task = yaml.safe_load((out / "runs" / f"{int(r['run']):05d}" / "task.yaml").read_text())
        assert task["render"]["seed"] == int(r["render.seed"]) and task["control"]["iterations"] == 30
        run_summary = json.loads((out / "runs" / f"{int(r['run']):05d}" / "run" / "summary.json").read_text())
        assert run_summary["iterations"] == 30
        assert str(run_summary["converged"]) == r["converged"]
    # 30 iterations are too few to converge from there: counted, classed, with a Wilson interval
    assert summary["converged"] == sum(r["converged"] == "True" for r in table)
    assert sum(summary["failures"].values()) == 4 - summary["converged"]
    assert summary["rate_ci95"][0] <= summary["rate"] <= summary["rate_ci95"][1]
    assert (out / "report.html").exists()
    # in process by default (no process per run), with where the time went
    assert summary["runner"] == "python"
    for r in table:
        assert float(r["cpu_s"]) > 0 and float(r["render_s"]) > 0 and float(r["track_s"]) > 0
        assert float(r["render_s"]) + float(r["track_s"]) <= float(r["wall_s"])
    timing = summary["time_breakdown"]
    assert timing["runs"] == 4 and timing["workers"] == 2
    # each part and the total are rounded to 0.01 s: their sum is within half a hundredth per term
    assert sum(timing["parts_s"].values()) == pytest.approx(timing["worker_s"], abs=0.005 * (len(timing["parts_s"]) + 1))
    # resume: nothing re-run, two more draws run alone
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("runs/*/result.json")}
    summary, _ = run_study(small_spec(tmp_path, runs=6), out, workers=2, exe=primservo_exe, quiet=True)
    assert summary["runs"] == 6 and len(rows(out)) == 6
    assert all(p.stat().st_mtime_ns == m for p, m in stamps.items())
    # --runs: only the first N draws (all done already: no cluster started, nothing re-run)
    summary, _ = run_study(small_spec(tmp_path, runs=6), out, runs=2, exe=primservo_exe, quiet=True)
    assert summary["runs"] == 2 and summary["requested"] == 2


def test_a_folder_of_another_spec_is_not_resumed(tmp_path, primservo_exe):
    out = tmp_path / "study"
    run_study(small_spec(tmp_path, runs=1, iterations=5), out, workers=1, exe=primservo_exe, quiet=True)
    with pytest.raises(SpecError, match="another spec"):
        run_study(small_spec(tmp_path, runs=1, iterations=6), out, workers=1, exe=primservo_exe, quiet=True)


def test_a_folder_whose_runs_another_build_made_is_not_resumed(tmp_path, primservo_exe):
    """Its figures would mix two trackers: resuming after a rebuild is refused, naming both."""
    out = tmp_path / "study"
    run_study(small_spec(tmp_path, runs=1, iterations=5), out, workers=1, exe=primservo_exe, quiet=True)
    meta = json.loads((out / "study.json").read_text())
    assert len(meta["build"]) == 16 and Path(meta["build_path"]).is_file()  # the executable or the module's core
    this_build = meta["build"]
    meta["build"] = "0123456789abcdef"
    (out / "study.json").write_text(json.dumps(meta))
    with pytest.raises(SpecError, match="another primservo build"):
        run_study(small_spec(tmp_path, runs=2, iterations=5), out, workers=1, exe=primservo_exe, quiet=True)
    # The same build resumes.
    meta["build"] = this_build
    (out / "study.json").write_text(json.dumps(meta))
    summary, _ = run_study(small_spec(tmp_path, runs=2, iterations=5), out, workers=1, exe=primservo_exe, quiet=True)
    assert summary["runs"] == 2


def _wait_for(predicate, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if predicate():
            return True
        time.sleep(0.2)
    return False


def test_separately_started_dask_scheduler_and_worker(tmp_path, primservo_exe):
    dask = Path(sys.executable).parent / "dask"
    sched_file = tmp_path / "scheduler.json"
    env = dict(os.environ, PRIMSERVO=str(primservo_exe))
    procs = []
    try:
        procs.append(subprocess.Popen([str(dask), "scheduler", "--host", "127.0.0.1", "--port", "0",
                                       "--no-dashboard", "--scheduler-file", str(sched_file)],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env))
        assert _wait_for(sched_file.exists, 60), "dask scheduler did not start"
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen([str(dask), "worker", "--scheduler-file", str(sched_file), "--nworkers", "1",
                                       "--nthreads", "1", "--no-dashboard"],
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env))
        out = tmp_path / "remote"
        res = subprocess.run(HARNESS + ["sweep", str(small_spec(tmp_path, runs=2, iterations=10)), "--out", str(out),
                                        "--scheduler", address, "--primservo", str(primservo_exe), "--quiet"],
                             capture_output=True, text=True, timeout=180, env=env)
        assert res.returncode == 0, res.stderr
        assert "0/2 converged" in res.stdout or "/2 converged" in res.stdout
        assert len(rows(out)) == 2 and json.loads((out / "summary.json").read_text())["machine"]["scheduler"] == address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)


def test_ctrl_c_stops_cleanly_keeps_results_and_resumes(tmp_path, primservo_exe):
    spec = small_spec(tmp_path, runs=40, iterations=40)
    out = tmp_path / "study"
    cmd = HARNESS + ["sweep", str(spec), "--out", str(out), "--workers", "1", "--primservo", str(primservo_exe)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert _wait_for(lambda: len(list(out.glob("runs/*/result.json"))) >= 2, 120), "no run finished"
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "resume" in stderr and "Traceback" not in stderr
    done = len(list(out.glob("runs/*/result.json")))
    assert 2 <= done < 40
    assert len(rows(out)) == done                              # the tables of what finished
    started = len(list(out.glob("runs/*/task.yaml")))
    assert started <= done + 1                                 # no new run after Ctrl-C (at most the one in flight)
    time.sleep(1.5)
    assert len(list(out.glob("runs/*/task.yaml"))) == started  # and none starts later
    # the same command again finishes the study without re-running what was kept
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("runs/*/result.json")}
    res = subprocess.run(cmd[:-2] + ["--workers", "2", "--primservo", str(primservo_exe), "--quiet"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    # what ran, one line on stderr even with --quiet (a copied checkout may run another): the
    # spec's default runner is the Python module in process, named by its folder
    assert f"sweep: running primservo in process, module {REPO / 'python' / 'primservo'}\n" in res.stderr
    assert len(rows(out)) == 40
    assert all(p.stat().st_mtime_ns == m for p, m in stamps.items())


def test_bad_spec_exits_2_with_one_line(tmp_path):
    res = subprocess.run(HARNESS + ["sweep", str(small_spec(tmp_path, runner="ssh")), "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2
    assert res.stderr.strip().count("\n") == 0 and "runner" in res.stderr and "spec.yaml" in res.stderr


def test_runner_and_mode_are_used_or_refused(tmp_path, primservo_exe):
    help_text = subprocess.run([str(primservo_exe), "simulate", "--help"], capture_output=True, text=True).stdout
    spec = small_spec(tmp_path, runs=1, iterations=5, mode="geometric")
    if "--geometric" in help_text:
        summary, _ = run_study(spec, tmp_path / "g", workers=1, exe=primservo_exe, quiet=True)
        assert summary["runs"] == 1 and summary["mode"] == "geometric"
    else:
        with pytest.raises(SpecError, match="mode: geometric"):
            run_study(spec, tmp_path / "g", workers=1, exe=primservo_exe, quiet=True)
    import importlib.util
    spec = small_spec(tmp_path, runs=1, iterations=5, runner="python", name="py.yaml")
    if importlib.util.find_spec("primservo") is None:
        with pytest.raises(SpecError, match="runner: python"):
            run_study(spec, tmp_path / "p", workers=1, quiet=True)
    else:
        summary, _ = run_study(spec, tmp_path / "p", workers=1, quiet=True)
        assert summary["runs"] == 1 and summary["failures"].get("error", 0) == 0


def test_ctrl_c_at_a_terminal_reaches_the_workers_too_and_stays_quiet(tmp_path, primservo_exe):
    # A terminal sends SIGINT to the whole process group: the workers must leave it to the sweep.
    # Enough runs that a Ctrl-C after the first two finished cannot come after the last one
    # (the workers write each result as they finish it, whatever the client has heard yet).
    spec = small_spec(tmp_path, runs=48, iterations=40)
    out = tmp_path / "study"
    proc = subprocess.Popen(HARNESS + ["sweep", str(spec), "--out", str(out), "--workers", "2", "--primservo",
                                       str(primservo_exe)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        assert _wait_for(lambda: len(list(out.glob("runs/*/result.json"))) >= 2, 120), "no run finished"
        os.killpg(proc.pid, signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)
    assert proc.returncode == 130 and "interrupted" in stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr
    assert len(rows(out)) == len(list(out.glob("runs/*/result.json"))) < 48
