# The small tier's image tokenizer: 64x64 frames (rendered at 128, resized), 8x8 codes, 1024 codes.
# The per-suite configs (configs/small/<suite>_{discrete,continuous}.yaml) take it as `base:` and share its
# vq.dir; train it once first:
#   rynn tokenizer train configs/small/vq.yaml
# Its frames come from the Long suite (goal-suite and object-suite scenes, so most objects of the four suites).
# Sized for 2 cores: small widths at the full 64 px resolution and many small batches (batch 4 beat batch 8 at the
# same compute in trials: 23.1 vs 21.7 dB val PSNR).
name: small_vq
out_dir: runs
data:
  path: runs/_data/small_vq_long
  generate_suite: long_shuffled
  tasks: []          # all 10 tasks
  demos: 3           # 30 episodes, about 12k training frames (front + wrist)
  render_res: 128
  image_size: 64
vq:
  dir: runs/_data/small_vq
  grid: 8
  codebook: 1024
  code_dim: 32
  channels: 16
  channel_mult: [1, 2, 4, 8]   # widths 16, 32, 64, 128 at 64, 32, 16, 8 px
  res_blocks: 1
  l2_codes: true
  restart_dead_codes: true
  perceptual_weight: 0.1
  steps: 5000
  batch: 4
  lr: 0.001
  val_every: 1000
train:
  threads: 2
