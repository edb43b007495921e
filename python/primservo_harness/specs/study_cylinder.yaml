# Robustness of the paper's cylinder task, vision phase only (no secondary schedule): where the
# robot may start, with what calibration, under image noise. 1000 seeded draws; a draw whose
# cylinder is not fully in view at iteration 0 is redrawn (and counted).
task: ../../../data/tasks/cylinder.yaml
runs: 1000
seed: 2026
iterations: 250
set: {secondary: []}
start:
  lateral: {uniform: [0, 0.12]}        # m, sideways in the desired image plane, any direction
  depth_factor: {uniform: [0.8, 1.4]}  # distance to the axis × this
  pan: {normal: [0, 5]}                # deg, about the camera's own centre
  tilt: {normal: [0, 5]}
  roll: {uniform: [-30, 30]}
visibility: {margin_px: 10, max_redraws: 200}
calibration:
  focal: {normal: [0, 0.03]}
  principal_point: {normal: [0, 5]}
  radius: {normal: [0, 0.05]}
  depth: {loguniform: [0.75, 1.33]}
parameters:
  render.noise_sigma: {uniform: [0, 4]}
report: {map: [start.depth_factor, start.pan]}
