# The paper's first primitive: one straight line, (rho, theta) of eq. (4)'s
# line in the image. Two features constrain two of the six d.o.f.: the
# virtual linkage leaves four free motions. simulate draws the line as the
# straight edge of a half-plane (grey 200 on the background's 60) facing the
# desired camera; `half_plane: [x, y, z]` would say on which side it lies.
name: line-edge
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: line, point: [0.05, 0, 0], direction: [0.1736482, 0.9848078, 0]}   # 10° off the vertical
pose:
  desired: [0, 0, 1, 0, 0, 0]
  initial: [0.03, 0.02, 1.15, 4, 8, 6]
control: {lambda: 1.0, interaction: desired, dt: 0.04, iterations: 200}
tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5}
render: {noise_sigma: 2.0, seed: 1}
