# Table (1)'s Object row on LIBERO's layout, a third cycle: suites_t0-object_regions (2500 steps, 0 / 20) ->
# object_regions_more (+2500, 4 / 20, training L1 still falling 0.15 -> 0.11) -> this run (+2500 with the same
# recipe and a fresh cosine cycle), 7500 steps in all.
#   rynn sweep configs/sweeps/suites_t0.yaml --only object_regions --no-eval
#   rynn train configs/small/object_regions_more.yaml
#   rynn train configs/small/object_regions_more2.yaml
#   rynn eval runs/object_regions_more2 --trials 20 --videos 1 --threads 1
base: spatial_continuous.yaml
name: object_regions_more2
data:
  path: runs/_data/small_object_regions_t0_d40
  generate_suite: object
  tasks: [0]
  demos: 40
sequence:
  chunk: 5
train:
  steps: 2500
  ckpt_every: 500
  threads: 1
  init_from: runs/object_regions_more
eval:
  trials: 20
