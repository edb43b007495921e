# Beyond the paper's experiments: the sphere of §4.2 drifts at (2, 1, 0) cm/s
# from iteration 50. The α-β filter estimates ∂e1/∂t (eq. 12–13), so the
# sphere stays centred instead of lagging by rate/λ. Remove `target_motion`
# to see the lag.
name: sphere-moving
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: sphere, center: [0, 0, 0], radius: 0.018}
pose:
  desired: [0, 0, 0.5, 0, 0, 0]
  initial: [0.04, -0.03, 0.62, 5, -8, 10]
control: {lambda: 1.0, interaction: desired, dt: 0.04, iterations: 400,
          target_motion: {alpha: 0.5, beta: 0.1, gamma: 0.0}}
target: {velocity: [0.02, 0.01, 0], from: 50}
tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5, ellipse_sample_step: 6}
render: {noise_sigma: 2.0, seed: 1}
