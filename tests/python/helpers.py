"""Fixtures shared by the tests: oracle-made run folders in the primservo format."""
import csv
import json
from pathlib import Path

from primservo_harness import simlog
from primservo_harness import taskfile as tf

SPECS = Path(__file__).resolve().parents[2] / "python" / "primservo_harness" / "specs"


def oracle_run(name, out, **kw):
    task = tf.load_task(SPECS / f"{name}.yaml")
    simlog.simulate(task, out, **kw)
    return task, Path(out)


def edit_log(run_dir, fn):
    """Rewrite log.csv applying fn(row dict) -> row dict to every row."""
    p = Path(run_dir) / "log.csv"
    rows = list(csv.DictReader(open(p)))
    rows = [fn(r) for r in rows]
    with open(p, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def edit_summary(run_dir, **kw):
    p = Path(run_dir) / "summary.json"
    d = json.loads(p.read_text())
    d.update(kw)
    p.write_text(json.dumps(d))
