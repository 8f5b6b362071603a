# Table (1)'s Object row on LIBERO's layout, a third cycle: suites_t0-object_regions (2500 steps, 0 / 20) ->
# object_regions_more (+2500, 4 / 20, training L1 still falling 0.15 -> 0.11) -> this run (+2500 with the same
# recipe and a fresh cosine cycle), 7500 steps in all.
#   rynn sweep configs/sweeps/suites_t0.yaml --only object_regions --no-eval
#   rynn train configs/small/object_regions_more.yaml
#   rynn train configs/small/object_regions_more2.yaml
#   rynn eval runs/object_regions_more2 --trials 20 --videos 1 --threads 1
base: object_regions_more.yaml
name: object_regions_more2
train:
  init_from: runs/object_regions_more
