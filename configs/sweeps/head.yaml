# Paper comparison: discrete action tokens vs the continuous Action Transformer head (97.4 vs 93.3 avg; on GPU
# 24.9-48.2 Hz continuous vs 2.5-3.7 Hz discrete; see the hz column).
# joint_*: one model trained with both losses (CE_action + CE_image + alpha * L1), acting with either head;
# discrete_only: alpha = 0, so the continuous head is never trained (the discrete baseline).
base: ../small/spatial_continuous.yaml
name: head
runs:
  - name: joint_continuous
    overrides: {model.head: continuous}
  - name: joint_discrete
    overrides: {model.head: discrete}
  - name: discrete_only
    overrides: {model.head: discrete, model.alpha: 0.0}
