# A real sequence: Debian's visp-images-data, ViSP-images/mbt-depth/castel/castel/
# image_%04d.pgm (30 frames, 640x480, from 0): a model castle seen by a hand-held camera.
# The ellipse is the round port on the tower's front, found by automatic detection near a
# pixel of it: a light disc (13 x 12 px in semi-axes) in a dark ring on a grey plate, lit
# from the upper right. The camera is calibrated (mbt-depth/castel/chateau.xml). No
# reference: a threshold joins the disc to the plate where the light falls on the ring;
# the tests check that it is followed on every frame without a jump or a change of size.
#   primservo run data/tasks/real_castel_port.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mbt-depth/castel/castel/image_%04d.pgm \
#     --first 0 --out out/real_castel_port
name: real-castel-port
camera: {px: 615.1674804688, py: 615.1675415039, u0: 312.1889953613, v0: 243.4373779297, width: 640, height: 480}
scene:
  - {type: ellipse, init: {auto: true, near: [[490, 149]]}}
desired_features: [0, 0, 0.0001, 0, 0.0001]   # x, y, n20, n11, n02: centred, 12 px in radius
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
