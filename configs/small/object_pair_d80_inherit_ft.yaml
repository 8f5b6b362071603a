# object_pair_d80_ft.yaml (the Object pair model for 4500 more steps on 80 DART demos a task: 2 / 20 on the Object
# suite's task 0, from 10 / 20) with the pair model's own state / action bins (train.init_bins: inherit) instead of
# bins widened to the new demos' range: separates the new data from the moved token meanings.
#   rynn train configs/small/object_pair_d80_inherit_ft.yaml
#   rynn eval runs/object_pair_d80_inherit_ft --suite object --tasks 0 --trials 20 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_pair_d80_inherit_ft/object_t0
base: object_pair_d80_ft.yaml
name: object_pair_d80_inherit_ft
train:
  init_bins: inherit
