"""The study's tables and report: Wilson interval numbers, failure classes, and the figures drawn."""
import csv
import json

import matplotlib.pyplot as plt
import numpy as np
import pytest
import yaml

from primservo_harness.cli import main
from primservo_harness.study_report import plot_convergence_iterations, plot_failure_map, plot_failures, write_report
from primservo_harness.study_results import summarise, wilson_interval, write_tables
from primservo_harness.study_runners import classify
from primservo_harness.study_spec import load_spec

from helpers import SPECS


@pytest.mark.parametrize("k, n, low, high", [
    (8, 10, 0.4902, 0.9433),        # the textbook example
    (0, 4, 0.0, 0.4899),
    (1000, 1000, 0.99617, 1.0),
    (995, 1000, 0.98838, 0.99786),
])
def test_wilson_interval(k, n, low, high):
    lo, hi = wilson_interval(k, n)
    assert lo == pytest.approx(low, abs=5e-5) and hi == pytest.approx(high, abs=5e-5)


def synthetic_rows(n=200, seed=0):
    """Runs that fail when depth_factor > 1.3 and pan > 5 (a corner of the map)."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        f, pan = rng.uniform(0.8, 1.4), rng.uniform(-10, 10)
        bad = f > 1.3 and pan > 5
        out.append({"run": i, "values": {"start.depth_factor": f, "start.pan": pan}, "redraws": 0,
                    "converged": not bad, "convergence_iteration": None if bad else int(100 + 50 * f),
                    "final_err_norm": 1e-2 if bad else 1e-4, "pose_error_mm": 30.0 if bad else 0.5 + f,
                    "pose_error_deg": 0.1, "tracking_lost": bad and i % 2 == 0, "lost_at": 40 if bad and i % 2 == 0 else None,
                    "failure_class": ("tracker lost" if i % 2 == 0 else "too slow") if bad else "",
                    "exit_code": 3 if bad and i % 2 == 0 else 0, "reason": "lost" if bad and i % 2 == 0 else "", "wall_s": 1.0})
    return out


def test_summary_counts_classes_and_interval():
    rows = synthetic_rows()
    s = summarise(rows)
    failed = [r for r in rows if not r["converged"]]
    assert s["runs"] == 200 and s["converged"] == 200 - len(failed)
    assert s["failures"] == {c: sum(r["failure_class"] == c for r in failed) for c in ("tracker lost", "too slow")
                             if any(r["failure_class"] == c for r in failed)}
    assert s["rate_ci95"] == wilson_interval(s["converged"], 200)


def test_report_page_and_figures(tmp_path):
    spec = load_spec(SPECS / "study_cylinder.yaml")
    rows = synthetic_rows()
    write_tables(rows, tmp_path, spec, requested=200, elapsed_s=12.0)
    table = list(csv.DictReader(open(tmp_path / "results.csv")))
    assert len(table) == 200 and "start.depth_factor" in table[0] and "failure_class" in table[0]
    page = write_report(tmp_path)
    text = page.read_text()
    s = json.loads((tmp_path / "summary.json").read_text())
    lo, hi = s["rate_ci95"]
    assert f"{100 * lo:.1f}" in text and f"{100 * hi:.1f}" in text
    for fig in ("failures.png", "convergence_iterations.png", "pose_errors.png", "failure_map.png"):
        assert (tmp_path / fig).stat().st_size > 1000 and f"src='{fig}'" in text
    assert "tracker lost" in text and "too slow" in text             # an example of each class
    assert "start.depth_factor × start.pan" in text                  # the spec's report.map
    # the CLI writes the same page
    (tmp_path / "report.html").unlink()
    assert main(["report", str(tmp_path)]) == 0 and (tmp_path / "report.html").exists()


def test_failure_map_puts_the_failures_in_their_corner():
    table = [{k: str(v) for k, v in {**r["values"], **r}.items() if k != "values"} for r in synthetic_rows(400)]
    fig, ax = plt.subplots()
    rate, count = plot_failure_map(ax, table, "start.depth_factor", "start.pan", bins=4)
    plt.close(fig)
    assert count.sum() == 400
    # bins over depth factor [0.8, 1.4] and pan [-10, 10]: failures only in the top-right cell (f > 1.25, pan > 5)
    assert rate[3, 3] > 0.5
    assert np.nansum(rate[:3, :]) == 0 and np.nansum(rate[:, :3]) == 0
    fig, ax = plt.subplots()
    counts = plot_failures(ax, table)
    its = plot_convergence_iterations(ax, table)
    plt.close(fig)
    assert sum(counts.values()) == sum(r["converged"] == "False" for r in table)
    assert len(its) == sum(r["converged"] == "True" for r in table)


def _run_folder(tmp_path, rows):
    d = tmp_path / "run"
    d.mkdir()
    with open(d / "log.csv", "w") as fh:
        fh.write("iter,t,tracked,err_norm,s_0,gt_0\n")
        for r in rows:
            fh.write(",".join(str(x) for x in r) + "\n")
    return d


def test_failure_classes(tmp_path):
    d = _run_folder(tmp_path, [(0, 0, 1, 0.2, 0.1, 0.1), (1, 0.04, 1, 0.1, 0.05, 0.0501), (2, 0.08, 0, "nan", 0.05, 0.05)])
    assert classify(0, {"converged": True}, d) == ""
    assert classify(2, None, d) == "initialisation"
    assert classify(None, None, d) == "error"
    assert classify(3, {"tracking_lost": True, "lost_at": 0}, d) == "initialisation"
    # lost at 2 while the last tracked features were 0.1 px from the truth: a false alarm
    assert classify(3, {"tracking_lost": True, "lost_at": 2}, d) == "false alarm"
    d2 = tmp_path / "far_run"
    d2.mkdir()
    (d2 / "log.csv").write_text("iter,t,tracked,err_norm,s_0,gt_0\n0,0,1,0.2,0.1,0.1\n1,0.04,1,0.1,0.05,0.08\n")
    assert classify(3, {"tracking_lost": True, "lost_at": 2}, d2) == "tracker lost"
    vision_ok = {"converged": False, "phases": [{"met": True}, {"met": False}], "final_err_norm": 5e-3}
    assert classify(0, vision_ok, d) == "segment"
    assert classify(0, {"converged": False, "phases": [{"met": False}], "final_err_norm": 0.5}, d) == "diverged"
    assert classify(0, {"converged": False, "phases": [{"met": False}], "final_err_norm": 0.01}, d) == "too slow"
