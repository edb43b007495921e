# A real sequence: Debian's visp-images-data, ViSP-images/cube/image.%04d.pgm (80 frames,
# 384x288, from 0): one of the white dots on a dark cube face (6-7 px across) in front of a
# comic page, tracked as an ellipse while the cube turns.
# The camera is NOT calibrated: px = py = 600 is a guess and (u0, v0) the image centre;
# the features (normalised) and the velocity depend on it, the tracking does not.
#   primservo run data/tasks/real_cube_dot.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/cube/image.%04d.pgm --out out/real_cube_dot
# Reference (an independent OpenCV fit): data/reference/real_cube_dot.csv.
name: real-cube-dot
camera: {px: 600, py: 600, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: ellipse, init: [[207, 83], [206, 85], [206, 87], [208, 88], [210, 88], [211, 86]]}  # frame 0
desired_features: [0, 0, 0.0025, 0, 0.0025]       # x, y, n20, n11, n02: a circle of 60 px at the centre
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
