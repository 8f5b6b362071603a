# Long task 0 (the soup and the sauce into the basket) fine-tuned from the 40-demo Object line's fifth stage
# (object_regions_dart_more4.yaml: 31 / 50 on Object task 0, the soup alone) instead of the Object pair model
# (long_pair_clean80_widen_ft.yaml: 4500 steps, 0 / 20, the soup placed in 6). The same 80 clean Long demos, bins
# widened to them; 2500 steps (a new cosine cycle), what one session had left. Its start has never seen the sauce
# picked: does the better soup pick carry, and is the sauce learnt from Long's demos alone?
#   rynn train configs/small/object_regions_dart_more4.yaml   (the starting run)
#   rynn train configs/small/long_object40_clean80_widen_ft.yaml
#   rynn eval runs/long_object40_clean80_widen_ft --trials 20 --videos 1 --threads 1
base: long_pair_clean80_widen_ft.yaml
name: long_object40_clean80_widen_ft
train:
  steps: 2500
  init_from: runs/object_regions_dart_more4
