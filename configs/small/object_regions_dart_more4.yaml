# A fifth cosine cycle of 2500 steps (12500 in all) on the 40 DART demos of Object task 0, from
# object_regions_dart_more3.yaml's weights: the line went 0 / 20 (2500 steps), 11 / 50 (5000), 21 / 50 (7500),
# 20 / 50 (10000). The control of object_regions_dart_more3_dagger1.yaml (the same steps with DAgger episodes).
#   rynn train configs/small/object_regions_dart_more3.yaml   (the starting run)
#   rynn train configs/small/object_regions_dart_more4.yaml
#   rynn eval runs/object_regions_dart_more4 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_more4/eval50
base: object_regions_dart_more.yaml
name: object_regions_dart_more4
train:
  init_from: runs/object_regions_dart_more3
