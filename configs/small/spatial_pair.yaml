# The instruction-blind probe on Spatial: sim suite spatial_pair, two tasks on one layout (initial state k is
# the same scene for both), "pick up the black bowl between the plate and the ramekin ..." (Spatial task 0) and
# "pick up the black bowl behind the plate ...": only the instruction says which bowl. The recipe of
# goal_t01.yaml (continuous head, K 5, 20 demos a task, 3500 steps, one thread; about 70 min beside another run).
#   rynn train configs/small/spatial_pair.yaml
#   rynn eval runs/spatial_pair --trials 20
#   rynn eval runs/spatial_pair --trials 20 --blind --policy-only --out runs/spatial_pair/blind   # instruction blanked
# Measured 2026-12-21: the Action Transformer 0/40; the same model's action tokens 25/40, and 6/40 blind:
#   rynn eval runs/spatial_pair --trials 20 --head discrete --policy-only [--blind] --out runs/spatial_pair/discrete_head
base: spatial_continuous.yaml
name: spatial_pair
data:
  path: runs/_data/small_spatial_pair
  generate_suite: spatial_pair
  tasks: [0, 1]
sequence:
  chunk: 5
train:
  steps: 3500
  ckpt_every: 250
  threads: 1
