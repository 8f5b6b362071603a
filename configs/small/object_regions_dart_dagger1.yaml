# DAgger from a short run: does the recipe that lifted Table (1)'s Object line (object_pair_dart_dagger1_ft.yaml)
# also work from the first stage of that line, the 2500-step one-task policy on 40 DART demos
# (object_regions_dart.yaml)? Its policy drives from 40 fresh layouts (seed 1) while the expert labels every step,
# half of the steps running the expert's action (beta 0.5); the successful episodes join the 40 DART demos. The
# fine-tune is the control object_regions_dart_more.yaml (2500 more steps, a second cosine cycle, on the demos
# alone) with the aggregate as its data. Measured 2026-12-25 (docs/RESULTS.md, "A fresh machine trains the Object
# line's first two stages again"): 13 / 50 against the control's 11 / 50, no measurable gain from a driver that
# never reaches the can (0 / 20, reached 0).
#   rynn train configs/small/object_regions_dart.yaml   (the driving run)
#   rynn dagger runs/object_regions_dart --out runs/_data/small_object_regions_dart_dagger1 --episodes 40 --base runs/_data/small_object_regions_t0_d40_dart05
#   rynn train configs/small/object_regions_dart_dagger1.yaml
#   rynn eval runs/object_regions_dart_dagger1 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_dagger1/eval50
base: object_regions_dart_more.yaml
name: object_regions_dart_dagger1
data:
  path: runs/_data/small_object_regions_dart_dagger1
