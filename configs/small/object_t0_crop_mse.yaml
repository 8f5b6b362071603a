# object_t0_crop.yaml with the Action Transformer trained on the squared error of the chunk instead of L1
# (model.head_loss: mse; not in the paper). Under L1 the head learns the median command of the situations it
# cannot tell apart: the Object approach's forward command is -1, 0 or +1 by the soup's depth, and the head gives
# every episode 0 (docs/RESULTS.md). The mean moves the arm the likelier way and lets the closed loop correct.
#   rynn train configs/small/object_t0_crop_mse.yaml
#   rynn eval runs/object_t0_crop_mse --trials 20
base: object_t0_crop.yaml
name: object_t0_crop_mse
model:
  head_loss: mse
