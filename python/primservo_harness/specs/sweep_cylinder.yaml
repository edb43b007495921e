# The paper's cylinder task, vision phase only (the secondary schedule removed): image noise, a
# focal-length error of the controller's camera and a radius error of its model, a 3 x 3 x 3 grid
# of 27 runs of 250 iterations from the task's own start pose.
task: ../../../data/tasks/cylinder.yaml
runs: 1
iterations: 250
set: {secondary: []}
grid:
  render.noise_sigma: [0, 2, 5]
  calibration.focal: [0, 0.05, 0.1]
  calibration.radius: [0, 0.1, 0.25]
report: {map: [calibration.focal, calibration.radius]}
