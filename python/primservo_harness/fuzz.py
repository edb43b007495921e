"""Fuzzing primservo with mutated task files (issue 9): seeded mutations of a
task, each run through the executable and judged by the contract of
ARCHITECTURE.md and the README:

- the exit status is 0, 2 or 3 (never a signal, never 1, never a hang);
- exit 2 is one line on stderr and nothing on stdout;
- ``linkage --json`` with exit 0 prints one JSON object;
- ``simulate`` with exit 0 or 3 leaves a log whose sent velocities
  ``v_x..w_z`` are finite and within ``control.max_velocity``.

``tests/python/test_fuzz.py`` runs a few hundred cases per shipped task;
``scripts/fuzz.py`` the long run whose counts the README reports.
"""
from __future__ import annotations

import copy
import json
import random
import shutil
import subprocess
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .logs import LogError, read_log_csv

SPECIAL_VALUES = [float("nan"), float("inf"), float("-inf"), 0, 0.0, -1, -1e-9, 1e300, -1e300, 1e-300, 5_000_000_000,
                  "abc", None, [], {}, [1, 2], True, "auto", 180, 1e4]
TEXT_MUTATIONS = ("duplicate_line", "second_document", "custom_tag", "control_char", "bad_utf8", "truncate",
                  "flip_byte", "delete_line", "long_list")
VELOCITY = ["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]
HANG_TIMEOUT_S = 60


@dataclass
class Case:
    """One mutated task: its text and what was done to it."""
    text: bytes
    mutation: str


@dataclass
class Outcome:
    case: Case
    command: str
    exit: int | str          # exit status, or "crash (signal N)" / "hang"
    problem: str = ""        # empty: the contract held


@dataclass
class Report:
    outcomes: list = field(default_factory=list)

    def counts(self):
        """{command: {exit class: count}} and the problems."""
        table = {}
        for o in self.outcomes:
            table.setdefault(o.command, {}).setdefault(str(o.exit), 0)
            table[o.command][str(o.exit)] += 1
        return table

    @property
    def problems(self):
        return [o for o in self.outcomes if o.problem]

    @property
    def crashes(self):
        return [o for o in self.outcomes if str(o.exit).startswith("crash")]

    @property
    def hangs(self):
        return [o for o in self.outcomes if o.exit == "hang"]


# --- mutations -------------------------------------------------------------

def _leaves(node, path=()):
    """Paths of every value in a nested dict/list (containers included)."""
    yield path
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, path + (i,))


def _get(node, path):
    for p in path:
        node = node[p]
    return node


def _set(root, path, value):
    _get(root, path[:-1])[path[-1]] = value


def _structural(raw, rng):
    """Mutates one value of the parsed task; returns a description."""
    paths = [p for p in _leaves(raw) if p]
    path = rng.choice(paths)
    value = _get(raw, path)
    where = ".".join(str(p) for p in path)
    kind = rng.random()
    if isinstance(value, (int, float)) and not isinstance(value, bool) and kind < 0.45:
        if kind < 0.25:  # a plausible change: the loop runs and must stay safe
            new = value * (1 + rng.gauss(0, 0.3)) + rng.gauss(0, 0.01)
        else:
            new = value * 10 ** rng.randint(-6, 6) * rng.choice((1, -1))
        _set(raw, path, type(value)(new) if isinstance(value, float) else new)
        return f"scale {where}"
    if kind < 0.75:
        _set(raw, path, copy.deepcopy(rng.choice(SPECIAL_VALUES)))
        return f"special {where}"
    parent = _get(raw, path[:-1])
    if kind < 0.85:
        del parent[path[-1]]
        return f"delete {where}"
    if isinstance(value, list) and kind < 0.95:
        if value and rng.random() < 0.5:
            value.pop(rng.randrange(len(value)))
            return f"shorten {where}"
        value.append(copy.deepcopy(value[0]) if value else 0)
        return f"lengthen {where}"
    if isinstance(parent, dict):
        parent[rng.choice(("colour", "radius", "lambda", "init", "type"))] = rng.choice(SPECIAL_VALUES)
        return f"add key beside {where}"
    return f"keep {where}"


def _textual(text, rng):
    """Mutates the YAML text itself (what a parse cannot express); returns (bytes, description)."""
    kind = rng.choice(TEXT_MUTATIONS)
    lines = text.split(b"\n")
    i = rng.randrange(len(lines))
    if kind == "duplicate_line":
        lines.insert(i, lines[i])
    elif kind == "second_document":
        lines += [b"---", b"name: second"]
    elif kind == "custom_tag":
        lines[i] = lines[i].replace(b": ", b": !custom ", 1)
    elif kind == "control_char":
        pos = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:pos] + bytes([rng.choice((1, 7, 8, 27, 127))]) + lines[i][pos:]
    elif kind == "bad_utf8":
        pos = rng.randrange(len(lines[i]) + 1)
        lines[i] = lines[i][:pos] + b"\xff\xfe" + lines[i][pos:]
    elif kind == "truncate":
        return text[: rng.randrange(len(text))], "truncate"
    elif kind == "flip_byte":
        data = bytearray(text)
        pos = rng.randrange(len(data))
        data[pos] = rng.randrange(256)
        return bytes(data), "flip byte"
    elif kind == "delete_line":
        del lines[i]
    elif kind == "long_list":
        lines.append(b"desired_features: [" + b",".join([b"0"] * rng.choice((100, 20000, 200000))) + b"]")
    return b"\n".join(lines), kind.replace("_", " ")


def mutations(task_text, count, seed):
    """`count` mutated versions of `task_text` (str), the same for the same seed."""
    rng = random.Random(seed)
    base = yaml.safe_load(task_text)
    cases = []
    for _ in range(count):
        raw = copy.deepcopy(base)
        descriptions = [_structural(raw, rng) for _ in range(rng.choice((1, 1, 1, 2, 3)))]
        text = yaml.safe_dump(raw, sort_keys=False, allow_unicode=True).encode()
        if rng.random() < 0.3:
            text, what = _textual(text, rng)
            descriptions.append(what)
        cases.append(Case(text, "; ".join(descriptions)))
    return cases


# --- running and judging ---------------------------------------------------

def _run(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, timeout=HANG_TIMEOUT_S, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None


def _exit_class(proc):
    if proc is None:
        return "hang"
    if proc.returncode < 0:
        return f"crash (signal {-proc.returncode})"
    return proc.returncode


def _message_problem(proc):
    err = proc.stderr.decode(errors="replace")
    if err.count("\n") != 1 or not err.endswith("\n"):
        return f"exit 2 with {err.count(chr(10))} stderr lines: {err[:300]!r}"
    if proc.stdout:
        return f"exit 2 wrote to stdout: {proc.stdout[:200]!r}"
    return ""


def _log_problem(out_dir):
    try:
        cols = read_log_csv(Path(out_dir) / "log.csv")
    except LogError as exc:
        return f"no readable log: {exc}"
    try:
        summary = json.loads((Path(out_dir) / "summary.json").read_text())
        v_max, w_max = summary["control"]["max_velocity_m_s"], summary["control"]["max_velocity_rad_s"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return f"no readable summary: {exc}"
    v = np.column_stack([cols[k] for k in VELOCITY]) if all(k in cols for k in VELOCITY) else None
    if v is None:
        return "log without v_x..w_z"
    if not np.all(np.isfinite(v)):
        return "non-finite velocity sent"
    limit = np.array([v_max] * 3 + [w_max] * 3) * (1 + 1e-9)
    if np.any(np.abs(v) > limit):
        return "velocity beyond control.max_velocity"
    return ""


def judge_linkage(exe, case, work):
    task = Path(work) / "task.yaml"
    task.write_bytes(case.text)
    proc = _run([str(exe), "linkage", str(task), "--json"])
    outcome = Outcome(case, "linkage", _exit_class(proc))
    if proc is None or proc.returncode < 0:
        outcome.problem = str(outcome.exit)
    elif proc.returncode not in (0, 2, 3):
        outcome.problem = f"exit {proc.returncode}: {proc.stderr.decode(errors='replace')[:300]!r}"
    elif proc.returncode == 2:
        outcome.problem = _message_problem(proc)
    elif proc.returncode == 0:
        try:
            json.loads(proc.stdout)
        except ValueError:
            outcome.problem = f"linkage --json printed no JSON: {proc.stdout[:200]!r}"
    return outcome


def judge_simulate(exe, case, work, iterations=3):
    task = Path(work) / "task.yaml"
    task.write_bytes(case.text)
    out = Path(work) / "out"
    proc = _run([str(exe), "simulate", str(task), "--out", str(out), "--iterations", str(iterations), "-q", "--force"])
    outcome = Outcome(case, "simulate", _exit_class(proc))
    if proc is None or proc.returncode < 0:
        outcome.problem = str(outcome.exit)
    elif proc.returncode not in (0, 2, 3):
        outcome.problem = f"exit {proc.returncode}: {proc.stderr.decode(errors='replace')[:300]!r}"
    elif proc.returncode == 2:
        outcome.problem = _message_problem(proc)
    else:
        outcome.problem = _log_problem(out)
    return outcome


def fuzz(exe, task_paths, cases_per_task, seed=1, simulate_every=3, workers=2, iterations=3, on_result=None):
    """Runs `cases_per_task` mutations of each task through `linkage` and every
    `simulate_every`-th one through `simulate` too; returns a Report.
    `on_result(outcome, done, total)` is called after each run (progress)."""
    jobs = []
    for t, path in enumerate(task_paths):
        text = Path(path).read_text()
        for k, case in enumerate(mutations(text, cases_per_task, seed * 1000 + t)):
            jobs.append(("linkage", case))
            if simulate_every and k % simulate_every == 0:
                jobs.append(("simulate", case))

    def one(job):
        command, case = job
        work = tempfile.mkdtemp(prefix="primservo_fuzz_")
        try:
            if command == "linkage":
                return judge_linkage(exe, case, work)
            return judge_simulate(exe, case, work, iterations)
        finally:
            shutil.rmtree(work, ignore_errors=True)

    report = Report()
    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        for outcome in pool.map(one, jobs):
            report.outcomes.append(outcome)
            if on_result:
                on_result(outcome, len(report.outcomes), len(jobs))
    return report
