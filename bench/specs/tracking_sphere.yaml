# make bench, tracking: the shipped sphere task's approach to s_d, then a
# shake about it (σ = 2 noise, the task's renderer settings).
task: ../../data/tasks/sphere.yaml
trajectory:
  segments:
    - {type: approach, frames: 80, to: [0, 0, 0.5, 0, 0, 0]}
    - {type: shake, frames: 70, amplitude: [0.003, 0.003, 0.003, 0.8, 0.8, 0.8], frequency: 1.0}
