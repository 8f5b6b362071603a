# The small tier's image tokenizer: 64x64 frames (rendered at 128, resized), 8x8 codes.
name: small_vq
out_dir: runs
data:
  path: runs/_data/small_vq_long
  generate_suite: long
  demos: 3
  render_res: 128
  image_size: 64
vq:
  dir: runs/_data/small_vq
  grid: 8
  codebook: 512
  code_dim: 32
  channels: 32
  channel_mult: [1, 2, 2, 4]
  res_blocks: 1
  steps: 2000
  batch: 16
  lr: 0.002
  val_every: 250
train:
  threads: 2
