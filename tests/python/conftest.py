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
