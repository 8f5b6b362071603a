# The Object blind probe on DART demos, started from the one-task DART policy: object_pair_regions_dart.yaml's
# data (tasks 0 soup and 1 tomato sauce, 40 DART demos each; only the instruction says which item goes into the
# basket), trained 2500 steps from runs/object_regions_dart_more (task 0 of object on DART demos, 5000 steps,
# 6 / 20; the soup scene is object_pair's). From scratch, 5000 steps on the two tasks did not learn the grasp
# (0 / 40, docs/RESULTS.md).
#   rynn train configs/small/object_regions_dart_more.yaml      (the starting run)
#   rynn train configs/small/object_pair_regions_dart_ft.yaml
#   rynn eval runs/object_pair_regions_dart_ft --trials 20 --videos 1 --threads 1
#   rynn eval runs/object_pair_regions_dart_ft --trials 20 --threads 1 --blind --policy-only --out runs/object_pair_regions_dart_ft/blind
base: object_pair_regions_dart.yaml
name: object_pair_regions_dart_ft
train:
  steps: 2500
  init_from: runs/object_regions_dart_more
