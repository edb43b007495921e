"""Progress lines on stderr for the harness's long steps (generate, check, plot, view); ``quiet``
turns them off. stdout keeps only the results.

``Steps`` prints one line per named step with the time since the start; ``Counter`` one line per
tenth of a known total (frames rendered, log rows written) with an ETA; ``watch_rows`` runs a
function (a primservo process) in a thread and counts the rows of the log it writes.
"""
from __future__ import annotations

import sys
import threading
import time
from pathlib import Path


def _clock(seconds):
    return f"{int(seconds // 60)}m{int(seconds % 60):02d}s" if seconds >= 60 else f"{seconds:.1f} s"


class Steps:
    """``label [k/n] what (t s)`` per step."""

    def __init__(self, label, total, quiet=False, stream=None):
        self.label, self.total, self.k = label, total, 0
        self.quiet, self.stream, self.t0 = quiet, stream or sys.stderr, time.time()

    def step(self, what):
        self.k += 1
        if not self.quiet:
            self.stream.write(f"{self.label} [{self.k}/{self.total}] {what} ({_clock(time.time() - self.t0)})\n")
            self.stream.flush()


class Counter:
    """``label: done/total unit (p %), ETA`` each time another tenth of the total is done, and at the end."""

    def __init__(self, label, total, unit="", quiet=False, stream=None):
        self.label, self.total, self.unit = label, max(int(total), 1), unit
        self.quiet, self.stream, self.t0 = quiet, stream or sys.stderr, time.time()
        self.done, self.shown = 0, -1

    def update(self, done):
        self.done = min(int(done), self.total)
        tenth = 10 * self.done // self.total
        if self.quiet or tenth == self.shown or self.done == 0:
            return
        self.shown = tenth
        spent = time.time() - self.t0
        rest = spent / self.done * (self.total - self.done)
        tail = f"{_clock(spent)}" if self.done >= self.total else f"ETA {_clock(rest)}"
        self.stream.write(f"{self.label}: {self.done}/{self.total} {self.unit} ({100 * self.done // self.total} %), {tail}\n")
        self.stream.flush()

    def add(self, n=1):
        self.update(self.done + n)


def count_rows(csv_path):
    """Data rows written so far in a CSV with a header (0 when it does not exist yet)."""
    try:
        with open(csv_path, "rb") as fh:
            return max(fh.read().count(b"\n") - 1, 0)
    except OSError:
        return 0


def watch_rows(fn, csv_path, total, label, quiet=False, period=0.5, stream=None):
    """Run ``fn()`` in a thread while counting the rows of ``csv_path`` every ``period`` s;
    returns what ``fn`` returned (re-raises what it raised)."""
    if quiet:
        return fn()
    counter = Counter(label, total, "rows", stream=stream)
    box = {}

    def target():
        try:
            box["value"] = fn()
        except BaseException as exc:  # noqa: BLE001 - re-raised in the caller's thread
            box["error"] = exc

    worker = threading.Thread(target=target, daemon=True)
    worker.start()
    while worker.is_alive():
        worker.join(period)
        counter.update(count_rows(Path(csv_path)))
    if "error" in box:
        raise box["error"]
    counter.update(max(count_rows(Path(csv_path)), counter.done))
    return box.get("value")
