# Table (1)'s Object row on LIBERO's layout (configs/sweeps/suites_t0.yaml row object_regions: 40 demos, 2500 steps)
# was still learning when it stopped (training L1 falling 0.29 -> 0.12); this run starts from its weights and
# trains 2500 more steps with the same recipe (a second cosine cycle), 5000 in all.
#   rynn sweep configs/sweeps/suites_t0.yaml --only object_regions --no-eval     (the starting run)
#   rynn train configs/small/object_regions_more.yaml
#   rynn eval runs/object_regions_more --trials 20 --videos 1 --threads 1
base: spatial_continuous.yaml
name: object_regions_more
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
  init_from: runs/suites_t0/suites_t0-object_regions
eval:
  trials: 20
