# Table (1)'s Spatial row (chunk_t0-continuous_k5 of configs/sweeps/chunk_t0.yaml: task 0, 20 clean demos, K 5,
# front + wrist, 2 frames, state, 2500 steps, one thread: 16 / 20) on 40 DART demos (the arm executes the
# expert's position action plus Gaussian noise of std 0.5 while the expert's own action is recorded):
# object_regions_dart.yaml's recipe (its base; 40 demos, the same 2500 steps) on Spatial.
#   rynn train configs/small/spatial_t0_dart.yaml
#   rynn eval runs/spatial_t0_dart --trials 20 --videos 1 --threads 1
base: object_regions_dart.yaml
name: spatial_t0_dart
data:
  path: runs/_data/small_spatial_t0_d40_dart05
  generate_suite: spatial
