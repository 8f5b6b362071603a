# The control of object_regions_dart_dagger2.yaml (0 / 50, the hover back, at peak lr 5e-4 and at 1e-4 alike):
# the same 2000 steps (a new cosine cycle) from object_regions_dart_dagger1.yaml's weights (13 / 50), on the first
# iteration's aggregate alone (the 40 DART demos and 40 DAgger episodes), without the second iteration's 26
# episodes. Does the collapse come from those episodes or from training on?
#   rynn train configs/small/object_regions_dart_dagger1.yaml   (the starting run)
#   rynn train configs/small/object_regions_dart_dagger1_more.yaml
#   rynn eval runs/object_regions_dart_dagger1_more --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_dagger1_more/eval50
base: object_regions_dart_dagger1.yaml
name: object_regions_dart_dagger1_more
train:
  steps: 2000
  threads: 1
  init_from: runs/object_regions_dart_dagger1
