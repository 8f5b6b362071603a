# object_regions_dart80.yaml (Object task 0 on LIBERO's layout, 80 DART demos, exec noise std 0.5, 2500 steps)
# with the noise truncated symmetrically about each command (data.exec_noise_symmetric) instead of clamped to
# [-1, 1]. The clamp moves large commands less than recorded (0.90 cm of x motion per recorded unit in the clamped
# demos, 1.23 in clean ones), and the clamped runs' missed grasps close 4-6 cm past the can toward the robot,
# in both heads (docs/RESULTS.md): does the bias-free noise take the overshoot away?
#   rynn train configs/small/object_regions_sdart80.yaml
#   rynn train configs/small/object_regions_sdart80_more.yaml    (2500 more steps from its weights)
#   rynn eval runs/object_regions_sdart80_more --trials 20 --videos 1 --threads 1
base: object_regions_dart80.yaml
name: object_regions_sdart80
data:
  path: runs/_data/small_object_regions_t0_d80_sdart05
  exec_noise_symmetric: true
