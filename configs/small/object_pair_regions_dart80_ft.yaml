# The Object blind probe again, from the 80-demo one-task DART policy (object_regions_dart80_more.yaml: 5000
# steps, 4 / 20) and for 4000 steps instead of 2500: object_pair_regions_dart_ft.yaml (2500 steps from the 40-demo
# policy) gave 4 / 40 with the instruction, 2 / 40 blind, and its arm reached the new task's item (the tomato
# sauce) in 4 of 20 trials only.
#   rynn train configs/small/object_regions_dart80_more.yaml      (the starting run)
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml
#   rynn eval runs/object_pair_regions_dart80_ft --trials 20 --videos 1 --threads 1
#   rynn eval runs/object_pair_regions_dart80_ft --trials 20 --threads 1 --blind --policy-only --out runs/object_pair_regions_dart80_ft/blind
base: object_pair_regions_dart.yaml
name: object_pair_regions_dart80_ft
train:
  steps: 4000
  threads: 1
  init_from: runs/object_regions_dart80_more
