# The instruction-blind probe on LIBERO-Object's layout, on DART demos: tasks 0 (alphabet soup, slot 0) and 1
# (tomato sauce, slot 2) of the object_pair suite share every scene, so only the instruction says which item goes
# into the basket. Table (1)'s recipe (front + wrist, 2 frames, state, K 5, one thread) with the DART demos of
# object_regions_dart.yaml (executed position actions + Gaussian noise of std 0.5, the expert's recorded), 40
# demos a task, 5000 steps from scratch: the same passes over each task's frames as object_regions_dart's 2500.
#   rynn train configs/small/object_pair_regions_dart.yaml
#   rynn eval runs/object_pair_regions_dart --trials 20 --videos 1 --threads 1
#   rynn eval runs/object_pair_regions_dart --trials 20 --threads 1 --blind --policy-only --out runs/object_pair_regions_dart/blind
base: object_pair_regions.yaml
name: object_pair_regions_dart
data:
  path: runs/_data/small_object_pair_regions_d40_dart05
  exec_noise: 0.5
train:
  steps: 5000
