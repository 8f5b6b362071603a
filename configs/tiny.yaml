# The tiny tier: 32x32 frames, 4x4 codes, a 2-layer d=64 model. Runs from a fresh checkout in seconds to a
# minute: makes its demos and image tokenizer on first use. Used by the tests.
name: tiny
out_dir: runs
data:
  path: runs/_data/tiny_spatial
  generate_suite: spatial
  tasks: [0, 1]
  demos: 3
  render_res: 64
  image_size: 32
vq:
  grid: 4
  codebook: 64
  code_dim: 16
  channels: 16
  channel_mult: [1, 2, 2, 2]
  steps: 60
  batch: 8
  lr: 0.003
  val_every: 30
sequence:
  history: 1
  chunk: 2
  text_vocab: 300
model:
  d_model: 64
  layers: 2
  heads: 4
  ffn: 172
  head_d: 32
  head_layers: 1
  head_heads: 2
  head_ffn: 64
  head_dropout: 0.0
train:
  steps: 20
  batch: 4
  lr: 0.002
  warmup: 4
  log_every: 1
  ckpt_every: 10
  threads: 2
eval:
  trials: 2
  wm_episodes: 1
  wm_steps: 2
