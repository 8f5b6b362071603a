# The small tier (the CPU benchmark), LIBERO-Object style suite: 64x64 frames rendered at 128, the shared
# 8x8-code image tokenizer of vq.yaml, a d 256 / 6 layer / 8 head action-world model on the 1:1 VLA/WM mix.
# discrete: the discrete-token baseline: alpha = 0, so only CE_action + CE_image train the model (the
# Action Transformer is built but gets no gradient) and it acts by decoding K action blocks in parallel under
# the action mask; object_continuous.yaml is the main model.
#   rynn tokenizer train configs/small/vq.yaml   # once, shared by the 8 small configs (else the first run
#                                                # trains it on its own frames)
#   rynn train configs/small/object_discrete.yaml && rynn eval runs/small_object_discrete
# Sequences: M = 2 frames, front + wrist camera, 8-D state, K = 5 as the paper's Object/Goal runs
# (configs/paper/libero_k5.yaml).
base: vq.yaml
name: small_object_discrete
out_dir: runs
data:
  path: runs/_data/small_object_regions
  generate_suite: object
  tasks: []          # all 10 tasks
  demos: 20          # scripted-expert demos per task
  render_res: 128
  image_size: 64
sequence:
  wrist: true
  state: true
  history: 2
  chunk: 5
  action_mask: true
model:
  d_model: 256
  layers: 6
  heads: 8
  ffn: 688
  head: discrete     # acts by decoding the action tokens
  alpha: 0.0         # no L1 loss: the continuous head is not trained
  head_d: 128
  head_layers: 2
  head_heads: 4
  head_ffn: 512
  head_dropout: 0.1
train:
  steps: 3000        # ~0.7-1.3 s a step on 2 cores (measured 1.17 s CPU at 1 thread): 35-65 min of training
  batch: 8
  lr: 5.0e-4
  warmup: 100
  schedule: cosine
  min_lr: 1.0e-5
  wm_ratio: 0.5      # the paper's 1:1 VLA / world-model mix
  log_every: 10
  ckpt_every: 500
  keep_last: 2
  threads: 0         # all cores
eval:
  trials: 20         # per task; the LIBERO protocol is 50 (rynn eval RUN_DIR --trials 50)
  wm_episodes: 4
  wm_steps: 8
  videos: 2
