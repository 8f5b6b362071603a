# A second DAgger iteration on the short Object line: object_regions_dart_dagger1.yaml's policy drives from 40 more
# fresh layouts (seed 2), a quarter of the steps running the expert's action (beta 0.25, DAgger's
# beta_i = 0.5^(i-1)); the successful episodes join the first iteration's aggregate (the 40 DART demos and 40
# DAgger episodes). 2000 steps, a new cosine cycle, from the first iteration's weights, on both cores.
# Measured 2026-12-25: 0 / 50, reached 0 (the hover back; docs/RESULTS.md, "A fresh machine trains ...").
#   rynn train configs/small/object_regions_dart_dagger1.yaml   (the driving run)
#   rynn dagger runs/object_regions_dart_dagger1 --out runs/_data/small_object_regions_dart_dagger2 --episodes 40 --expert-share 0.25 --seed 2 --base runs/_data/small_object_regions_dart_dagger1
#   rynn train configs/small/object_regions_dart_dagger2.yaml
#   rynn eval runs/object_regions_dart_dagger2 --trials 50 --videos 1 --threads 2 --policy-only --open-loop 0 --out runs/object_regions_dart_dagger2/eval50
base: object_regions_dart_dagger1.yaml
name: object_regions_dart_dagger2
data:
  path: runs/_data/small_object_regions_dart_dagger2
train:
  steps: 2000
  threads: 2
  init_from: runs/object_regions_dart_dagger1
