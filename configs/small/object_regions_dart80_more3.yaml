# object_regions_dart80_more2.yaml trained on from its weights, 2500 more steps (a fourth cosine cycle, 10000 in
# all): the passes over each frame of the 40-demo DART run at 5000 steps (object_regions_dart_more.yaml, 6 / 20).
#   rynn train configs/small/object_regions_dart80_more2.yaml    (the starting run)
#   rynn train configs/small/object_regions_dart80_more3.yaml
#   rynn eval runs/object_regions_dart80_more3 --trials 20 --videos 1 --threads 1
base: object_regions_dart80.yaml
name: object_regions_dart80_more3
train:
  init_from: runs/object_regions_dart80_more2
