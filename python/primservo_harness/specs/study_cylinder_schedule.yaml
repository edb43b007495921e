# The paper's cylinder task with its secondary schedule (+5 cm/s on [200, 380), -5 cm/s on
# [420, 630) along x): the vision phase and each segment judged apart (summary.json "phases").
# The same start, calibration and noise distributions as study_cylinder.yaml; 1000 draws.
# With the ∂ê1/∂t estimate of eq. 13 on (control.target_motion): when the depth in L is not the
# true distance the paper's free motion is not free in the world and the segments otherwise leak
# into the image error, above the paper's 2e-3 (README, "The leak"). Gains α = 0.8, β = 0.5
# (β ≈ α²/(2 − α)): with the first shipped 0.5, 0.1 the estimate learnt the drift too slowly and
# the error peaked above 2e-3 3-10 iterations into a segment in 24 % of the draws (README,
# "Studies: what the shipped ones say").
# ViSP's adaptive gain λ(‖e‖∞) = 3 exp(−33 ‖e‖∞) + 1 (vpAdaptiveGain 4, 1, slope 100): λ ≈ 1, the
# paper's, while the error is large (the vision phase's first steps), 4 once it is small (the
# segments). Under a depth error in L a segment starts up to 25 % fast and the trajectory cost's
# position term (eq. 19, gain λ) brings the speed back; at λ = 1 the lead gained meanwhile kept
# the segment's mean speed up to 3 % high (76/1000 draws outside the paper's 2 %), at λ(0) = 4 it
# is a quarter of that (README, "Studies: what the shipped ones say").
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
set:
  control.target_motion: {alpha: 0.8, beta: 0.5, gamma: 0.0}
  control.lambda: {zero: 4.0, infinity: 1.0, slope: 100.0}
parameters:
  render.noise_sigma: {uniform: [0, 4]}
report: {map: [calibration.focal, calibration.radius]}
