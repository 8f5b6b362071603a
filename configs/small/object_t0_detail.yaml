# Object task 0 ("pick up the alphabet soup and place it in the basket") with 120 demos and the detail-weighted
# tokenizer (vq_detail.yaml), trained twice as long as the Table (1) rows: the 2500-step row object_d120 of
# configs/sweeps/suites_t0.yaml was ~0.85 passes over its VLA samples and under-fitted.
#   rynn tokenizer train configs/small/vq_detail.yaml     # once
#   rynn train configs/small/object_t0_detail.yaml        # about 95 min at one thread beside another run
#   rynn eval runs/object_t0_detail --trials 20
base: spatial_continuous.yaml
name: object_t0_detail
data:
  path: runs/_data/small_object_t0_d120
  generate_suite: object_shuffled
  tasks: [0]
  demos: 120
vq:
  dir: runs/_data/small_vq_detail
sequence:
  chunk: 5
train:
  steps: 5000
  ckpt_every: 250
  threads: 1
