# A real sequence: Debian's visp-images-data, ViSP-images/mbt-depth/castel/castel/
# image_%04d.pgm (30 frames, 640x480, from 0): a model castle seen by a hand-held camera.
# The line is the inner edge of a picture frame's left side, in the background at the left
# of the view, with the picture's flowers and a pair of scissors beside it.
# The camera is calibrated (mbt-depth/castel/chateau.xml). No reference: the flowers'
# edges beside it are taken by the reference maker; the tests check that it is followed
# on every frame without a jump.
#   primservo run data/tasks/real_castel_picture.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mbt-depth/castel/castel/image_%04d.pgm \
#     --first 0 --out out/real_castel_picture
name: real-castel-picture
camera: {px: 615.1674804688, py: 615.1675415039, u0: 312.1889953613, v0: 243.4373779297, width: 640, height: 480}
scene:
  - {type: line, init: [[45, 35], [66, 135]]}      # on the frame's inner edge in frame 0
desired_features: [0, 0]
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
