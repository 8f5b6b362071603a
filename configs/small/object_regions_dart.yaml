# Table (1)'s Object row on LIBERO's layout (configs/sweeps/suites_t0.yaml row object_regions: task 0, 40 demos,
# 2500 steps, K 5, front + wrist, 2 frames, state, one thread) on DART demos: the arm executes the expert's
# position action plus Gaussian noise of std 0.5 while the expert's own action is recorded, so the demos show the
# expert correcting near the can from where the noise pushed it (the 5000-step clean model fails 12 of 16 trials
# at the can, 2-6 cm off, without closing). The same 40 demo starts as the clean data.
#   rynn train configs/small/object_regions_dart.yaml
#   rynn train configs/small/object_regions_dart_more.yaml      (2500 more steps from its weights)
#   rynn eval runs/object_regions_dart_more --trials 20 --videos 1 --threads 1
base: spatial_continuous.yaml
name: object_regions_dart
data:
  path: runs/_data/small_object_regions_t0_d40_dart05
  generate_suite: object
  tasks: [0]
  demos: 40
  exec_noise: 0.5
sequence:
  chunk: 5
train:
  steps: 2500
  ckpt_every: 500
  threads: 1
eval:
  trials: 20
