"""Fuzzing through the executable (issue 9): seeded mutations of every shipped
task through `linkage` (and a quarter of them through `simulate`, 3
iterations). Every exit is 0, 2 or 3; exit 2 is one line on stderr; a log
left by exit 0 or 3 holds finite velocities within control.max_velocity; no
crash, no hang. PRIMSERVO_FUZZ_CASES sets the number of mutations per task."""
import os

from primservo_harness import fuzz

from conftest import TASKS

# Each case is a process start (0.1-0.5 s: ViSP brings 270 shared libraries), so
# 20 a task here; tests/cpp/test_fuzz_in_process.cpp runs 300 a task in-process
# and scripts/fuzz.py the long runs.
CASES_PER_TASK = int(os.environ.get("PRIMSERVO_FUZZ_CASES", "20"))


def test_mutated_shipped_tasks_keep_the_contract(primservo_exe):
    report = fuzz.fuzz(primservo_exe, TASKS, CASES_PER_TASK, seed=9, simulate_every=4)
    problems = [f"{o.command} [{o.case.mutation}] -> {o.exit}: {o.problem}" for o in report.problems]
    assert not problems, f"{len(problems)} of {len(report.outcomes)} cases broke the contract:\n" + "\n".join(problems[:20])
    counts = report.counts()
    # The mutations reach both the checks and the loop: some are refused, some run.
    assert counts["linkage"].get("2", 0) > 0 and counts["linkage"].get("0", 0) > 0, counts
    assert counts["simulate"].get("2", 0) > 0 and counts["simulate"].get("0", 0) > 0, counts


def test_mutations_are_reproducible():
    text = TASKS[0].read_text()
    a = fuzz.mutations(text, 20, seed=3)
    b = fuzz.mutations(text, 20, seed=3)
    assert [c.text for c in a] == [c.text for c in b]
    assert len({c.text for c in a}) > 15  # and they differ from each other
