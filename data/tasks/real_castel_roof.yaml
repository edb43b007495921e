# A real sequence: Debian's visp-images-data, ViSP-images/mbt-depth/castel/castel/
# image_%04d.pgm (30 frames, 640x480, from 0): a model castle seen by a hand-held camera.
# The line is the front edge of the tower's roof, a thin lit ridge (3 px) between two dark
# surfaces; 20 px above it the roof's bricks make another edge of much the same contrast,
# and a search wide enough takes part of the sites there.
# The camera is calibrated (mbt-depth/castel/chateau.xml). No reference: a ridge has no
# side to segment; the tests check that it is followed on every frame without a jump.
#   primservo run data/tasks/real_castel_roof.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mbt-depth/castel/castel/image_%04d.pgm \
#     --first 0 --out out/real_castel_roof
name: real-castel-roof
camera: {px: 615.1674804688, py: 615.1675415039, u0: 312.1889953613, v0: 243.4373779297, width: 640, height: 480}
scene:
  - {type: line, init: [[340, 69], [444, 90]]}     # on the roof's front edge in frame 0
desired_features: [0, 0]
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
