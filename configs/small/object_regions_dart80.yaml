# object_regions_dart.yaml (its base: Object task 0 on LIBERO's layout, DART demos with exec noise std 0.5, 2500
# steps, K 5, front + wrist, 2 frames, state, one thread) on 80 demos instead of 40: does more data, rather than
# more steps, close the held-out z error that separates reaching the can from hovering over it? The 40-demo runs:
# 6 / 20 (Zen 3) and 0 / 20 (Zen 5) at 2500 steps, 6 / 20 at 5000 (object_regions_dart_more.yaml).
#   rynn train configs/small/object_regions_dart80.yaml
#   rynn train configs/small/object_regions_dart80_more.yaml    (2500 more steps from its weights)
#   rynn eval runs/object_regions_dart80_more --trials 20 --videos 1 --threads 1
base: object_regions_dart.yaml
name: object_regions_dart80
data:
  path: runs/_data/small_object_regions_t0_d80_dart05
  demos: 80
