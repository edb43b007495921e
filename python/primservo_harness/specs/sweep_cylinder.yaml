# Robustness of the paper's cylinder task (vision phase only): image noise,
# a focal-length error of the controller's camera and a radius error of its
# model, 3 x 3 x 3 = 27 runs of 250 iterations, two at a time.
task: ../../../data/tasks/cylinder.yaml
mode: grid
out: out/sweep-cylinder
iterations: 250
parameters:
  noise_sigma: [0, 2, 5]
  focal_error: [0, 0.05, 0.1]
  radius_error: [0, 0.1, 0.25]
