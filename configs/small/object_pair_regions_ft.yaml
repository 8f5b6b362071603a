# The instruction-blind probe on LIBERO-Object's layout, started from the Object policy: tasks 0 (alphabet soup,
# slot 0) and 1 (tomato sauce, slot 2) of the object_pair suite share every scene, so only the instruction says
# which item goes into the basket. Starts from runs/object_regions_more (task 0 of object, 5000 steps; the soup
# scene is object_pair's) and trains 2500 steps on both tasks with Table (1)'s recipe, 40 demos a task.
#   rynn train configs/small/object_regions_more.yaml         (the starting run)
#   rynn train configs/small/object_pair_regions_ft.yaml
#   rynn eval runs/object_pair_regions_ft --trials 20 --videos 1 --threads 1
#   rynn eval runs/object_pair_regions_ft --trials 20 --threads 1 --blind --policy-only --out runs/object_pair_regions_ft/blind
base: object_pair_regions.yaml
name: object_pair_regions_ft
train:
  init_from: runs/object_regions_more
