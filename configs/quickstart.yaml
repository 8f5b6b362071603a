# The README main job (scripts/quickstart.sh): demos of two Spatial tasks, a 32x32 VQ tokenizer, a small
# action-world model trained on the 1:1 VLA/world-model mix with both heads, then evaluation. Sized to finish
# in minutes on 2 cores: it shows the whole pipeline working, not the benchmark's success rates
# (configs/small/ is the benchmark).
base: tiny.yaml
name: quickstart
data:
  path: runs/_data/quickstart_spatial
  tasks: [0, 1]
  demos: 6
  render_res: 64
  image_size: 32
vq:
  steps: 150
  val_every: 50
model:
  d_model: 128
  layers: 3
  heads: 4
  ffn: 344
  head_d: 64
  head_layers: 2
  head_heads: 4
  head_ffn: 128
train:
  steps: 200
  batch: 8
  lr: 0.001
  warmup: 20
  log_every: 10
  ckpt_every: 100
eval:
  trials: 4
  wm_episodes: 2
  wm_steps: 4
  videos: 1
