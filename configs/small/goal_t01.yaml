# The instruction-blind probe: a model that succeeds on two tasks only the instruction tells apart.
# Goal tasks 0 ("open the drawer of the cabinet") and 1 ("press the button") share one scene with fixed targets;
# the four movable objects change slots every episode in both, so the first frame does not say which task it is.
# The recipe of configs/sweeps/suites_t0.yaml (continuous head, K 5, 20 demos a task, one thread), with 3500
# steps for the two tasks (Goal 0 alone: 20/20 after 2500). About 71 min of training beside another run.
#   rynn train configs/small/goal_t01.yaml
#   rynn eval runs/goal_t01 --trials 20
#   rynn eval runs/goal_t01 --trials 20 --blind --policy-only --out runs/goal_t01/blind   # instruction blanked
base: spatial_continuous.yaml
name: goal_t01
data:
  path: runs/_data/small_goal_t01
  generate_suite: goal
  tasks: [0, 1]
sequence:
  chunk: 5
train:
  steps: 3500
  ckpt_every: 250
  threads: 1
