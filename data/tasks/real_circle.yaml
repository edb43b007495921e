# A real sequence: Debian's visp-images-data, ViSP-images/mire-2/image.%04d.pgm (501
# frames, 384x288, from 1): a hand-held box whose top is a dark square with a large white
# disc (tracked here, an ellipse in the image) and four small ones, in front of a cluttered
# scene; the box turns, tilts and moves the disc's image up to 10 px a frame.
# The camera is NOT calibrated: px = py = 600 is a guess and (u0, v0) the image centre;
# the features (normalised) and the velocity depend on it, the tracking does not.
#   primservo run data/tasks/real_circle.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mire-2/image.%04d.pgm --out out/real_circle
# Reference (an independent OpenCV fit): data/reference/real_circle.csv.
name: real-circle
camera: {px: 600, py: 600, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: ellipse, init: [[155, 190], [131, 204], [137, 228], [162, 235], [187, 224], [184, 199]]}  # frame 1
desired_features: [0, 0, 0.0025, 0, 0.0025]       # x, y, n20, n11, n02: a circle of 60 px at the centre
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
