# DAgger from the second stage of the Object line (object_regions_dart_more.yaml: 11 / 50, its arm reaches the can
# in 47 of 50 trials and closes 3-7 cm off): `rynn dagger` lets that policy drive from 40 fresh layouts (seed 1),
# half of the steps running the expert's action (beta 0.5), the expert labelling every step; the successful
# episodes join the run's 40 DART demos. 2500 steps (a new cosine cycle) from the driving run's weights; the
# control is object_regions_dart_more2.yaml (the same steps on the 40 demos alone). From the first stage, whose
# arm never reaches the can, DAgger gave 13 / 50 (object_regions_dart_dagger1.yaml).
#   rynn train configs/small/object_regions_dart_more.yaml   (the driving run)
#   rynn dagger runs/object_regions_dart_more --out runs/_data/small_object_regions_dart_more_dagger1 --episodes 40 --base runs/_data/small_object_regions_t0_d40_dart05
#   rynn train configs/small/object_regions_dart_more_dagger1.yaml
#   rynn eval runs/object_regions_dart_more_dagger1 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_more_dagger1/eval50
base: object_regions_dart_more.yaml
name: object_regions_dart_more_dagger1
data:
  path: runs/_data/small_object_regions_dart_more_dagger1
train:
  init_from: runs/object_regions_dart_more
