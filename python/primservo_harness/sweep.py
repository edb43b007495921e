"""``sweep SPEC --out DIR [--workers N] [--scheduler ADDRESS] [--runs N]``: a Monte-Carlo study
of a task on Dask. The spec format is in study_spec.py, the engine in study_engine.py, the tables
in study_results.py and the report page in study_report.py; this module is the entry point."""
from __future__ import annotations

from .study_engine import run_study
from .study_report import write_report
from .study_spec import SpecError, load_spec

__all__ = ["run_study", "write_report", "load_spec", "SpecError", "sweep"]


def sweep(spec_path, out_dir=None, workers=None, scheduler=None, runs=None, exe=None, quiet=False):
    """Runs or resumes the study; returns (summary, interrupted)."""
    return run_study(spec_path, out_dir, workers=workers, scheduler=scheduler, runs=runs, exe=exe, quiet=quiet)
