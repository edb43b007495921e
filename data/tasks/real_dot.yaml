# A real sequence: Debian's visp-images-data, ViSP-images/mire-2/image.%04d.pgm (501
# frames, 384x288, from 1): the small white dot at the bottom left of the dark square on a
# hand-held box (semi-axes 4-11 px as the box tilts), tracked as an ellipse; the box jerks
# 12 px in one frame out of rest (frame 201) and stops short after a jerk (frame 334).
# The camera is NOT calibrated: px = py = 600 is a guess and (u0, v0) the image centre;
# the features (normalised) and the velocity depend on it, the tracking does not.
#   primservo run data/tasks/real_dot.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mire-2/image.%04d.pgm --out out/real_dot
# Reference (an independent OpenCV fit): data/reference/real_dot.csv.
name: real-dot
camera: {px: 600, py: 600, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: ellipse, init: [[90, 260], [85, 266], [89, 272], [96, 272], [101, 266], [97, 260]]}  # frame 1
desired_features: [0, 0, 0.0025, 0, 0.0025]       # x, y, n20, n11, n02: a circle of 60 px at the centre
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
