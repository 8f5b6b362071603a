# Table (1)'s Long row on LIBERO's layout, a third cycle: suites_t0-long_regions (2500 steps, 0 / 20) ->
# long_regions_more (+2500, 0 / 20, 2 reached; training L1 still falling 0.17 -> 0.13) -> this run (+2500 with the same
# recipe and a fresh cosine cycle), 7500 steps in all.
#   rynn sweep configs/sweeps/suites_t0.yaml --only long_regions --no-eval
#   rynn train configs/small/long_regions_more.yaml
#   rynn train configs/small/long_regions_more2.yaml
#   rynn eval runs/long_regions_more2 --trials 20 --videos 1 --threads 1
base: long_regions_more.yaml
name: long_regions_more2
train:
  init_from: runs/long_regions_more
