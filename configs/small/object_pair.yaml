# The instruction-blind probe on Object: tasks 0 (alphabet soup, slot 0) and 1 (tomato sauce, slot 2) of the
# object_pair suite share one LIBERO-Object layout (the same initial states and demo layouts); only the
# instruction says which item goes into the basket. object_t0.yaml's recipe, 60 demos a task.
#   rynn train configs/small/object_pair.yaml
#   rynn eval runs/object_pair --trials 20
#   rynn eval runs/object_pair --trials 20 --blind --policy-only --out runs/object_pair/blind   # instruction blanked
# 2026-12-22: 0 / 40 with the instruction (reached 0 + 8), so the blind run was not made (docs/RESULTS.md).
base: object_t0.yaml
name: object_pair
data:
  path: runs/_data/small_object_pair_r_d60
  generate_suite: object_pair
  tasks: [0, 1]
  demos: 60
