# Object task 0 ("pick up the alphabet soup and place it in the basket") with 120 demos, front camera only and
# one frame of history: 156 tokens a VLA sample instead of 384 (178 a world-model one against 330), so a step
# costs about half and 6000 steps (~2 passes over the 11.8k VLA samples) take about the time of 2500 of
# object_d120 (configs/sweeps/suites_t0.yaml, ~0.85 passes), which under-fitted. Tests whether passes are what Object
# lacks (docs/RESULTS.md, Table (1)).
# The front camera alone matched front + wrist on Spatial task 0 (configs/sweeps/task0.yaml, no_wrist_state).
#   rynn train configs/small/object_t0_front.yaml        # 108 min at one thread beside three other jobs (2026-12-21)
#   rynn eval runs/object_t0_front --trials 20
base: spatial_continuous.yaml
name: object_t0_front
data:
  path: runs/_data/small_object_t0_d120
  generate_suite: object_shuffled
  tasks: [0]
  demos: 120
sequence:
  wrist: false
  history: 1
  chunk: 5
train:
  steps: 6000
  ckpt_every: 500
  threads: 1
