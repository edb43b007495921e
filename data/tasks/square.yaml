# The paper's introduction: the four edge lines of a square realise a rigid
# linkage, so the camera converges to the desired pose in all six d.o.f.
name: square-rigid
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: square, center: [0, 0, 0], normal: [0, 0, 1], side: 0.2}
pose:
  desired: [0, 0, 0.8, 0, 0, 20]          # rotated 20° about the optical axis: no edge is horizontal
  initial: [0.05, -0.03, 1.0, 8, -6, 35]
control: {lambda: 1.0, interaction: desired, dt: 0.04, iterations: 400}
tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5}
render: {noise_sigma: 2.0, seed: 1}
