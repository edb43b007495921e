#!/usr/bin/env python3
"""The long fuzz run of issue 9, outside CI: CASES mutated task files (split
over the shipped tasks) through `primservo linkage`, every Nth also through
`primservo simulate` (3 iterations). Prints the counts the README's
"Reliability" section reports: cases, exits by class, crashes, hangs, and
every broken contract (exit status 1 when there is one).

  .venv/bin/python scripts/fuzz.py [--cases 10000] [--seed 1] [--workers 2] [--primservo build/primservo]
  .venv/bin/python scripts/fuzz.py --in-process [--cases 10000]

Each case through the executable is a process start (0.1-0.5 s on a busy
two-core machine); --in-process runs the C++ fuzz test (tests/cpp/
test_fuzz_in_process.cpp: runCli() in one process, every 4th case through
simulate too) with CASES / (number of shipped tasks) mutations per task, in about a minute.
"""
import argparse
import json
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

from primservo_harness import fuzz  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=10000, help="mutated task files in all (default 10000)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--simulate-every", type=int, default=5, help="every Nth case also through simulate")
    parser.add_argument("--primservo", default=str(REPO / "build" / "primservo"))
    parser.add_argument("--report", help="write every broken contract as JSON here")
    parser.add_argument("--in-process", action="store_true", help="run build/tests/test_fuzz_in_process instead")
    args = parser.parse_args()

    tasks = sorted((REPO / "data" / "tasks").glob("*.yaml"))
    if args.in_process:
        import os
        import subprocess
        env = dict(os.environ, PRIMSERVO_FUZZ_CASES_PER_TASK=str(-(-args.cases // len(tasks))))
        return subprocess.run([str(REPO / "build" / "tests" / "test_fuzz_in_process")], env=env).returncode

    per_task = -(-args.cases // len(tasks))
    start = time.time()
    def progress(outcome, done, total):
        if outcome.problem:
            print(f"  broken: {outcome.command} [{outcome.case.mutation}] -> {outcome.exit}: {outcome.problem}", flush=True)
        if done % 500 == 0 or done == total:
            print(f"  {done}/{total} runs, {time.time() - start:.0f} s", flush=True)

    report = fuzz.fuzz(args.primservo, tasks, per_task, seed=args.seed, simulate_every=args.simulate_every,
                       workers=args.workers, on_result=progress)
    cases = per_task * len(tasks)
    print(f"{cases} mutated task files ({per_task} of each of {len(tasks)} shipped tasks), seed {args.seed}, "
          f"{time.time() - start:.0f} s")
    for command, exits in sorted(report.counts().items()):
        total = sum(exits.values())
        print(f"  {command:<9} {total:>6} runs: " + ", ".join(f"exit {k}: {v}" for k, v in sorted(exits.items())))
    print(f"  crashes: {len(report.crashes)}, hangs: {len(report.hangs)}, broken contracts: {len(report.problems)}")
    for o in report.problems[:30]:
        print(f"    {o.command} [{o.case.mutation}] -> {o.exit}: {o.problem}")
    if args.report:
        Path(args.report).write_text(json.dumps([{"command": o.command, "mutation": o.case.mutation, "exit": str(o.exit),
                                                  "problem": o.problem, "task": o.case.text.decode(errors="replace")}
                                                 for o in report.problems], indent=1))
    return 1 if report.problems else 0


if __name__ == "__main__":
    sys.exit(main())
