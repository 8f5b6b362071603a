# vq_crop.yaml (the front camera cut to the workspace) at 48 px with 4-px codes: a 12x12 grid of codes, each
# covering 4x4 pixels instead of 8x8 (the Object probe: one colour per 8-px cell says about what the codes say,
# 16-px pixels say much more; docs/RESULTS.md "Where Object's soup is lost").
#   rynn tokenizer train configs/small/vq_crop48.yaml
base: vq_crop.yaml
name: small_vq_crop48
data:
  image_size: 48
vq:
  dir: runs/_data/small_vq_crop48
  grid: 12
  channel_mult: [1, 2, 4]   # widths 16, 32, 64 at 48, 24, 12 px
