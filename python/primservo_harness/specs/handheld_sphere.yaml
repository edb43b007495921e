# Hand-held camera (25 Hz) in front of a sphere near the right image border: the image
# jumps 5-25 px a frame and turns between legs, the border cuts the sphere's ellipse and
# lets it go again, textured background, 12 ms exposure at 25 Hz (motion blur: 0.3 of the
# frame's motion), noise 3.
name: handheld-sphere
camera: {px: 480, py: 480, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: sphere, center: [0.13, 0, 0], radius: 0.05}
pose:
  desired: [0, 0, 0.6, 0, 0, 0]
  initial: [0, 0, 0.6, 0, 0, 0]
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: handheld, legs: [[3, 10, 0], [3, 18, 180], [3, 14, 20], [3, 12, 10], [4, 7, 120],
                              [3, 25, 200], [4, 13, 330], [3, 12, 60], [4, 20, 175], [4, 9, 280]]}
render:
  noise_sigma: 3.0
  blur_sigma: 0.5
  seed: 13
  exposure: 0.3
  exposure_samples: 5
  props:
    - {type: board, center: [0, 0, 0.6], normal: [0, 0, 1], axis: [1, 0, 0], size: [4, 4], grey: 80,
       texture: {contrast: 12, scale: 0.005, seed: 7}}
