# object_regions_sdart80.yaml trained on from its weights, 2500 more steps with the same recipe (a second cosine
# cycle, 5000 in all), as object_regions_dart80_more.yaml does for the clamped-noise run (4 / 20).
#   rynn train configs/small/object_regions_sdart80.yaml         (the starting run)
#   rynn train configs/small/object_regions_sdart80_more.yaml
#   rynn eval runs/object_regions_sdart80_more --trials 20 --videos 1 --threads 1
base: object_regions_sdart80.yaml
name: object_regions_sdart80_more
train:
  init_from: runs/object_regions_sdart80
