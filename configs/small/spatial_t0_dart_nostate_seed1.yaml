# spatial_t0_dart_nostate.yaml (40 DART demos, no state block: 15 / 20, never closed 0, against 10 / 20 and 5
# hovering with the state) with another initialisation and data-order seed: does the hover stay gone?
#   rynn train configs/small/spatial_t0_dart_nostate_seed1.yaml
#   rynn eval runs/spatial_t0_dart_nostate_seed1 --trials 20 --videos 1 --threads 1
base: spatial_t0_dart_nostate.yaml
name: spatial_t0_dart_nostate_seed1
train:
  seed: 1
