# A second DAgger iteration from object_regions_dart_more3_dagger1.yaml: its policy drives from 40 more fresh
# layouts (seed 2), half of the steps running the expert's action (beta 0.5 again: the beta 0.25 iteration of the
# short line collapsed, object_regions_dart_dagger2.yaml, 0 / 50, and its cause is in those episodes); the
# successful episodes join the first iteration's aggregate (the 40 DART demos and 40 DAgger episodes). 2000
# steps, a new cosine cycle, from the first iteration's weights.
#   rynn train configs/small/object_regions_dart_more3_dagger1.yaml   (the driving run)
#   rynn dagger runs/object_regions_dart_more3_dagger1 --out runs/_data/small_object_regions_dart_more3_dagger2 --episodes 40 --seed 2 --base runs/_data/small_object_regions_dart_more3_dagger1
#   rynn train configs/small/object_regions_dart_more3_dagger2.yaml
#   rynn eval runs/object_regions_dart_more3_dagger2 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_more3_dagger2/eval50
base: object_regions_dart_more.yaml
name: object_regions_dart_more3_dagger2
data:
  path: runs/_data/small_object_regions_dart_more3_dagger2
train:
  steps: 2000
  init_from: runs/object_regions_dart_more3_dagger1
