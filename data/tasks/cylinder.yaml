# Paper §4.1 (Fig. 2): position the camera 1 m from a cylinder of radius 4 cm
# so that it appears centred and vertical, then turn around it with the
# secondary task: vx = +5 cm/s on iterations [200, 380), −5 cm/s on [420, 630).
name: cylinder-fig2
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 2.0}   # long enough that its ends stay out of view
pose:
  desired: [0, 0, 1, 0, 0, 0]              # cdMo: axis along the camera's y, 1 m ahead
  initial: [0.06, 0.02, 1.25, 6, 12, 10]   # cMo at iteration 0
control: {lambda: 1.0, interaction: desired, dt: 0.04, iterations: 630}
secondary:
  - {axis: vx, velocity: 0.05, from: 200, to: 380}
  - {axis: vx, velocity: -0.05, from: 420, to: 630}
tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5}
render: {noise_sigma: 2.0, seed: 1}
