# One DAgger iteration on the Long line: `rynn dagger` lets long_pair_clean80_widen_ft_more.yaml's policy drive
# from 60 fresh layouts (seed 1), half of the steps running the expert's action (beta 0.5), the expert labelling
# every step; the successful episodes join the 80 clean demos. 1000 steps (a new cosine cycle; what one session's
# time left) from the driving run's weights and bins.
#   rynn train configs/small/long_pair_clean80_widen_ft_more.yaml   (the driving run)
#   rynn dagger runs/long_pair_clean80_widen_ft_more --out runs/_data/small_long_clean80_dagger1 --episodes 60 --base runs/_data/small_long_regions_t0_d80
#   rynn train configs/small/long_pair_clean80_dagger1_ft.yaml
#   rynn eval runs/long_pair_clean80_dagger1_ft --trials 20 --videos 1 --threads 1
base: long_pair_clean80_widen_ft_more.yaml
name: long_pair_clean80_dagger1_ft
data:
  path: runs/_data/small_long_clean80_dagger1
train:
  steps: 1000
  init_from: runs/long_pair_clean80_widen_ft_more
