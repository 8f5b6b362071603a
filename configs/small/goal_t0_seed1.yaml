# Table (1)'s Goal row again (suites_t0-goal of configs/sweeps/suites_t0.yaml: task 0 "open the drawer of the
# cabinet", 20 demos, K 5, front + wrist, 2 frames, state, 2500 steps, one thread: 20 / 20) with another
# initialisation and data-order seed (train.seed 1): does the row hold up? Evaluated on all 50 initial states.
#   rynn train configs/small/goal_t0_seed1.yaml
#   rynn eval runs/goal_t0_seed1 --trials 50 --videos 1 --threads 1
base: spatial_continuous.yaml
name: goal_t0_seed1
data:
  path: runs/_data/small_goal_t0
  generate_suite: goal
  tasks: [0]
sequence:
  chunk: 5
train:
  steps: 2500
  ckpt_every: 500
  threads: 1
  seed: 1
eval:
  trials: 20
