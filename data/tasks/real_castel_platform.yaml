# A real sequence: Debian's visp-images-data, ViSP-images/mbt-depth/castel/castel/
# image_%04d.pgm (30 frames, 640x480, from 0): a model castle on a table seen by a
# hand-held camera that moves slowly round it. The line is the front edge of the platform
# in front of the tower: its lit top (light) over its shaded front (dark); the edge is a
# painted model's, not straight to a pixel (the reference's own edge points lie up to
# 0.8 px off its fit).
# The camera is calibrated (mbt-depth/castel/chateau.xml).
#   primservo run data/tasks/real_castel_platform.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mbt-depth/castel/castel/image_%04d.pgm \
#     --first 0 --out out/real_castel_platform
# Reference (an independent OpenCV fit of the edge, `reference --edge`):
# data/reference/real_castel_platform.csv.
name: real-castel-platform
camera: {px: 615.1674804688, py: 615.1675415039, u0: 312.1889953613, v0: 243.4373779297, width: 640, height: 480}
scene:
  - {type: line, init: [[220, 375], [400, 326]]}   # on the platform's front edge in frame 0
desired_features: [0, 0]                            # rho, theta (deg): vertical through the centre
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
