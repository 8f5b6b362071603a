# 4000 more steps (a new cosine cycle) from long_pair_clean80_widen_ft.yaml's weights (0 / 20 on the evaluation
# states with the soup placed in 6; 1 / 20 from its training layouts, the sauce reached in 4 of 8 after a placed
# soup), on the same 80 clean Long demos: the second grasp was learnt, barely, on the layouts it trained on. Does it
# grow with passes? The bins are the source run's (already widened to these demos), inherited as they are.
#   rynn train configs/small/long_pair_clean80_widen_ft.yaml   (the starting run)
#   rynn train configs/small/long_pair_clean80_widen_ft_more.yaml
#   rynn eval runs/long_pair_clean80_widen_ft_more --trials 20 --videos 1 --threads 1
base: long_pair_clean80_widen_ft.yaml
name: long_pair_clean80_widen_ft_more
train:
  steps: 4000
  init_from: runs/long_pair_clean80_widen_ft
  init_bins: inherit
