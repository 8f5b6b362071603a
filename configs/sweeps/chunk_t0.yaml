# Paper ablation (Fig. 5b, Tab. 3 of docs/RESULTS.md) on one task: action mask vs plain causal mask at chunk
# lengths K 1, 5, 20 (K 1: one row, the masks are the same there); the K 10 rows are task0-discrete_mask / task0-discrete_causal of ./task0.yaml.
# First row: the continuous baseline at K 5 (t0_long, 65%, is K 10), which isolates the chunk length from
# the task count in the two-task runs of docs/RESULTS.md (Goal and Object configs use K 5).
# Rows run in order; a stopped sweep resumes where it stopped. Each row ~50 min training on one thread
# beside another job, plus its evaluation:
#   rynn sweep configs/sweeps/chunk_t0.yaml
base: ../small/spatial_continuous.yaml
name: chunk_t0
out_dir: runs
overrides:
  data.path: runs/_data/small_spatial_t0
  data.tasks: [0]
  train.steps: 2500
  train.ckpt_every: 500
  train.threads: 1
  eval.trials: 20
runs:
  - name: continuous_k5
    overrides: {sequence.chunk: 5}
  - name: discrete_mask_k5
    overrides: {sequence.chunk: 5, model.head: discrete, model.alpha: 0.0}
  - name: discrete_causal_k5
    overrides: {sequence.chunk: 5, model.head: discrete, model.alpha: 0.0, sequence.action_mask: false}
  - name: discrete_mask_k20
    overrides: {sequence.chunk: 20, model.head: discrete, model.alpha: 0.0}
  - name: discrete_causal_k20
    overrides: {sequence.chunk: 20, model.head: discrete, model.alpha: 0.0, sequence.action_mask: false}
  # K 1 has one action block, so the action mask blocks nothing and equals the causal mask (test
  # Mask.ChunkOfOneIsCausalUnderTheActionMask): one row stands for both.
  - name: discrete_mask_k1
    overrides: {sequence.chunk: 1, model.head: discrete, model.alpha: 0.0}
