# Table (1)'s Spatial row (chunk_t0-continuous_k5 of configs/sweeps/chunk_t0.yaml: task 0, 20 clean demos, K 5,
# front + wrist, 2 frames, state, 2500 steps, one thread: 16 / 20 on states 0-19; seed 1 of the same recipe 13 / 20
# and 31 / 50) on twice the clean demos, for twice the steps (the same passes over each demo): do more layouts
# carry to more of LIBERO's 50 initial states? (40 DART demos at 2500 steps gave 10 / 20.)
#   rynn train configs/small/spatial_t0_d40.yaml
#   rynn eval runs/spatial_t0_d40 --trials 50 --videos 1 --threads 1
base: spatial_continuous.yaml
name: spatial_t0_d40
data:
  path: runs/_data/small_spatial_t0_d40
  tasks: [0]
  demos: 40
sequence:
  chunk: 5
train:
  steps: 5000
  ckpt_every: 500
  threads: 1
eval:
  trials: 20
