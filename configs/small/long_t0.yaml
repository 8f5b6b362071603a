# Long task 0 ("put both the alphabet soup and the tomato sauce in the basket", 520 steps) on the LIBERO layout
# (soup in slot 0, tomato sauce in slot 1; the shuffled layout is the suite long_shuffled). object_t0.yaml's
# recipe with the paper's Long chunk (K 10) and more steps for two pick-and-places.
#   rynn train configs/small/long_t0.yaml
#   rynn eval runs/long_t0 --trials 20
base: object_t0.yaml
name: long_t0
data:
  path: runs/_data/small_long_r_t0_d120
  generate_suite: long
sequence:
  chunk: 10
train:
  steps: 6000
