# The paper's cylinder task with its secondary schedule (+5 cm/s on [200, 380), -5 cm/s on
# [420, 630) along x): the vision phase and each segment judged apart (summary.json "phases").
# The same start, calibration and noise distributions as study_cylinder.yaml; 1000 draws.
task: ../../../data/tasks/cylinder.yaml
runs: 1000
seed: 2027
start:
  lateral: {uniform: [0, 0.12]}
  depth_factor: {uniform: [0.8, 1.4]}
  pan: {normal: [0, 5]}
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
report: {map: [calibration.focal, calibration.radius]}
