# A real sequence: Debian's visp-images-data, ViSP-images/line/image.%04d.pgm (33 frames,
# 365x256, from 1): a straight edge between a bright and a dark region, seen by a moving
# camera; from frame 16 a second bright bar comes in on the right, parallel to it.
# The camera is NOT calibrated: px = py = 600 is a guess and (u0, v0) the image centre;
# the features (normalised) and the velocity depend on it, the tracking does not.
#   primservo run data/tasks/real_line.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/line/image.%04d.pgm --out out/real_line
# Reference (an independent OpenCV fit): data/reference/real_line.csv.
name: real-line
camera: {px: 600, py: 600, u0: 182.5, v0: 128, width: 365, height: 256}
scene:
  - {type: line, init: [[155, 52], [296, 227]]}   # on the edge in frame 1
desired_features: [0, 0]                          # rho, theta (deg): vertical through the centre
desired_depth: 1.0
control: {lambda: 0.5, dt: 0.04}
