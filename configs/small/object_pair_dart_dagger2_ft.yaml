# A second DAgger iteration on the Object line: object_pair_dart_dagger1_ft.yaml's policy drives from 40 more
# fresh layouts a task (seed 2), a quarter of the steps running the expert's action (beta 0.25, DAgger's
# beta_i = 0.5^(i-1)); the successful episodes join the first iteration's aggregate (the 40 + 40 DART demos and
# 80 DAgger episodes). 2000 steps (what one session's time left), a new cosine cycle, from the first
# iteration's weights.
#   rynn train configs/small/object_pair_dart_dagger1_ft.yaml   (the driving run)
#   rynn dagger runs/object_pair_dart_dagger1_ft --out runs/_data/small_object_pair_dart_dagger2 --episodes 40 --expert-share 0.25 --seed 2 --base runs/_data/small_object_pair_dart_dagger1
#   rynn train configs/small/object_pair_dart_dagger2_ft.yaml
#   rynn eval runs/object_pair_dart_dagger2_ft --suite object --tasks 0 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_pair_dart_dagger2_ft/object_t0_50
base: object_pair_dart_dagger1_ft.yaml
name: object_pair_dart_dagger2_ft
data:
  path: runs/_data/small_object_pair_dart_dagger2
train:
  steps: 2000
  init_from: runs/object_pair_dart_dagger1_ft
