# Hand-held camera (25 Hz) that starts fast from rest: the image jumps 21-25 px in the first
# frame (sharp frame 0, then 7 px of motion blur), a limb leaves the view at frame 7 (the
# cylinder cannot be tracked on one limb: a loss), and the camera turns back: the cylinder is
# in view again from frame 8, where a constant-velocity prediction no longer is.
# tests/python/test_handheld_turns.py runs `primservo run` on it with the default settings.
name: handheld-cylinder-turn-back
camera: {px: 480, py: 480, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 0.4}
pose:
  desired: [0, 0, 1, 0, 0, 0]
  initial: [0, 0, 1, 0, 0, 0]
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: handheld, legs: [[4, 25, 355], [3, 24, 350], [4, 16, 175]]}
render:
  noise_sigma: 3.0
  blur_sigma: 0.5
  seed: 1002
  exposure: 0.3
  exposure_samples: 5
  props:
    - {type: board, center: [0, 0, 0.8], normal: [0, 0, 1], axis: [1, 0, 0], size: [5, 5], grey: 80,
       texture: {contrast: 12, scale: 0.006, seed: 6}}
