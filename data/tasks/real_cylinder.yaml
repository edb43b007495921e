# A real sequence: Debian's visp-images-data, ViSP-images/mbt/cube/image%04d.pgm (218
# frames, 640x480, from 0): a grey tube 4 cm in radius standing on a table beside a cube,
# seen by a camera that moves round it; a hand and a dark sleeve come up against the tube's
# left limb from frame 60, and late in the sequence the cube's textured side comes up against
# its right limb.
# The camera is calibrated (ViSP-images/mbt/cube.xml) and the tube's radius is that of
# ViSP's model of the scene (mbt/cube_and_cylinder.cao); its axis in the scene frame below
# is that model's too (the init points decide where it is tracked).
#   primservo run data/tasks/real_cylinder.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mbt/cube/image%04d.pgm --out out/real_cylinder
# Reference (an independent OpenCV fit of each limb): data/reference/real_cylinder.csv.
name: real-cylinder
camera: {px: 547.7367575, py: 542.0744058, u0: 338.7036994, v0: 234.5083345, width: 640, height: 480}
scene:
  - type: cylinder
    axis: [0, 0, 1]
    point: [-0.17, -0.03, 0]
    radius: 0.04
    init: [[204.6, 210], [181.6, 100], [284.5, 205], [277.4, 100]]   # two points on each limb in frame 0
desired_features: [-0.08, 0, -0.08, 180]   # rho1, theta1 (deg), rho2, theta2: upright, centred, 0.5 m away
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
