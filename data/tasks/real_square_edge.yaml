# A real sequence: Debian's visp-images-data, ViSP-images/mire-2/image.%04d.pgm (501
# frames, 384x288, from 1): the left side of the dark square on top of a hand-held box
# (dark square, light box), followed as a line while the box turns and tilts; at times only
# 75 px of it are straight in view between the square's corners.
# The camera is NOT calibrated: px = py = 600 is a guess and (u0, v0) the image centre;
# the features (normalised) and the velocity depend on it, the tracking does not.
#   primservo run data/tasks/real_square_edge.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mire-2/image.%04d.pgm --out out/real_square_edge
# Reference (an independent OpenCV fit of the dark side): data/reference/real_square_edge.csv.
name: real-square-edge
camera: {px: 600, py: 600, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: line, init: [[53, 180], [55, 270]]}   # on the square's left side in frame 1
desired_features: [0, 0]                          # rho, theta (deg): vertical through the centre
desired_depth: 1.0
control: {lambda: 0.5, dt: 0.04}
