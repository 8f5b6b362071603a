# vq.yaml on front frames cropped to the workspace (data.crop): the box keeps the arm, the basket and the six
# Object-suite slots and drops the empty front of the table and most of the wall, so a grocery item (3-4 px at
# 64x64 of the whole frame) is 1.4x larger and the three slot depths fall in different code rows. Wrist frames
# are not cropped. Same frames (the Long suite's), steps and sizes as vq.yaml.
#   rynn tokenizer train configs/small/vq_crop.yaml
# then train with the same box: configs/small/object_t0_crop.yaml.
base: vq.yaml
name: small_vq_crop
data:
  crop: {top: 0.06, left: 0.14, height: 0.7, width: 0.7}
vq:
  dir: runs/_data/small_vq_crop
