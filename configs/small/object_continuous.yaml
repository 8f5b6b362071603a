# The small tier (the CPU benchmark), LIBERO-Object style suite: 64x64 frames rendered at 128, the shared
# 8x8-code image tokenizer of vq.yaml, a d 256 / 6 layer / 8 head action-world model on the 1:1 VLA/WM mix.
# continuous: trained with CE_action + CE_image + alpha * L1 and acting with the Action Transformer head
# (the paper's main model); object_discrete.yaml is the discrete-token baseline.
#   rynn tokenizer train configs/small/vq.yaml   # once, shared by the 8 small configs (else the first run
#                                                # trains it on its own frames)
#   rynn train configs/small/object_continuous.yaml && rynn eval runs/small_object_continuous
# Sequences: M = 2 frames, front + wrist camera, 8-D state, K = 5 as the paper's Object/Goal runs
# (configs/paper/libero_k5.yaml).
base: vq.yaml
name: small_object_continuous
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
  head: continuous   # acts with the Action Transformer chunk
  alpha: 10.0        # weight of the L1 loss of the continuous head (reference)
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
