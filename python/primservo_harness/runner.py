"""Finding and running primservo: the executable, or the Python module in process.

``exe=IN_PROCESS`` runs ``simulate`` / ``run`` through :mod:`primservo` (the same C++
functions, no process per run, the GIL released while they run), which is what sweeps
want. The harness's oracle never uses primservo: it stays independent."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path


class HarnessError(RuntimeError):
    """A known failure of the harness (no executable, bad arguments): one line, non-zero exit."""


# The checkout's own build, when the harness is installed from it (editable).
REPO_BUILD = Path(__file__).resolve().parents[2] / "build" / "primservo"


def locate_primservo(explicit=None):
    """(path, where it came from): --primservo PATH, else $PRIMSERVO, else `primservo` on
    PATH, else the checkout's build/primservo."""
    for cand, origin in ((explicit, "--primservo"), (os.environ.get("PRIMSERVO"), "$PRIMSERVO")):
        if cand:
            p = Path(cand)
            if not (p.is_file() and os.access(p, os.X_OK)):
                raise HarnessError(f"{origin}={cand}: not an executable file")
            return p, origin
    found = shutil.which("primservo")
    if found:
        return Path(found), "PATH"
    if REPO_BUILD.is_file() and os.access(REPO_BUILD, os.X_OK):
        return REPO_BUILD, "the harness's checkout"
    raise HarnessError("primservo executable not found: give --primservo PATH, set PRIMSERVO, put it on PATH "
                       f"or build {REPO_BUILD} (make demo)")


def find_primservo(explicit=None):
    """The executable of :func:`locate_primservo`."""
    return locate_primservo(explicit)[0]


def say_which_primservo(command, exe, origin=None, stream=None):
    """One line on stderr naming what `command` runs: the executable's absolute path (and
    where it was found), or the primservo module's folder in process — in a copied or moved
    checkout the one that ran is not always the one you think."""
    import sys
    stream = stream or sys.stderr
    if exe is None or str(exe) == IN_PROCESS:
        import importlib.util
        spec = importlib.util.find_spec("primservo")
        where = Path(spec.origin).resolve().parent if spec and spec.origin else "?"
        print(f"{command}: running primservo in process, module {where}", file=stream)
    else:
        print(f"{command}: running {Path(exe).resolve()}" + (f" (from {origin})" if origin else ""), file=stream)


IN_PROCESS = "in-process"


def in_process_available():
    """Whether the primservo module (with its C++ extension) can be imported."""
    try:
        import primservo  # noqa: F401
    except ImportError:
        return False
    return True


def _run_in_process(mode, task, out_dir, images):
    """`primservo MODE` through the module, as a CompletedProcess (exit 2 for bad input, 1 else)."""
    import primservo
    cmd = [IN_PROCESS, mode, str(task), "--out", str(out_dir)]
    try:
        if mode == "simulate":
            result = primservo.simulate(task, out=out_dir, force=True)
        elif mode == "run":
            result = primservo.run(task, images, out=out_dir, force=True)
        else:
            raise HarnessError(f"mode {mode}: in process only simulate and run")
    except primservo.ConfigError as exc:
        return subprocess.CompletedProcess(cmd, 2, "", f"primservo: error: {exc}")
    except HarnessError:
        raise
    except Exception as exc:  # what the executable reports as exit 1
        return subprocess.CompletedProcess(cmd, 1, "", f"primservo: error: {type(exc).__name__}: {exc}")
    reason = result.summary.get("reason") or ""
    return subprocess.CompletedProcess(cmd, result.exit_status, "", reason)


def run_primservo(exe, mode, task, out_dir, images=None, timeout=None, extra=()):
    """Run `primservo MODE TASK --out DIR [--images PATTERN] --force`; returns CompletedProcess.

    The harness owns its run folders: ``--force`` lets a re-run replace the run
    already there (primservo refuses a folder holding a run otherwise). With
    ``exe=IN_PROCESS`` it runs in this process (``timeout`` and ``extra`` do not apply)."""
    if str(exe) == IN_PROCESS:
        Path(out_dir).mkdir(parents=True, exist_ok=True)
        return _run_in_process(mode, task, out_dir, images)
    cmd = [str(exe), mode, str(task), "--out", str(out_dir), "--force"]
    if images:
        cmd += ["--images", str(images)]
    cmd += list(extra)
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as exc:
        return subprocess.CompletedProcess(cmd, 124, exc.stdout or "", f"timeout after {timeout} s")


def linkage_json(exe, task, timeout=60):
    """`primservo linkage TASK --json` parsed."""
    import json
    res = subprocess.run([str(exe), "linkage", str(task), "--json"], capture_output=True, text=True, timeout=timeout)
    if res.returncode != 0:
        raise HarnessError(f"primservo linkage {task} exited {res.returncode}: {res.stderr.strip()[-300:]}")
    return json.loads(res.stdout)
