# object_regions_dart80_more.yaml trained on from its weights, 2500 more steps with the same recipe (a third
# cosine cycle, 7500 in all). 80 demos visit each frame half as often as the 40-demo runs for the same steps: the
# 80-demo run at 5000 steps (4 / 20) has had the passes of the 40-demo one at 2500 (0 / 20 and 6 / 20 in two
# runs); object_regions_dart80_more3.yaml goes on to 10000, the passes of the 40-demo run at 5000 (6 / 20).
#   rynn train configs/small/object_regions_dart80_more.yaml     (the starting run)
#   rynn train configs/small/object_regions_dart80_more2.yaml
#   rynn eval runs/object_regions_dart80_more2 --trials 20 --videos 1 --threads 1
base: object_regions_dart80.yaml
name: object_regions_dart80_more2
train:
  init_from: runs/object_regions_dart80_more
