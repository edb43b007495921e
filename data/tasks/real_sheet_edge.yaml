# A real sequence: Debian's visp-images-data, ViSP-images/mbt/cube/image%04d.pgm (218
# frames of 640x480 from 0, a hand-held calibrated camera, mbt/cube.xml). The line is the
# lower edge of the sheet of paper under the cube: white on a white table, a step of about
# ten grey levels, which the detector's default thresholds do not find (`init: {auto: true,
# near: [[350, 375]]}` finds it at lowered ones). Its reference, made by `reference --edge
# --faint` (data/reference/real_sheet_edge.csv), is for frames 0-170: later the edge is
# short beside the cube, whose edges the reference's edge pixels take.
#   primservo run data/tasks/real_sheet_edge.yaml \
#     --images /usr/share/visp-images-data/ViSP-images/mbt/cube/image%04d.pgm \
#     --first 0 --last 170 --out out/real_sheet_edge
name: real-sheet-edge
camera: {px: 547.7367575, py: 542.0744058, u0: 338.7036994, v0: 234.5083345, width: 640, height: 480}
scene:
  - {type: line, init: [[285, 413], [420, 335]]}   # on the sheet's lower edge in frame 0
desired_features: [0, 0]
desired_depth: 0.5
control: {lambda: 0.5, dt: 0.04}
