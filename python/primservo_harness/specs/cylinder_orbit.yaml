# 500 frames around the paper's cylinder: approach, orbit, shake.
name: cylinder-orbit
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 0.8}
pose:
  desired: [0, 0, 1, 0, 0, 0]
  initial: [0.08, 0.02, 1.25, 4, 8, 6]
control: {lambda: 0.5, interaction: desired, dt: 0.04}
trajectory:
  segments:
    - {type: approach, frames: 150, to: [0, 0, 1, 0, 0, 0]}
    - {type: orbit, frames: 250, axis: [0, 1, 0], center: [0, 0, 0], angle: 40}
    - {type: shake, frames: 99, amplitude: [0.004, 0.004, 0.004, 0.8, 0.8, 0.8], frequency: 1.0}
render: {noise_sigma: 2.0, blur_sigma: 0.6, light_gradient: 40, seed: 1}
