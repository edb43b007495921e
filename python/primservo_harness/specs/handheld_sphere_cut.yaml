# Hand-held camera (25 Hz) in front of a sphere (5 cm, 0.6 m away, 13 cm right of the axis):
# the camera turns right fast, the right border cuts the sphere to under half of its contour
# (frames 7-10: 47-49 %, its centre out of the image), then it comes back into full view.
# tests/python/test_sphere_cut_by_border.py runs `primservo run` on it with the default settings.
name: handheld-sphere-cut
camera: {px: 480, py: 480, u0: 192, v0: 144, width: 384, height: 288}
scene:
  - {type: sphere, center: [0.13, 0, 0], radius: 0.05}
pose:
  desired: [0, 0, 0.6, 0, 0, 0]
  initial: [0, 0, 0.6, 0, 0, 0]
control: {lambda: 0.5, dt: 0.04}
trajectory:
  segments:
    - {type: handheld, legs: [[4, 7, 300], [3, 25, 20], [3, 12, 100], [3, 18, 225], [4, 13, 150]]}
render:
  noise_sigma: 3.0
  blur_sigma: 0.5
  seed: 1001
  exposure: 0.3
  exposure_samples: 5
  props:
    - {type: board, center: [0, 0, 0.6], normal: [0, 0, 1], axis: [1, 0, 0], size: [4, 4], grey: 80,
       texture: {contrast: 12, scale: 0.005, seed: 7}}
