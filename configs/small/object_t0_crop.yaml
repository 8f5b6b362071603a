# object_t0_front.yaml (Object task 0, 120 demos, front camera, one frame, K 5) with learned image positions and
# the front camera cropped to the workspace (data.crop, the box of vq_crop.yaml): the items are 1.4x larger in
# the 64x64 frame and the three slot depths fall in different code rows. Tests whether the forward (x) error of
# the approach, on the blind floor in every whole-frame Object model, comes from how small the items are.
#   rynn tokenizer train configs/small/vq_crop.yaml   # the tokenizer of the cropped frames, once
#   rynn train configs/small/object_t0_crop.yaml
#   rynn eval runs/object_t0_crop --trials 20
base: object_t0_front.yaml
name: object_t0_crop
data:
  crop: {top: 0.06, left: 0.14, height: 0.7, width: 0.7}
vq:
  dir: runs/_data/small_vq_crop
model:
  image_pos: learned_2d
