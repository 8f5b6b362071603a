# object_t0_crop.yaml (Object task 0, 120 demos, front camera cropped to the workspace, learned image positions)
# with finer image codes: the cropped view at 48 px in a 12x12 grid of 4-px codes (vq_crop48.yaml), 144 codes a
# frame instead of 64 (240 tokens a VLA sample instead of 156, 346 a world-model one instead of 178). Tests
# whether the codes are what hides the soup's depth (the forward, x, command of the approach).
#   rynn tokenizer train configs/small/vq_crop48.yaml   # once
#   rynn train configs/small/object_t0_crop48.yaml
#   rynn eval runs/object_t0_crop48 --trials 20
base: object_t0_crop.yaml
name: object_t0_crop48
data:
  image_size: 48
vq:
  dir: runs/_data/small_vq_crop48
  grid: 12
  channel_mult: [1, 2, 4]
