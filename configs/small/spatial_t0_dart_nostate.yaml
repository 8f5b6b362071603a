# spatial_t0_dart.yaml (Table (1)'s Spatial recipe on 40 DART demos: 10 / 20, 5 trials hovering at the bowl without
# closing) without the state block (sequence.state: false). Open loop the DART-trained policies predict each chunk's
# gripper as the gripper state they are given: the whole chunk stays open until the fingers have begun to close,
# then all closed (docs/RESULTS.md), so in closed loop nothing starts the close. Without the fingers' state the
# close has to come from the frames.
#   rynn train configs/small/spatial_t0_dart_nostate.yaml
#   rynn eval runs/spatial_t0_dart_nostate --trials 20 --videos 1 --threads 1
base: spatial_t0_dart.yaml
name: spatial_t0_dart_nostate
sequence:
  state: false
