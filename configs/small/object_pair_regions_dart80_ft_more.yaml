# 3000 more steps (a new cosine cycle) from object_pair_regions_dart80_ft.yaml's weights (Table (1)'s Object row:
# 10 / 20 on states 0-19, 26 / 50 on all 50), on the same 40 DART demos a task: the Object line rose with passes
# (0 / 20 at 2500 steps, 4 at 5000, 10 at 9000 with the pair data); does it go on rising at 12000?
#   rynn train configs/small/object_pair_regions_dart80_ft.yaml   (the starting run)
#   rynn train configs/small/object_pair_regions_dart80_ft_more.yaml
#   rynn eval runs/object_pair_regions_dart80_ft_more --suite object --tasks 0 --trials 50 --videos 1 --threads 1 --policy-only --open-loop 0 --out runs/object_pair_regions_dart80_ft_more/object_t0_50
base: object_pair_regions_dart80_ft.yaml
name: object_pair_regions_dart80_ft_more
train:
  steps: 3000
  init_from: runs/object_pair_regions_dart80_ft
