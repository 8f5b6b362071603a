# Table (1)'s Long row on LIBERO's layout (configs/sweeps/suites_t0.yaml row long_regions: task 0, soup then
# tomato sauce into the basket, 40 demos, K 5, front + wrist, 2 frames, state, one thread) on DART demos, as
# object_regions_dart.yaml (its base) does for Object: the arm executes the expert's position action plus Gaussian
# noise of std 0.5 while the expert's own action is recorded. The clean demos placed the soup in 2 of 20 trials
# after 7500 steps and never the sauce; Object went from 0 to 6 / 20 at 2500 steps on DART demos (0 / 20 when run
# again, 6 / 20 at 5000). Long's episodes are about twice Object's, so 7500 steps in one cosine cycle (about 2 h at
# one thread on a Zen 5).
#   rynn train configs/small/long_regions_dart.yaml
#   rynn eval runs/long_regions_dart --trials 20 --videos 1 --threads 1
base: object_regions_dart.yaml
name: long_regions_dart
data:
  path: runs/_data/small_long_regions_t0_d40_dart05
  generate_suite: long
train:
  steps: 7500
