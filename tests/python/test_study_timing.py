"""Where a study's time goes (study_timing): a run's stage seconds from its summary.json, and the
study's breakdown of the worker-seconds into the loop's stages, the rest of the runs and Dask."""
import pytest

from primservo_harness.study_timing import DASK, REST, WAITING, breakdown, format_breakdown, stage_seconds


def test_stage_seconds_are_median_times_count():
    summary = {"timing_us": {"render": {"median": 1000.0, "p99": 2000.0, "count": 250},
                             "track": {"median": 400.0, "p99": 900.0, "count": 250},
                             "control": {"median": 4.0, "p99": 9.0, "count": 250},
                             "log": {"median": 20.0, "p99": 50.0, "count": 250}}}
    assert stage_seconds(summary) == {"render_s": 0.25, "track_s": 0.1, "control_s": 0.001, "log_s": 0.005}
    # geometric mode renders nothing (an empty stage); a crash leaves no summary at all
    summary["timing_us"]["render"] = {"median": None, "p99": None, "count": 0}
    assert stage_seconds(summary)["render_s"] == 0.0
    assert stage_seconds(None) == {"render_s": 0.0, "track_s": 0.0, "control_s": 0.0, "log_s": 0.0}


def test_breakdown_splits_the_worker_seconds():
    run = {"wall_s": 2.0, "cpu_s": 1.0, "render_s": 1.0, "track_s": 0.5, "control_s": 0.01, "log_s": 0.09}
    b = breakdown([dict(run) for _ in range(10)], elapsed_s=12.0, workers=2, cluster_start_s=1.5)
    assert b["worker_s"] == 24.0 and b["run_wall_s"] == 20.0 and b["run_cpu_s"] == 10.0
    parts = b["parts_s"]
    assert parts["render"] == 10.0 and parts["track"] == 5.0
    # CPU 1.0 s a run of which the stages 1.6 s by their medians: no CPU left, 0.4 s a run waited
    assert parts[REST] == 0.0 and parts[WAITING] == pytest.approx(10 * (2.0 - 1.6))
    assert parts[DASK] == pytest.approx(4.0)
    assert sum(parts.values()) == pytest.approx(b["worker_s"])          # every worker-second is somewhere
    assert sum(b["shares"].values()) == pytest.approx(1.0, abs=1e-3)
    assert b["cpu_per_wall"] == 0.5 and b["per_run_cpu_s"] == 1.0 and b["idle_machine_estimate_s"] == 5.0
    idle = breakdown([dict(run, cpu_s=2.0) for _ in range(10)], elapsed_s=10.0, workers=2)
    assert idle["parts_s"][REST] == pytest.approx(4.0) and idle["parts_s"][WAITING] == 0.0  # an idle machine
    text = format_breakdown(b)
    assert "10 runs in 12 s on 2 workers" in text and "render" in text and "50 % of their wall time" in text
