"""sweep: a small grid through a fake primservo, failures recorded, resume skips finished runs."""
import csv
import json

import numpy as np
import yaml

from helpers import SPECS
from primservo_harness import sweep as W


def spec(tmp_path, **extra):
    d = {"task": str(SPECS / "paper_sphere.yaml"), "mode": "grid", "iterations": 60,
         "parameters": {"noise_sigma": [0, 60], "gain": [0.5, 1.0], "focal_error": [0.05],
                        "radius_error": [0.1], "initial_offset": [[0.01, 0, 0, 0, 0, 0]]}}
    d.update(extra)
    p = tmp_path / "sweep.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def test_small_sweep_with_failures_and_resume(tmp_path, fake_primservo, capsys):
    out = tmp_path / "out"
    csv_path, rows = W.sweep(spec(tmp_path), fake_primservo, out, jobs=2)
    assert len(rows) == 4
    table = list(csv.DictReader(open(csv_path)))
    assert len(table) == 4
    failed = [r for r in table if r["status"] == "failed"]
    assert len(failed) == 2 and all(r["noise_sigma"] == "60" for r in failed)
    assert all("tracking lost" in r["reason"] and r["exit_code"] == "3" for r in failed)
    assert all(r["converged"] in ("True", "False") and r["final_err_norm"] for r in table)
    assert (out / "summary.png").stat().st_size > 0
    assert "4/4" in capsys.readouterr().err                         # progress bar on stderr
    # the written task carries the perturbations
    one = next((out / "runs").iterdir())
    t = yaml.safe_load((one / "task.yaml").read_text())
    assert t["render"]["camera"]["px"] == 840.0
    assert t["scene"][0]["radius"] == np.float64(0.018 * 1.1) and t["render"]["scene"][0]["radius"] == 0.018
    assert t["pose"]["initial"][0] == 0.03 + 0.01 and t["control"]["iterations"] == 60
    # resume: nothing re-run (results kept), an extra condition runs alone
    stamps = {p: p.stat().st_mtime_ns for p in (out / "runs").glob("*/result.json")}
    csv_path, rows = W.sweep(spec(tmp_path, parameters={"noise_sigma": [0, 60, 1], "gain": [0.5, 1.0],
                                                         "focal_error": [0.05], "radius_error": [0.1],
                                                         "initial_offset": [[0.01, 0, 0, 0, 0, 0]]}),
                             fake_primservo, out, jobs=2)
    assert len(rows) == 6
    assert all(p.stat().st_mtime_ns == m for p, m in stamps.items())


def test_random_draws_are_reproducible(tmp_path):
    s = {"mode": "random", "runs": 5, "seed": 3,
         "parameters": {"noise_sigma": {"uniform": [0, 4]}, "initial_offset": {"normal": [[0] * 6, [0.01] * 3 + [2] * 3]},
                        "gain": [0.5, 1.0]}}
    a, b = W.conditions(s), W.conditions(s)
    assert a == b and len(a) == 5 and len({W.run_id(c) for c in a}) == 5
    assert all(0 <= c["noise_sigma"] <= 4 and len(c["initial_offset"]) == 6 for c in a)


def test_harness_side_error_is_recorded(tmp_path):
    bad = tmp_path / "primservo"
    bad.write_text("#!/bin/sh\necho 'boom: segfault' >&2\nexit 139\n")
    bad.chmod(0o755)
    csv_path, rows = W.sweep(spec(tmp_path, parameters={"gain": [1.0]}), bad, tmp_path / "o", jobs=1, progress=False)
    assert rows[0]["status"] == "failed" and "boom" in rows[0]["reason"]
    assert json.loads(next((tmp_path / "o" / "runs").glob("*/result.json")).read_text())["exit_code"] == 139
