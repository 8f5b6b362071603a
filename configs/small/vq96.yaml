# vq.yaml at 96x96 (rendered at 128, resized) with a 12x12 grid: 144 codes a frame instead of 64, so an Object
# grocery covers ~5x5 px instead of ~3x3 (docs/RESULTS.md, "The tokenizer loses the groceries"). Same frames,
# widths, codebook and steps as vq.yaml; each step costs ~2.25x.
#   rynn tokenizer train configs/small/vq96.yaml   # 26 min 11 s at 2 threads alone: val PSNR 27.95 dB (vq.yaml 26.09)
# then a run takes it with data.image_size: 96, vq.grid: 12, vq.dir: runs/_data/small_vq96 (object_t0_96.yaml).
base: vq.yaml
name: small_vq96
data:
  image_size: 96
vq:
  dir: runs/_data/small_vq96
  grid: 12           # 96 / 8: three halvings, channel_mult [1, 2, 4, 8] as vq.yaml
