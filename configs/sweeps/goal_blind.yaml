# The instruction-blind probe needs a model that succeeds on tasks only the instruction tells apart.
# Goal tasks 0 and 1 share one scene and have fixed targets (the cabinet's drawer, the button); the four
# movable objects change slots every episode in both. With the instruction blanked a policy can at best guess
# which of the two to do. The recipe is suites_t0's (continuous head, K 5, 20 demos a task, one thread),
# with 3500 steps for the two tasks (Goal 0 alone: 20/20 after 2500).
#   rynn sweep configs/sweeps/goal_blind.yaml
#   rynn eval runs/goal_blind/goal_blind-goal01 --trials 20 --blind --policy-only --out runs/goal_blind/goal_blind-goal01/blind
base: ../small/spatial_continuous.yaml
name: goal_blind
out_dir: runs
overrides:
  sequence.chunk: 5
  train.ckpt_every: 250
  train.threads: 1
  eval.trials: 20
runs:
  - name: goal01
    overrides: {data.generate_suite: goal, data.path: runs/_data/small_goal_t01, 'data.tasks': [0, 1],
                train.steps: 3500}
