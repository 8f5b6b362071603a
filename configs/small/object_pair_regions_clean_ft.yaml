# Table (1)'s Object row (object_pair_regions_dart80_ft.yaml: the two-task object_pair data, 40 DART demos a task,
# 4000 steps from the 80-demo one-task DART policy object_regions_dart80_more: 10 / 20 on the Object suite's task 0,
# 26 / 50 on all 50 states) with clean demos for the two tasks instead of DART ones: the DART policies hover over
# the can because they read the gripper command off the gripper state (scripts/close_anticipation.py: they close
# by a chunk's end in 5 of the 16 training chunks where the expert closes, the clean Spatial ones in 16). Does
# the last stage on clean demos make this line close on time?
#   rynn train configs/small/object_regions_dart80_more.yaml      (the starting run)
#   rynn train configs/small/object_pair_regions_clean_ft.yaml
#   rynn eval runs/object_pair_regions_clean_ft --suite object --tasks 0 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_pair_regions_clean_ft/object_t0_50
base: object_pair_regions_dart80_ft.yaml
name: object_pair_regions_clean_ft
data:
  path: runs/_data/small_object_pair_regions_d40
  exec_noise: 0
