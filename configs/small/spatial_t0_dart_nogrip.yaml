# spatial_t0_dart.yaml (Spatial task 0 on 40 DART demos, 2500 steps: 10 / 20, 5 trials never close) with the
# gripper's two finger dims of the state held at their midpoint (sequence.state_drop: [6, 7]): the arm's pose
# stays in the state block, the gripper's opening does not. Without the whole state block the hover went (never
# closed 0 and 1 in two seeds, against 5) but the success did not reliably rise (15 and 6 / 20): is it the gripper
# dims the DART policy copies its gripper command from (scripts/close_anticipation.py)?
#   rynn train configs/small/spatial_t0_dart_nogrip.yaml
#   rynn eval runs/spatial_t0_dart_nogrip --trials 20 --videos 1 --threads 1
base: spatial_t0_dart.yaml
name: spatial_t0_dart_nogrip
sequence:
  state_drop: [6, 7]
