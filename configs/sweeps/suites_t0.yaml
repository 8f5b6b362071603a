# Table (1) at the size one session affords: the continuous head trained on task 0 of each suite with the
# recipe that reached 80% on Spatial task 0 (chunk_t0-continuous_k5: 20 demos, 18/2 split, 2500 steps, K 5,
# one thread). The whole-suite runs of configs/small/ are short of optimiser steps on 2 cores (0% at 3000
# steps on Spatial, docs/RESULTS.md), so this measures each suite's first task with the epochs it needs.
# The Spatial row has the settings of chunk_t0-continuous_k5 (80%, 16/20, 2026-12-17); run it with --only
# spatial to measure it again under this sweep's name.
# Two runs at a time, one thread each:
#   mpirun -np 2 rynn sweep configs/sweeps/suites_t0.yaml        (about 2 x 60 min, 20 trials a row)
#   rynn sweep configs/sweeps/suites_t0.yaml --only object,goal   (the same rows on one process, in turn)
base: ../small/spatial_continuous.yaml
name: suites_t0
out_dir: runs
overrides:
  data.tasks: [0]
  sequence.chunk: 5
  train.steps: 2500
  train.ckpt_every: 500
  train.threads: 1
  eval.trials: 20
runs:
  - name: object
    overrides: {data.generate_suite: object_shuffled, data.path: runs/_data/small_object_t0}
  - name: goal
    overrides: {data.generate_suite: goal, data.path: runs/_data/small_goal_t0}
  - name: spatial
    overrides: {data.generate_suite: spatial, data.path: runs/_data/small_spatial_t0}
  - name: long
    overrides: {data.generate_suite: long_shuffled, data.path: runs/_data/small_long_t0}
  # Object fails on new layouts with 20 demos (5%; 2000 more steps: 0%): six times the layouts, same steps.
  - name: object_d120
    overrides: {data.generate_suite: object_shuffled, data.path: runs/_data/small_object_t0_d120, data.demos: 120}
  # The discrete head (the paper's baseline: alpha 0, K action blocks decoded at once under the action mask),
  # the same data and steps as the continuous rows above (Spatial: chunk_t0-discrete_k5 of chunk_t0.yaml).
  - name: goal_discrete
    overrides: {data.generate_suite: goal, data.path: runs/_data/small_goal_t0, model.head: discrete, model.alpha: 0.0}
  - name: object_discrete
    overrides: {data.generate_suite: object_shuffled, data.path: runs/_data/small_object_t0, model.head: discrete, model.alpha: 0.0}
  - name: long_discrete
    overrides: {data.generate_suite: long_shuffled, data.path: runs/_data/small_long_t0, model.head: discrete, model.alpha: 0.0}
  # 2026-12-22: Object and Long on LIBERO's fixed per-item regions (the suites object and long since 385e4b9;
  # every row above ran on what is now object_shuffled / long_shuffled). 40 demos a task (more passes than 120), 2500 steps as every row.
  - name: object_regions
    overrides: {data.generate_suite: object, data.path: runs/_data/small_object_regions_t0_d40, data.demos: 40}
  - name: long_regions
    overrides: {data.generate_suite: long, data.path: runs/_data/small_long_regions_t0_d40, data.demos: 40}
