# Paper ablation: the wrist camera and the proprioceptive state both help the policy.
# sequence.wrist: the eye-in-hand frame in every VLA/WM sample; sequence.state: the 8-D state tokens in the prompt.
base: ../small/spatial_continuous.yaml
name: wrist_state
grid:
  sequence.wrist: [true, false]
  sequence.state: [true, false]
