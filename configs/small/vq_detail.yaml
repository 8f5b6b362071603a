# vq.yaml with the detail-weighted L1 (vq.detail_weight): the pixels that differ from their 5x5 surroundings
# (edges, the groceries of the Object scene at 3x3 px) weigh up to several times the table's. With the plain L1
# the 8x8-code tokenizer turns the Object suite's small cans into brown smudges (docs/RESULTS.md, "The tokenizer
# loses the groceries"), so an Object policy cannot tell the soup from the sauces.
#   rynn tokenizer train configs/small/vq_detail.yaml
# then point a run at it: vq.dir=runs/_data/small_vq_detail (same frames, steps and sizes as vq.yaml).
base: vq.yaml
name: small_vq_detail
vq:
  dir: runs/_data/small_vq_detail
  detail_weight: 4.0
