# The classic image-based visual servoing task (Corke's toolbox, Chaumette's
# tutorials): four points at the corners of a 20 cm square, features (x, y)
# of each with L of paper eq. (4). Eight features, rank 6: a rigid linkage.
# simulate draws each point as a 1 cm dark disc and tracks it as a dot (vpDot2).
name: points-ibvs
camera: {px: 800, py: 800, u0: 320, v0: 240, width: 640, height: 480}
scene:
  - {type: point, position: [-0.1, -0.1, 0]}
  - {type: point, position: [0.1, -0.1, 0]}
  - {type: point, position: [0.1, 0.1, 0]}
  - {type: point, position: [-0.1, 0.1, 0]}
pose:
  desired: [0, 0, 0.8, 0, 0, 0]
  initial: [0.05, -0.03, 1.0, 8, -6, 25]
control: {lambda: 1.0, interaction: desired, dt: 0.04, iterations: 300}
render: {noise_sigma: 2.0, seed: 1, background: 200}
