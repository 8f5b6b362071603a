# object_t0_front.yaml with learned image positions and 3x the demos (360 layouts of Object task 0 instead of
# 120), same 6000 steps (so ~0.7 passes over the VLA samples instead of ~2). Tests whether the forward (x) error
# of the approach, on the blind floor in every 120-demo Object model, comes from too few layouts: a VQ code id
# for "the soup in this cell" is seen in few of 108 training layouts (scripts/grasp_probe.py: a ridge read-out of
# the first frame's code ids finds the grasp point 0.80x the blind error in x, the pixels 0.43x).
#   rynn train configs/small/object_t0_d360.yaml     # makes the 360 demos first (~6 min)
#   rynn eval runs/object_t0_pos_d360 --trials 20
base: object_t0_front.yaml
name: object_t0_pos_d360
data:
  path: runs/_data/small_object_t0_d360
  demos: 360
model:
  image_pos: learned_2d
