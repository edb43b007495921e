# Hand-held camera (25 Hz) in front of a straight edge: the image jumps 5-25 px a frame
# and turns between legs, the edge leaves the view partly (top, bottom) and comes back, a
# bright bar stands parallel to it 54-74 px away (a distractor), the background is
# textured, the camera is integrated over a 12 ms exposure at 25 Hz (motion blur: 0.3 of
# the frame's motion), noise 3.
name: handheld-line
camera: {px: 480, py: 480, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: line, point: [0, 0, 0], direction: [0.15, 1, 0]}
pose:
  desired: [0, 0, 1, 0, 0, 0]
  initial: [0, 0, 1, 0, 0, 0]
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: handheld, legs: [[4, 12, 0], [4, 20, 180], [4, 22, 85], [3, 25, 200], [4, 9, 290],
                              [3, 18, 30], [4, 24, 260], [4, 14, 100], [4, 6, 10], [3, 19, 160]]}
render:
  noise_sigma: 3.0
  blur_sigma: 0.5
  seed: 11
  exposure: 0.3
  exposure_samples: 5
  props:
    - {type: board, center: [0, 0, 0.8], normal: [0, 0, 1], axis: [1, 0, 0], size: [5, 5], grey: 95,
       texture: {contrast: 12, scale: 0.006, seed: 5}}
    - {type: board, edge: {point: [0, 0, 0], direction: [0.15, 1, 0]}, across: [-1, 0, 0],
       size: [0.5, 0.5], grey: 200, edge_of: 0}
    - {type: board, edge: {point: [0.115, 0, 0], direction: [0.15, 1, 0]}, across: [1, 0, 0],
       size: [0.5, 0.04], grey: 200, distractor_for: 0}
