# A 2x2 sweep of the tiny tier (tests/train/sweep_test.cpp): wrist camera on/off x action mask on/off.
# rynn sweep configs/sweeps/tiny_smoke.yaml  ->  runs/tiny_smoke/table.{md,csv}
base: ../tiny.yaml
name: tiny_smoke
grid:
  sequence.wrist: [true, false]
  sequence.action_mask: [true, false]
