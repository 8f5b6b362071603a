# Table (1)'s Long row from the Object pair model's weights: Long task 0 puts the alphabet soup, then the tomato
# sauce, into the basket, the two groceries object_pair_regions_dart80_ft.yaml grasps on the Object layout (soup
# 13 / 20, sauce 5 / 20; 0 / 20 on Long as it is, reached 0). Long's 40 DART demos of long_regions_dart.yaml
# (7500 steps from scratch: 0 / 20, reached 15, lifted 7), 4500 steps from the pair model. The text BPE and the
# state / action bins are the pair model's (train.init_from); Long's data reach past them in y (action y up to
# 1.0 against 0.747, state y to 0.114 against 0.045), clipped to the edge bins: long_pair_widen_ft.yaml widens them.
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml   (the starting run)
#   rynn train configs/small/long_pair_ft.yaml
#   rynn eval runs/long_pair_ft --trials 20 --videos 1 --threads 1
base: long_regions_dart.yaml
name: long_pair_ft
train:
  steps: 4500
  init_from: runs/object_pair_regions_dart80_ft
