"""The paper's Fig. 2 from Python: the cylinder task of §4.1 in closed loop, then its panels.

    .venv/bin/python python/examples/fig2_cylinder.py [OUT]      (default out/fig2)
"""
import sys
from pathlib import Path

import primservo
from primservo_harness.plot import plot_run

task_file = Path(__file__).resolve().parents[2] / "data" / "tasks" / "cylinder.yaml"
out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/fig2")
result = primservo.simulate(primservo.Task.load(task_file), out=out)
s = result.summary
print(f"{s['name']}: converged={s['converged']} at iteration {s['convergence_iteration']}, "
      f"final |s - s_d| = {s['final_err_norm']:.2e}")
paths, _, _ = plot_run(out, task=task_file)
print("figure:", *paths)
