# Hand-held camera (25 Hz) in front of a cylinder 0.4 m long: the image jumps 5-25 px a
# frame and turns between legs, the cylinder leaves the view partly (its ends, one side)
# and comes back, textured background, 12 ms exposure at 25 Hz (motion blur: 0.3 of the
# frame's motion), noise 3.
name: handheld-cylinder
camera: {px: 480, py: 480, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: cylinder, axis: [0, 1, 0], point: [0, 0, 0], radius: 0.04, length: 0.4}
pose:
  desired: [0, 0, 1, 0, 0, 0]
  initial: [0, 0, 1, 0, 0, 0]
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: handheld, legs: [[4, 10, 0], [3, 24, 170], [4, 24, 95], [4, 15, 275], [3, 21, 20],
                              [4, 8, 200], [4, 25, 265], [4, 16, 85], [3, 12, 350], [4, 20, 180]]}
render:
  noise_sigma: 3.0
  blur_sigma: 0.5
  seed: 12
  exposure: 0.3
  exposure_samples: 5
  props:
    - {type: board, center: [0, 0, 0.8], normal: [0, 0, 1], axis: [1, 0, 0], size: [5, 5], grey: 80,
       texture: {contrast: 12, scale: 0.006, seed: 6}}
