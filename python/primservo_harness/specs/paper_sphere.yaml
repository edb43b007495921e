# The paper's §4.2 experiment as a task file.
name: paper-sphere
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: sphere, center: [0, 0, 0], radius: 0.018}
pose:
  desired: [0, 0, 0.5, 0, 0, 0]
  initial: [0.03, -0.02, 0.7, 5, -5, 10]
control: {lambda: 1.0, interaction: desired, dt: 0.04, iterations: 300}
tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5}
render: {noise_sigma: 2.0, seed: 1}
