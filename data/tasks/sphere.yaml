# Paper §4.2 (Fig. 3): position the camera 50 cm from a sphere of radius
# 1.8 cm so that it appears as a centred circle; no secondary task.
name: sphere-fig3
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: sphere, center: [0, 0, 0], radius: 0.018}
pose:
  desired: [0, 0, 0.5, 0, 0, 0]
  initial: [0.04, -0.03, 0.62, 5, -8, 10]
control: {lambda: 0.5, interaction: desired, dt: 0.04, iterations: 300}
tracker: {range: 10, threshold: 15000, sample_step: 5, mask_size: 5, ellipse_sample_step: 6}
render: {noise_sigma: 2.0, seed: 1}
