# long_pair_d80_widen_ft.yaml (4500 steps from the Object pair model on 80 Long DART demos, bins widened: 0 / 20,
# the soup placed in 4, the sauce never reached) on 80 clean Long demos: the DART policies hover over the can,
# reading the gripper command off the gripper state (scripts/close_anticipation.py); on Spatial the clean demos
# gave the better policy (40 clean: 18 / 20; 40 DART: 10 / 20).
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml   (the starting run)
#   rynn train configs/small/long_pair_clean80_widen_ft.yaml
#   rynn eval runs/long_pair_clean80_widen_ft --trials 20 --videos 1 --threads 1
base: long_pair_d80_widen_ft.yaml
name: long_pair_clean80_widen_ft
data:
  path: runs/_data/small_long_regions_t0_d80
  exec_noise: 0
