# The control of object_regions_dart_more_dagger1.yaml: a third cosine cycle of 2500 steps from
# object_regions_dart_more.yaml's weights (11 / 50) on its own 40 DART demos, no DAgger episodes.
#   rynn train configs/small/object_regions_dart_more.yaml   (the starting run)
#   rynn train configs/small/object_regions_dart_more2.yaml
#   rynn eval runs/object_regions_dart_more2 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_more2/eval50
base: object_regions_dart_more.yaml
name: object_regions_dart_more2
train:
  init_from: runs/object_regions_dart_more
