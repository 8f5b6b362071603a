# Object task 0 ("pick up the alphabet soup and place it in the basket") on the LIBERO-Object layout: as in
# LIBERO's BDDL files each grocery starts in its own 5 cm region, the soup always in slot 0 (sim/suites_libero.cpp;
# the earlier layout that shuffles the slots every episode is the suite object_shuffled). The recipe of
# object_t0_crop.yaml, the best of the shuffled runs: 120 demos, front camera cropped to the workspace, one frame,
# 8-D state, K 5, learned image positions, the cropped-frame tokenizer.
#   rynn tokenizer train configs/small/vq_crop.yaml   # once (the shuffled scenes' frames; the same items and camera)
#   rynn train configs/small/object_t0.yaml
#   rynn eval runs/object_t0 --trials 20
# 2026-12-22: 0 / 20, reached 0 (47 min of training beside two others; docs/RESULTS.md, "Object and Long on LIBERO's layout").
base: object_t0_crop.yaml
name: object_t0
data:
  path: runs/_data/small_object_r_t0_d120
  generate_suite: object
train:
  steps: 4000
