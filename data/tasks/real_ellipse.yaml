# A real sequence: Debian's visp-images-data, ViSP-images/ellipse-1/image.%04d.pgm (50
# frames, 365x256, from 1): a bright ellipse on a dark background, cut by the image border
# (right, then top and bottom) while the camera moves.
# The camera is NOT calibrated: px = py = 600 is a guess and (u0, v0) the image centre;
# the features (normalised) and the velocity depend on it, the tracking does not.
#   primservo run data/tasks/real_ellipse.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/ellipse-1/image.%04d.pgm --out out/real_ellipse
# Reference (an independent OpenCV fit): data/reference/real_ellipse.csv.
name: real-ellipse
camera: {px: 600, py: 600, u0: 182.5, v0: 128, width: 365, height: 256}
scene:
  - {type: ellipse, init: [[247, 37], [107, 93], [43, 153], [125, 240], [265, 219], [335, 189]]}  # frame 1
desired_features: [0, 0, 0.0025, 0, 0.0025]       # x, y, n20, n11, n02: a circle of 60 px at the centre
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
