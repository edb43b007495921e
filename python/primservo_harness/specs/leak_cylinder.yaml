# Point 4 of issue 12: how much the secondary motion leaks into the image error under a calibration
# error g = (1 + focal error)/(1 + radius error), and what the paper offers against it: L at s_d
# (as shipped), L at the current features with the depth reconstructed from the image and the
# radius (interaction: current), and the ∂ê1/∂t estimate of eq. 13 (control.target_motion), which
# sees the leak as a drift of e1. The paper's schedule from the task's start pose; each segment's
# steady error is in runs/*/run/summary.json, phases[1:].steady_err_norm.
task: ../../../data/tasks/cylinder.yaml
runs: 1
grid:
  calibration.focal: [-0.1, 0, 0.1]
  calibration.radius: [-0.1, 0, 0.1]
  control.interaction: [desired, current]
  control.target_motion: [null, {alpha: 0.5, beta: 0.1, gamma: 0.0}]
