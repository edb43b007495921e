# make bench, tracking: the shipped cylinder task's approach to s_d, then a
# shake about it (σ = 2 noise, the task's renderer settings).
task: ../../data/tasks/cylinder.yaml
trajectory:
  segments:
    - {type: approach, frames: 80, to: [0, 0, 1, 0, 0, 0]}
    - {type: shake, frames: 70, amplitude: [0.004, 0.004, 0.004, 0.8, 0.8, 0.8], frequency: 1.0}
