# Hand-held camera (25 Hz) in front of the edge of a bright board, a bright bar 4 cm wide
# parallel to it 11.5 cm away (a distractor with the same contrast on its far side): near the
# right border the camera overshoots and turns back (frame 24) and the constant-velocity
# prediction leaves the view while the edge is still in it; from frame 31 the bar's far edge
# passes where the edge was at frame 23. The edge was lost at frame 24 and the bar's edge,
# which within a few pixels across it looks like the board's, taken at frame 31 (58 px off
# to the end). Now the edge is searched where it was and kept because it looks like itself
# over its template's width; nothing may be tracked on the bar.
# tests/python/test_handheld_turns.py runs `primservo run` on it with the default settings.
name: handheld-line-bar-in-its-place
camera: {px: 480, py: 480, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: line, point: [0, 0, 0], direction: [0.15, 1, 0]}
pose:
  desired: [0, 0, 1, 0, 0, 0]
  initial: [0, 0, 1, 0, 0, 0]
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: handheld, legs: [[3, 25, 65], [4, 6, 325], [4, 20, 270], [4, 24, 35], [4, 14, 100],
                              [4, 22, 310], [4, 12, 180], [3, 18, 75], [3, 19, 205], [4, 9, 155]]}
render:
  noise_sigma: 3.0
  blur_sigma: 0.5
  seed: 2011
  exposure: 0.3
  exposure_samples: 5
  props:
    - {type: board, center: [0, 0, 0.8], normal: [0, 0, 1], axis: [1, 0, 0], size: [5, 5], grey: 95,
       texture: {contrast: 12, scale: 0.006, seed: 5}}
    - {type: board, edge: {point: [0, 0, 0], direction: [0.15, 1, 0]}, across: [-1, 0, 0],
       size: [0.5, 0.5], grey: 200, edge_of: 0}
    - {type: board, edge: {point: [0.115, 0, 0], direction: [0.15, 1, 0]}, across: [1, 0, 0],
       size: [0.5, 0.04], grey: 200, distractor_for: 0}
