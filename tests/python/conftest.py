"""Shared fixtures: the real primservo executable (PRIMSERVO env var) and paths."""
import os
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

REPO = Path(__file__).resolve().parents[2]
TASKS = sorted((REPO / "data" / "tasks").glob("*.yaml"))


@pytest.fixture(scope="session")
def primservo_exe():
    """Path of the real executable from $PRIMSERVO: unset -> skip; set but missing -> fail."""
    path = os.environ.get("PRIMSERVO")
    if not path:
        pytest.skip("PRIMSERVO is not set (the Makefile sets it to build/primservo)")
    p = Path(path)
    if not (p.is_file() and os.access(p, os.X_OK)):
        pytest.fail(f"PRIMSERVO={path} is set but is not an executable file")
    return p


@pytest.fixture(scope="session")
def repo():
    return REPO


FAKE = '''#!{python}
"""Fake primservo for the harness tests: simulate via the oracle loop; fails (exit 3,
tracking lost) when render.noise_sigma >= 50; exit 2 on a bad task."""
import json, sys
from pathlib import Path
import yaml
from primservo_harness import simlog, taskfile as tf
args = sys.argv[1:]
mode, task_path = args[0], args[1]
out = Path(args[args.index("--out") + 1])
try:
    task = tf.load_task(task_path)
except tf.TaskError as exc:
    print(f"error: {{exc}}", file=sys.stderr); sys.exit(2)
noise = float((task.raw.get("render") or {{}}).get("noise_sigma", 0))
simlog.simulate(task, out, iterations=int(task.control.get("iterations", 100)))
if noise >= 50:
    s = json.loads((out / "summary.json").read_text())
    s.update(tracking_lost=True, lost_at=3, reason="tracking lost: too few moving-edge sites", converged=False)
    (out / "summary.json").write_text(json.dumps(s))
    print("tracking lost at iteration 3", file=sys.stderr)
    sys.exit(3)
'''


@pytest.fixture
def fake_primservo(tmp_path):
    """An executable script standing in for primservo (simulate through the oracle loop)."""
    import sys
    p = tmp_path / "primservo"
    p.write_text(FAKE.format(python=sys.executable))
    p.chmod(0o755)
    return p


# Tests marked `issue8_tracker` need the trackers of issue 8 (prediction, gating, partial
# views) and fail on the tracker before it; they are expected failures until it is merged.
# The one line to remove then:
ISSUE8_TRACKER_PENDING = False


def pytest_collection_modifyitems(config, items):
    for item in items:
        if ISSUE8_TRACKER_PENDING and item.get_closest_marker("issue8_tracker"):
            item.add_marker(pytest.mark.xfail(reason="needs issue 8 tracker prediction", strict=False))


def tracker_override():
    """Tracker keys merged into the tasks of the footage tests, from $PRIMSERVO_TRACKER
    (JSON, e.g. '{"range": 35}'): to check the harness side with today's tracker."""
    import json
    text = os.environ.get("PRIMSERVO_TRACKER")
    return json.loads(text) if text else {}


HANDHELD = ("line", "cylinder", "sphere")


@pytest.fixture(scope="session")
def handheld_sequences(tmp_path_factory):
    """The three shipped hand-held specs generated once per session: {name: folder}."""
    from primservo_harness.generate import generate
    base = tmp_path_factory.mktemp("handheld")
    specs = REPO / "python" / "primservo_harness" / "specs"
    return {n: generate(specs / f"handheld_{n}.yaml", base / n, workers=2)["out"] for n in HANDHELD}


@pytest.fixture(scope="session")
def bare_exe():
    """tools/bare_me_track from $BARE_ME_TRACK (the Makefile sets it): unset -> skip."""
    path = os.environ.get("BARE_ME_TRACK")
    if not path:
        pytest.skip("BARE_ME_TRACK is not set (the Makefile sets it to build/tools/bare_me_track)")
    p = Path(path)
    if not (p.is_file() and os.access(p, os.X_OK)):
        pytest.fail(f"BARE_ME_TRACK={path} is set but is not an executable file")
    return p
