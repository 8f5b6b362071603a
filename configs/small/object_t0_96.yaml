# Object task 0 ("pick up the alphabet soup and place it in the basket") at 96x96 with the 12x12-code tokenizer
# of vq96.yaml: the groceries cover ~5x5 px instead of ~3x3 at 64x64, where no Object run passed 10% (more demos,
# more passes and a detail-weighted tokenizer did not move it; docs/RESULTS.md, Table (1)). Otherwise as
# object_t0_front.yaml: 120 demos, front camera only, one frame of history, K 5.
# 144 codes a frame (160 tokens with row ends and markers, 76 at 64 px): 240 tokens a VLA sample (156), 346 a
# world-model one (178); `rynn model info configs/small/object_t0_96.yaml`. 1.18 steps/s at one thread alone.
#   rynn tokenizer train configs/small/vq96.yaml     # once
#   rynn train configs/small/object_t0_96.yaml     # 71 min at one thread (25 min of it beside a CI run)
#   rynn eval runs/object_t0_96 --trials 20        # 1/20 (docs/RESULTS.md, "Object at 96x96")
base: object_t0_front.yaml
name: object_t0_96
data:
  image_size: 96
vq:
  dir: runs/_data/small_vq96
  grid: 12
train:
  steps: 4000
  threads: 1
