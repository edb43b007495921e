# The paper's §4.1 experiment as a task file (λ = 1: with 0.5 the loop is still at 7e-3 at it. 200).
name: paper-cylinder
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 0.8}
pose:
  desired: [0, 0, 1, 0, 0, 0]
  initial: [0.1, 0.05, 1.3, 10, 20, 15]
control: {lambda: 1.0, interaction: desired, dt: 0.04, iterations: 630}
secondary:
  - {axis: vx, velocity: 0.05, from: 200, to: 380}
  - {axis: vx, velocity: -0.05, from: 420, to: 630}
tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5}
render: {noise_sigma: 2.0, seed: 1}
