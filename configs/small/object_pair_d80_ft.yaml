# The Object pair model (object_pair_regions_dart80_ft.yaml: 9000 steps in all, 10 / 20 on the Object suite's
# task 0, 45% on object_pair) for 4500 more steps on 80 DART demos a task instead of 40 (160 layouts), bins
# widened to the new demos' range (train.init_bins: widen).
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml   (the starting run)
#   rynn train configs/small/object_pair_d80_ft.yaml
#   rynn eval runs/object_pair_d80_ft --suite object --tasks 0 --trials 20 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_pair_d80_ft/object_t0
base: object_pair_regions_dart80_ft.yaml
name: object_pair_d80_ft
data:
  path: runs/_data/small_object_pair_regions_d80_dart05
  demos: 80
train:
  steps: 4500
  init_from: runs/object_pair_regions_dart80_ft
  init_bins: widen
