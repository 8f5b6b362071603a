# long_pair_ft.yaml with the pair model's state / action bins widened to cover Long's data (train.init_bins:
# widen): action y up to 1.0 (0.747 in the pair data), state y to 0.114 (0.045) and the other bounds Long's data
# pass; tokens keep their values on every dimension whose range does not move. The same 40 DART demos, 4500 steps.
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml   (the starting run)
#   rynn train configs/small/long_pair_widen_ft.yaml
#   rynn eval runs/long_pair_widen_ft --trials 20 --videos 1 --threads 1
base: long_pair_ft.yaml
name: long_pair_widen_ft
train:
  init_bins: widen
