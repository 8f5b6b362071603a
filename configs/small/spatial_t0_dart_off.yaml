# spatial_t0_dart.yaml (Spatial task 0 on 40 DART demos, noise of std 0.5 on the executed position actions: 10 / 20,
# 5 of 20 trials hovering at the bowl without closing; 20 clean demos: 16 / 20) with the noise off on every step
# whose largest position command is below 0.3 (data.exec_noise_off_below: within 1.5 cm of each waypoint of the
# expert), so the demos still show corrections but the expert reaches the grasp point, and closes, clean.
#   rynn train configs/small/spatial_t0_dart_off.yaml
#   rynn eval runs/spatial_t0_dart_off --trials 20 --videos 1 --threads 1
base: spatial_t0_dart.yaml
name: spatial_t0_dart_off
data:
  path: runs/_data/small_spatial_t0_d40_dart05_off03
  exec_noise_off_below: 0.3
