# The second DAgger iteration from the first Object stage (object_regions_dart_dagger2.yaml: 0 / 50, the hover
# back) again at a fifth of the peak learning rate: does a fresh warm-up to 5e-4 on a 2000-step fine-tune undo
# the weights it starts from?
#   rynn train configs/small/object_regions_dart_dagger2_lr1e4.yaml
#   rynn eval runs/object_regions_dart_dagger2_lr1e4 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_regions_dart_dagger2_lr1e4/eval50
base: object_regions_dart_dagger2.yaml
name: object_regions_dart_dagger2_lr1e4
train:
  lr: 0.0001
  threads: 1
