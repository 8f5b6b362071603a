# DAgger from the fourth stage of the Object line (object_regions_dart_more3.yaml: 20 / 50, reaches the can in 46
# of 50 trials, never closes in 3): `rynn dagger` lets that policy drive from 40 fresh layouts (seed 1), half of
# the steps running the expert's action (beta 0.5), the expert labelling every step; the successful episodes join
# the run's 40 DART demos. 2500 steps (a new cosine cycle) from the driving run's weights; the control is
# object_regions_dart_more4.yaml (the same steps on the 40 demos alone). From the second stage (11 / 50) the same
# recipe gave 11 / 50 against its control's 21 / 50 (object_regions_dart_more_dagger1.yaml).
#   rynn train configs/small/object_regions_dart_more3.yaml   (the driving run)
#   rynn dagger runs/object_regions_dart_more3 --out runs/_data/small_object_regions_dart_more3_dagger1 --episodes 40 --base runs/_data/small_object_regions_t0_d40_dart05
#   rynn train configs/small/object_regions_dart_more3_dagger1.yaml
#   rynn eval runs/object_regions_dart_more3_dagger1 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_more3_dagger1/eval50
base: object_regions_dart_more.yaml
name: object_regions_dart_more3_dagger1
data:
  path: runs/_data/small_object_regions_dart_more3_dagger1
train:
  init_from: runs/object_regions_dart_more3
