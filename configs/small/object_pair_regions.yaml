# The instruction-blind probe on the LIBERO-Object layout with Table (1)'s recipe (configs/sweeps/suites_t0.yaml:
# front + wrist camera, 2 frames, state, K 5, 2500 steps, one thread): tasks 0 (alphabet soup, slot 0) and 1
# (tomato sauce, slot 2) of the object_pair suite share every scene; only the instruction says which item goes
# into the basket. 40 demos a task.
#   rynn train configs/small/object_pair_regions.yaml
#   rynn eval runs/object_pair_regions --trials 20 --threads 1
#   rynn eval runs/object_pair_regions --trials 20 --threads 1 --blind --policy-only --out runs/object_pair_regions/blind
base: spatial_continuous.yaml
name: object_pair_regions
data:
  path: runs/_data/small_object_pair_regions_d40
  generate_suite: object_pair
  tasks: [0, 1]
  demos: 40
sequence:
  chunk: 5
train:
  steps: 2500
  ckpt_every: 500
  threads: 1
eval:
  trials: 20
