# Robustness of the paper's sphere task (r = 1.8 cm at 50 cm): start poses, calibration (focal,
# principal point, radius, depth in L) and image noise; 1000 draws, the sphere fully in view at
# iteration 0 (redrawn otherwise). 400 iterations: an underestimated depth in L slows it down.
task: ../../../data/tasks/sphere.yaml
runs: 1000
seed: 2028
iterations: 400
start:
  lateral: {uniform: [0, 0.08]}
  depth_factor: {uniform: [0.8, 1.4]}
  pan: {normal: [0, 4]}
  tilt: {normal: [0, 4]}
  roll: {uniform: [-30, 30]}
visibility: {margin_px: 10, max_redraws: 200}
calibration:
  focal: {normal: [0, 0.03]}
  principal_point: {normal: [0, 5]}
  radius: {normal: [0, 0.05]}
  depth: {loguniform: [0.75, 1.33]}
parameters:
  render.noise_sigma: {uniform: [0, 4]}
report: {map: [start.depth_factor, calibration.depth]}
