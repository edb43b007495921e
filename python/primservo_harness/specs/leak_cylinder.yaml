# Point 4 of issue 12: the leak of the secondary motion into the image error under calibration
# error g = (1 + focal error)/(1 + radius error). The paper's schedule from the task's start pose,
# over a grid of g; run it three times, as shipped (L at s_d), with `control.interaction: current`
# and with `control.target_motion` (the ∂ê1/∂t estimate of eq. 13), e.g. by `--out` folders and
# `set:` edits; summary.json "phases" give each segment's steady_err_norm.
task: ../../../data/tasks/cylinder.yaml
runs: 1
grid:
  calibration.focal: [-0.1, 0, 0.1]
  calibration.radius: [-0.1, 0, 0.1]
