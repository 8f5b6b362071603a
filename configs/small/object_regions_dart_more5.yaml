# A sixth cosine cycle of 2500 steps (15000 in all) on the 40 DART demos of Object task 0, from
# object_regions_dart_more4.yaml's weights: the line went 0 / 20 (2500 steps), 11 / 50 (5000), 21 / 50 (7500),
# 20 / 50 (10000), 31 / 50 (12500).
#   rynn train configs/small/object_regions_dart_more4.yaml   (the starting run)
#   rynn train configs/small/object_regions_dart_more5.yaml
#   rynn eval runs/object_regions_dart_more5 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_more5/eval50
base: object_regions_dart_more.yaml
name: object_regions_dart_more5
train:
  init_from: runs/object_regions_dart_more4
