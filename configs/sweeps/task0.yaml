# The paper's ablations on one task, sized to one session on 2 cores. Trained on the whole suite, the small
# model is short of optimiser steps (0% at 3000 steps, ~0.6 passes; docs/RESULTS.md), while one Spatial task
# with ~5.5 passes reaches 65% (runs/exp/t0_long, the continuous baseline of this table, not re-run here).
# Each row changes one thing from that baseline:
#   discrete_mask    Tab. 1: the discrete-token head (alpha 0, acts with the action tokens), action mask on
#   discrete_causal  Fig. 5b: the same with the plain causal mask
#   vla_only         Tab. 2: no world-model data (every step is a VLA step)
#   no_wrist_state   Tab. 4: front camera only, no state tokens
# Two runs at a time, one thread each, is ~1.5x the throughput of one run on two threads
# (`rynn bench train-step --threads 1` twice at once vs `--threads 2`), so run it over two ranks:
#   mpirun -np 2 rynn sweep configs/sweeps/task0.yaml        (about 2 x 55 min, 20 trials a row)
base: ../small/spatial_continuous.yaml
name: task0
out_dir: runs
overrides:
  data.path: runs/_data/small_spatial_t0
  data.tasks: [0]
  train.steps: 2500
  train.ckpt_every: 500
  train.threads: 1
  eval.trials: 20
runs:
  - name: discrete_mask
    overrides: {model.head: discrete, model.alpha: 0.0}
  - name: discrete_causal
    overrides: {model.head: discrete, model.alpha: 0.0, sequence.action_mask: false}
  - name: vla_only
    overrides: {train.wm_ratio: 0.0}
  - name: no_wrist_state
    overrides: {sequence.wrist: false, sequence.state: false}
