"""The study engine: every draw of a spec is a Dask task; results kept run by run.

By default a ``LocalCluster`` of worker processes on this machine (one thread each: a run is
CPU-bound); ``scheduler="tcp://host:8786"`` uses an existing cluster instead. Resumable: a run
whose ``runs/<index>/result.json`` exists is not run again (the folder's ``study.json`` must
belong to the same spec). Ctrl-C cancels what is queued, keeps every finished run and writes the
tables of what is done.
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
import signal
import sys
import time
from pathlib import Path

from .runner import HarnessError, locate_primservo, say_which_primservo
from .study_results import write_tables
from .study_runners import run_one, write_result
from .study_spec import SpecError, load_spec
from .study_timing import breakdown, format_breakdown


class Progress:
    """A one-line progress bar with rate and ETA on stderr."""

    def __init__(self, total, done, quiet=False, stream=None):
        self.total, self.done, self.failed = total, done, 0
        self.start_done, self.t0 = done, time.time()
        self.quiet, self.stream = quiet, stream or sys.stderr
        self.show()

    def add(self, failed):
        self.done += 1
        self.failed += bool(failed)
        self.show()

    def eta(self):
        ran = self.done - self.start_done
        if ran <= 0:
            return None
        return (time.time() - self.t0) / ran * (self.total - self.done)

    def show(self):
        if self.quiet:
            return
        w = 30
        k = int(w * self.done / max(self.total, 1))
        eta = self.eta()
        eta_text = "--" if eta is None else f"{int(eta // 60)}m{int(eta % 60):02d}s"
        self.stream.write(f"\rstudy [{'#' * k}{'.' * (w - k)}] {self.done}/{self.total} "
                          f"({self.failed} not converged) ETA {eta_text}   ")
        if self.done >= self.total:
            self.stream.write("\n")
        self.stream.flush()


def build_of(exe):
    """(sha256 prefix, path) of what runs the draws: the executable, or the Python
    module's compiled core (runner: python)."""
    if exe is None:
        import importlib.util
        origin = importlib.util.find_spec("primservo._core").origin
    else:
        origin = exe
    return hashlib.sha256(Path(origin).read_bytes()).hexdigest()[:16], str(origin)


def _open_folder(spec, out, build):
    """Creates or checks DIR/study.json: resuming a folder made by another spec, or whose
    runs another primservo build made (its figures would mix two trackers), is refused."""
    out.mkdir(parents=True, exist_ok=True)
    meta_path = out / "study.json"
    meta = {"spec": str(spec.path), "fingerprint": spec.fingerprint(), "runner": spec.runner, "mode": spec.mode,
            "build": build[0], "build_path": build[1]}
    if meta_path.exists():
        old = json.loads(meta_path.read_text())
        if old.get("fingerprint") != meta["fingerprint"]:
            raise SpecError(f"{out}: holds a study of another spec ({old.get('spec')}); use another --out or delete it")
        has_runs = any((out / "runs").glob("*/result.json"))
        if has_runs and old.get("build", meta["build"]) != meta["build"]:
            raise SpecError(f"{out}: its runs were made by another primservo build ({old.get('build')}, "
                            f"{old.get('build_path')}); this one is {meta['build']} ({meta['build_path']}): "
                            "use another --out, or delete it, to measure this one")
        if has_runs and "build" not in old:
            print(f"sweep: {out} does not say which primservo made its runs; resuming it with {meta['build']}",
                  file=sys.stderr)
    meta_path.write_text(json.dumps(meta, indent=1))
    (out / "runs").mkdir(exist_ok=True)


def _client(workers, scheduler):
    from dask.distributed import Client, LocalCluster
    logging.getLogger("distributed").setLevel(logging.ERROR)
    if scheduler:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as exc:
            raise HarnessError(f"--scheduler {scheduler}: cannot connect ({exc})") from exc
    # The workers ignore SIGINT (they inherit it): a terminal's Ctrl-C reaches the whole process
    # group, and only this process should act on it, by cancelling and closing the cluster.
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        # Worker logs only above ERROR: at shutdown a worker whose heartbeat meets the closed
        # scheduler logs an ERROR with a traceback (harmless, and alarming); a run's own
        # failure reaches the client as its result.
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.CRITICAL)
    finally:
        signal.signal(signal.SIGINT, previous)
    return Client(cluster), cluster


def _terminate_as_interrupt(signum, frame):
    raise KeyboardInterrupt


def _check_runner(spec, exe):
    """The runner the spec asks for exists here (else one line naming the key); returns
    (the executable, where it was found), or (None, None) for runner: python."""
    if spec.runner == "python":
        import importlib.util
        if importlib.util.find_spec("primservo") is None:
            raise SpecError(f"{spec.path}: runner: python needs the primservo Python module (pip install .)")
        return None, None
    found, origin = locate_primservo(exe)
    exe = str(found)
    if spec.mode == "geometric":
        import subprocess
        help_text = subprocess.run([exe, "simulate", "--help"], capture_output=True, text=True, timeout=60).stdout
        if "--geometric" not in help_text:
            raise SpecError(f"{spec.path}: mode: geometric needs `primservo simulate --geometric`, which {exe} lacks")
    return exe, origin


def run_study(spec_path, out_dir=None, workers=None, scheduler=None, runs=None, exe=None, quiet=False):
    """Runs (or resumes) a study; returns (summary dict, interrupted flag)."""
    spec = load_spec(spec_path)
    out = Path(out_dir or spec.raw.get("out") or Path("out") / f"study-{spec.base.name}")
    exe, origin = _check_runner(spec, exe)
    _open_folder(spec, out, build_of(exe))
    say_which_primservo("sweep", exe, origin)
    n = spec.total if runs is None else min(int(runs), spec.total)
    if n < 1:
        raise SpecError(f"--runs: expected >= 1, got {runs}")
    draws = spec.draws(n)
    results = {}
    todo = []
    for d in draws:
        rj = out / "runs" / f"{d.index:05d}" / "result.json"
        if rj.exists():
            results[d.index] = json.loads(rj.read_text())
        else:
            todo.append(d)
    progress = Progress(n, len(results), quiet)
    interrupted = False
    t0 = time.time()
    session_rows, cluster_start_s, n_workers = [], 0.0, workers or os.cpu_count() or 1
    if todo:
        client, cluster = _client(workers, scheduler)
        cluster_start_s = time.time() - t0
        try:
            n_workers = len(client.scheduler_info().get("workers", {})) or n_workers
        except Exception:  # noqa: BLE001 - only the breakdown's denominator
            pass
        futures = {}
        previous_term = signal.signal(signal.SIGTERM, _terminate_as_interrupt)  # SIGTERM stops as Ctrl-C does
        try:
            from dask.distributed import as_completed
            for d in todo:
                run_dir = out / "runs" / f"{d.index:05d}"
                job = {"index": d.index, "task": d.task, "run_dir": str(run_dir.resolve()), "runner": spec.runner,
                       "mode": spec.mode, "timeout": spec.timeout, "exe": exe, "values": d.values,
                       "redraws": d.redraws}
                futures[client.submit(run_one, job, key=f"primservo-run-{spec.fingerprint()}-{d.index}",
                                      pure=False)] = d
            def keep(fut):
                """Writes a finished run's result.json (once)."""
                d = futures[fut]
                if d.index in results:
                    return
                try:
                    res = fut.result()
                except Exception as exc:  # noqa: BLE001 - a worker-side failure is a result too
                    res = {"run": d.index, "converged": False, "failure_class": "error",
                           "reason": f"{type(exc).__name__}: {exc}"[:200]}
                if res.get("interrupted"):  # stopped by a Ctrl-C that reached the run: not a result
                    return
                res.update(values=d.values, redraws=d.redraws)
                write_result(out / "runs" / f"{d.index:05d}", res)
                results[d.index] = res
                session_rows.append(res)
                progress.add(not res.get("converged"))

            for fut in as_completed(list(futures)):
                keep(fut)
        except KeyboardInterrupt:
            interrupted = True
            client.cancel([f for f in futures if not f.done()], force=True)
            # Runs that finished while this process was busy are results too: keep them.
            for fut in futures:
                if fut.status == "finished":
                    try:
                        keep(fut)
                    except Exception:  # noqa: BLE001 - a result that cannot be read now is run again on resume
                        pass
        finally:
            signal.signal(signal.SIGTERM, previous_term)
            try:
                client.close(timeout=10)
                if cluster is not None:
                    cluster.close(timeout=10)
            except Exception:  # noqa: BLE001 - closing after Ctrl-C may race with dying workers
                pass
        if interrupted:
            # A run its worker finished before the cluster closed wrote its result.json, even
            # when its future was cancelled before the news came: the tables count it too.
            for d in todo:
                rj = out / "runs" / f"{d.index:05d}" / "result.json"
                if d.index not in results and rj.exists():
                    try:
                        res = json.loads(rj.read_text())
                    except (OSError, json.JSONDecodeError):
                        continue
                    results[d.index] = res
                    session_rows.append(res)
    elapsed = time.time() - t0
    ordered = [results[d.index] for d in draws if d.index in results]
    timing = breakdown(session_rows, elapsed, n_workers, cluster_start_s) if session_rows else None
    summary = write_tables(ordered, out, spec, requested=n, elapsed_s=elapsed, workers=workers, scheduler=scheduler,
                           time_breakdown=timing)
    if timing and not quiet:
        print(format_breakdown(timing), file=sys.stderr)
    try:
        from .study_report import write_report
        write_report(out)
    except Exception as exc:  # noqa: BLE001 - the tables are the result; the page is a convenience
        print(f"study: report not written: {type(exc).__name__}: {exc}", file=sys.stderr)
    if interrupted:
        print(f"\nstudy: interrupted; {len(ordered)} of {n} runs finished and kept in {out} "
              "(run the same command again to resume)", file=sys.stderr)
    return summary, interrupted
