# Table (1)'s Spatial row again (chunk_t0-continuous_k5 of configs/sweeps/chunk_t0.yaml: task 0, the same 20 clean
# demos, K 5, front + wrist, 2 frames, state, 2500 steps, one thread: 16 / 20) with another initialisation and
# data-order seed (train.seed 1): does the row hold up? Evaluated on all 50 of LIBERO's initial states.
#   rynn train configs/small/spatial_t0_seed1.yaml
#   rynn eval runs/spatial_t0_seed1 --trials 50 --videos 1 --threads 1
base: spatial_continuous.yaml
name: spatial_t0_seed1
data:
  path: runs/_data/small_spatial_t0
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
